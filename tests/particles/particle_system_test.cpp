#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/systems/string.hpp"

namespace phase {
namespace {

std::vector<double> randomState(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> X(n);
  for (double& x : X)
    x = u(rng);
  return X;
}

TEST(ParticleSystem, LayoutIsPositionThenVelocityPerParticle) {
  ParticleSystem system;
  system.addParticle({Vec3(1, 2, 3), Vec3(4, 5, 6), 2.0, false});
  system.addParticle({Vec3(7, 8, 9), Vec3(10, 11, 12), 1.0, false});
  ASSERT_EQ(system.dimension(), 12u);
  std::vector<double> X(12);
  system.getState(X);
  for (int i = 0; i < 12; ++i)
    EXPECT_EQ(X[i], i + 1);
  // No force: f = [v1, 0, v2, 0].
  std::vector<double> dX(12);
  system.evaluateDerivatives(X, 0.0, dX);
  const std::vector<double> expected{4, 5, 6, 0, 0, 0, 10, 11, 12, 0, 0, 0};
  EXPECT_EQ(dX, expected);
}

TEST(ParticleSystem, DerivativeIsForceOverMass) {
  ParticleSystem system;
  system.addParticle({Vec3::Zero(), Vec3::Zero(), 2.0, false});
  system.addForce(std::make_unique<Gravity>(Vec3(0, -10, 0)));
  std::vector<double> X(6), dX(6);
  system.getState(X);
  system.evaluateDerivatives(X, 0.0, dX);
  EXPECT_DOUBLE_EQ(dX[4], -10.0);  // F = m g, a = g whatever the mass
}

TEST(ParticleSystem, EvaluatingAnotherStateEqualsSetStateThenEvaluate) {
  auto system = makeString({.particles = 7});
  std::vector<double> original(system->dimension());
  system->getState(original);
  const auto other = randomState(system->dimension(), 42);

  std::vector<double> direct(system->dimension());
  system->evaluateDerivatives(other, 0.5, direct);
  std::vector<double> after(system->dimension());
  system->getState(after);
  EXPECT_EQ(after, original) << "evaluateDerivatives changed the system";

  system->setState(other);
  std::vector<double> current(system->dimension()), viaSet(system->dimension());
  system->getState(current);
  system->evaluateDerivatives(current, 0.5, viaSet);
  EXPECT_EQ(direct, viaSet);
}

TEST(ParticleSystem, WrongSizedSpansThrow) {
  auto system = makeString({.particles = 3});
  std::vector<double> wrong(system->dimension() + 1), right(system->dimension());
  EXPECT_THROW(system->getState(wrong), std::invalid_argument);
  EXPECT_THROW(system->setState(wrong), std::invalid_argument);
  EXPECT_THROW(system->evaluateDerivatives(wrong, 0.0, right), std::invalid_argument);
  EXPECT_THROW(system->evaluateDerivatives(right, 0.0, wrong), std::invalid_argument);
  EXPECT_THROW(system->energy(wrong), std::invalid_argument);
}

TEST(ParticleSystem, RejectsBadParticlesAndForces) {
  ParticleSystem system;
  EXPECT_THROW(system.addParticle({Vec3::Zero(), Vec3::Zero(), 0.0, false}), std::invalid_argument);
  EXPECT_THROW(system.addParticle({Vec3::Zero(), Vec3::Zero(), -1.0, false}),
               std::invalid_argument);
  EXPECT_THROW(system.addParticle({Vec3(NAN, 0, 0), Vec3::Zero(), 1.0, false}),
               std::invalid_argument);
  system.addParticle({});
  auto springs = std::make_unique<Springs>();
  springs->add({0, 1, 10, 0, 1});
  EXPECT_THROW(system.addForce(std::move(springs)), std::invalid_argument);
  Springs s;
  EXPECT_THROW(s.add({0, 0, 10, 0, 1}), std::invalid_argument);
  EXPECT_THROW(s.add({0, 1, 0, 0, 1}), std::invalid_argument);
  EXPECT_THROW(s.add({0, 1, 10, -1, 1}), std::invalid_argument);
}

TEST(ParticleSystem, PinnedParticlesStayPut) {
  auto system = makeString({.particles = 10});
  system->setPinned(9, true);  // pin both ends
  const auto top = system->particle(0).position;
  const auto bottom = system->particle(9).position;
  IntegrateOptions options;
  options.method = "rk4";  // fixed steps of dt
  options.dt = 1e-3;
  ASSERT_TRUE(integrate(*system, 0.0, 2.0, options).ok());
  EXPECT_EQ(system->particle(0).position, top);
  EXPECT_EQ(system->particle(9).position, bottom);
  EXPECT_EQ(system->particle(9).velocity, Vec3::Zero());
  EXPECT_GT((system->particle(5).position - top).norm(), 0.0);  // the rest did move
}

TEST(ParticleSystem, HangingStringSettlesToTheStaticExtension) {
  // N free masses below a pinned top, each spring k: extension m g N (N + 1) / (2 k).
  const int free = 9;
  StringOptions o;
  o.particles = free + 1;
  o.mass = 0.1;
  o.stiffness = 50;
  o.damping = 0.5;
  o.drag = 0.5;
  o.length = 1.0;
  o.angle = 0;  // hanging straight down, at rest length
  auto system = makeString(o);
  IntegrateOptions options;
  options.method = "rk4";  // fixed steps of dt
  options.dt = 2e-3;
  ASSERT_TRUE(integrate(*system, 0.0, 60.0, options).ok());
  const double length = -system->particle(free).position.y();
  const double expected = o.mass * 9.81 * free * (free + 1) / (2 * o.stiffness);
  EXPECT_NEAR(length - o.length, expected, 0.01 * expected);
}

TEST(ParticleSystem, UndampedStringConservesEnergy) {
  auto system = makeString({.particles = 8, .damping = 0, .drag = 0});
  std::vector<double> X(system->dimension());
  system->getState(X);
  const double before = system->energy(X).total();
  IntegrateOptions options;
  options.method = "rk4";  // fixed steps of dt
  options.dt = 1e-4;
  ASSERT_TRUE(integrate(*system, 0.0, 1.0, options).ok());
  system->getState(X);
  const Energy after = system->energy(X);
  EXPECT_GT(after.kinetic, 1.0);  // it fell and swings
  EXPECT_NEAR(after.total(), before, 1e-7 * after.kinetic);
}

}  // namespace
}  // namespace phase
