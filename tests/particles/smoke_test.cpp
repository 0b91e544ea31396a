// Emitters, expiry and the forces of smoke: buoyancy, drag, curl-noise turbulence.
#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/stepper.hpp"
#include "phase/particles/curl_noise.hpp"
#include "phase/particles/emitter.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/viscous_drag.hpp"

namespace phase {
namespace {

TEST(Smoke, LiveCountSettlesAtRateTimesLifetime) {
  ParticleSystem system;
  system.addForce(std::make_unique<ViscousDrag>(0.01));
  Emitter emitter({.rate = 200, .lifetime = 0.5});
  auto stepper = makeStepper("rk4");
  const double h = 0.01;
  std::vector<std::size_t> counts;
  for (int k = 0; k < 200; ++k) {
    const double t0 = k * h, t1 = (k + 1) * h;
    if (system.dimension() > 0) stepper->step(system, t0, h);  // the dimension changes freely
    emitter.emit(system, t0, t1);
    system.removeExpired(t1);
    if (t1 > 1.0) counts.push_back(system.particleCount());
  }
  for (std::size_t n : counts)
    EXPECT_NEAR(static_cast<double>(n), 200 * 0.5, 2.0);
}

TEST(Smoke, EmitterKeepsTheLongRunRate) {
  ParticleSystem system;
  Emitter emitter({.rate = 37.5, .lifetime = 100});
  for (int k = 0; k < 1000; ++k)
    emitter.emit(system, k * 0.013, (k + 1) * 0.013);
  EXPECT_NEAR(static_cast<double>(system.particleCount()), 37.5 * 13.0, 1.0);
}

TEST(Smoke, BuoyantParticleReachesBuoyancyOverDragTerminalVelocity) {
  // m dv/dt = m b - k v: terminal speed m b / k = 0.002 * 3 / 0.004 = 1.5 m/s.
  ParticleSystem system;
  system.addParticle({Vec3::Zero(), Vec3::Zero(), 0.002, false});
  system.addForce(std::make_unique<Gravity>(Vec3(0, 3, 0), "buoyancy"));
  system.addForce(std::make_unique<ViscousDrag>(0.004));
  auto stepper = makeStepper("rk4");
  for (int k = 0; k < 2000; ++k)
    stepper->step(system, k * 0.01, 0.01);  // 40 time constants
  EXPECT_NEAR(system.particle(0).velocity.y(), 1.5, 1e-9);
  EXPECT_EQ(system.forces()[0]->name(), "buoyancy");
}

TEST(Smoke, CurlNoiseIsDivergenceFree) {
  const CurlNoise noise(0.8, 0.5, 8, 2.0, 7);
  const double d = 1e-5;
  double largest = 0, speed = 0;
  for (int k = 0; k < 20; ++k) {
    const Vec3 x(0.1 * k, std::sin(k), 0.3 * std::cos(2.0 * k));
    const double t = 0.05 * k;
    double divergence = 0;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = d;
      divergence += (noise.velocity(x + e, t)[a] - noise.velocity(x - e, t)[a]) / (2 * d);
    }
    largest = std::max(largest, std::abs(divergence));
    speed = std::max(speed, noise.velocity(x, t).norm());
  }
  EXPECT_GT(speed, 0.1);  // it does move the air
  EXPECT_LT(largest, 1e-7);
}

TEST(Smoke, RemovingParticlesRenumbersSprings) {
  ParticleSystem system;
  for (int i = 0; i < 4; ++i)
    system.addParticle({Vec3(i, 0, 0), Vec3::Zero(), 1.0 + i, false});
  auto& springs = system.addForce(std::make_unique<Springs>());
  springs.add({0, 1, 1, 0, 1});
  springs.add({2, 3, 5, 0, 1});
  springs.add({1, 3, 7, 0, 2});
  system.removeParticles({1});
  ASSERT_EQ(system.particleCount(), 3u);
  EXPECT_EQ(system.mass(1), 3.0);           // the old particle 2
  ASSERT_EQ(springs.springs().size(), 1u);  // the two springs on particle 1 went with it
  EXPECT_EQ(springs.springs()[0].i, 1u);
  EXPECT_EQ(springs.springs()[0].j, 2u);
  EXPECT_EQ(springs.springs()[0].stiffness, 5.0);
}

}  // namespace
}  // namespace phase
