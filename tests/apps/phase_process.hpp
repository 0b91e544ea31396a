#pragma once
// Running the built `phase` binary (or any command) from a test, in a scratch folder of its own.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace phase::testing {

/// The environment of the tests' `phase view` runs: Mesa's software rasteriser, and in
/// sanitized builds no leak check. The LeakSanitizer of Debian 12's GCC 12 crashes at the
/// viewer's exit in about half of its runs ("Tracer caught signal 11" while it reads a dynamic
/// TLS range such as 0x1647-0x1800002749, a bug of the runtime, not a leak); ASan's other checks
/// and UBSan stay on, and the library's leaks are checked by every other test.
inline std::string viewerEnvironment() {
#ifdef PHASE_SANITIZED
  return "LIBGL_ALWAYS_SOFTWARE=1 ASAN_OPTIONS=detect_leaks=0 ";
#else
  return "LIBGL_ALWAYS_SOFTWARE=1 ";
#endif
}

struct Outcome {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh scratch folder per test, removed afterwards.
class ScratchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("phase-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Runs a shell command line, its output captured.
  Outcome shell(const std::string& command) {
    const auto out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const int status = std::system((command + " >" + out.string() + " 2>" + err.string()).c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }
  /// Runs `phase ARGS`.
  Outcome phase(const std::string& args) { return shell(std::string(PHASE_CLI) + " " + args); }

  std::filesystem::path dir_;
};

}  // namespace phase::testing
