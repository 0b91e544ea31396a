// Self-collision's list of candidate pairs (self_collision.hpp): a list kept from an earlier
// pass must find every pair that a walk of this pass's boxes would, in the same order. Checked
// against a SelfCollision restarted at every step (its list is always new) on two sheets
// that creep into each other by less than the list's margin per step, bit for bit, with the
// exact triangle-triangle test at every step; and the list is kept while a cloth only falls.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "phase/particles/exact_predicates.hpp"
#include "phase/particles/self_collision.hpp"
#include "support/grid_triangles.hpp"

namespace phase {
namespace {

constexpr double kThickness = 0.01;  // m: the list's margin is half of it per side

struct Sheets {
  std::vector<double> state;  // 6 doubles a particle
  std::vector<double> mass, inverseMass;
  std::vector<std::uint8_t> pinned;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Vec3> velocity;  // prescribed, per particle
};

// `count` horizontal n x n sheets of spacing 5 cm, each 5 cm above the last and shifted a
// little so that no vertex lies over another; sheet k moves at velocities[k].
Sheets sheets(int n, const std::vector<Vec3>& velocities) {
  Sheets s;
  const double spacing = 0.05;
  for (std::size_t sheet = 0; sheet < velocities.size(); ++sheet) {
    const auto first = static_cast<std::uint32_t>(s.mass.size());
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const double k = static_cast<double>(sheet);
        s.state.insert(s.state.end(),
                       {c * spacing + 0.013 * k, 0.05 * k, r * spacing + 0.007 * k, 0, 0, 0});
        s.mass.push_back(1e-3 * (1 + 0.1 * ((r + 2 * c) % 3)));
        s.inverseMass.push_back(1 / s.mass.back());
        s.pinned.push_back(0);
        s.velocity.push_back(velocities[sheet]);
      }
    }
    test::appendGridTriangles(s.triangles, first, static_cast<std::uint32_t>(n));
  }
  return s;
}

// The state a step of h would end in, every particle at its prescribed velocity.
std::vector<double> stepped(const Sheets& s, const std::vector<double>& from, double h) {
  std::vector<double> X = from;
  for (std::size_t i = 0; i < s.velocity.size(); ++i) {
    for (Eigen::Index k = 0; k < 3; ++k) {
      const auto c = static_cast<std::size_t>(k);
      X[6 * i + c] += h * s.velocity[i][k];
      X[6 * i + 3 + c] = s.velocity[i][k];
    }
  }
  return X;
}

TEST(SelfCollisionCandidates, AKeptListFindsWhatAFreshOneFindsAsSheetsCreepTogether) {
  // The upper sheet sinks 2 mm a step onto the lower one (the margin is 5 mm: the list is
  // kept for some steps and made again as the motion adds up), both drifting 3 cm a step
  // sideways (taken out as the mesh's mean motion). They meet after some 25 steps and are
  // held apart for the rest.
  const double h = 0.05;
  Sheets s = sheets(8, {Vec3(0.6, 0, 0), Vec3(0.6, -0.04, 0)});
  SelfCollision kept, fresh;
  kept.addSurface(s.triangles, kThickness, s.state);
  fresh.addSurface(s.triangles, kThickness, s.state);
  std::vector<double> X = s.state, Y = s.state;
  SelfCollisionStats keptStats, freshStats;
  for (int step = 0; step < 60; ++step) {
    std::vector<double> next = stepped(s, X, h);
    keptStats += kept.apply(next, s.mass, s.inverseMass, s.pinned, h);
    fresh.restart(Y);  // where it stands already, but its pairs are found again
    std::vector<double> nextFresh = stepped(s, Y, h);
    freshStats += fresh.apply(nextFresh, s.mass, s.inverseMass, s.pinned, h);
    ASSERT_EQ(next, nextFresh) << "step " << step;
    ASSERT_TRUE(intersectingTrianglePairs(next, s.triangles).empty()) << "step " << step;
    X = next;
    Y = nextFresh;
  }
  // The sheets met (the list had to take in pairs it did not have) ...
  EXPECT_GT(keptStats.proximityImpulses, 100u);
  EXPECT_EQ(keptStats.proximityImpulses, freshStats.proximityImpulses);
  EXPECT_EQ(keptStats.collisionImpulses, freshStats.collisionImpulses);
  // ... and the kept list was made again as the motion added up, but not at every pass.
  EXPECT_GT(keptStats.broadPhaseWalks, 5u);
  EXPECT_LT(keptStats.broadPhaseWalks, keptStats.collisionPasses / 2);
  // The upper sheet pushed the lower one down, but stayed above it by about the thickness.
  double lower = 0, upper = 0;
  for (std::size_t i = 0; i < 64; ++i) {
    lower += X[6 * i + 1] / 64;
    upper += X[6 * (i + 64) + 1] / 64;
  }
  EXPECT_GT(upper - lower, 0.5 * kThickness);
}

TEST(SelfCollisionCandidates, AFallingClothWalksTheTreesOnce) {
  // Every particle moves alike (free fall at 1 m/s, 5 cm a step: ten times the margin): the
  // mesh's mean motion is all of it, the boxes do not move relative to each other, and the
  // pairs found at the first pass serve every later one.
  const double h = 0.05;
  Sheets s = sheets(12, {Vec3(0, -1, 0)});
  SelfCollision collision;
  collision.addSurface(s.triangles, kThickness, s.state);
  std::vector<double> X = s.state;
  SelfCollisionStats stats;
  for (int step = 0; step < 20; ++step) {
    X = stepped(s, X, h);
    stats += collision.apply(X, s.mass, s.inverseMass, s.pinned, h);
  }
  EXPECT_EQ(stats.collisionPasses, 20u);
  EXPECT_EQ(stats.broadPhaseWalks, 1u);
  EXPECT_EQ(stats.proximityImpulses + stats.collisionImpulses, 0u);
}

TEST(SelfCollisionCandidates, AFastCornerIsFoundByAWalkOfItsOwnBoxes) {
  // One sheet at rest, a second above it at rest for some steps (its list made), then
  // thrown through the first in one step (8 cm, past every margin): the pass walks the trees
  // with its own boxes and the collision is found.
  const double h = 0.05;
  Sheets s = sheets(6, {Vec3::Zero(), Vec3::Zero()});
  SelfCollision collision;
  collision.addSurface(s.triangles, kThickness, s.state);
  std::vector<double> X = s.state;
  for (int step = 0; step < 5; ++step) {
    X = stepped(s, X, h);
    collision.apply(X, s.mass, s.inverseMass, s.pinned, h);
  }
  for (std::size_t i = 36; i < 72; ++i)
    s.velocity[i] = Vec3(0, -1.6, 0);
  const auto upperLessLower = [](const std::vector<double>& state) {
    double lower = 0, upper = 0;
    for (std::size_t i = 0; i < 36; ++i) {
      lower += state[6 * i + 1] / 36;
      upper += state[6 * (i + 36) + 1] / 36;
    }
    return upper - lower;
  };
  X = stepped(s, X, h);
  ASSERT_LT(upperLessLower(X), -0.02);  // unresolved, it would end 3 cm below
  const SelfCollisionStats stats = collision.apply(X, s.mass, s.inverseMass, s.pinned, h);
  EXPECT_GT(stats.collisionImpulses, 0u);
  EXPECT_GE(stats.broadPhaseWalks, 1u);
  EXPECT_GT(upperLessLower(X), 0.0);
  EXPECT_TRUE(intersectingTrianglePairs(X, s.triangles).empty());
}

}  // namespace
}  // namespace phase
