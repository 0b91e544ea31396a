// A method's settings in a scene: [simulation.options] reaches the run, a mistake in it is a
// located SceneError, and the command line's overrides (SettingsOverrides, applyOverrides,
// checkSettings) drop or merge them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"
#include "phase/scene/scene.hpp"

namespace phase {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A sagging sheet pinned at its corners, under baraff_witkin at a frame-sized step: every step
// has a real linear solve for CG.
std::string clothScene(const std::string& options) {
  return R"([simulation]
integrator = "baraff_witkin"
dt = 0.02
duration = 0.4
fps = 10
)" + options +
         R"(
[[cloth]]
columns = 10
rows = 10
orientation = "horizontal"
pin = "corners"
)";
}

SceneRunResult run(Scene& scene) {
  return runScene(scene, [](double, std::span<const double>) {});
}

TEST(MethodOptionsScene, OptionsReachTheSettings) {
  const Scene scene = parseScene(clothScene("[simulation.options]\npreconditioner = \"diagonal\"\n"
                                            "cg_iterations = 50\nwarm_start = false\n"
                                            "cg_tolerance = 1e-4\n"),
                                 "cloth.toml");
  EXPECT_EQ(scene.settings.integrator, "baraff_witkin");
  const auto& v = scene.settings.options.values;
  ASSERT_EQ(v.size(), 4u);
  // Values are kept as text: strings as written, numbers and booleans as they read.
  EXPECT_EQ(v.at("preconditioner"), "diagonal");
  EXPECT_EQ(v.at("cg_iterations"), "50");
  EXPECT_EQ(v.at("warm_start"), "false");
  EXPECT_EQ(std::stod(v.at("cg_tolerance")), 1e-4);
}

TEST(MethodOptionsScene, NoOptionsTableMeansNoOptions) {
  const Scene scene = parseScene(clothScene(""), "cloth.toml");
  EXPECT_TRUE(scene.settings.options.empty());
}

TEST(MethodOptionsScene, TheDefaultIntegratorIsDopri5) {
  const Scene scene = parseScene("[[string]]\nparticles = 3\n", "string.toml");
  EXPECT_EQ(scene.settings.integrator, "dopri5");
  EXPECT_EQ(SceneSettings{}.integrator, std::string(kDefaultIntegrator));
  // Options without an integrator are checked against dopri5's (the controller's).
  const Scene controlled =
      parseScene("[simulation.options]\nsafety = 0.8\n[[string]]\nparticles = 3\n", "s.toml");
  EXPECT_EQ(controlled.settings.options.values.at("safety"), "0.8");
  EXPECT_THROW(parseScene("[simulation.options]\nnewton_iterations = 3\n[[string]]\n", "s.toml"),
               SceneError);
}

TEST(MethodOptionsScene, EveryMethodsDeclaredDefaultsAreAcceptedInAScene) {
  // Each option of each method, at the default `phase systems` shows, written as TOML text: the
  // printed default must read back (a value may be any number, text or boolean).
  int checked = 0;
  for (const StepperInfo& info : stepperInfos()) {
    std::string options = "[simulation.options]\n";
    for (const MethodOptionSpec& spec : info.options)
      options += spec.name + " = \"" + spec.defaultValue + "\"\n";
    SCOPED_TRACE(info.name + "\n" + options);
    const std::string text =
        "[simulation]\nintegrator = \"" + info.name + "\"\n" + options + "[[string]]\n";
    const Scene scene = parseScene(text, info.name + ".toml");
    EXPECT_EQ(scene.settings.options.values.size(), info.options.size());
    EXPECT_NO_THROW(checkSettings(scene.settings));
    checked += static_cast<int>(info.options.size());
  }
  EXPECT_GT(checked, 20);
}

TEST(MethodOptionsScene, ADiagonalPreconditionerTakesMoreCgIterationsThanTheDefault) {
  Scene defaults = parseScene(clothScene(""), "default.toml");
  Scene diagonal =
      parseScene(clothScene("[simulation.options]\npreconditioner = \"diagonal\"\n"), "diag.toml");
  const SceneRunResult a = run(defaults);
  const SceneRunResult b = run(diagonal);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  ASSERT_GT(a.stats.linearIterations, 0u);
  // The default, symmetric Gauss-Seidel, needs fewer iterations than Jacobi (diagonal).
  EXPECT_GT(b.stats.linearIterations, a.stats.linearIterations)
      << "default " << a.stats.linearIterations << ", diagonal " << b.stats.linearIterations;
}

TEST(MethodOptionsScene, ACgIterationCapOfOneCapsTheIterations) {
  Scene capped = parseScene(clothScene("[simulation.options]\ncg_iterations = 1\n"), "capped.toml");
  const SceneRunResult r = run(capped);
  ASSERT_TRUE(r.ok()) << r.message;
  // At most one iteration per step (cg_iterations 0 would mean the DOF count, at least 10).
  EXPECT_LE(r.stats.linearIterations, r.stats.steps);
  EXPECT_GT(r.stats.linearIterations, 0u);
}

// A stiff string at a large step: backward Euler needs several Newton iterations per step.
std::string stringScene(const std::string& options) {
  return R"([simulation]
integrator = "backward_euler"
dt = 0.01
duration = 0.2
fps = 10
)" + options +
         R"(
[[string]]
particles = 6
stiffness = 5000
)";
}

TEST(MethodOptionsScene, OneNewtonIterationFailsWhereTheDefaultSucceeds) {
  Scene defaults = parseScene(stringScene(""), "default.toml");
  const SceneRunResult good = run(defaults);
  ASSERT_TRUE(good.ok()) << good.message;
  EXPECT_EQ(good.stats.splitSteps, 0u);

  // With the steps split where Newton fails, one iteration gets through in pieces.
  Scene split =
      parseScene(stringScene("[simulation.options]\nnewton_iterations = 1\n"), "split.toml");
  const SceneRunResult pieces = run(split);
  ASSERT_TRUE(pieces.ok()) << pieces.message;
  EXPECT_GT(pieces.stats.splitSteps, 0u);
  EXPECT_GT(pieces.stats.deepestSplit, 0);

  Scene oneIteration =
      parseScene(stringScene("max_step_splits = 0\n[simulation.options]\nnewton_iterations = 1\n"),
                 "one.toml");
  ASSERT_EQ(oneIteration.settings.maxStepSplits, 0);
  ASSERT_EQ(oneIteration.settings.options.values.at("newton_iterations"), "1");
  const SceneRunResult bad = run(oneIteration);
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.failure, IntegrateFailure::newtonFailed);
  EXPECT_TRUE(contains(bad.message, "backward_euler: Newton's method did not converge"))
      << bad.message;
  EXPECT_TRUE(contains(bad.message, "after 1 iteration ")) << bad.message;
  EXPECT_LT(bad.t, good.t);
}

TEST(MethodOptionsScene, AnUnknownOptionListsTheValidOnesWithTheirDefaults) {
  const std::string text =
      "[simulation]\nintegrator = \"backward_euler\"\n\n"
      "[simulation.options]\nnewton_iteration = 5\n\n[[string]]\n";
  try {
    (void)parseScene(text, "typo.toml");
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 5u);  // the misspelt option's value
    EXPECT_EQ(e.column(), 20u);
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("typo.toml:5:20: [simulation] options.newton_iteration: ", 0), 0u) << what;
    // Every option of the method, each with its default as the registry declares it.
    for (const MethodOptionSpec& spec : stepperInfo("backward_euler").options) {
      EXPECT_TRUE(contains(what, spec.name + " (default " + spec.defaultValue + ")"))
          << spec.name << " in " << what;
    }
    EXPECT_TRUE(contains(what, "newton_iterations (default 20)")) << what;
    EXPECT_TRUE(contains(what, "newton_tolerance (default 1e-09)")) << what;
  }
}

TEST(MethodOptionsScene, BadValuesAreLocatedErrors) {
  // Every mistake is located at the option's value, on line 4.
  const auto problem = [](const std::string& integrator, const std::string& option,
                          std::uint32_t line = 4) {
    try {
      (void)parseScene("[simulation]\nintegrator = \"" + integrator + "\"\n[simulation.options]\n" +
                           option + "\n[[cloth]]\nrows = 3\n",
                       "bad.toml");
    } catch (const SceneError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_GT(e.column(), 0u) << e.what();
      return std::string(e.what());
    }
    ADD_FAILURE() << option << ": no error";
    return std::string();
  };
  EXPECT_TRUE(contains(problem("backward_euler", "newton_iterations = 0"),
                       "option newton_iterations: expected a whole number >= 1, got '0'"));
  EXPECT_TRUE(contains(problem("backward_euler", "newton_iterations = 2.5"),
                       "option newton_iterations: expected a whole number >= 1, got '2.5'"));
  EXPECT_TRUE(contains(problem("backward_euler", "newton_tolerance = \"small\""),
                       "option newton_tolerance: expected a number > 0, got 'small'"));
  EXPECT_TRUE(contains(problem("backward_euler", "refresh_jacobian = 1"),
                       "option refresh_jacobian: expected true or false, got '1'"));
  EXPECT_TRUE(contains(problem("backward_euler", "linear_solver = \"qr\""),
                       "option linear_solver: expected one of "));
  EXPECT_TRUE(contains(problem("baraff_witkin", "cg_tolerance = 0"),
                       "option cg_tolerance: expected a number > 0, got '0'"));
  EXPECT_TRUE(contains(problem("baraff_witkin", "warm_start = \"yes\""),
                       "option warm_start: expected true or false, got 'yes'"));
  EXPECT_TRUE(contains(problem("dopri5", "safety = 1.5"),
                       "option safety: expected a number > 0 and <= 1, got '1.5'"));
  EXPECT_TRUE(
      contains(problem("dopri5", "controller = \"fuzzy\""), "option controller: expected one of"));
  // A table or an array is not a value.
  EXPECT_TRUE(contains(problem("baraff_witkin", "preconditioner = { kind = \"diagonal\" }"),
                       "options.preconditioner: expected a number, text or boolean"));
}

TEST(MethodOptionsScene, AnInlineOptionsTableWorksToo) {
  const Scene scene = parseScene(
      "[simulation]\nintegrator = \"backward_euler\"\noptions = { newton_iterations = 4 }\n"
      "[[string]]\n",
      "inline.toml");
  EXPECT_EQ(scene.settings.options.values.at("newton_iterations"), "4");
  try {
    (void)parseScene("[simulation]\noptions = 3\n[[string]]\n", "notatable.toml");
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 2u) << e.what();
  }
}

// The command line's overrides over a scene's settings.

SceneSettings implicitSettings() {
  SceneSettings s;
  s.integrator = "backward_euler";
  s.options.set("newton_iterations", "5").set("newton_tolerance", "1e-08");
  return s;
}

TEST(ApplyOverrides, ANewIntegratorDropsTheFilesOptions) {
  SceneSettings s = implicitSettings();
  SettingsOverrides o;
  o.integrator = "rk4";
  ASSERT_NO_THROW(applyOverrides(s, o));  // rk4 has no options: the file's would be an error
  EXPECT_EQ(s.integrator, "rk4");
  EXPECT_TRUE(s.options.empty());
}

TEST(ApplyOverrides, ANewIntegratorTakesTheCommandLinesOptionsOnly) {
  SceneSettings s = implicitSettings();
  SettingsOverrides o;
  o.integrator = "crank_nicolson";
  o.options.set("refresh_jacobian", "false");
  applyOverrides(s, o);
  EXPECT_EQ(s.integrator, "crank_nicolson");
  ASSERT_EQ(s.options.values.size(), 1u);  // not the file's newton_* although it has them
  EXPECT_EQ(s.options.values.at("refresh_jacobian"), "false");
}

TEST(ApplyOverrides, TheSameIntegratorMergesAndTheCommandLineWins) {
  SceneSettings s = implicitSettings();
  SettingsOverrides o;
  o.integrator = "backward_euler";  // named again: the file's options still apply
  o.options.set("newton_iterations", "7").set("refresh_jacobian", "false");
  applyOverrides(s, o);
  EXPECT_EQ(s.integrator, "backward_euler");
  ASSERT_EQ(s.options.values.size(), 3u);
  EXPECT_EQ(s.options.values.at("newton_iterations"), "7");     // the command line's
  EXPECT_EQ(s.options.values.at("newton_tolerance"), "1e-08");  // the file's
  EXPECT_EQ(s.options.values.at("refresh_jacobian"), "false");  // added
}

TEST(ApplyOverrides, NoIntegratorGivenMergesToo) {
  SceneSettings s = implicitSettings();
  SettingsOverrides o;
  o.options.set("newton_tolerance", "1e-12");
  o.dt = 0.5;
  applyOverrides(s, o);
  EXPECT_EQ(s.integrator, "backward_euler");
  EXPECT_EQ(s.options.values.at("newton_iterations"), "5");
  EXPECT_EQ(s.options.values.at("newton_tolerance"), "1e-12");
  EXPECT_EQ(s.dt, 0.5);
}

TEST(ApplyOverrides, OnlyTheGivenFieldsChange) {
  SceneSettings s = implicitSettings();
  s.dt = 0.002;
  s.rtol = 1e-5;
  s.atol = 1e-7;
  s.duration = 3;
  s.fps = 24;
  s.output = "scene-out";
  applyOverrides(s, SettingsOverrides{});
  EXPECT_EQ(s.integrator, "backward_euler");
  EXPECT_EQ(s.options.values.size(), 2u);
  EXPECT_EQ(s.dt, 0.002);
  EXPECT_EQ(s.rtol, 1e-5);
  EXPECT_EQ(s.atol, 1e-7);
  EXPECT_EQ(s.duration, 3);
  EXPECT_EQ(s.fps, 24);
  EXPECT_EQ(s.output, "scene-out");

  SettingsOverrides o;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.duration = 0;
  o.fps = 60;
  o.output = "cli-out";
  applyOverrides(s, o);
  EXPECT_EQ(s.dt, 0.002);
  EXPECT_EQ(s.rtol, 1e-8);
  EXPECT_EQ(s.atol, 1e-10);
  EXPECT_EQ(s.duration, 0);
  EXPECT_EQ(s.fps, 60);
  EXPECT_EQ(s.output, "cli-out");
}

TEST(ApplyOverrides, ChecksTheResult) {
  {
    SceneSettings s = implicitSettings();
    SettingsOverrides o;
    o.options.set("newton_iterations", "0");
    try {
      applyOverrides(s, o);
      FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(contains(e.what(),
                           "integrator 'backward_euler', option newton_iterations: "
                           "expected a whole number >= 1, got '0'"))
          << e.what();
    }
  }
  {
    // The file's options for the old method are dropped, but one given for it on the command
    // line is still an error for the new one.
    SceneSettings s = implicitSettings();
    SettingsOverrides o;
    o.integrator = "rk4";
    o.options.set("newton_iterations", "5");
    try {
      applyOverrides(s, o);
      FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(contains(e.what(), "integrator 'rk4' has no option 'newton_iterations'"))
          << e.what();
    }
  }
  {
    SceneSettings s;
    SettingsOverrides o;
    o.dt = -0.01;
    try {
      applyOverrides(s, o);
      FAIL() << "no error";
    } catch (const SettingError& e) {
      EXPECT_EQ(e.setting(), "dt");
    }
  }
}

// checkSettings: the one check, with the setting named.

std::string settingOf(const SceneSettings& s, std::string* message = nullptr) {
  try {
    checkSettings(s);
  } catch (const SettingError& e) {
    if (message) *message = e.what();
    return e.setting();
  }
  return "";
}

TEST(CheckSettings, TheDefaultsAreGood) {
  EXPECT_NO_THROW(checkSettings(SceneSettings{}));
  EXPECT_EQ(settingOf(SceneSettings{}), "");
}

TEST(CheckSettings, EachBadSettingIsNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* setting;
    void (*spoil)(SceneSettings&, double);
    double value;
  };
  const Case cases[] = {
      {"dt", [](SceneSettings& s, double v) { s.dt = v; }, 0},
      {"dt", [](SceneSettings& s, double v) { s.dt = v; }, -1e-3},
      {"dt", [](SceneSettings& s, double v) { s.dt = v; }, nan},
      {"dt", [](SceneSettings& s, double v) { s.dt = v; }, inf},
      {"rtol", [](SceneSettings& s, double v) { s.rtol = v; }, 0},
      {"rtol", [](SceneSettings& s, double v) { s.rtol = v; }, nan},
      {"atol", [](SceneSettings& s, double v) { s.atol = v; }, -1},
      {"atol", [](SceneSettings& s, double v) { s.atol = v; }, inf},
      {"duration", [](SceneSettings& s, double v) { s.duration = v; }, -1},
      {"duration", [](SceneSettings& s, double v) { s.duration = v; }, inf},
      {"duration", [](SceneSettings& s, double v) { s.duration = v; }, nan},
      {"fps", [](SceneSettings& s, double v) { s.fps = v; }, 0},
      {"fps", [](SceneSettings& s, double v) { s.fps = v; }, -30},
  };
  for (const Case& c : cases) {
    SceneSettings s;
    c.spoil(s, c.value);
    std::string message;
    EXPECT_EQ(settingOf(s, &message), c.setting) << c.setting << " = " << c.value;
    EXPECT_EQ(message.rfind(std::string(c.setting) + " ", 0), 0u) << message;
  }
  SceneSettings zeroDuration;
  zeroDuration.duration = 0;  // >= 0: a run of no time is allowed
  EXPECT_NO_THROW(checkSettings(zeroDuration));
}

TEST(CheckSettings, MessagesPrintNumbersAsGiven) {
  SceneSettings s;
  std::string message;
  s.dt = 0;
  settingOf(s, &message);
  EXPECT_EQ(message, "dt must be a positive finite step in seconds, got 0");
  s = {};
  s.rtol = -1e-9;
  settingOf(s, &message);
  EXPECT_EQ(message, "rtol must be a positive finite tolerance, got -1e-09");
  s = {};
  s.duration = -2.5;
  settingOf(s, &message);
  EXPECT_EQ(message, "duration must be finite and not negative, got -2.5");
}

TEST(CheckSettings, TheFirstBadSettingIsReported) {
  SceneSettings s;
  s.dt = 0;
  s.fps = 0;
  s.integrator = "nosuch";
  EXPECT_EQ(settingOf(s), "dt");
}

TEST(CheckSettings, AnUnknownIntegratorOrOptionIsAnInvalidArgument) {
  SceneSettings s;
  s.integrator = "rk5";
  try {
    checkSettings(s);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "unknown integrator 'rk5'; valid integrators: ")) << e.what();
  }
  s = {};
  s.options.set("bogus", "1");
  try {
    checkSettings(s);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "integrator 'dopri5' has no option 'bogus'; its options: "))
        << e.what();
    EXPECT_TRUE(contains(e.what(), "controller (default ")) << e.what();
  }
}

TEST(CheckSettings, RunSceneChecksTooAndWritesNoFrame) {
  Scene scene = parseScene("[[string]]\nparticles = 3\n", "s.toml");
  scene.settings.dt = 0;
  scene.settings.integrator = "rk4";
  int frames = 0;
  EXPECT_THROW(runScene(scene, [&](double, std::span<const double>) { ++frames; }), SettingError);
  EXPECT_EQ(frames, 0);
}

}  // namespace
}  // namespace phase
