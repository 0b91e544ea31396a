// `phase view` under Xvfb (a virtual X display, Mesa's software rasteriser): it opens a window,
// draws frames, switches the integrator from a script and exits cleanly with a screenshot that
// is not blank; without a display it fails with one line that suggests `phase render`.
#include <gtest/gtest.h>

#include "image_file.hpp"
#include "phase_process.hpp"

namespace {

namespace fs = std::filesystem;
using phase::testing::Outcome;

class View : public phase::testing::ScratchTest {};

TEST_F(View, ScriptedRunUnderXvfbSwitchesTheIntegratorAndTakesAScreenshot) {
  const fs::path shot = dir_ / "shot.png";
  const Outcome o =
      shell("LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s '-screen 0 1024x768x24' " +
            std::string(PHASE_CLI) + " view string --frames 30 --script integrator=euler@10 " +
            "--width 640 --height 400 --screenshot " + shot.string());
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("frame 10: integrator euler"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("30 frames"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("integrator euler"), std::string::npos) << o.out;
  const auto image = phase::render::readPng(shot);
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 400);
  // Not blank: a good share of pixels differ from the top-right corner's background colour
  // (the particles, the springs and the control panel).
  const std::size_t corner = (static_cast<std::size_t>(image.width) - 1) * 3;
  std::size_t differing = 0;
  for (std::size_t p = 0; p < image.rgb.size(); p += 3) {
    int d = 0;
    for (std::size_t c = 0; c < 3; ++c)
      d = std::max(d, std::abs(int(image.rgb[p + c]) - int(image.rgb[corner + c])));
    differing += d > 30 ? 1 : 0;
  }
  EXPECT_GT(differing, image.rgb.size() / 3 / 50) << "the screenshot looks blank";
  EXPECT_FALSE(fs::exists(dir_ / "imgui.ini"));
}

TEST_F(View, WithoutADisplayOneLineSuggestingRender) {
  const Outcome o = shell("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(PHASE_CLI) + " view");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("phase render"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
}

TEST_F(View, ABadScriptIsAUsageError) {
  const Outcome o = shell("LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a " + std::string(PHASE_CLI) +
                          " view --frames 2 --script integrator=euler");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--script"), std::string::npos) << o.err;
}

}  // namespace
