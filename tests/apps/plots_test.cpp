// `phase compare --plots DIR`: gnuplot PNGs of energy against time and error against step size,
// with the data files they were drawn from; a clear error when gnuplot is missing.
#include <gtest/gtest.h>

#include "image_file.hpp"
#include "phase_process.hpp"

namespace {

namespace fs = std::filesystem;
using phase::testing::Outcome;
using phase::testing::slurp;

class Plots : public phase::testing::ScratchTest {};

TEST_F(Plots, EnergyAndConvergencePngs) {
  const fs::path plots = dir_ / "plots";
  const Outcome o = phase("compare circle --duration 1 --plots " + plots.string());
  ASSERT_EQ(o.code, 0) << o.err;
  for (const char* png : {"energy.png", "convergence.png"}) {
    const auto image = phase::render::readPng(plots / png);
    EXPECT_EQ(image.width, 960) << png;
    EXPECT_EQ(image.height, 600) << png;
  }
  const std::string convergence = slurp(plots / "convergence.dat");
  EXPECT_TRUE(convergence.starts_with("dt euler ")) << convergence;
  EXPECT_EQ(std::count(convergence.begin(), convergence.end(), '\n'), 1 + 5);  // dt .. dt/16
  const std::string energy = slurp(plots / "energy.dat");
  EXPECT_EQ(std::count(energy.begin(), energy.end(), '\n'), 1 + 31);  // 30 fps for 1 s
  for (const auto& entry : fs::directory_iterator(plots))             // no partial PNG or log left
    EXPECT_FALSE(entry.path().filename().string().starts_with(".")) << entry.path();
}

TEST_F(Plots, WithoutGnuplotAClearErrorAndNothingWritten) {
  const fs::path plots = dir_ / "plots";
  const Outcome o =
      shell("PATH=/nonexistent " + std::string(PHASE_CLI) + " compare --plots " + plots.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--plots needs gnuplot"), std::string::npos) << o.err;
  EXPECT_TRUE(o.out.empty()) << o.out;
  EXPECT_FALSE(fs::exists(plots));
}

}  // namespace
