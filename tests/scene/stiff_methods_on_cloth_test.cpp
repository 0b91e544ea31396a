// The stiff methods with Newton iterations on scenes/cloth-fold.toml at its own 1/120 s step.
// The cloth starts flat and at rest: its velocities are zero, and so are their error weights'
// relative parts, and the first steps bend it far from the prediction.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"

namespace phase {
namespace {

SceneRunResult runFold(const std::string& method, int maxStepSplits, double duration,
                       const std::string& jacobian = "") {
  Scene scene = loadScene(std::filesystem::path(PHASE_SCENES_DIR) / "cloth-fold.toml");
  SettingsOverrides overrides;
  overrides.integrator = method;
  overrides.duration = duration;
  if (!jacobian.empty()) overrides.options.set("jacobian", jacobian);
  applyOverrides(scene.settings, overrides);
  scene.settings.maxStepSplits = maxStepSplits;
  return runScene(scene, [](double, std::span<const double>) {});
}

TEST(StiffMethodsOnCloth, Radau5TakesClothFoldsFirstStepsWhole) {
  // radau5 iterated a fixed step to 1e-10 relative, below what rounding lets the cloth reach
  // (its corrections stall at 0.013 of that), and reported "does not contract" at t = 1/120 s.
  const SceneRunResult r = runFold("radau5", 0, 0.05);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.steps, 6u);
  EXPECT_EQ(r.stats.splitSteps, 0u);
  EXPECT_GT(r.stats.reducedFactorizations, 0u);  // 2400 unknowns solved as 1200
}

TEST(StiffMethodsOnCloth, BdfTakesClothFoldsFirstStepsWhole) {
  // bdf gave up at t = 0 after its 4 Newton iterations, which contracted by 0.1 each (a fixed
  // step now iterates up to 20 times), and at t = 1/120 s Newton, started from the prediction
  // with J there, contracted by only 0.4-0.7 from corrections 10^4 times its tolerance, at any
  // dt down to 1/960 s. A fixed step now goes on from its last iterate with J evaluated there:
  // the first 0.3 s take every step whole.
  const SceneRunResult whole = runFold("bdf", 0, 0.3);
  ASSERT_TRUE(whole.ok()) << whole.message;
  EXPECT_EQ(whole.stats.steps, 36u);
  EXPECT_EQ(whole.stats.splitSteps, 0u);
  // Later, as the cloth swings down, some steps still need halves (10 of the first 60).
  const SceneRunResult split = runFold("bdf", kDefaultMaxStepSplits, 0.5);
  ASSERT_TRUE(split.ok()) << split.message;
  EXPECT_EQ(split.stats.steps, 60u);
  EXPECT_GT(split.stats.splitSteps, 0u);
  EXPECT_LT(split.stats.splitSteps, split.stats.steps / 2);  // most steps are taken whole
}

TEST(StiffMethodsOnCloth, AutoGoesStiffOnClothFoldFromItsFirstStepAndNotOnClothOnSphere) {
  // auto's check before the first fixed step: cloth-fold at 1/120 s has h rho ~ 7 (dopri5 is
  // stable to 3.3), cloth-on-sphere at 1/1000 s h rho ~ 0.7. Read from f alone cloth-fold
  // looked mild (its cloth lies at rest) and dopri5 diverged at step 5; read in two iterations
  // from a pattern of signs cloth-on-sphere looked stiff and ran 60 times slower.
  const SceneRunResult fold = runFold("auto", 0, 0.05);
  ASSERT_TRUE(fold.ok()) << fold.message;
  EXPECT_EQ(fold.stats.switches, 1u);
  EXPECT_EQ(fold.stats.stiffSteps, fold.stats.steps);
  Scene sphere = loadScene(std::filesystem::path(PHASE_SCENES_DIR) / "cloth-on-sphere.toml");
  SettingsOverrides overrides;
  overrides.integrator = "auto";
  overrides.duration = 0.05;
  applyOverrides(sphere.settings, overrides);
  const SceneRunResult mild = runScene(sphere, [](double, std::span<const double>) {});
  ASSERT_TRUE(mild.ok()) << mild.message;
  EXPECT_EQ(mild.stats.switches, 0u);
  EXPECT_EQ(mild.stats.stiffSteps, 0u);
}

TEST(StiffMethodsOnCloth, Rosenbrock23WithTheDefiniteJacobianGetsPastTheRunaway) {
  // With the exact J, rosenbrock23 runs away at t = 0.3 s (particle 1, beside the pinned
  // corner, moves hundreds of rest lengths in one step); with the definite one, which leaves
  // out the negative stiffness of compressed springs, it ran the scene's 3 s.
  const SceneRunResult exact = runFold("rosenbrock23", 0, 0.5);
  ASSERT_FALSE(exact.ok());
  EXPECT_EQ(exact.failure, IntegrateFailure::diverged);
  EXPECT_LT(exact.t, 0.31);
  const SceneRunResult definite = runFold("rosenbrock23", 0, 0.5, "definite");
  ASSERT_TRUE(definite.ok()) << definite.message;
  EXPECT_EQ(definite.stats.steps, 60u);
}

}  // namespace
}  // namespace phase
