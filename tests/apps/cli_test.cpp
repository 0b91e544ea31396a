// The `phase` command line as a user runs it: exit codes, messages, and the files it writes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("phase-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command =
        std::string(PHASE_CLI) + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }

  /// Expects exit code 2, one line on stderr containing `message`, and no output files.
  void expectUsageError(const std::string& args, const std::string& message) {
    const fs::path out = dir_ / "result";
    const Outcome o = run(args + " --out " + out.string());
    EXPECT_EQ(o.code, 2) << args << "\n" << o.err;
    EXPECT_NE(o.err.find(message), std::string::npos) << args << "\nstderr: " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(out / "states.csv"));
    EXPECT_FALSE(fs::exists(out / "energy.csv"));
  }

  fs::path dir_;
};

TEST_F(Cli, RunWritesStatesAndEnergy) {
  const fs::path out = dir_ / "result";
  const Outcome o = run("run string --set particles=4 --duration 1 --fps 10 --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string states = slurp(out / "states.csv");
  EXPECT_EQ(states.substr(0, states.find('\n')),
            "t,X0,X1,X2,X3,X4,X5,X6,X7,X8,X9,X10,X11,X12,X13,X14,X15,X16,X17,X18,X19,X20,X21,"
            "X22,X23");
  EXPECT_EQ(std::count(states.begin(), states.end(), '\n'), 1 + 11);  // header + 11 frames
  const std::string energy = slurp(out / "energy.csv");
  EXPECT_EQ(energy.substr(0, energy.find('\n')), "t,kinetic,potential,total");
  EXPECT_EQ(std::count(energy.begin(), energy.end(), '\n'), 1 + 11);
  EXPECT_NE(o.out.find("states.csv"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(out)) {  // no temporary files left behind
    EXPECT_TRUE(entry.path().filename() == "states.csv" || entry.path().filename() == "energy.csv")
        << entry.path();
  }
}

TEST_F(Cli, RunWithNoArgumentsRunsTheStringDemo) {
  // Run from inside the scratch folder so the default output folder lands there.
  const std::string command = "cd " + dir_.string() + " && " + PHASE_CLI + " run >/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string states = slurp(dir_ / "out" / "states.csv");
  EXPECT_EQ(std::count(states.begin(), states.end(), '\n'), 1 + 151);  // 5 s at 30 fps
}

TEST_F(Cli, BadInputExitsTwoWithOneLine) {
  expectUsageError("run rope", "unknown system 'rope'");
  expectUsageError("run --integrator rk5", "unknown integrator 'rk5'");
  expectUsageError("run --set stifness=3", "no parameter 'stifness'");
  expectUsageError("run --set particles", "--set expects name=value");
  expectUsageError("run --set mass=heavy", "not a number");
  expectUsageError("run --set mass=-1", "mass");
  expectUsageError("run --dt 0", "--dt");
  expectUsageError("run --dt -0.01", "--dt");
  expectUsageError("run --dt nan", "--dt");
  expectUsageError("run --dt inf", "--dt");
  expectUsageError("run --duration -1", "--duration");
  expectUsageError("run --fps 0", "--fps");
  expectUsageError("run --bogus", "bogus");
  expectUsageError("run --integrator dopri5 --rtol 0", "--rtol");
  expectUsageError("run --rtol -1e-6", "--rtol");
  expectUsageError("run --rtol nan", "--rtol");
  expectUsageError("run --atol 0", "--atol");
  expectUsageError("run --atol nan", "--atol");
}

TEST_F(Cli, UnwritableOutputFolderExitsTwo) {
  const fs::path file = dir_ / "a-file";
  std::ofstream(file) << "x";
  const Outcome o = run("run --duration 0.1 --out " + (file / "sub").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("cannot create output folder"), std::string::npos) << o.err;
}

TEST_F(Cli, DivergenceExitsNonZeroAndWritesNothing) {
  const fs::path out = dir_ / "result";
  const Outcome o =
      run("run string --integrator euler --dt 0.02 --duration 20 --out " + out.string());
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("diverged at t = "), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out / "states.csv"));
  EXPECT_FALSE(fs::exists(out / "energy.csv"));
}

TEST_F(Cli, CompareListsEveryIntegrator) {
  const Outcome o = run("compare circle --dt 0.01 --duration 6.283185307179586");
  ASSERT_EQ(o.code, 0) << o.err;
  for (const char* name : {"euler", "midpoint", "trapezoid", "ralston", "heun3", "rk4", "rk38",
                           "bs3", "dopri5", "tsit5", "dop853", "vern7", "vern9", "rejected"}) {
    EXPECT_NE(o.out.find(name), std::string::npos) << name;
  }
  EXPECT_NE(o.out.find("exact solution"), std::string::npos);
}

TEST_F(Cli, CompareShowsWhereExplicitMethodsDiverge) {
  // At this step eight fixed-step methods diverge between t = 1.8 and 6.9 s.
  const Outcome o = run("compare string --dt 0.02 --duration 6");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("diverged at t = "), std::string::npos) << o.out;
}

TEST_F(Cli, RunsASceneFileWithCommandLineOverrides) {
  const fs::path out = dir_ / "scene";
  const Outcome o = run(std::string("run ") + PHASE_SOURCE_DIR +
                        "/scenes/smoke.toml --duration 0.5 --fps 10 --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string states = slurp(out / "states.csv");
  EXPECT_EQ(std::count(states.begin(), states.end(), '\n'), 1 + 6);  // 0.5 s at 10 fps
  // Particles are born as it runs: the header is as wide as the widest frame, and the first
  // frame (no particle yet) is a time followed by empty fields.
  const std::string header = states.substr(0, states.find('\n'));
  const std::string firstRow =
      states.substr(header.size() + 1, states.find('\n', header.size() + 1) - header.size() - 1);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','),
            std::count(firstRow.begin(), firstRow.end(), ','));
  EXPECT_EQ(firstRow.substr(0, 2), "0,");
  EXPECT_NE(o.out.find("particles born"), std::string::npos);
}

// A scene whose cloth collides with itself says what self-collision did; one without says
// nothing of it.
TEST_F(Cli, RunPrintsSelfCollisionFiguresForASelfCollidingCloth) {
  const Outcome fold =
      run(std::string("run ") + PHASE_SOURCE_DIR +
          "/scenes/cloth-fold.toml --duration 1 --fps 10 -q --out " + (dir_ / "fold").string());
  ASSERT_EQ(fold.code, 0) << fold.err;
  // Parsed with sscanf: GCC 12's <regex> trips -Wmaybe-uninitialized under AddressSanitizer.
  const std::size_t at = fold.out.find("\n  self-collision: ");
  ASSERT_NE(at, std::string::npos) << fold.out;
  unsigned long long impulses = 0, zones = 0, rounds = 0, past = 0;
  int consumed = 0;
  ASSERT_EQ(std::sscanf(fold.out.c_str() + at,
                        "\n  self-collision: %llu impulses, %llu steps with impact zones, %llu "
                        "rounds of strain limit after it, %llu steps left past the limit by it%n",
                        &impulses, &zones, &rounds, &past, &consumed),
            4)
      << fold.out;
  EXPECT_EQ(fold.out[at + static_cast<std::size_t>(consumed)], '\n') << fold.out;
  EXPECT_GT(impulses, 0u) << fold.out;  // the cloth reaches itself within 1 s
  const Outcome flat = run(std::string("run ") + PHASE_SOURCE_DIR +
                           "/scenes/cloth-on-sphere.toml --duration 0.1 --fps 10 -q --out " +
                           (dir_ / "flat").string());
  ASSERT_EQ(flat.code, 0) << flat.err;
  EXPECT_EQ(flat.out.find("self-collision"), std::string::npos) << flat.out;
}

TEST_F(Cli, ASceneErrorExitsTwoWithItsLocation) {
  const fs::path out = dir_ / "result";
  const std::string file = std::string(PHASE_SOURCE_DIR) + "/tests/scene/errors/unknown-key.toml";
  const Outcome o = run("run " + file + " --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find(file + ":6:1: [[string]] #1 has no key 'stifness'"), std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("run " + std::string(PHASE_SOURCE_DIR) + "/scenes/string.toml --set mass=1").code,
            2);
  EXPECT_EQ(run("run no/such/scene.toml").code, 2);
}

TEST_F(Cli, EveryMalformedSceneFileExitsTwoWithItsLocationAndWritesNothing) {
  int files = 0;
  for (const auto& entry :
       fs::directory_iterator(std::string(PHASE_SOURCE_DIR) + "/tests/scene/errors")) {
    ++files;
    const fs::path out = dir_ / ("result-" + entry.path().stem().string());
    const Outcome o = run("run " + entry.path().string() + " --out " + out.string());
    EXPECT_EQ(o.code, 2) << entry.path();
    EXPECT_EQ(o.err.rfind("phase: error: " + entry.path().string() + ":", 0), 0u) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(out)) << entry.path();
  }
  EXPECT_GE(files, 15);
}

TEST_F(Cli, ASceneNamesItsExportFormats) {
  const fs::path scene = dir_ / "export.toml";
  std::ofstream(scene) << "[output]\nformats = [\"vtk\"]\n\n[[string]]\nparticles = 3\n";
  const fs::path out = dir_ / "exported";
  const Outcome o = run("run " + scene.string() + " --duration 0.1 --fps 10 --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "vtk" / "export.pvd"));
  std::ofstream(scene) << "[output]\nformats = [\"stl\"]\n\n[[string]]\n";
  EXPECT_EQ(run("run " + scene.string() + " --out " + out.string()).code, 2);
}

TEST_F(Cli, SystemsListsParametersAndDefaults) {
  const Outcome o = run("systems");
  ASSERT_EQ(o.code, 0);
  for (const char* word : {"circle", "pendulum", "string", "particles", "mass", "stiffness",
                           "damping", "drag", "length", "rk4"}) {
    EXPECT_NE(o.out.find(word), std::string::npos) << word;
  }
}

}  // namespace

namespace {

TEST_F(Cli, RunAdaptiveReportsStepsAndRejections) {
  const fs::path out = dir_ / "result";
  const Outcome o =
      run("run pendulum --integrator dopri5 --rtol 1e-6 --atol 1e-9 --duration 2 "
          "--fps 10 --out " +
          out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("adaptive, rtol = 1e-06, atol = 1e-09"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("rejected"), std::string::npos) << o.out;
  const std::string states = slurp(out / "states.csv");
  EXPECT_EQ(std::count(states.begin(), states.end(), '\n'), 1 + 21);  // frames, not steps
}

}  // namespace
