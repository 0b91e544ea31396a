// stepScene, the one step shared by runScene and the viewer: the step, then colliders,
// emitters and lifetimes, in that order, and nothing after a step that left the state
// non-finite.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"

namespace phase {
namespace {

// A particle 1 cm above the ground, falling at 1 m/s: one 0.1 s step takes it below.
const char* kFalling = R"(
[[points]]
positions = [[0, 0.01, 0]]
velocities = [[0, -1, 0]]
[[collider]]
type = "plane"
)";

TEST(StepScene, TheColliderActsAfterTheStep) {
  Scene scene = parseScene(kFalling, "falling");
  auto stepper = makeStepper("euler");
  const SceneStep step = stepScene(scene, *stepper, 0, 0.1);
  ASSERT_TRUE(step.finite);
  EXPECT_EQ(step.scene.contacts, 1u);
  EXPECT_EQ(step.scene.failSafeProjections, 1u);  // euler knows nothing of contacts
  EXPECT_GE(scene.particles->state()[1], 0.0);    // y: back on the ground, not 9 cm under it
  EXPECT_GE(scene.particles->state()[4], 0.0);    // and no longer moving into it
}

TEST(StepScene, AnImplicitStepHoldsTheContactFromTheFirstStep) {
  // A particle at rest on the ground under gravity. baraff_witkin holds it there inside its
  // solve (the scene's colliders are attached before the first step), so the between-step
  // projection, the fail-safe, has nothing to do, not even once. Before the colliders were
  // attached at the first step, that step fell into the ground and was projected back.
  Scene scene = parseScene(R"(
[[points]]
positions = [[0, 0, 0]]
[[collider]]
type = "plane"
)",
                           "resting");
  auto stepper = makeStepper("baraff_witkin");
  for (int k = 0; k < 3; ++k) {
    const SceneStep step = stepScene(scene, *stepper, k / 60.0, (k + 1) / 60.0);
    ASSERT_TRUE(step.finite);
    EXPECT_EQ(step.scene.failSafeProjections, 0u) << "step " << k;
    EXPECT_EQ(step.scene.contacts, 1u) << "step " << k;  // held in the solve
    EXPECT_NEAR(scene.particles->state()[1], 0.0, 1e-9) << "step " << k;
    EXPECT_NEAR(scene.particles->state()[4], 0.0, 1e-9) << "step " << k;
  }
  EXPECT_EQ(scene.particles->contactStats().failSafeProjections, 0u);
}

TEST(StepScene, EmittersAddAndLifetimesRemove) {
  Scene scene = parseScene(R"(
[[emitter]]
rate = 100
lifetime = 0.05
)",
                           "emitter");
  auto stepper = makeStepper("rk4");
  std::uint64_t born = 0, expired = 0;
  for (int k = 0; k < 10; ++k) {
    const SceneStep step = stepScene(scene, *stepper, 0.01 * k, 0.01 * (k + 1));
    ASSERT_TRUE(step.finite);
    born += step.scene.born;
    expired += step.scene.expired;
  }
  EXPECT_EQ(born, 10u);  // one per 1/100 s
  EXPECT_GT(expired, 0u);
  EXPECT_EQ(scene.particles->particleCount(), born - expired);
  EXPECT_EQ(scene.system->dimension(), 6 * (born - expired));
}

TEST(StepScene, NothingActsAfterANonFiniteStep) {
  Scene scene = parseScene(std::string(kFalling) + R"(
[[emitter]]
rate = 1000
lifetime = 1
)",
                           "falling");
  std::vector<double> X(scene.system->dimension());
  scene.system->getState(X);
  X[1] = std::numeric_limits<double>::quiet_NaN();
  scene.system->setState(X);
  auto stepper = makeStepper("euler");
  const SceneStep step = stepScene(scene, *stepper, 0, 0.1);
  EXPECT_FALSE(step.finite);
  EXPECT_EQ(step.scene.contacts + step.scene.born, 0u);
  EXPECT_EQ(scene.particles->particleCount(), 1u);
}

TEST(RunScene, CountsTheSolverWorkOfAnImplicitMethod) {
  // A small cloth on a ball under baraff_witkin, stepped by the scene runner (it has a
  // collider): one Jacobian per step, a factorisation per solve (one per step, or more where
  // the step's first pass, solved to the trial tolerance, is solved on, or where the contacts
  // take more passes), and the CG iterations are counted.
  Scene scene = parseScene(R"(
[simulation]
integrator = "baraff_witkin"
dt = 0.016666666666666666
duration = 0.5
[[cloth]]
columns = 6
rows = 6
origin = [-0.5, 0.7, -0.5]
orientation = "horizontal"
[[collider]]
type = "sphere"
center = [0, 0.3, 0]
radius = 0.3
)",
                           "cloth on a ball");
  const SceneRunResult result = runScene(scene, {});
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.stats.steps, 30u);
  EXPECT_EQ(result.stats.jacobians, result.stats.steps);
  EXPECT_GE(result.stats.factorizations, result.stats.steps);
  EXPECT_LE(result.stats.factorizations, 4 * result.stats.steps);  // 3 passes, the first refined
  EXPECT_GE(result.stats.linearIterations, result.stats.steps);    // at least one per step
  EXPECT_GT(result.scene.contacts, 0u);
}

}  // namespace
}  // namespace phase
