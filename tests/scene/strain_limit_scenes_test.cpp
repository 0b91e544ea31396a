// The cloth strain limit in scenes: `max_stretch` is read and checked like every key, and no
// spring of any shipped cloth scene is ever longer than (1 + max_stretch) times its rest length
// by more than 0.5 % of it, after any step, with each of a representative set of integrators.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "phase/particles/forces/springs.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"
#include "phase/scene/scene_error.hpp"

namespace phase {
namespace {

std::string clothScene(const std::string& extra) {
  return "[[cloth]]\ncolumns = 4\nrows = 3\n" + extra + "\n";
}

TEST(MaxStretch, DefaultsToTenPercentOnStructuralAndShearSprings) {
  const Scene scene = parseScene(clothScene(""), "cloth.toml");
  const auto& links = scene.particles->strainLimiter().links();
  // structural 3 * 3 + 4 * 2 = 17, shear 2 * 3 * 2 = 12; flex springs are not limited.
  ASSERT_EQ(links.size(), 29u);
  for (const auto& link : links)
    EXPECT_NEAR(link.maxLength, 1.1 * link.restLength, 1e-15);
  EXPECT_TRUE(scene.actsBetweenSteps());
}

TEST(MaxStretch, TakesTheSceneValue) {
  const Scene scene = parseScene(clothScene("max_stretch = 0.02"), "cloth.toml");
  for (const auto& link : scene.particles->strainLimiter().links())
    EXPECT_NEAR(link.maxLength, 1.02 * link.restLength, 1e-15);
}

TEST(MaxStretch, ZeroNegativeOrNotANumberIsALocatedError) {
  for (const std::string value : {"0", "-0.1", "\"ten\"", "[0.1]", "true"}) {
    SCOPED_TRACE(value);
    try {
      (void)parseScene(clothScene("max_stretch = " + value), "cloth.toml");
      FAIL() << "accepted max_stretch = " << value;
    } catch (const SceneError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("cloth.toml:4:"), std::string::npos) << message;
      EXPECT_NE(message.find("max_stretch"), std::string::npos) << message;
    }
  }
}

/// Largest (length - (1 + max_stretch) rest) / rest over every spring of the scene's cloth:
/// flex springs too, which the bound reaches through the structural ones.
double worstExcess(const ParticleSystem& system, double maxStretch) {
  const ParticleState state(system.state(), system.masses());
  double worst = -1;
  for (const auto& force : system.forces()) {
    const auto* springs = dynamic_cast<const Springs*>(force.get());
    if (!springs) continue;
    for (const Spring& s : springs->springs()) {
      const double length = (state.position(s.i) - state.position(s.j)).norm();
      worst = std::max(worst, (length - (1 + maxStretch) * s.restLength) / s.restLength);
    }
  }
  return worst;
}

std::vector<std::filesystem::path> shippedClothScenes() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(PHASE_SCENES_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find("[[cloth]]") != std::string::npos) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Method {
  std::string name;
  double dt;        ///< 0: the scene's own
  double duration;  ///< s, at most the scene's
};

class ShippedClothScenes : public testing::TestWithParam<Method> {};

TEST_P(ShippedClothScenes, NoSpringIsEverPastTheStretchLimit) {
  const Method& method = GetParam();
  const auto files = shippedClothScenes();
  ASSERT_GE(files.size(), 3u);  // cloth-on-sphere, flag, swinging-ball (and flag-large)
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    Scene scene = loadScene(file);
    const std::size_t particles = scene.particles->particleCount();
    // The 100 x 100 flag and the 256 x 256 cloth run only their own method (LargeClothScenes,
    // below): the explicit methods need thousands of steps a second there.
    const bool large = particles > 2000;
    if (large) continue;
    // cloth-fold's 2 g particles on 300 N/m springs are past the explicit methods' stability at
    // its 1/120 s (they run away within 5 steps: ExplicitMethodsRunningAwayOnClothFold...
    // below); they run it at 1/480 s.
    const bool fold = file.filename() == "cloth-fold.toml";
    SettingsOverrides overrides;
    overrides.integrator = method.name;
    if (method.dt > 0) overrides.dt = method.dt;
    if (fold && method.name != "baraff_witkin") overrides.dt = 1.0 / 480;
    // The first second or so: the drop onto the ball, the ball's swing into the curtain, the
    // flag's first gusts. The test runs under the sanitizers too, ~5 times slower.
    overrides.duration = std::min(scene.settings.duration, large ? 0.5 : method.duration);
#ifdef PHASE_SANITIZED
    // Some 20 times slower there: cloth-fold at 1/480 s to its first folds (from 0.6-0.8 s).
    if (fold && method.name != "baraff_witkin") overrides.duration = 1.0;
#endif
    applyOverrides(scene.settings, overrides);
    const double maxStretch = scene.particles->strainLimiter().links().front().maxLength /
                                  scene.particles->strainLimiter().links().front().restLength -
                              1;
    double worst = -1;
    std::uint64_t steps = 0;
    const SceneRunResult r = runScene(
        scene, [](double, std::span<const double>) {},
        [&](double) {
          ++steps;
          worst = std::max(worst, worstExcess(*scene.particles, maxStretch));
        });
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_GT(steps, 0u);
    EXPECT_GT(r.scene.strainCorrections, 0u);  // it had work to do
    EXPECT_LE(worst, 0.005) << "a spring was " << 100 * worst << " % of rest past the limit";
    if (fold) {
      EXPECT_GT(r.scene.selfCollisionImpulses, 0u);  // it folds onto itself
      EXPECT_EQ(r.scene.stepsPastStrainLimit, 0u);
    }
  }
}

// flag-large (10^4 particles) and cloth-large (65 536) under their own method, baraff_witkin at
// 1/60 s, through what loads the limiter most: flag-large's first gusts, cloth-large's draping
// over the ball (with the limiter's old 100 sweeps a call, it ended steps of 0.5-0.9 s up to
// 1.3 % of rest past the limit, and flag-large with its old, softer springs 30 %).
TEST(LargeClothScenes, NoSpringIsEverPastTheStretchLimitUnderTheirOwnMethod) {
#ifdef PHASE_SANITIZED
  GTEST_SKIP() << "a step of cloth-large takes 0.4 s in Release, some 20 times that here";
#endif
  int large = 0;
  for (const auto& file : shippedClothScenes()) {
    Scene scene = loadScene(file);
    if (scene.particles->particleCount() <= 2000) continue;
    SCOPED_TRACE(file.filename().string());
    ++large;
    ASSERT_EQ(scene.settings.integrator, "baraff_witkin");
    SettingsOverrides overrides;
    overrides.duration = std::min(scene.settings.duration, 1.0);
    applyOverrides(scene.settings, overrides);
    const auto& link = scene.particles->strainLimiter().links().front();
    const double maxStretch = link.maxLength / link.restLength - 1;
    double worst = -1;
    const SceneRunResult r = runScene(
        scene, [](double, std::span<const double>) {},
        [&](double) { worst = std::max(worst, worstExcess(*scene.particles, maxStretch)); });
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_GT(r.scene.strainCorrections, 0u);
    EXPECT_LE(worst, 0.005) << "a spring was " << 100 * worst << " % of rest past the limit";
  }
  EXPECT_EQ(large, 2);  // flag-large, cloth-large
}

// An explicit method past its stability limit keeps a finite state under the strain limit (the
// limiter holds every link's length), so the driver's non-finite test never fires; the
// relative speed of a link's ends does (run_scene.hpp, SceneDiverged): the run fails as
// diverged, within a few steps, instead of crawling on through self-collision's wild motion.
TEST(ClothRunaway, ExplicitMethodsRunningAwayOnClothFoldAtItsStepAreReportedDiverged) {
  for (const std::string method : {"rk4", "dopri5", "verlet"}) {
    SCOPED_TRACE(method);
    Scene scene = loadScene(std::filesystem::path(PHASE_SCENES_DIR) / "cloth-fold.toml");
    SettingsOverrides overrides;
    overrides.integrator = method;
    overrides.duration = 1.0;
    applyOverrides(scene.settings, overrides);
    const SceneRunResult r = runScene(scene, [](double, std::span<const double>) {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.failure, IntegrateFailure::diverged);
    EXPECT_EQ(r.message.rfind("diverged at t = ", 0), 0u) << r.message;
    EXPECT_NE(r.message.find("rest lengths relative to each other in one step"), std::string::npos)
        << r.message;
    EXPECT_LT(r.t, 0.1);  // 12 steps of 1/120 s
    EXPECT_EQ(r.stats.steps, static_cast<std::uint64_t>(std::lround(r.t * 120)));
    // The evaluations of f include the runaway step's (phase compare printed 0 for them).
    if (method == "rk4") {
      EXPECT_EQ(r.stats.evaluations, 4 * (r.stats.steps + 1));
    } else {
      EXPECT_GT(r.stats.evaluations, r.stats.steps);
    }
    const auto state = scene.particles->state();  // finite: the non-finite test could not see it
    EXPECT_TRUE(std::all_of(state.begin(), state.end(), [](double x) { return std::isfinite(x); }));
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, ShippedClothScenes,
                         testing::Values(Method{"rk4", 0, 1.5}, Method{"dopri5", 0, 1},
                                         Method{"verlet", 0, 1.5},
                                         Method{"baraff_witkin", 1.0 / 60, 1.5}),
                         [](const testing::TestParamInfo<Method>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace phase
