#include <gtest/gtest.h>

#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/viscous_drag.hpp"

namespace phase {
namespace {

struct Setup {
  std::vector<double> X;
  std::vector<double> mass;
  std::vector<double> F;
  ParticleState state() const { return {X, mass}; }
  Vec3 force(std::size_t i) const { return {F[6 * i + 3], F[6 * i + 4], F[6 * i + 5]}; }
};

Setup twoParticles() {
  // Particle 0 at the origin at rest, particle 1 at (3, 4, 0) moving along +x at 1 m/s.
  return {{0, 0, 0, 0, 0, 0, 3, 4, 0, 1, 0, 0}, {1.0, 2.0}, std::vector<double>(12, 0.0)};
}

TEST(Forces, SpringPullsAlongTheSpringWithHookesLaw) {
  auto s = twoParticles();
  Springs springs;
  springs.add({0, 1, 10.0, 0.0, 2.0});  // length 5, rest 2: tension 30 N
  ForceAccumulator acc(s.F);
  springs.accumulate(s.state(), 0, acc);
  EXPECT_NEAR((s.force(0) - Vec3(18, 24, 0)).norm(), 0, 1e-12);  // 30 N towards particle 1
  EXPECT_NEAR((s.force(1) + s.force(0)).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(springs.potentialEnergy(s.state()), 0.5 * 10 * 9);
}

TEST(Forces, SpringDampingActsOnTheRelativeVelocityAlongTheSpring) {
  auto s = twoParticles();
  Springs springs;
  springs.add({0, 1, 1e-12, 5.0, 5.0});  // at rest length: damping only
  ForceAccumulator acc(s.F);
  springs.accumulate(s.state(), 0, acc);
  // closing speed along the unit direction (0.6, 0.8): v1 . d = 0.6 m/s; force 3 N.
  EXPECT_NEAR((s.force(1) - Vec3(-1.8, -2.4, 0)).norm(), 0, 1e-9);
}

TEST(Forces, AnchorSpringAndGravityAndDrag) {
  auto s = twoParticles();
  ForceAccumulator acc(s.F);
  AnchorSpring anchor(1, Vec3(3, 0, 0), 2.0, 0.0, 1.0);  // length 4, rest 1: 6 N down
  anchor.accumulate(s.state(), 0, acc);
  EXPECT_NEAR((s.force(1) - Vec3(0, -6, 0)).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(anchor.potentialEnergy(s.state()), 9.0);

  std::fill(s.F.begin(), s.F.end(), 0.0);
  Gravity gravity(Vec3(0, -10, 0));
  gravity.accumulate(s.state(), 0, acc);
  EXPECT_EQ(s.force(1), Vec3(0, -20, 0));
  EXPECT_DOUBLE_EQ(gravity.potentialEnergy(s.state()), 2.0 * 10 * 4);

  std::fill(s.F.begin(), s.F.end(), 0.0);
  ViscousDrag drag(0.5);
  drag.accumulate(s.state(), 0, acc);
  EXPECT_EQ(s.force(1), Vec3(-0.5, 0, 0));
  EXPECT_EQ(s.force(0), Vec3::Zero());
  EXPECT_THROW(ViscousDrag(-1), std::invalid_argument);
  EXPECT_THROW(AnchorSpring(0, Vec3::Zero(), -1, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace phase
