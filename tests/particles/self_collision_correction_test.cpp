// SelfCollision::applyCorrection, which checks a change made after a step's self-collision (the
// strain limiter's, in actBetweenSteps): a correction that would carry one sheet through another
// is stopped, with linear momentum kept, and one that brings nothing into contact leaves the
// state as it was, without the proximity repulsion that apply() gives a close pair every call.
#include <gtest/gtest.h>

#include <vector>

#include "phase/particles/exact_predicates.hpp"
#include "phase/particles/self_collision.hpp"
#include "support/grid_triangles.hpp"

namespace phase {
namespace {

// Two n x n sheets of 2 g particles, 5 cm apart in the grid, at rest, one `gap` above the other
// (offset a little sideways so that no vertex lies exactly over another).
struct Sheets {
  std::vector<double> state, mass, inverseMass;
  std::vector<std::uint8_t> pinned;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::uint32_t perSheet = 0;
};

Sheets sheets(int n, double gap) {
  Sheets s;
  s.perSheet = static_cast<std::uint32_t>(n * n);
  for (int sheet = 0; sheet < 2; ++sheet) {
    const auto first = static_cast<std::uint32_t>(sheet) * s.perSheet;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        s.state.insert(s.state.end(),
                       {0.05 * c + 0.013 * sheet, gap * sheet, 0.05 * r + 0.007 * sheet, 0, 0, 0});
        s.mass.push_back(0.002);
        s.inverseMass.push_back(500);
        s.pinned.push_back(0);
      }
    }
    test::appendGridTriangles(s.triangles, first, static_cast<std::uint32_t>(n));
  }
  return s;
}

Vec3 momentum(const Sheets& s, const std::vector<double>& X) {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < s.mass.size(); ++i)
    p += s.mass[i] * Vec3(X[6 * i + 3], X[6 * i + 4], X[6 * i + 5]);
  return p;
}

constexpr double kStep = 1.0 / 60;

TEST(SelfCollisionCorrection, ACorrectionThroughTheOtherSheetIsStoppedWithMomentumKept) {
  Sheets s = sheets(6, 0.04);  // 4 cm apart: beyond the 1 cm thickness
  SelfCollision collision;
  collision.addSurface(s.triangles, 0.01, s.state);
  std::vector<double> X = s.state;
  const SelfCollisionStats step = collision.apply(X, s.mass, s.inverseMass, s.pinned, kStep);
  EXPECT_EQ(step.proximityImpulses + step.collisionImpulses, 0u);  // nothing near
  // The correction: half the upper sheet (its last three columns) moved 8 cm down, bent
  // through the lower one.
  for (std::uint32_t i = s.perSheet; i < 2 * s.perSheet; ++i) {
    if ((i - s.perSheet) % 6 >= 3) X[6 * i + 1] -= 0.08;
  }
  ASSERT_GT(intersectingTrianglePairs(X, s.triangles).size(), 10u);
  const SelfCollisionStats corrected =
      collision.applyCorrection(X, s.mass, s.inverseMass, s.pinned, kStep);
  EXPECT_GT(corrected.collisionImpulses, 0u);
  EXPECT_EQ(corrected.proximityImpulses, 0u);
  EXPECT_TRUE(intersectingTrianglePairs(X, s.triangles).empty());
  EXPECT_LT(momentum(s, X).norm(), 1e-15) << momentum(s, X).transpose();  // was zero
}

TEST(SelfCollisionCorrection, ACorrectionThatTouchesNothingLeavesTheStateWithoutRepulsion) {
  Sheets s = sheets(6, 0.005);  // 5 mm apart: inside the 1 cm thickness
  SelfCollision collision;
  collision.addSurface(s.triangles, 0.01, s.state);
  std::vector<double> X = s.state;
  const SelfCollisionStats step = collision.apply(X, s.mass, s.inverseMass, s.pinned, kStep);
  EXPECT_GT(step.proximityImpulses, 0u);  // the close pair is pushed apart
  const std::vector<double> afterStep = X;
  const SelfCollisionStats corrected =
      collision.applyCorrection(X, s.mass, s.inverseMass, s.pinned, kStep);
  EXPECT_EQ(corrected.proximityImpulses + corrected.collisionImpulses, 0u);
  EXPECT_EQ(corrected.impactZoneSteps, 0u);
  for (std::size_t k = 0; k < X.size(); ++k)
    ASSERT_NEAR(X[k], afterStep[k], 1e-15) << k;
  // apply() from the same state pushes again (what a correction must not do twice a step).
  const SelfCollisionStats again = collision.apply(X, s.mass, s.inverseMass, s.pinned, kStep);
  EXPECT_GT(again.proximityImpulses, 0u);
}

}  // namespace
}  // namespace phase
