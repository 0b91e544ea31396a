// Contacts inside the Baraff–Witkin solve (Baraff & Witkin 1998, sections 5 and 6): a particle
// in contact with a collider is held by a 3x3 filter and a prescribed velocity change in the
// filtered PCG (ParticleSystem::blockConstraints), so that the step ends it on the surface;
// the between-step projection (Colliders::resolve) is left as a fail-safe, and counted.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/collider.hpp"
#include "phase/particles/colliders/plane_collider.hpp"
#include "phase/particles/colliders/sphere_collider.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/particle_system.hpp"
#include "support/cloth_patch.hpp"

namespace phase {
namespace {

constexpr double kFrame = 1.0 / 60;
constexpr double kG = 9.81;

/// One step of baraff_witkin, then the fail-safe projection, as runScene steps a scene.
void step(ParticleSystem& system, const Colliders& colliders, BaraffWitkin& stepper, int k,
          double h = kFrame) {
  stepper.step(system, k * h, h);
  colliders.resolve(system, (k + 1) * h);
}

TEST(ContactSolve, AParticleRestingOnAPlaneStaysExactlyOnIt) {
  ParticleSystem system;
  system.addParticle({Vec3(0.3, 0, -0.2), Vec3::Zero(), 0.7, false});
  system.addForce(std::make_unique<Gravity>(Vec3(0, -kG, 0)));
  Colliders ground;
  ground.add(std::make_unique<PlaneCollider>(Vec3::Zero(), Vec3(0, 1, 0)));
  system.setContactColliders(&ground);
  BaraffWitkin stepper;
  for (int k = 0; k < 120; ++k) {
    step(system, ground, stepper, k);
    const Particle p = system.particle(0);
    ASSERT_LE(std::abs(p.position.y()), 1e-9) << "step " << k;
    ASSERT_LE(std::abs(p.velocity.y()), 1e-12) << "step " << k;
    ASSERT_EQ(p.position.x(), 0.3);  // no tangential force, no tangential motion
  }
  EXPECT_EQ(system.contactStats().failSafeProjections, 0u);
  EXPECT_EQ(system.contactStats().solveContacts, 120u);
  EXPECT_EQ(stepper.lastConstrainedBlocks(), 1u);
}

TEST(ContactSolve, AFallingParticleLandsOnThePlaneWithoutPenetrating) {
  // Predicted contact: the step in which the free fall would cross the plane ends the particle
  // on it instead, so the fail-safe never acts.
  ParticleSystem system;
  system.addParticle({Vec3(0, 0.25, 0), Vec3(0, -0.4, 0), 1.0, false});
  system.addForce(std::make_unique<Gravity>(Vec3(0, -kG, 0)));
  Colliders ground;
  ground.add(std::make_unique<PlaneCollider>(Vec3::Zero(), Vec3(0, 1, 0)));
  system.setContactColliders(&ground);
  BaraffWitkin stepper;
  bool landed = false;
  for (int k = 0; k < 90; ++k) {
    step(system, ground, stepper, k);
    const Particle p = system.particle(0);
    ASSERT_GE(p.position.y(), -1e-9) << "step " << k;
    landed = landed || p.position.y() <= 1e-9;
  }
  EXPECT_TRUE(landed);
  EXPECT_LE(std::abs(system.particle(0).velocity.y()), 1e-12) << "at rest on the plane";
  EXPECT_EQ(system.contactStats().failSafeProjections, 0u);
}

/// A particle starting at rest on a plane through the origin tilted by theta about z, with
/// friction mu: returns the system after `steps` steps of h, and checks every step that it
/// stays on the plane.
struct Slope {
  double theta, mu;
  Vec3 normal() const { return {std::sin(theta), std::cos(theta), 0}; }
  Vec3 downhill() const { return {std::cos(theta), -std::sin(theta), 0}; }
};

ParticleSystem slide(const Slope& slope, int steps, double h = kFrame) {
  ParticleSystem system;
  system.addParticle({Vec3::Zero(), Vec3::Zero(), 0.5, false});
  system.addForce(std::make_unique<Gravity>(Vec3(0, -kG, 0)));
  Colliders plane;
  plane.add(std::make_unique<PlaneCollider>(Vec3::Zero(), slope.normal(),
                                            ContactMaterial{0.0, slope.mu}));
  system.setContactColliders(&plane);
  BaraffWitkin stepper;
  for (int k = 0; k < steps; ++k) {
    step(system, plane, stepper, k, h);
    const Particle p = system.particle(0);
    EXPECT_LE(std::abs(p.position.dot(slope.normal())), 1e-9) << "step " << k;
    EXPECT_LE(std::abs(p.velocity.dot(slope.normal())), 1e-12) << "step " << k;
  }
  EXPECT_EQ(system.contactStats().failSafeProjections, 0u);
  return system;
}

TEST(ContactSolve, FrictionlessSlidingAcceleratesAtGSinTheta) {
  // On a frictionless slope the tangential acceleration is g sin(theta): after n steps of h
  // the velocity is g sin(theta) n h exactly (constant acceleration), and the step's
  // q_{k+1} = q_k + h v_{k+1} puts the particle at g sin(theta) h^2 n (n + 1) / 2, within
  // g sin(theta) h t / 2 of the closed form g sin(theta) t^2 / 2.
  const Slope slope{std::numbers::pi / 6, 0.0};
  const int n = 60;
  const ParticleSystem system = slide(slope, n);
  const double a = kG * std::sin(slope.theta), t = n * kFrame;
  const Particle p = system.particle(0);
  EXPECT_NEAR(p.velocity.dot(slope.downhill()), a * t, 1e-12);
  EXPECT_NEAR(p.position.dot(slope.downhill()), a * kFrame * kFrame * n * (n + 1) / 2, 1e-12);
  EXPECT_NEAR(p.position.dot(slope.downhill()), 0.5 * a * t * t, 0.5 * a * kFrame * t + 1e-12);
}

TEST(ContactSolve, CoulombFrictionDeceleratesByMuGCosTheta) {
  // Sliding (tan(theta) > mu): the acceleration is g (sin(theta) - mu cos(theta)).
  const Slope slope{std::numbers::pi / 6, 0.3};
  const int n = 60;
  const ParticleSystem system = slide(slope, n);
  const double a = kG * (std::sin(slope.theta) - slope.mu * std::cos(slope.theta));
  const Particle p = system.particle(0);
  EXPECT_NEAR(p.velocity.dot(slope.downhill()), a * n * kFrame, 1e-12);
  EXPECT_NEAR(p.position.dot(slope.downhill()), a * kFrame * kFrame * n * (n + 1) / 2, 1e-12);
}

TEST(ContactSolve, StaticFrictionHoldsAParticleOnAGentleSlope) {
  // tan(theta) < mu: static friction (the particle fully constrained, S = 0) keeps it at rest.
  const Slope slope{0.1, 0.3};
  const ParticleSystem system = slide(slope, 60);
  EXPECT_LE(system.particle(0).velocity.norm(), 1e-12);
  EXPECT_LE(system.particle(0).position.norm(), 1e-12);
}

TEST(ContactSolve, AMovingSphereCarriesAParticleOnItsSurface) {
  // A particle resting on top of a ball that rises at 0.5 m/s: the contact gives it the ball's
  // normal velocity, so it rides on the surface without entering it.
  ParticleSystem system;
  system.addParticle({Vec3(0, 1.0, 0), Vec3::Zero(), 1.0, false});
  system.addForce(std::make_unique<Gravity>(Vec3(0, -kG, 0)));
  Colliders ball;
  const Vec3 centre(0, 0.5, 0), up(0, 0.5, 0);
  ball.add(
      std::make_unique<SphereCollider>(MotionPath{[=](double t) -> Vec3 { return centre + t * up; },
                                                  [=](double) -> Vec3 { return up; }},
                                       0.5));
  system.setContactColliders(&ball);
  BaraffWitkin stepper;
  for (int k = 0; k < 60; ++k) {
    step(system, ball, stepper, k);
    const double t = (k + 1) * kFrame;
    const Particle p = system.particle(0);
    ASSERT_NEAR(p.position.y(), 1.0 + 0.5 * t, 1e-9) << "step " << k;
    ASSERT_NEAR(p.velocity.y(), 0.5, 1e-9) << "step " << k;
  }
  EXPECT_EQ(system.contactStats().failSafeProjections, 0u);
}

/// A 12 x 12 patch (support/cloth_patch.hpp) unpinned and dropped on a ball under its centre.
struct DroppedCloth {
  std::unique_ptr<ParticleSystem> cloth;
  Colliders ball;
  Vec3 centre{0.5, -0.35, -0.5};
  double radius = 0.3;
  DroppedCloth() {
    test::ClothPatchOptions o;
    o.n = 12;
    cloth = test::makeClothPatch(o);
    for (std::size_t i = 0; i < cloth->particleCount(); ++i)
      cloth->setPinned(i, false);
    ball.add(std::make_unique<SphereCollider>(MotionPath::fixed(centre), radius,
                                              ContactMaterial{0.0, 0.3}));
    cloth->setContactColliders(&ball);
  }
  double maxStretch() const {
    double stretch = 0;
    for (const auto& force : cloth->forces()) {
      if (const auto* springs = dynamic_cast<const Springs*>(force.get())) {
        for (const Spring& s : springs->springs()) {
          const double length =
              (cloth->particle(s.i).position - cloth->particle(s.j).position).norm();
          stretch = std::max(stretch, (length - s.restLength) / s.restLength);
        }
      }
    }
    return stretch;
  }
  double deepest() const {
    double d = INFINITY;
    for (std::size_t i = 0; i < cloth->particleCount(); ++i)
      d = std::min(d, (cloth->particle(i).position - centre).norm() - radius);
    return d;
  }
};

TEST(ContactSolve, ClothOnABallNeedsNoFailSafeOnceItLiesThere) {
  DroppedCloth drop;
  BaraffWitkin stepper;
  const int steps = 120;  // 2 s: the cloth falls 0.05 m, lands at 0.1 s and settles
  std::uint64_t lateProjections = 0, lateIterations = 0;
  int maxIterations = 0;
  double deepest = INFINITY;
  int passes = 0;
  for (int k = 0; k < steps; ++k) {
    const std::uint64_t before = drop.cloth->contactStats().failSafeProjections;
    stepper.step(*drop.cloth, k * kFrame, kFrame);
    deepest = std::min(deepest, drop.deepest());  // before the fail-safe
    drop.ball.resolve(*drop.cloth, (k + 1) * kFrame);
    maxIterations = std::max(maxIterations, stepper.lastIterations());
    passes += stepper.lastConstraintPasses();
    if (k >= steps / 2) {
      lateProjections += drop.cloth->contactStats().failSafeProjections - before;
      lateIterations += static_cast<std::uint64_t>(stepper.lastIterations());
    }
  }
  EXPECT_GE(deepest, -1e-3) << "how deep a step left a particle in the ball";
  const auto& stats = drop.cloth->contactStats();
  // Every late step holds the particles on the ball in the solve; the fail-safe has (next to)
  // nothing left to do.
  EXPECT_GE(stats.solveContacts, 3u * steps / 2);  // the cap of the ball under the cloth
  EXPECT_LE(lateProjections, 5u) << "of " << stats.solveContacts << " contacts in the solve";
  EXPECT_EQ(stepper.cgLimitHits(), 0u);
  EXPECT_LE(maxIterations, 3 * 100);  // three passes at most, far below the cap of 432
  const double centreHeight = drop.cloth->particle(5 * 12 + 5).position.y();
  EXPECT_NEAR(centreHeight, drop.centre.y() + drop.radius, 0.01) << "lies on the top";
  ::testing::Test::RecordProperty("late_cg_iterations_per_step",
                                  std::to_string(static_cast<double>(lateIterations) / 60));
  ::testing::Test::RecordProperty("max_stretch", std::to_string(drop.maxStretch()));
  std::printf(
      "cloth on ball: %llu contacts in the solve, %llu fail-safe (%llu late), %.2f CG "
      "iterations per late step, max %d, stretch %.2f %%, deepest %.3g m, %.2f passes per step\n",
      static_cast<unsigned long long>(stats.solveContacts),
      static_cast<unsigned long long>(stats.failSafeProjections),
      static_cast<unsigned long long>(lateProjections),
      static_cast<double>(lateIterations) / (steps - steps / 2), maxIterations,
      100 * drop.maxStretch(), deepest, static_cast<double>(passes) / steps);
}

TEST(ContactSolve, SlidingFrictionOfAParticleMovingAlongTheNormalIsTangential) {
  // A particle moving straight into a tilted plane: its tangential velocity is rounding, whose
  // direction is noise. A tangential push (the explicit acceleration) makes the prediction
  // slide, so friction is the sliding force, of full size: it must lie in the plane and oppose
  // the prediction's tangential velocity, as from rest.
  const Vec3 normal = Vec3(1, 2, 0.5).normalized();
  const Vec3 along = Vec3(2, -1, 0).normalized();  // in the plane
  ParticleSystem system;
  // Within the contact distance, at 1.3 m/s into the plane (1 m/s would leave no rounding).
  system.addParticle({0.0005 * normal, -1.3 * normal, 0.2, false});
  Colliders plane;
  plane.add(std::make_unique<PlaneCollider>(Vec3::Zero(), normal, ContactMaterial{0.0, 0.5}));
  system.setContactColliders(&plane);
  const Vec3 v = system.particle(0).velocity;
  const double rounding = (v - v.dot(normal) * normal).norm();  // the tangential part
  ASSERT_GT(rounding, 0.0);
  ASSERT_LE(rounding, 1e-15);
  std::vector<double> X(system.state().begin(), system.state().end()), f(6, 0.0);
  for (int r = 0; r < 3; ++r) {
    f[r] = v[r];
    f[3 + r] = 90 * along[r];  // 1.5 m/s of tangential velocity in a step
  }
  std::vector<double> S{1, 0, 0, 0, 1, 0, 0, 0, 1}, z(3, 0.0), y(3, 0.0), force(3, 0.0);
  system.blockConstraints(X, f, 0, kFrame, {S, z, y, force, {}});
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Sb(S.data());
  const Eigen::Map<const Vec3> fb(force.data());
  ASSERT_LE((Sb - (Eigen::Matrix3d::Identity() - normal * normal.transpose())).norm(), 1e-15)
      << "held sliding on the plane";
  // mu m dv_n / h, dv_n = the normal velocity the contact takes out (1.3 m/s less 0.5 mm / h).
  const double expected = 0.5 * 0.2 * (1.3 - 0.0005 / kFrame) / kFrame;
  EXPECT_NEAR(fb.norm(), expected, 1e-12 * expected);
  EXPECT_LE(std::abs(fb.dot(normal)), 1e-14 * fb.norm()) << "friction is tangential";
  EXPECT_NEAR(fb.normalized().dot(along), -1.0, 1e-12) << "against the tangential push";
}

TEST(ContactSolve, TheFiltersAreSymmetricProjectionsAndZLiesInTheConstrainedDirections) {
  DroppedCloth drop;
  BaraffWitkin stepper;
  for (int k = 0; k < 40; ++k)
    step(*drop.cloth, drop.ball, stepper, k);
  const std::size_t n = drop.cloth->dimension(), dofs = n / 2;
  std::vector<double> X(drop.cloth->state().begin(), drop.cloth->state().end()), f(n);
  drop.cloth->evaluateDerivatives(X, 40 * kFrame, f);
  std::vector<double> S(3 * dofs, 0.0), z(dofs, 0.0), y(dofs, 0.0), force(dofs, 0.0);
  for (std::size_t b = 0; b < dofs / 3; ++b)
    S[9 * b] = S[9 * b + 4] = S[9 * b + 8] = 1;
  ASSERT_TRUE(drop.cloth->hasBlockConstraints());
  drop.cloth->blockConstraints(X, f, 40 * kFrame, kFrame, {S, z, y, force, {}});
  int held = 0;
  for (std::size_t b = 0; b < dofs / 3; ++b) {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Sb(S.data() + 9 * b);
    const Eigen::Map<const Vec3> zb(z.data() + 3 * b), fb(force.data() + 3 * b);
    if (!Sb.isIdentity(0.0)) ++held;
    EXPECT_LE((Sb - Sb.transpose()).norm(), 0.0) << "block " << b;
    EXPECT_LE((Sb * Sb - Sb).norm(), 1e-14) << "block " << b;
    EXPECT_LE((Sb * zb).norm(), 1e-14 * (1 + zb.norm())) << "block " << b;
    EXPECT_LE((fb - Sb * fb).norm(), 1e-14 * (1 + fb.norm())) << "friction is tangential";
  }
  EXPECT_GE(held, 3);
  // The next step, from there, converges within the iteration cap.
  step(*drop.cloth, drop.ball, stepper, 40);
  EXPECT_EQ(stepper.cgLimitHits(), 0u);
  EXPECT_GE(stepper.lastConstrainedBlocks(), static_cast<std::size_t>(held));
}

TEST(ContactSolve, AGhostIsLeftToItsOwner) {
  // Three particles inside the ground; the middle one a ghost (a copy that another process
  // advances, phase::mpi): the solve holds the other two only, the projection moves the other
  // two only, and the mark follows the ghost when a particle before it is removed.
  ParticleSystem system;
  for (const double x : {0.0, 1.0, 2.0})
    system.addParticle({Vec3(x, -0.01, 0), Vec3(0, -0.5, 0), 1.0, false});
  system.addForce(std::make_unique<Gravity>(Vec3(0, -kG, 0)));
  system.setGhost(1, true);
  EXPECT_TRUE(system.ghost(1));
  EXPECT_FALSE(system.ghost(0));
  Colliders ground;
  ground.add(std::make_unique<PlaneCollider>(Vec3::Zero(), Vec3(0, 1, 0)));
  system.setContactColliders(&ground);
  const std::size_t n = system.dimension();
  std::vector<double> X(system.state().begin(), system.state().end()), f(n);
  system.evaluateDerivatives(X, 0, f);
  std::vector<double> filter(27, 0.0), change(9, 0.0), shift(9, 0.0), force(9, 0.0);
  for (std::size_t b = 0; b < 3; ++b)
    filter[9 * b] = filter[9 * b + 4] = filter[9 * b + 8] = 1;
  system.blockConstraints(X, f, 0, kFrame, {filter, change, shift, force, {}});
  EXPECT_EQ(system.contactStats().solveContacts, 2u);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(shift[3 + c], 0.0);  // the ghost: untouched
    EXPECT_EQ(change[3 + c], 0.0);
    EXPECT_EQ(force[3 + c], 0.0);
    for (std::size_t r = 0; r < 3; ++r)
      EXPECT_EQ(filter[9 + 3 * r + c], r == c ? 1.0 : 0.0);
  }
  EXPECT_NE(filter[4], 1.0);           // the others: held against the normal
  EXPECT_NEAR(shift[1], 0.01, 1e-15);  // the others: moved out by the depth
  EXPECT_NEAR(shift[7], 0.01, 1e-15);
  EXPECT_EQ(ground.resolve(system, 0), 2u + 2u);  // two projected, two held in the solve
  EXPECT_EQ(system.particle(1).position.y(), -0.01);
  EXPECT_GE(system.particle(0).position.y(), 0.0);
  system.removeParticles({0});
  EXPECT_TRUE(system.ghost(0));
  EXPECT_FALSE(system.ghost(1));
}

TEST(ContactSolve, WhatAContactRemembersFollowsItsParticle) {
  // A particle resting on the ground remembers its last step's contact (held, impulse m g h);
  // adding a particle and removing the one before it keep that memory with it (they started
  // afresh before, whenever the count changed: every step of a scene with an emitter).
  ParticleSystem system;
  system.addParticle({Vec3(-1, 0.5, 0), Vec3::Zero(), 1.0, false});
  system.addParticle({Vec3(0, 0, 0), Vec3::Zero(), 0.5, false});
  system.addForce(std::make_unique<Gravity>(Vec3(0, -kG, 0)));
  Colliders ground;
  ground.add(std::make_unique<PlaneCollider>(Vec3::Zero(), Vec3(0, 1, 0)));
  system.setContactColliders(&ground);
  BaraffWitkin stepper;
  step(system, ground, stepper, 0);
  const auto memory = system.contactMemory(1);
  EXPECT_TRUE(memory.held);
  EXPECT_NEAR(memory.impulse, 0.5 * kG * kFrame, 1e-9);
  EXPECT_FALSE(system.contactMemory(0).held);  // in the air
  system.addParticle({Vec3(1, 0.5, 0), Vec3::Zero(), 1.0, false});
  system.removeParticles({0});
  EXPECT_TRUE(system.contactMemory(0).held);
  EXPECT_EQ(system.contactMemory(0).impulse, memory.impulse);
  EXPECT_FALSE(system.contactMemory(1).held);
  system.setContactMemory(1, {true, 0.25});
  EXPECT_TRUE(system.contactMemory(1).held);
  EXPECT_EQ(system.contactMemory(1).impulse, 0.25);
  EXPECT_THROW(system.contactMemory(2), std::out_of_range);
}

}  // namespace
}  // namespace phase
