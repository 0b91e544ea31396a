// Self-collision's parts against independent references: the exact orientation predicates
// against integer arithmetic in __int128 (no rounding at all), the triangle–triangle test on
// hand-built cases, continuous collision detection on motions with known contact times, and
// the response on a free cloth: momentum kept to rounding, no crossing left.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "phase/particles/ccd.hpp"
#include "phase/particles/exact_predicates.hpp"
#include "phase/particles/self_collision.hpp"
#include "support/grid_triangles.hpp"

namespace phase {
namespace {

__extension__ typedef __int128 I128;  // GCC's, exact to 2^127

int sign128(I128 x) {
  return x > 0 ? 1 : (x < 0 ? -1 : 0);
}

// det[a - d; b - d; c - d] of integer points, exactly.
int orient3dInteger(const std::array<std::int64_t, 3>& a, const std::array<std::int64_t, 3>& b,
                    const std::array<std::int64_t, 3>& c, const std::array<std::int64_t, 3>& d) {
  I128 u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = a[k] - d[k];
    v[k] = b[k] - d[k];
    w[k] = c[k] - d[k];
  }
  const I128 det = u[0] * (v[1] * w[2] - v[2] * w[1]) + u[1] * (v[2] * w[0] - v[0] * w[2]) +
                   u[2] * (v[0] * w[1] - v[1] * w[0]);
  return sign128(det);
}

Vec3 toVec(const std::array<std::int64_t, 3>& p, double scale) {
  return Vec3(static_cast<double>(p[0]) * scale, static_cast<double>(p[1]) * scale,
              static_cast<double>(p[2]) * scale);
}

TEST(Orient3d, MatchesIntegerArithmeticOnNearlyCoplanarPoints) {
  // Points up to 2^30 (a determinant up to some 2^96, far past a double's 53 bits), the fourth
  // on the plane of the other three or one unit off it; scaled by 2^-40 too (a power of two
  // keeps every sign).
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> coord(-(1 << 30), 1 << 30);
  std::uniform_int_distribution<std::int64_t> small(-3, 3);
  int naiveWrong = 0, zeros = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<std::int64_t, 3> a{}, b{}, c{}, d{};
    for (int k = 0; k < 3; ++k) {
      a[k] = coord(rng);
      b[k] = a[k] + coord(rng) / 1024;
      c[k] = a[k] + coord(rng) / 1024;
    }
    const std::int64_t p = small(rng), q = small(rng);
    for (int k = 0; k < 3; ++k)
      d[k] = a[k] + p * (b[k] - a[k]) + q * (c[k] - a[k]);
    d[static_cast<std::size_t>(trial % 3)] += small(rng) / 2;  // -1, 0 or 1 off the plane
    const int exact = orient3dInteger(a, b, c, d);
    zeros += exact == 0;
    for (double scale : {1.0, std::ldexp(1.0, -40)}) {
      const Vec3 A = toVec(a, scale), B = toVec(b, scale), C = toVec(c, scale), D = toVec(d, scale);
      ASSERT_EQ(orient3d(A, B, C, D), exact) << "trial " << trial;
      const double naive = (A - D).dot((B - D).cross(C - D));
      naiveWrong += (naive > 0 ? 1 : (naive < 0 ? -1 : 0)) != exact;
    }
  }
  EXPECT_GT(zeros, 1000);       // the exactly coplanar cases were there
  EXPECT_GT(naiveWrong, 1000);  // and plain doubles get many of them wrong
}

TEST(Orient2d, MatchesIntegerArithmeticOnNearlyCollinearPoints) {
  // Shewchuk's example: a = (0.5 + i 2^-53, 0.5 + j 2^-53) against the line through (12, 12)
  // and (24, 24). Scaled by 2^53 every coordinate is an integer below 2^58, so __int128 has
  // the determinant exactly.
  const double ulp = std::ldexp(1.0, -53);
  const I128 unit = static_cast<I128>(1) << 53;
  int naiveWrong = 0, zeros = 0;
  for (int i = 0; i < 128; ++i) {
    for (int j = 0; j < 128; ++j) {
      const std::array<double, 2> A{0.5 + i * ulp, 0.5 + j * ulp}, B{12, 12}, C{24, 24};
      const I128 ax = unit / 2 + i, ay = unit / 2 + j, bx = 12 * unit, cx = 24 * unit;
      const I128 det = (ax - cx) * (bx - cx) - (ay - cx) * (bx - cx);
      zeros += det == 0;
      ASSERT_EQ(orient2d(A, B, C), sign128(det)) << i << ", " << j;
      const double naive = (A[0] - C[0]) * (B[1] - C[1]) - (A[1] - C[1]) * (B[0] - C[0]);
      naiveWrong += (naive > 0 ? 1 : (naive < 0 ? -1 : 0)) != sign128(det);
    }
  }
  EXPECT_EQ(zeros, 128);        // the diagonal i = j lies on the line
  EXPECT_GT(naiveWrong, 1000);  // plain doubles get much of the grid wrong
}

using Tri = std::array<Vec3, 3>;

TEST(TrianglesIntersect, HandBuiltCases) {
  const Tri floor{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  // Crossing: a triangle standing through the floor's interior.
  EXPECT_TRUE(
      trianglesIntersect(floor, {Vec3(0.2, 0.2, -1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
  // Touching: a corner on the floor's face, an edge on its edge, corner to corner.
  EXPECT_TRUE(trianglesIntersect(floor, {Vec3(0.2, 0.2, 0), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
  EXPECT_TRUE(trianglesIntersect(floor, {Vec3(0.5, 0.5, 0), Vec3(0.5, 0.5, 1), Vec3(2, 2, 0.5)}));
  EXPECT_TRUE(trianglesIntersect(floor, {Vec3(1, 0, 0), Vec3(2, 0, 1), Vec3(2, 1, 1)}));
  // A hair above or below the face: the exact test sees the difference.
  const double tiny = 1e-300;
  EXPECT_FALSE(
      trianglesIntersect(floor, {Vec3(0.2, 0.2, tiny), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
  EXPECT_TRUE(
      trianglesIntersect(floor, {Vec3(0.2, 0.2, -tiny), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
  // Just past the floor's hypotenuse x + y = 1, in its plane's line of reach.
  const double past = 0.5 + std::ldexp(1.0, -50);
  EXPECT_FALSE(
      trianglesIntersect(floor, {Vec3(past, past, 0), Vec3(past, past, 1), Vec3(2, 2, -1)}));
  // Parallel planes apart; parallel and the other pierced only by the planes' extension.
  EXPECT_FALSE(trianglesIntersect(floor, {Vec3(0, 0, 1e-9), Vec3(1, 0, 1e-9), Vec3(0, 1, 1e-9)}));
  EXPECT_FALSE(trianglesIntersect(floor, {Vec3(2, 2, -1), Vec3(3, 2, 1), Vec3(2, 3, 1)}));
  // Coplanar: overlapping, one inside the other, disjoint, sharing only an edge's point.
  EXPECT_TRUE(
      trianglesIntersect(floor, {Vec3(0.5, 0.5, 0), Vec3(-0.5, 0.2, 0), Vec3(0.2, -0.5, 0)}));
  EXPECT_TRUE(trianglesIntersect(floor, {Vec3(0.1, 0.1, 0), Vec3(0.2, 0.1, 0), Vec3(0.1, 0.2, 0)}));
  EXPECT_TRUE(trianglesIntersect({Vec3(0.1, 0.1, 0), Vec3(0.2, 0.1, 0), Vec3(0.1, 0.2, 0)}, floor));
  EXPECT_FALSE(trianglesIntersect(floor, {Vec3(1, 1, 0), Vec3(2, 1, 0), Vec3(1, 2, 0)}));
  EXPECT_TRUE(trianglesIntersect(floor, {Vec3(0.5, 0.5, 0), Vec3(2, 1, 0), Vec3(1, 2, 0)}));
  // Coplanar in the tilted plane x + y + z = 1 (dyadic points: exactly in it): overlapping,
  // apart.
  const auto at = [](double u, double v) { return Vec3(u, v, 1 - u - v); };
  EXPECT_TRUE(trianglesIntersect(Tri{at(0, 0), at(1, 0), at(0, 1)},
                                 Tri{at(0.25, 0.25), at(2, 0.375), at(0.375, 2)}));
  EXPECT_FALSE(trianglesIntersect(Tri{at(0, 0), at(1, 0), at(0, 1)},
                                  Tri{at(0.625, 0.625), at(2, 0.75), at(0.75, 2)}));
}

TEST(IntersectingTrianglePairs, CountsOnlyPairsThatShareNoParticle) {
  // Two triangles that cross; with a common corner (the same particle) they are neighbours of
  // one mesh and not counted, with the corner doubled (two particles there) they are.
  const std::vector<Vec3> points{Vec3(0, 0, 0),      Vec3(1, 0, 0),     Vec3(0, 1, 0),
                                 Vec3(0.3, 0.3, -1), Vec3(0.3, 0.3, 1), Vec3(0, 0, 0)};
  std::vector<double> X;
  for (const Vec3& p : points)
    X.insert(X.end(), {p.x(), p.y(), p.z(), 0, 0, 0});
  const std::vector<std::array<std::uint32_t, 3>> shared{{0, 1, 2}, {0, 3, 4}};
  const std::vector<std::array<std::uint32_t, 3>> doubled{{0, 1, 2}, {5, 3, 4}};
  EXPECT_TRUE(intersectingTrianglePairs(X, shared).empty());
  const auto pairs = intersectingTrianglePairs(X, doubled);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0][0], 0u);
  EXPECT_EQ(pairs[0][1], 1u);
}

TEST(Ccd, CubicRootsOfAKnownCubic) {
  // (t - 0.25)(t - 0.5)(t - 0.75) = t^3 - 1.5 t^2 + 0.6875 t - 0.09375, and shifted out of [0, 1].
  std::array<double, 3> roots{};
  ASSERT_EQ(cubicRootsInUnitInterval({-0.09375, 0.6875, -1.5, 1}, roots), 3);
  EXPECT_NEAR(roots[0], 0.25, 1e-13);
  EXPECT_NEAR(roots[1], 0.5, 1e-13);
  EXPECT_NEAR(roots[2], 0.75, 1e-13);
  // (t - 0.25)^2 (t - 2): a double root inside (a touch without a sign change: reported), one
  // outside.
  ASSERT_EQ(cubicRootsInUnitInterval({-0.125, 1.0625, -2.5, 1}, roots), 1);
  EXPECT_EQ(roots[0], 0.25);
  // (t - 0.25)^2 (t - 2) - 0.01: below zero all through [0, 1].
  EXPECT_EQ(cubicRootsInUnitInterval({-0.135, 1.0625, -2.5, 1}, roots), 0);
  // Linear and quadratic: 2 t - 1; (t - 0.1)(t - 0.9).
  ASSERT_EQ(cubicRootsInUnitInterval({-1, 2, 0, 0}, roots), 1);
  EXPECT_NEAR(roots[0], 0.5, 1e-14);
  ASSERT_EQ(cubicRootsInUnitInterval({0.09, -1, 1, 0}, roots), 2);
  EXPECT_NEAR(roots[0], 0.1, 1e-13);
  EXPECT_NEAR(roots[1], 0.9, 1e-13);
}

TEST(Ccd, PointThroughAMovingTriangleAtItsKnownTime) {
  // The point falls from z = 1 at 4 (units per motion) while the triangle rises from z = 0 at
  // 1 and tilts: its plane at (0.2, 0.2) is z = t + 0.5 t (x - 0.2) ... = t there. They meet
  // when 1 - 4 t = t: t = 0.2.
  const std::array<Vec3, 4> x{Vec3(0.2, 0.2, 1), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const std::array<Vec3, 4> d{Vec3(0, 0, -4), Vec3(0, 0, 1 - 0.1), Vec3(0, 0, 1 + 0.4),
                              Vec3(0, 0, 1 - 0.1)};
  Impact impact;
  ASSERT_TRUE(continuousCollision(PairKind::pointTriangle, x, d, 1e-9, impact));
  EXPECT_NEAR(impact.time, 0.2, 1e-12);
  EXPECT_NEAR(impact.proximity.distance, 0, 1e-12);
  // The normal points to the point's side at the start (up), so the relative motion is
  // against it.
  Vec3 relative = Vec3::Zero();
  for (std::size_t k = 0; k < 4; ++k)
    relative += impact.proximity.weights[k] * d[k];
  EXPECT_GT(impact.proximity.normal.z(), 0.9);
  EXPECT_LT(relative.dot(impact.proximity.normal), 0);
  // Beside the triangle the plane is crossed too, but nothing is hit.
  std::array<Vec3, 4> beside = x;
  beside[0] = Vec3(0.8, 0.8, 1);
  EXPECT_FALSE(continuousCollision(PairKind::pointTriangle, beside, d, 1e-9, impact));
}

TEST(Ccd, CrossingEdgesAtTheirKnownTime) {
  // An edge along x at z = 0 moving up at 1, one along y at z = 1 moving down at 2: they
  // meet at t = 1/3, at (0.3, 0.6, 1/3).
  const std::array<Vec3, 4> x{Vec3(0, 0.6, 0), Vec3(1, 0.6, 0), Vec3(0.3, 0, 1), Vec3(0.3, 1, 1)};
  const std::array<Vec3, 4> d{Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 0, -2), Vec3(0, 0, -2)};
  Impact impact;
  ASSERT_TRUE(continuousCollision(PairKind::edgeEdge, x, d, 1e-9, impact));
  EXPECT_NEAR(impact.time, 1.0 / 3, 1e-12);
  EXPECT_NEAR(impact.proximity.weights[1], 0.3, 1e-9);   // s along the first edge
  EXPECT_NEAR(-impact.proximity.weights[3], 0.6, 1e-9);  // t along the second
  EXPECT_LT(impact.proximity.normal.z(), -0.9);          // the first edge started below
  // Edges that pass each other in parallel planes never touch.
  std::array<Vec3, 4> apart = x;
  apart[2] = Vec3(1.5, 0, 1), apart[3] = Vec3(1.5, 1, 1);
  EXPECT_FALSE(continuousCollision(PairKind::edgeEdge, apart, d, 1e-9, impact));
}

TEST(Ccd, ProximityOfPointTriangleAndEdgeEdge) {
  const Proximity a =
      pointTriangleProximity(Vec3(0.25, 0.25, 0.5), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
  EXPECT_NEAR(a.distance, 0.5, 1e-15);
  EXPECT_NEAR(a.weights[1], -0.5, 1e-15);
  const Proximity b =
      pointTriangleProximity(Vec3(2, -1, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
  EXPECT_NEAR(b.distance, std::sqrt(2.0), 1e-15);  // nearest the corner (1, 0, 0)
  EXPECT_NEAR(b.weights[2], -1, 1e-15);
  const Proximity c =
      edgeEdgeProximity(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0.5, -1, 1), Vec3(0.5, 1, 1));
  EXPECT_NEAR(c.distance, 1, 1e-15);
  EXPECT_NEAR(c.weights[1], 0.25, 1e-15);
  EXPECT_NEAR(c.weights[3], -0.5, 1e-15);
}

// Two square sheets of n x n particles (one cloth's mesh, with random masses), 4 cm apart,
// moving into each other so that a step of h carries them 4 cm closer, give or take 2 cm a
// particle: at its end they pass through each other here and there.
struct TwoSheets {
  std::vector<double> start, end;
  std::vector<double> mass, inverseMass;
  std::vector<std::uint8_t> pinned;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  double h = 0.05;
};

TwoSheets twoSheets(int n) {
  TwoSheets s;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2), massOf(0.5e-3, 2e-3);
  const double spacing = 0.05;
  for (int sheet = 0; sheet < 2; ++sheet) {
    const auto first = static_cast<std::uint32_t>(s.mass.size());
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const Vec3 x(c * spacing + 0.013 * sheet, 0.04 * sheet, r * spacing + 0.007 * sheet);
        const Vec3 v(jitter(rng), (sheet == 0 ? 0.4 : -0.4) + jitter(rng), jitter(rng));
        s.start.insert(s.start.end(), {x.x(), x.y(), x.z(), v.x(), v.y(), v.z()});
        const Vec3 x1 = x + s.h * v;
        s.end.insert(s.end.end(), {x1.x(), x1.y(), x1.z(), v.x(), v.y(), v.z()});
        s.mass.push_back(massOf(rng));
        s.inverseMass.push_back(1 / s.mass.back());
        s.pinned.push_back(0);
      }
    }
    test::appendGridTriangles(s.triangles, first, static_cast<std::uint32_t>(n));
  }
  return s;
}

Vec3 momentum(const std::vector<double>& X, const std::vector<double>& mass) {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < mass.size(); ++i)
    p += mass[i] * Vec3(X[6 * i + 3], X[6 * i + 4], X[6 * i + 5]);
  return p;
}

Vec3 massMoment(const std::vector<double>& X, const std::vector<double>& mass) {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < mass.size(); ++i)
    p += mass[i] * Vec3(X[6 * i], X[6 * i + 1], X[6 * i + 2]);
  return p;
}

void expectResolved(int maxPasses, bool expectZones) {
  TwoSheets s = twoSheets(10);
  ASSERT_TRUE(intersectingTrianglePairs(s.start, s.triangles).empty());
  ASSERT_GT(intersectingTrianglePairs(s.end, s.triangles).size(), 20u);  // passed through
  SelfCollision collision;
  collision.setMaxPasses(maxPasses);
  collision.addSurface(s.triangles, 0.01, s.start);
  std::vector<double> X = s.end;
  const SelfCollisionStats stats = collision.apply(X, s.mass, s.inverseMass, s.pinned, s.h);
  EXPECT_GT(stats.collisionImpulses, 0u);
  EXPECT_EQ(stats.impactZoneSteps > 0, expectZones);
  EXPECT_TRUE(intersectingTrianglePairs(X, s.triangles).empty());
  // Linear momentum and the centre of mass, to rounding (some 100 impulses of ~1e-3 N s).
  const Vec3 p0 = momentum(s.end, s.mass), p1 = momentum(X, s.mass);
  EXPECT_LT((p1 - p0).norm(), 1e-15) << (p1 - p0).transpose();
  EXPECT_LT((massMoment(X, s.mass) - massMoment(s.end, s.mass)).norm(), 1e-15);
  // A second step from there, at rest relative to each other, finds nothing to cross.
  std::vector<double> again = X;
  for (std::size_t i = 0; i < s.mass.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      again[6 * i + static_cast<std::size_t>(k)] +=
          s.h * X[6 * i + 3 + static_cast<std::size_t>(k)];
  }
  collision.apply(again, s.mass, s.inverseMass, s.pinned, s.h);
  EXPECT_TRUE(intersectingTrianglePairs(again, s.triangles).empty());
}

TEST(SelfCollision, TwoLayersOfAFreeClothCollideWithoutCrossingAndKeepMomentum) {
  expectResolved(100, false);
}

TEST(SelfCollision, ImpactZonesTakeOverWhenPassesRunOut) {
  expectResolved(1, true);
}

TEST(SelfCollision, BadSetUpIsRefused) {
  SelfCollision collision;
  const std::vector<double> state(18, 0.0);
  const std::vector<std::array<std::uint32_t, 3>> triangle{{0, 1, 2}}, past{{0, 1, 3}};
  EXPECT_THROW(collision.addSurface(triangle, 0, state), std::invalid_argument);
  EXPECT_THROW(collision.addSurface(triangle, std::nan(""), state), std::invalid_argument);
  EXPECT_THROW(collision.addSurface(past, 0.01, state), std::invalid_argument);
  EXPECT_THROW(collision.setMaxPasses(0), std::invalid_argument);
}

}  // namespace
}  // namespace phase
