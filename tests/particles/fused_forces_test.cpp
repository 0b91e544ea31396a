// ParticleSystem::evaluateDerivatives fuses per-particle forces (Force::perParticle) with its
// own per-particle passes. Each particle's force must still be 0 + F_1 + F_2 + ... in the order
// the forces were added, then F / m: the test sums the forces one by one itself (each force's
// accumulate on 1 thread, in order) and compares the bits, on 1, 2 and 3 threads, for forces in
// mixed orders (springs before and after gravity and drag, an anchor spring among them, all per
// particle), with pinned particles and uneven masses.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "phase/ode/threads.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/turbulence.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_system.hpp"
#include "support/thread_count.hpp"

namespace phase {
namespace {

using test::ThreadCount;

constexpr std::size_t kParticles = 9000;  // several chunks of every per-particle loop

using ForceMaker = std::function<std::unique_ptr<Force>()>;

std::unique_ptr<Force> springs() {
  auto s = std::make_unique<Springs>();
  for (std::size_t i = 0; i + 1 < kParticles; ++i)
    s->add({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1), 300, 0.5, 0.01});
  return s;
}
std::unique_ptr<Force> gravity() {
  return std::make_unique<Gravity>();
}
std::unique_ptr<Force> buoyancy() {
  return std::make_unique<Gravity>(Vec3(0.1, 2, -0.3));
}
std::unique_ptr<Force> drag() {
  return std::make_unique<ViscousDrag>(0.37);
}
std::unique_ptr<Force> turbulence() {
  return std::make_unique<Turbulence>(CurlNoise(0.5, 0.3), 0.02);
}
std::unique_ptr<Force> anchor() {
  return std::make_unique<AnchorSpring>(17, Vec3(0.2, 0.3, 0.1), 50, 0.3, 0.05);
}

std::unique_ptr<ParticleSystem> makeSystem(const std::vector<ForceMaker>& makers) {
  auto system = std::make_unique<ParticleSystem>();
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < kParticles; ++i) {
    Particle p;
    p.position = Vec3(0.01 * static_cast<double>(i) + 0.003 * u(random), u(random), u(random));
    p.velocity = Vec3(u(random), u(random), u(random));
    p.mass = 0.5 + 0.25 * (u(random) + 1);
    p.pinned = i % 97 == 5;
    system->addParticle(p);
  }
  for (const auto& make : makers)
    system->addForce(make());
  return system;
}

// The definition, one force at a time: dx/dt = v, F = sum of the forces in order, dv/dt = F/m.
std::vector<double> referenceDerivatives(const ParticleSystem& system, double t) {
  const ThreadCount count(1);
  const auto x = system.state();
  std::vector<double> d(x.size(), 0.0);
  ForceAccumulator accumulator(d);
  const ParticleState state(x, system.masses());
  for (const auto& force : system.forces())
    force->accumulate(state, t, accumulator);
  for (std::size_t i = 0; i < system.particleCount(); ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      double& x_ = d[kParticleStride * i + c];
      double& v_ = d[kParticleStride * i + 3 + c];
      x_ = system.pinned(i) ? 0.0 : x[kParticleStride * i + 3 + c];
      v_ *= system.pinned(i) ? 0.0 : 1.0 / system.mass(i);
    }
  }
  return d;
}

void expectFusedIsTheSum(const std::vector<ForceMaker>& makers, const char* what) {
  auto system = makeSystem(makers);
  const double t = 0.3;
  const auto reference = referenceDerivatives(*system, t);
  for (int n : {1, 2, 3}) {
    const ThreadCount count(n);
    std::vector<double> d(system->dimension(), -1.0);
    system->evaluateDerivatives(system->state(), t, d);
    EXPECT_EQ(d, reference) << what << " on " << n << " threads";
  }
}

TEST(FusedForces, SpringsThenPerParticleForces) {
  expectFusedIsTheSum({springs, gravity, drag}, "springs, gravity, drag");
}

TEST(FusedForces, PerParticleForcesAroundSprings) {
  expectFusedIsTheSum({gravity, springs, drag, turbulence}, "gravity, springs, drag, turbulence");
}

TEST(FusedForces, RunsOfPerParticleForcesBetweenOthers) {
  expectFusedIsTheSum({drag, buoyancy, springs, gravity, turbulence, anchor, drag, springs},
                      "drag, buoyancy, springs, gravity, turbulence, anchor, drag, springs");
}

TEST(FusedForces, EveryForcePerParticleIsOnePass) {
  expectFusedIsTheSum({buoyancy, drag, turbulence, gravity}, "buoyancy, drag, turbulence, gravity");
}

TEST(FusedForces, NoForces) {
  expectFusedIsTheSum({}, "no force");
}

}  // namespace
}  // namespace phase
