// --threads on the command line and `threads` in a scene: a bad count is a usage error (exit 2)
// that names it, the run's summary says how many threads it used, and the states it writes do
// not depend on that number.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "phase_process.hpp"

namespace phase {
namespace {

namespace fs = std::filesystem;
using testing::Outcome;

constexpr const char* kString =
    "[[string]]\nparticles = 5\nmass = 0.1\nstiffness = 100\nlength = 1\n";

class ThreadsCli : public testing::ScratchTest {
 protected:
  Outcome runTo(const std::string& args, const fs::path& out) {
    return phase(args + " --quiet --out " + out.string());
  }
  /// Exit 2, `part` on stderr, nothing written (compare writes no folder: `out` false).
  void expectUsageError(const std::string& args, const std::string& part, bool out = true) {
    const fs::path folder = dir_ / "refused";
    const Outcome o = out ? runTo(args, folder) : phase(args + " --quiet");
    EXPECT_EQ(o.code, 2) << args << "\n" << o.err;
    EXPECT_NE(o.err.find(part), std::string::npos) << args << "\n" << o.err;
    EXPECT_FALSE(fs::exists(folder)) << args;
  }
};

TEST_F(ThreadsCli, BadCountsAreUsageErrors) {
  expectUsageError("run string --duration 0.01 --threads 0",
                   "--threads must be a whole number >= 1, got 0");
  expectUsageError("run string --duration 0.01 --threads -2",
                   "--threads must be a whole number >= 1, got -2");
  expectUsageError("run string --duration 0.01 --threads two", "--threads");
  expectUsageError("compare string --duration 0.01 --threads 0",
                   "--threads must be a whole number >= 1, got 0", false);
  const fs::path scene = dir_ / "bad.toml";
  std::ofstream(scene) << "[simulation]\nthreads = 0\n" << kString;
  expectUsageError("run " + scene.string(), "threads: expected a whole number >= 1");
}

TEST_F(ThreadsCli, TheSummarySaysTheThreadsAndTheStatesDoNotDependOnThem) {
  // A string long enough that its loops are shared (6000 particles and springs).
  const std::string args =
      "run string --set particles=6000 -i rk4 --dt 1e-4 --duration 0.002 --fps 1000";
  const Outcome one = runTo(args + " --threads 1", dir_ / "one");
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_NE(one.out.find("1 rank, 1 thread\n"), std::string::npos) << one.out;
  const Outcome two = runTo(args + " --threads 2", dir_ / "two");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_NE(two.out.find("1 rank, 2 threads\n"), std::string::npos) << two.out;
  const std::string states = testing::slurp(dir_ / "one" / "states.csv");
  EXPECT_GT(states.size(), 10000u);
  EXPECT_EQ(states, testing::slurp(dir_ / "two" / "states.csv"));
  // A scene's own count, overridden by the flag.
  const fs::path scene = dir_ / "three.toml";
  std::ofstream(scene) << "[simulation]\nthreads = 3\nduration = 0.01\n" << kString;
  const Outcome three = runTo("run " + scene.string(), dir_ / "three");
  ASSERT_EQ(three.code, 0) << three.err;
  EXPECT_NE(three.out.find("1 rank, 3 threads\n"), std::string::npos) << three.out;
  const Outcome flag = runTo("run " + scene.string() + " --threads 1", dir_ / "flag");
  ASSERT_EQ(flag.code, 0) << flag.err;
  EXPECT_NE(flag.out.find("1 rank, 1 thread\n"), std::string::npos) << flag.out;
}

}  // namespace
}  // namespace phase
