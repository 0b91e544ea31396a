// The cloth strain limiter (Provot 1995): the stretch bound after one call, conservation of
// linear and angular momentum and of the centre of mass on a free cloth, pinned particles as
// infinite mass, and the closed forms of one link.
#include <gtest/gtest.h>

#include <cmath>

#include "phase/particles/strain_limit.hpp"
#include "phase/particles/systems/cloth.hpp"

namespace phase {
namespace {

struct Momenta {
  Vec3 linear = Vec3::Zero();
  Vec3 angular = Vec3::Zero();  ///< about the origin
  Vec3 centre = Vec3::Zero();   ///< centre of mass
  double kinetic = 0;
};

Momenta momenta(const ParticleSystem& system) {
  const ParticleState state(system.state(), system.masses());
  Momenta m;
  double total = 0;
  for (std::size_t i = 0; i < system.particleCount(); ++i) {
    const double mass = system.mass(i);
    m.linear += mass * state.velocity(i);
    m.angular += mass * state.position(i).cross(Vec3(state.velocity(i)));
    m.centre += mass * state.position(i);
    m.kinetic += 0.5 * mass * state.velocity(i).squaredNorm();
    total += mass;
  }
  m.centre /= total;
  return m;
}

/// Largest (length / maxLength - 1) over the limiter's links: <= 0 within the limit.
double worstExcess(const ParticleSystem& system) {
  const ParticleState state(system.state(), system.masses());
  double worst = -1;
  for (const auto& link : system.strainLimiter().links()) {
    const double length = (state.position(link.i) - state.position(link.j)).norm();
    worst = std::max(worst, (length - link.maxLength) / link.restLength);
  }
  return worst;
}

/// A pseudo-random number in [-1, 1), fixed by k.
double noise(unsigned k) {
  const double s = std::sin(12.9898 * k + 78.233) * 43758.5453;
  return 2 * (s - std::floor(s)) - 1;
}

/// A cloth of 12 x 9 particles stretched unevenly to up to 1.5 times its size, moving and
/// spinning with uneven velocities.
ParticleSystem stretchedCloth(const std::string& pin) {
  ParticleSystem system;
  ClothOptions o;
  o.columns = 12;
  o.rows = 9;
  o.width = 1.1;
  o.height = 0.8;
  o.mass = 0.01;
  o.pin = pin;
  o.maxStretch = 0.1;
  addCloth(system, o);
  const ParticleState start(system.state(), system.masses());
  unsigned k = 0;
  for (std::size_t i = 0; i < system.particleCount(); ++i) {
    if (system.pinned(i)) continue;
    const Vec3 x = start.position(i);
    // Stretched along x (up to 1.5 times), sheared and lifted out of the plane.
    const Vec3 stretched(x.x() * (1.2 + 0.3 * std::sin(3 * x.y())), x.y() + 0.2 * x.x() * x.x(),
                         0.1 * std::sin(5 * x.x()) + 0.02 * noise(++k));
    system.setPosition(i, stretched);
    // A drift, a spin about y and uneven noise.
    const Vec3 v = Vec3(0.3, -0.2, 0.1) + Vec3(0, 2, 0).cross(stretched) +
                   0.5 * Vec3(noise(k + 1), noise(k + 2), noise(k + 3));
    k += 3;
    system.setVelocity(i, v);
  }
  return system;
}

TEST(StrainLimit, FreeClothKeepsMomentaAndCentreOfMassAndMeetsTheBound) {
  ParticleSystem system = stretchedCloth("none");
  ASSERT_GT(worstExcess(system), 0.2);  // the start is well past the limit
  const Momenta before = momenta(system);
  const StrainLimitStats stats = system.limitStrain();
  const Momenta after = momenta(system);
  EXPECT_GT(stats.corrections, 0u);
  EXPECT_EQ(stats.unconverged, 0u);
  EXPECT_LE(worstExcess(system), 1e-3);  // the limiter's tolerance
  // Linear and angular momentum and the centre of mass are those of before, to rounding.
  EXPECT_LE((after.linear - before.linear).norm(), 1e-12 * before.linear.norm());
  EXPECT_LE((after.angular - before.angular).norm(), 1e-12 * before.angular.norm());
  EXPECT_LE((after.centre - before.centre).norm(), 1e-12 * before.centre.norm());
  // No energy injected: the corrections only take kinetic energy out.
  EXPECT_LT(after.kinetic, before.kinetic);
}

TEST(StrainLimit, PinnedParticlesDoNotMove) {
  ParticleSystem system = stretchedCloth("top-corners");
  // Pull a free corner far out: the pinned corner next to it is held, the cloth gives way.
  system.setPosition(1, Vec3(-1.0, 0.5, 0.3));
  std::vector<Vec3> pins;
  for (std::size_t i = 0; i < system.particleCount(); ++i) {
    if (system.pinned(i)) pins.push_back(system.particle(i).position);
  }
  ASSERT_EQ(pins.size(), 2u);
  const StrainLimitStats stats = system.limitStrain();
  EXPECT_GT(stats.corrections, 0u);
  EXPECT_EQ(stats.unconverged, 0u);
  EXPECT_LE(worstExcess(system), 1e-3);
  std::size_t k = 0;
  for (std::size_t i = 0; i < system.particleCount(); ++i) {
    if (!system.pinned(i)) continue;
    EXPECT_EQ(system.particle(i).position, pins[k]);  // exactly
    EXPECT_EQ(system.particle(i).velocity, Vec3::Zero());
    ++k;
  }
}

/// Two particles of masses m1 and m2 on one link of rest length 1, limit 1.1.
ParticleSystem pair(double m1, double m2, const Vec3& x2, const Vec3& v1, const Vec3& v2,
                    bool pinFirst = false) {
  ParticleSystem system;
  system.addParticle({Vec3::Zero(), v1, m1, pinFirst});
  system.addParticle({x2, v2, m2, false});
  system.strainLimiter().beginGroup({0, 1});
  system.strainLimiter().addLink(0, 1, 1.0, 0.1);
  system.strainLimiter().setOverRelaxation(1);  // plain projection: onto the limit exactly
  return system;
}

TEST(StrainLimit, OneLinkShortensByTheInverseMassShares) {
  // Length 2 along x, limit 1.1: 0.9 to take up, shared 3 : 1 by inverse mass (m = 1 and 3).
  ParticleSystem system = pair(1, 3, Vec3(2, 0, 0), Vec3::Zero(), Vec3::Zero());
  system.limitStrain();
  EXPECT_NEAR(system.particle(0).position.x(), 0.9 * 0.75, 1e-15);
  EXPECT_NEAR(system.particle(1).position.x(), 2 - 0.9 * 0.25, 1e-15);
}

TEST(StrainLimit, APinnedEndIsInfiniteMass) {
  ParticleSystem system = pair(1, 3, Vec3(0, -2, 0), Vec3::Zero(), Vec3(0, -1, 0), true);
  system.limitStrain();
  EXPECT_EQ(system.particle(0).position, Vec3::Zero());
  EXPECT_NEAR((system.particle(1).position - Vec3(0, -1.1, 0)).norm(), 0, 1e-15);
  // The free end stops moving away from the pin: an inelastic stop.
  EXPECT_NEAR(system.particle(1).velocity.norm(), 0, 1e-15);
}

TEST(StrainLimit, VelocityLosesOnlyTheStretchingPartAlongTheLink) {
  // Ends separating along x at 2 m/s relative, and moving along y: the centre-of-mass velocity
  // stays, the relative x speed goes, the relative y speed is what keeps the angular momentum.
  ParticleSystem system = pair(2, 2, Vec3(1.5, 0, 0), Vec3(-1, 0, 0), Vec3(1, 0.5, 0));
  const Momenta before = momenta(system);
  system.limitStrain();
  const Momenta after = momenta(system);
  const Vec3 v1 = system.particle(0).velocity, v2 = system.particle(1).velocity;
  EXPECT_NEAR((v1 + v2 - Vec3(0, 0.5, 0)).norm(), 0, 1e-14);  // 2 (v1 + v2) / 4 = V
  EXPECT_NEAR((v2 - v1).x(), 0, 1e-14);
  // Angular momentum about the centre: mu r × u = 1 * (1.5 * 0.5) before, 1 * 1.1 * u_y after.
  EXPECT_NEAR((v2 - v1).y(), 0.5 * 1.5 / 1.1, 1e-14);
  EXPECT_NEAR((after.angular - before.angular).norm(), 0, 1e-14);
  EXPECT_LT(after.kinetic, before.kinetic);
}

TEST(StrainLimit, WithinTheLimitNothingMoves) {
  ParticleSystem system = pair(1, 1, Vec3(1.05, 0, 0), Vec3(-1, 0, 0), Vec3(1, 0, 0));
  const std::vector<double> before(system.state().begin(), system.state().end());
  const StrainLimitStats stats = system.limitStrain();
  EXPECT_EQ(stats.corrections, 0u);
  EXPECT_EQ(stats.sweeps, 1u);
  EXPECT_EQ(std::vector<double>(system.state().begin(), system.state().end()), before);
}

TEST(StrainLimit, RemovingParticlesRenumbersTheLinks) {
  ParticleSystem system;
  for (int k = 0; k < 4; ++k)
    system.addParticle({Vec3(k, 0, 0)});
  system.strainLimiter().beginGroup({0, 1, 2, 3});
  system.strainLimiter().addLink(0, 1, 1, 0.1);
  system.strainLimiter().addLink(2, 3, 1, 0.1);
  system.strainLimiter().setOverRelaxation(1);
  system.removeParticles({1});
  ASSERT_EQ(system.strainLimiter().links().size(), 1u);
  EXPECT_EQ(system.strainLimiter().links()[0].i, 1u);
  EXPECT_EQ(system.strainLimiter().links()[0].j, 2u);
  system.setPosition(2, Vec3(5, 0, 0));
  system.limitStrain();
  EXPECT_NEAR((system.particle(2).position - system.particle(1).position).norm(), 1.1, 1e-14);
}

TEST(StrainLimit, OverRelaxedShorteningStopsAtTheRestLength) {
  // Excess 0.9: 1.8 times it would take the link below its rest length 1, which it stops at.
  ParticleSystem system = pair(1, 1, Vec3(2, 0, 0), Vec3::Zero(), Vec3::Zero());
  system.strainLimiter().setOverRelaxation(1.8);
  system.limitStrain();
  EXPECT_NEAR((system.particle(1).position - system.particle(0).position).norm(), 1, 1e-15);
  // Excess 0.05: shortened by 0.09, past the limit 1.1 to 1.06.
  system.setPosition(0, Vec3::Zero());
  system.setPosition(1, Vec3(0, 1.15, 0));
  system.limitStrain();
  EXPECT_NEAR((system.particle(1).position - system.particle(0).position).norm(), 1.06, 1e-15);
}

TEST(StrainLimit, RefusesBadLinks) {
  StrainLimiter limiter;
  EXPECT_THROW(limiter.addLink(0, 1, 1, 0.1), std::invalid_argument);  // no group
  limiter.beginGroup({0, 1});
  EXPECT_THROW(limiter.addLink(0, 0, 1, 0.1), std::invalid_argument);
  EXPECT_THROW(limiter.addLink(0, 2, 1, 0.1), std::invalid_argument);  // not in the group
  EXPECT_THROW(limiter.addLink(0, 1, 0, 0.1), std::invalid_argument);
  EXPECT_THROW(limiter.addLink(0, 1, 1, 0), std::invalid_argument);
  EXPECT_THROW(limiter.addLink(0, 1, 1, -0.1), std::invalid_argument);
  EXPECT_THROW(limiter.addLink(0, 1, 1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(limiter.beginGroup({}), std::invalid_argument);
  EXPECT_THROW(limiter.beginGroup({1, 1}), std::invalid_argument);
  EXPECT_THROW(limiter.setOverRelaxation(2), std::invalid_argument);
  EXPECT_THROW(limiter.setOverRelaxation(0.9), std::invalid_argument);
}

}  // namespace
}  // namespace phase
