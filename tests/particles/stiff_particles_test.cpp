// Stiff particle systems at a frame-sized step: a stiff String and a cloth patch stay stable
// with backward_euler and baraff_witkin where rk4 diverges; pinned particles stay put.
#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/systems/circle.hpp"
#include "phase/particles/systems/cloth.hpp"
#include "phase/particles/systems/pendulum.hpp"
#include "phase/particles/systems/string.hpp"
#include "support/cloth_patch.hpp"

namespace phase {
namespace {

constexpr double kFrame = 1.0 / 60;

struct Outcome {
  bool ok = false;
  double energyGain = 0;  // largest E(t) - E(0) seen, J (a stable damped run stays <= ~0)
};

Outcome run(PhysicalSystem& system, const std::string& method, double duration) {
  std::vector<double> X(system.dimension());
  system.getState(X);
  const double e0 = system.energy(X).total();
  Outcome outcome;
  IntegrateOptions options;
  options.method = method;
  options.dt = kFrame;
  options.observer = [&](double, std::span<const double> state) {
    outcome.energyGain = std::max(outcome.energyGain, system.energy(state).total() - e0);
  };
  const auto result = integrate(system, 0.0, duration, options);
  outcome.ok = result.ok();
  return outcome;
}

TEST(StiffParticles, StiffStringAtAFrameStep) {
  // k/m = 1e6 s^-2: omega h = 1000 / 60, over 20 times rk4's stability limit.
  const StringOptions stiff{.particles = 10, .mass = 0.1, .stiffness = 1e5};
  for (const std::string method : {"backward_euler", "baraff_witkin"}) {
    auto system = makeString(stiff);
    const Outcome o = run(*system, method, 2.0);
    EXPECT_TRUE(o.ok) << method;
    // Backward Euler dissipates: the total energy never rises above its start by more than
    // the rounding of the spring energies.
    EXPECT_LT(o.energyGain, 1e-6) << method;
  }
  auto system = makeString(stiff);
  const Outcome rk4 = run(*system, "rk4", 2.0);
  EXPECT_FALSE(rk4.ok && rk4.energyGain < 1.0) << "rk4 unexpectedly stable";
}

TEST(StiffParticles, AutoAtFixedStepsGoesStiffForTheStiffStringOnly) {
  // auto's check before and between fixed steps: the String of 20 masses at h = 10^-3
  // (rho <= 2 sqrt(k / m) = 141, h rho <= 0.14, inside dopri5's 3.3) stays explicit; the stiff
  // String at a frame step (h rho ~ 33) is stiff from the first step. A check that started
  // from a pattern of signs in error weights took the first for stiff (h rho > 3 in three
  // checks) by its 10th step.
  const auto runAuto = [](const StringOptions& options, double dt) {
    auto system = makeString(options);
    IntegrateOptions o;
    o.method = "auto";
    o.adaptive = false;
    o.dt = dt;
    return integrate(*system, 0.0, 1.0, o);
  };
  const IntegrateResult mild = runAuto({.particles = 20}, 1e-3);
  ASSERT_TRUE(mild.ok()) << mild.message;
  EXPECT_EQ(mild.stats.switches, 0u);
  const IntegrateResult stiff = runAuto({.particles = 10, .mass = 0.1, .stiffness = 1e5}, kFrame);
  ASSERT_TRUE(stiff.ok()) << stiff.message;
  EXPECT_EQ(stiff.stats.switches, 1u);
  // Every step by the stiff method (bdf at fixed steps), the pieces of split steps counted.
  EXPECT_EQ(stiff.stats.stiffSteps,
            stiff.stats.steps - stiff.stats.splitSteps + stiff.stats.splitPieces);
}

TEST(StiffParticles, ClothPatchAtAFrameStep) {
  for (const std::string method : {"backward_euler", "baraff_witkin"}) {
    // 5 x 5 keeps backward Euler on the dense LU (150 unknowns): fast under ASan too.
    auto cloth = test::makeClothPatch({.n = 5});
    const Outcome o = run(*cloth, method, 0.5);
    EXPECT_TRUE(o.ok) << method;
    EXPECT_LT(o.energyGain, 1e-6) << method;
    // It hangs: every particle within the cloth's size of the pinned edge.
    for (std::size_t i = 0; i < cloth->particleCount(); ++i)
      EXPECT_LT(cloth->particle(i).position.norm(), 2.0) << method << " particle " << i;
  }
  auto cloth = test::makeClothPatch({.n = 5});
  const Outcome rk4 = run(*cloth, "rk4", 0.5);
  EXPECT_FALSE(rk4.ok && rk4.energyGain < 1.0) << "rk4 unexpectedly stable";
}

TEST(StiffParticles, PinnedParticlesStayExactlyPutUnderBaraffWitkin) {
  auto cloth = test::makeClothPatch({.n = 6});
  const Vec3 left = cloth->particle(0).position;
  const Vec3 right = cloth->particle(5).position;
  BaraffWitkin stepper;
  for (int k = 0; k < 60; ++k)
    stepper.step(*cloth, k * kFrame, kFrame);
  EXPECT_EQ(cloth->particle(0).position, left);
  EXPECT_EQ(cloth->particle(5).position, right);
  EXPECT_EQ(cloth->particle(0).velocity, Vec3::Zero());
  EXPECT_LT(cloth->particle(35).position.y(), -0.1);  // the free corner did fall
  EXPECT_GT(stepper.lastIterations(), 0);
  EXPECT_EQ(stepper.cgLimitHits(), 0u);
}

TEST(StiffParticles, BaraffWitkinMatchesBackwardEulerForSmallSteps) {
  // Both are first-order approximations of the same backward Euler step: as h shrinks their
  // difference after a fixed time shrinks like h^2 per step, h overall.
  std::vector<double> gaps;
  for (double h : {2e-3, 1e-3}) {
    auto a = makeString({.particles = 5});
    auto b = makeString({.particles = 5});
    IntegrateOptions options;
    options.dt = h;
    options.method = "backward_euler";
    ASSERT_TRUE(integrate(*a, 0.0, 0.2, options).ok());
    options.method = "baraff_witkin";
    ASSERT_TRUE(integrate(*b, 0.0, 0.2, options).ok());
    double gap = 0;
    for (std::size_t i = 0; i < a->state().size(); ++i)
      gap = std::max(gap, std::abs(a->state()[i] - b->state()[i]));
    gaps.push_back(gap);
  }
  EXPECT_GT(gaps[0] / gaps[1], 1.6);
}

TEST(StiffParticles, BaraffWitkinRefusesSystemsWithoutForceJacobians) {
  CircleSystem circle;
  EXPECT_THROW(makeStepper("baraff_witkin")->step(circle, 0.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace phase
