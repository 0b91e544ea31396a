#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/stepper.hpp"
#include "phase/particles/colliders/plane_collider.hpp"
#include "phase/particles/colliders/sphere_collider.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/systems/cloth.hpp"

namespace phase {
namespace {

/// Steps the system with rk4 and resolves the colliders after every step, calling `check`.
template <class Check>
void simulate(ParticleSystem& system, const Colliders& colliders, double h, int steps,
              Check check) {
  auto stepper = makeStepper("rk4");
  for (int k = 0; k < steps; ++k) {
    stepper->step(system, k * h, h);
    colliders.resolve(system, (k + 1) * h);
    check((k + 1) * h);
  }
}

double lowestDistance(const ParticleSystem& system, const Colliders& colliders, double t) {
  double lowest = INFINITY;
  for (std::size_t i = 0; i < system.particleCount(); ++i) {
    for (const auto& c : colliders.all()) {
      Vec3 n;
      lowest = std::min(lowest, c->distance(system.particle(i).position, t, n));
    }
  }
  return lowest;
}

ParticleSystem ball(double height, double vy = 0) {
  ParticleSystem system;
  system.addParticle({Vec3(0, height, 0), Vec3(0, vy, 0), 1.0, false});
  system.addForce(std::make_unique<Gravity>());
  return system;
}

TEST(Colliders, RestitutionOneBouncesBackToTheDropHeight) {
  auto system = ball(1.0);
  Colliders ground;
  ground.add(
      std::make_unique<PlaneCollider>(Vec3::Zero(), Vec3(0, 1, 0), ContactMaterial{1.0, 0.0}));
  double apex = 0;
  bool bounced = false;
  simulate(system, ground, 1e-4, 9500, [&](double) {  // down and up: 0.90 s
    const auto p = system.particle(0);
    if (p.velocity.y() > 0) bounced = true;
    if (bounced) apex = std::max(apex, p.position.y());
  });
  ASSERT_TRUE(bounced);
  // The contact is found at the end of the step that crossed the plane, so the bounce may gain
  // up to one step's fall (g h v ~ 1e-3 here).
  EXPECT_NEAR(apex, 1.0, 2e-3);
}

TEST(Colliders, RestitutionZeroStopsTheNormalMotion) {
  auto system = ball(0.5);
  Colliders ground;
  ground.add(
      std::make_unique<PlaneCollider>(Vec3::Zero(), Vec3(0, 1, 0), ContactMaterial{0.0, 0.0}));
  simulate(system, ground, 1e-3, 1000, [](double) {});
  const auto p = system.particle(0);
  EXPECT_NEAR(p.position.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.velocity.y(), 0.0, 1e-12);
}

TEST(Colliders, FrictionTakesTangentialSpeedInProportion) {
  // One contact by hand: v = (2, -1, 0) into the ground, e = 0, mu = 0.5: the normal speed 1
  // goes, and the tangential speed loses mu * 1 = 0.5.
  ParticleSystem system;
  system.addParticle({Vec3(0, -0.01, 0), Vec3(2, -1, 0), 1.0, false});
  Colliders ground;
  ground.add(
      std::make_unique<PlaneCollider>(Vec3::Zero(), Vec3(0, 1, 0), ContactMaterial{0.0, 0.5}));
  EXPECT_EQ(ground.resolve(system, 0.0), 1u);
  EXPECT_NEAR((system.particle(0).velocity - Vec3(1.5, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(system.particle(0).position.y(), 0, 1e-15);
}

TEST(Colliders, NoParticleInsideAColliderAfterAnyStep) {
  ParticleSystem cloth;
  ClothOptions o;
  o.columns = o.rows = 10;
  o.orientation = "horizontal";
  o.origin = Vec3(-0.5, 1.0, -0.5);
  addCloth(cloth, o);
  cloth.addForce(std::make_unique<Gravity>());
  Colliders colliders;
  colliders.add(std::make_unique<SphereCollider>(
      MotionPath::oscillate(Vec3(0, 0.4, 0), Vec3(0.3, 0, 0), 0.8), 0.4));
  colliders.add(std::make_unique<PlaneCollider>(Vec3::Zero(), Vec3(0, 1, 0)));
  double worst = INFINITY;
  simulate(cloth, colliders, 1e-3, 1500,
           [&](double t) { worst = std::min(worst, lowestDistance(cloth, colliders, t)); });
  EXPECT_GE(worst, -1e-12);
}

TEST(Colliders, ClothDroppedOnASphereComesToRestOnIt) {
  ParticleSystem cloth;
  ClothOptions o;
  o.columns = o.rows = 11;
  o.width = o.height = 1.0;
  o.orientation = "horizontal";
  o.origin = Vec3(-0.5, 1.0, -0.5);
  addCloth(cloth, o);
  cloth.addForce(std::make_unique<Gravity>());
  cloth.addForce(std::make_unique<ViscousDrag>(0.01));
  Colliders sphere;
  sphere.add(std::make_unique<SphereCollider>(MotionPath::fixed(Vec3(0, 0.3, 0)), 0.3,
                                              ContactMaterial{0.0, 0.8}));
  simulate(cloth, sphere, 1e-3, 4000, [](double) {});
  const std::size_t centre = clothIndex(o, 5, 5);
  EXPECT_NEAR(cloth.particle(centre).position.y(), 0.6, 1e-3) << "the centre lies on the top";
  double speed = 0;
  for (std::size_t i = 0; i < cloth.particleCount(); ++i) {
    speed = std::max(speed, cloth.particle(i).velocity.norm());
  }
  EXPECT_LT(speed, 0.05) << "at rest";
}

TEST(Colliders, AMovingSphereCarriesATouchingParticle) {
  // A particle resting in front of a sphere moving at 1 m/s: after the contact, with e = 0,
  // its normal velocity equals the sphere's.
  ParticleSystem system;
  system.addParticle({Vec3(0.45, 0, 0), Vec3::Zero(), 1.0, false});
  Colliders colliders;
  colliders.add(std::make_unique<SphereCollider>(
      MotionPath{[](double t) { return Vec3(t, 0, 0); }, [](double) { return Vec3(1, 0, 0); }},
      0.5));
  EXPECT_EQ(colliders.resolve(system, 0.0), 1u);
  EXPECT_NEAR(system.particle(0).position.x(), 0.5, 1e-15);
  EXPECT_NEAR(system.particle(0).velocity.x(), 1.0, 1e-15);
}

TEST(Colliders, SwingPathVelocityIsTheDerivativeOfItsPosition) {
  const MotionPath path = MotionPath::swing(Vec3(0, 2, 0), 1.5, 0.7, 3.0, Vec3(0, 0, 1));
  for (double t : {0.1, 0.9, 2.2}) {
    const double d = 1e-6;
    const Vec3 numeric = (path.position(t + d) - path.position(t - d)) / (2 * d);
    EXPECT_NEAR((numeric - path.velocity(t)).norm(), 0, 1e-8);
  }
  EXPECT_NEAR((path.position(0) - Vec3(0, 2, 0)).norm(), 1.5, 1e-12);
}

}  // namespace
}  // namespace phase
