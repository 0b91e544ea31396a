// A method's settings on the command line: --option NAME=VALUE in run and compare, the scene
// file's [simulation.options] against --integrator, and how `phase systems` lists them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "phase/ode/stepper.hpp"
#include "phase_process.hpp"

namespace phase {
namespace {

namespace fs = std::filesystem;
using testing::Outcome;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

long lines(const std::string& text) {
  return std::count(text.begin(), text.end(), '\n');
}

class CliOptions : public testing::ScratchTest {
 protected:
  /// Expects exit code 2, one line on stderr containing every one of `parts`, and no output
  /// (in a folder of its own given with --out, unless `out` is false: compare writes none).
  Outcome expectUsageError(const std::string& args, const std::vector<std::string>& parts,
                           bool out = true) {
    const fs::path folder = dir_ / ("usage-error-" + std::to_string(++usageErrors_));
    const Outcome o = phase(args + (out ? " --out " + folder.string() : std::string()));
    EXPECT_EQ(o.code, 2) << args << "\n" << o.err;
    EXPECT_EQ(o.err.rfind("phase: error: ", 0), 0u) << args << "\n" << o.err;
    for (const std::string& part : parts)
      EXPECT_TRUE(contains(o.err, part)) << args << "\nmissing: " << part << "\nstderr: " << o.err;
    EXPECT_EQ(lines(o.err), 1) << o.err;
    EXPECT_FALSE(fs::exists(folder)) << args;
    return o;
  }

  /// Runs `phase ARGS --out` a folder of its own; `folder` is set to it.
  Outcome runTo(const std::string& args, fs::path* folder = nullptr) {
    const fs::path out = dir_ / ("run-" + std::to_string(++runs_));
    if (folder) *folder = out;
    return phase(args + " --out " + out.string());
  }

  /// A scene file in the scratch folder.
  std::string scene(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  int usageErrors_ = 0;
  int runs_ = 0;
};

TEST_F(CliOptions, AnUnknownOptionListsTheMethodsOptions) {
  // The default integrator, dopri5: its options are the controller's.
  std::vector<std::string> parts = {"integrator 'dopri5' has no option 'bogus'; its options: "};
  for (const MethodOptionSpec& spec : stepperInfo("dopri5").options)
    parts.push_back(spec.name + " (default " + spec.defaultValue + ")");
  expectUsageError("run string --duration 0.1 --option bogus=1", parts);

  parts = {"integrator 'backward_euler' has no option 'bogus'; its options: "};
  for (const MethodOptionSpec& spec : stepperInfo("backward_euler").options)
    parts.push_back(spec.name + " (default " + spec.defaultValue + ")");
  expectUsageError("run string --integrator backward_euler --option bogus=1", parts);

  expectUsageError("run string --integrator rk4 --option bogus=1",
                   {"integrator 'rk4' has no option 'bogus'; its options: none"});
}

TEST_F(CliOptions, ABadValueNamesTheOptionAndTheValue) {
  expectUsageError("run string --integrator backward_euler --option newton_iterations=0",
                   {"integrator 'backward_euler', option newton_iterations: expected a whole "
                    "number >= 1, got '0'"});
  expectUsageError("run string --integrator backward_euler --option newton_tolerance=-1",
                   {"option newton_tolerance: expected a number > 0, got '-1'"});
  expectUsageError("run string --integrator backward_euler --option refresh_jacobian=maybe",
                   {"option refresh_jacobian: expected true or false, got 'maybe'"});
  const std::string cloth = scene("cloth.toml", "[[cloth]]\nrows = 4\ncolumns = 4\n");
  expectUsageError("run " + cloth + " --integrator baraff_witkin --option preconditioner=bogus",
                   {"option preconditioner: expected one of diagonal, block_diagonal, "
                    "symmetric_gauss_seidel, got 'bogus'"});
  expectUsageError("run string --option safety=2",
                   {"integrator 'dopri5', option safety: expected a number > 0 and <= 1, got '2'"});
}

// A malformed --option is refused while the command line is parsed, as one line.
TEST_F(CliOptions, AMalformedAssignmentIsAUsageError) {
  expectUsageError("run string --option newton_iterations", {"--option expects name=value"});
  expectUsageError("run string --option =3", {"--option expects name=value, got '=3'"});
}

TEST_F(CliOptions, AValidOptionRunsAndWritesStates) {
  const fs::path out = dir_ / "result";
  const Outcome o = phase(
      "run string --set particles=4 --integrator backward_euler --option newton_iterations=20 "
      "--option newton_tolerance=1e-10 --dt 0.01 --duration 0.5 --fps 10 --out " +
      out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err, "");
  const std::string states = testing::slurp(out / "states.csv");
  EXPECT_EQ(lines(states), 1 + 6);  // header + 0.5 s at 10 fps
  EXPECT_TRUE(fs::exists(out / "energy.csv"));
  EXPECT_TRUE(contains(o.out, "backward_euler")) << o.out;
}

TEST_F(CliOptions, AnOptionReachesTheMethod) {
  // One Newton iteration cannot converge on a stiff string at a large step: where the default
  // takes every step whole, the run takes each in pieces (and says so).
  const std::string args =
      "run string --set particles=6 --set stiffness=5000 --integrator backward_euler --dt 0.01 "
      "--duration 0.2 --fps 10";
  const fs::path good = dir_ / "good", bad = dir_ / "bad";
  const Outcome ok = phase(args + " --out " + good.string());
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_FALSE(contains(ok.out, "steps split")) << ok.out;
  // With one iteration every step fails whole and is taken in halves instead.
  const Outcome split = phase(args + " --option newton_iterations=1 --out " + bad.string());
  EXPECT_EQ(split.code, 0) << split.err;
  EXPECT_TRUE(contains(split.out, "steps split where Newton failed: 20 of 20")) << split.out;
}

TEST_F(CliOptions, ALaterOptionWins) {
  const fs::path out = dir_ / "result";
  const Outcome o = phase(
      "run string --integrator backward_euler --option newton_iterations=0 "
      "--option newton_iterations=10 --duration 0.1 --out " +
      out.string());
  EXPECT_EQ(o.code, 0) << o.err;
}

TEST_F(CliOptions, NumbersInMessagesPrintAsGiven) {
  expectUsageError("run --rtol -1e-9", {"--rtol must be a positive finite tolerance, got -1e-09"});
  expectUsageError("run --dt 0", {"--dt must be a positive finite step in seconds, got 0"});
  expectUsageError("run --duration -2.5", {"--duration", "got -2.5"});
}

TEST_F(CliOptions, SystemsListsEachMethodsOptionsAndTheDefaultIntegrator) {
  const Outcome o = phase("systems");
  ASSERT_EQ(o.code, 0) << o.err;
  std::vector<std::string> rows;
  std::istringstream in(o.out);
  for (std::string row; std::getline(in, row);)
    rows.push_back(row);
  // The integrator's own line ("  backward_euler ..."), then its options, indented deeper,
  // up to the next integrator's line.
  const auto section = [&](const std::string& method) {
    std::string text;
    bool inside = false;
    for (const std::string& row : rows) {
      const bool integratorLine = row.size() > 2 && row.rfind("  ", 0) == 0 && row[2] != ' ';
      if (integratorLine) inside = row.rfind("  " + method + " ", 0) == 0;
      if (inside) text += row + "\n";
    }
    return text;
  };
  const std::string implicit = section("backward_euler");
  ASSERT_FALSE(implicit.empty()) << o.out;
  const StepperInfo& info = stepperInfo("backward_euler");
  for (const MethodOptionSpec& spec : info.options) {
    bool listed = false;
    std::istringstream rowsOfSection(implicit);
    for (std::string row; std::getline(rowsOfSection, row);) {
      listed = listed || (contains(row, spec.name) && contains(row, spec.defaultValue));
    }
    EXPECT_TRUE(listed) << spec.name << " (default " << spec.defaultValue << ") under\n"
                        << implicit << "\nin\n"
                        << o.out;
  }
  EXPECT_TRUE(contains(implicit, "newton_tolerance")) << o.out;
  // dopri5 is named as the default integrator (on its own line or in the heading).
  bool defaultNamed = false;
  for (const std::string& row : rows) {
    defaultNamed = defaultNamed || (contains(row, "dopri5") && contains(row, "default"));
  }
  EXPECT_TRUE(defaultNamed) << o.out;
}

TEST_F(CliOptions, CompareAppliesEachOptionWhereAMethodHasIt) {
  const Outcome o = phase("compare string --option newton_iterations=30 --duration 0.2");
  ASSERT_EQ(o.code, 0) << o.err;
  // Every method still ran (the explicit ones without the option).
  for (const char* name : {"euler", "rk4", "dopri5", "backward_euler", "bdf2", "rosenbrock23"})
    EXPECT_TRUE(contains(o.out, name)) << name << "\n" << o.out;
  EXPECT_FALSE(contains(o.out, "has no option")) << o.out;
}

TEST_F(CliOptions, CompareRefusesAnOptionNoMethodHas) {
  expectUsageError("compare --option nosuch=1", {"--option nosuch: no integrator has this option"},
                   false);
  expectUsageError("compare string --option nosuch=1 --duration 0.2",
                   {"--option nosuch: no integrator has this option"}, false);
}

// compare checks every value, by each method that reads it, before any run.
TEST_F(CliOptions, CompareRefusesAnIntegrator) {
  expectUsageError("compare string --integrator rk4 --duration 0.2",
                   {"compare runs every integrator: --integrator does not apply"}, false);
}

TEST_F(CliOptions, CompareRefusesABadValue) {
  expectUsageError("compare string --option newton_iterations=0 --duration 0.2",
                   {"built-in string: integrator 'backward_euler', option newton_iterations: "
                    "expected a whole number >= 1, got '0'"},
                   false);
  expectUsageError("compare string --option safety=0 --duration 0.2",
                   {"option safety: expected a number > 0 and <= 1, got '0'"}, false);
}

// Options for backward_euler that make it fail: one Newton iteration cannot converge on a stiff
// string at this step (the default, 20, does), and the steps are not split where it fails.
// Whether a run fails shows whether they applied.
const char* kOneNewtonIteration = R"([simulation]
integrator = "backward_euler"
dt = 0.01
duration = 0.2
fps = 10
max_step_splits = 0

[simulation.options]
newton_iterations = 1
refresh_jacobian = false

[[string]]
particles = 6
stiffness = 5000
)";

TEST_F(CliOptions, ASceneFilesOptionsApplyToItsIntegrator) {
  const std::string file = scene("one-iteration.toml", kOneNewtonIteration);
  fs::path out;
  Outcome o = runTo("run " + file, &out);
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_TRUE(contains(o.err, "after 1 iteration ")) << o.err;
  EXPECT_FALSE(fs::exists(out / "states.csv"));
  // Naming the file's own integrator keeps them.
  o = runTo("run " + file + " --integrator backward_euler");
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_TRUE(contains(o.err, "after 1 iteration ")) << o.err;
  // --option overrides the file's value for the same name.
  o = runTo("run " + file + " --option newton_iterations=25", &out);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "states.csv"));
  o = runTo("run " + file + " --integrator backward_euler --option newton_iterations=25");
  EXPECT_EQ(o.code, 0) << o.err;
  // And is checked against the method.
  expectUsageError("run " + file + " --option newton_iterations=0",
                   {file + ": integrator 'backward_euler', option newton_iterations: expected a "
                           "whole number >= 1, got '0'"});
}

TEST_F(CliOptions, AnotherIntegratorDropsTheSceneFilesOptions) {
  const std::string file = scene("one-iteration.toml", kOneNewtonIteration);
  fs::path out;
  // rk4 has no options: the file's would be an error if they were kept.
  Outcome o = runTo("run " + file + " --integrator rk4", &out);
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "states.csv"));
  EXPECT_TRUE(contains(o.out, "rk4")) << o.out;
  // crank_nicolson has newton_iterations too, and fails with 1 when given it; from the file it
  // is dropped.
  o = runTo("run " + file + " --integrator crank_nicolson --option newton_iterations=1");
  EXPECT_EQ(o.code, 1) << o.err;
  o = runTo("run " + file + " --integrator crank_nicolson", &out);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "states.csv"));
  // Options for the new integrator come from --option.
  EXPECT_EQ(runTo("run " + file + " --integrator dopri5 --option safety=0.8").code, 0);
  // The dropped ones are not accepted on the command line for it either.
  expectUsageError("run " + file + " --integrator rk4 --option newton_iterations=25",
                   {"integrator 'rk4' has no option 'newton_iterations'"});
}

TEST_F(CliOptions, AShippedSceneRunsWithAnotherIntegratorAndItsOptions) {
  // scenes/string.toml names rk4, which has no options.
  const fs::path out = dir_ / "result";
  const Outcome o = phase(std::string("run ") + PHASE_SOURCE_DIR +
                          "/scenes/string.toml --integrator backward_euler --option "
                          "newton_iterations=20 --dt 0.01 --duration 0.2 --out " +
                          out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "states.csv"));
}

TEST_F(CliOptions, CompareTakesASceneFilesOptions) {
  const std::string file = scene("one-iteration.toml", kOneNewtonIteration);
  Outcome o = phase("compare " + file);
  ASSERT_EQ(o.code, 0) << o.err;
  // The file's newton_iterations = 1 reaches every implicit method, whose rows show the failure.
  EXPECT_TRUE(contains(o.out, "backward_euler: Newton's method did not converge")) << o.out;
  EXPECT_TRUE(contains(o.out, "crank_nicolson: Newton's method did not converge")) << o.out;
  EXPECT_FALSE(contains(o.out, "has no option")) << o.out;
  // --option overrides it for all of them.
  o = phase("compare " + file + " --option newton_iterations=25");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_FALSE(contains(o.out, "Newton's method did not converge")) << o.out;
}

}  // namespace
}  // namespace phase
