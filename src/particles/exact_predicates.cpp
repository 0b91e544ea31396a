#include "phase/particles/exact_predicates.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace phase {

namespace {

// ---- Floating-point expansions (Shewchuk 1997, section 2) ----
// A value held as a sum of doubles ordered by increasing magnitude that do not overlap, so the
// last non-zero component carries the value's sign.

struct Expansion {
  static constexpr int kCapacity = 256;
  std::array<double, kCapacity> c;
  int n = 0;
};

// a + b = s + e exactly.
inline void twoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

// a * b = p + e exactly (fma computes the rounding error of the product exactly).
inline void twoProduct(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

// e += b (Grow-Expansion with zero elimination), in place: component k is written after
// component k of the input is read, k never ahead.
void grow(Expansion& e, double b) {
  double q = b;
  int k = 0;
  for (int i = 0; i < e.n; ++i) {
    double h;
    twoSum(q, e.c[static_cast<std::size_t>(i)], q, h);
    if (h != 0) e.c[static_cast<std::size_t>(k++)] = h;
  }
  if (q != 0 || k == 0) e.c[static_cast<std::size_t>(k++)] = q;
  assert(k <= Expansion::kCapacity);
  e.n = k;
}

Expansion difference(double a, double b) {
  Expansion e;
  e.n = 1;
  e.c[0] = a;
  grow(e, -b);
  return e;
}

Expansion product(const Expansion& x, const Expansion& y) {
  Expansion r;
  for (int j = 0; j < y.n; ++j) {
    for (int i = 0; i < x.n; ++i) {
      double p, err;
      twoProduct(x.c[static_cast<std::size_t>(i)], y.c[static_cast<std::size_t>(j)], p, err);
      grow(r, err);
      grow(r, p);
    }
  }
  return r;
}

void add(Expansion& r, const Expansion& x, double sign) {
  for (int i = 0; i < x.n; ++i)
    grow(r, sign * x.c[static_cast<std::size_t>(i)]);
}

int sign(const Expansion& e) {
  if (e.n == 0) return 0;
  const double top = e.c[static_cast<std::size_t>(e.n - 1)];
  return top > 0 ? 1 : (top < 0 ? -1 : 0);
}

// Shewchuk's bounds (7 + 56 eps) eps and (3 + 16 eps) eps with eps = 2^-53, rounded up
// generously: a determinant larger than this times its permanent has the sign it shows.
constexpr double kOrient3dBound = 1e-15;
constexpr double kOrient2dBound = 1e-15;

int orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Expansion ax = difference(a.x(), d.x()), ay = difference(a.y(), d.y()),
                  az = difference(a.z(), d.z());
  const Expansion bx = difference(b.x(), d.x()), by = difference(b.y(), d.y()),
                  bz = difference(b.z(), d.z());
  const Expansion cx = difference(c.x(), d.x()), cy = difference(c.y(), d.y()),
                  cz = difference(c.z(), d.z());
  // a . (b x c) with every product exact.
  Expansion det;
  const auto term = [&](const Expansion& s, const Expansion& u, const Expansion& v,
                        const Expansion& w, const Expansion& x) {
    Expansion cross = product(u, v);
    add(cross, product(w, x), -1);
    add(det, product(s, cross), 1);
  };
  term(ax, by, cz, bz, cy);
  term(ay, bz, cx, bx, cz);
  term(az, bx, cy, by, cx);
  return sign(det);
}

}  // namespace

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y(), adz = a.z() - d.z();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y(), bdz = b.z() - d.z();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y(), cdz = c.z() - d.z();
  const double m1 = bdy * cdz, m2 = bdz * cdy, m3 = bdz * cdx, m4 = bdx * cdz, m5 = bdx * cdy,
               m6 = bdy * cdx;
  const double det = adx * (m1 - m2) + ady * (m3 - m4) + adz * (m5 - m6);
  const double permanent = std::abs(adx) * (std::abs(m1) + std::abs(m2)) +
                           std::abs(ady) * (std::abs(m3) + std::abs(m4)) +
                           std::abs(adz) * (std::abs(m5) + std::abs(m6));
  if (std::abs(det) > kOrient3dBound * permanent) return det > 0 ? 1 : -1;
  return orient3dExact(a, b, c, d);
}

int orient2d(const std::array<double, 2>& a, const std::array<double, 2>& b,
             const std::array<double, 2>& c) {
  const double l = (a[0] - c[0]) * (b[1] - c[1]);
  const double r = (a[1] - c[1]) * (b[0] - c[0]);
  const double det = l - r;
  if (std::abs(det) > kOrient2dBound * (std::abs(l) + std::abs(r))) return det > 0 ? 1 : -1;
  Expansion e = product(difference(a[0], c[0]), difference(b[1], c[1]));
  add(e, product(difference(a[1], c[1]), difference(b[0], c[0])), -1);
  return sign(e);
}

namespace {

using Point2 = std::array<double, 2>;

// Collinear p, q, r: whether r lies on the closed segment pq (exact: comparisons only).
bool onSegment(const Point2& p, const Point2& q, const Point2& r) {
  return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) &&
         std::min(p[1], q[1]) <= r[1] && r[1] <= std::max(p[1], q[1]);
}

bool segmentsIntersect2d(const Point2& p, const Point2& q, const Point2& a, const Point2& b) {
  const int d1 = orient2d(p, q, a), d2 = orient2d(p, q, b);
  const int d3 = orient2d(a, b, p), d4 = orient2d(a, b, q);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && onSegment(p, q, a)) || (d2 == 0 && onSegment(p, q, b)) ||
         (d3 == 0 && onSegment(a, b, p)) || (d4 == 0 && onSegment(a, b, q));
}

bool insideTriangle2d(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  const int s1 = orient2d(a, b, p), s2 = orient2d(b, c, p), s3 = orient2d(c, a, p);
  return !((s1 < 0 || s2 < 0 || s3 < 0) && (s1 > 0 || s2 > 0 || s3 > 0));
}

// pq in the plane of abc: the 2-D test in the projection that drops the axis along which the
// triangle's normal is largest (a projection that keeps the plane's points apart, so it keeps
// every orientation sign up to one common flip).
bool coplanarSegmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                             const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).cwiseAbs();
  int drop = 2;
  if (n.x() >= n.y() && n.x() >= n.z()) {
    drop = 0;
  } else if (n.y() >= n.z()) {
    drop = 1;
  }
  const int u = drop == 0 ? 1 : 0, v = drop == 2 ? 1 : 2;
  const auto flat = [&](const Vec3& x) { return Point2{x[u], x[v]}; };
  const Point2 P = flat(p), Q = flat(q), A = flat(a), B = flat(b), C = flat(c);
  if (insideTriangle2d(P, A, B, C) || insideTriangle2d(Q, A, B, C)) return true;
  return segmentsIntersect2d(P, Q, A, B) || segmentsIntersect2d(P, Q, B, C) ||
         segmentsIntersect2d(P, Q, C, A);
}

}  // namespace

bool segmentTriangleIntersect(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                              const Vec3& c) {
  const int o1 = orient3d(a, b, c, p), o2 = orient3d(a, b, c, q);
  if (o1 * o2 > 0) return false;  // both ends strictly on one side
  if (o1 == 0 && o2 == 0) return coplanarSegmentTriangle(p, q, a, b, c);
  // The segment meets the plane at one point; the line pq passes through the closed triangle
  // when it passes no two of its edges on opposite sides.
  const int s1 = orient3d(p, q, a, b), s2 = orient3d(p, q, b, c), s3 = orient3d(p, q, c, a);
  return !((s1 < 0 || s2 < 0 || s3 < 0) && (s1 > 0 || s2 > 0 || s3 > 0));
}

bool trianglesIntersect(const std::array<Vec3, 3>& t, const std::array<Vec3, 3>& u) {
  for (int k = 0; k < 3; ++k) {
    if (segmentTriangleIntersect(t[k], t[(k + 1) % 3], u[0], u[1], u[2])) return true;
    if (segmentTriangleIntersect(u[k], u[(k + 1) % 3], t[0], t[1], t[2])) return true;
  }
  return false;
}

std::vector<std::array<std::size_t, 2>> intersectingTrianglePairs(
    std::span<const double> X, std::span<const std::array<std::uint32_t, 3>> triangles) {
  const auto point = [&](std::uint32_t i) {
    return Vec3(X[kParticleStride * i], X[kParticleStride * i + 1], X[kParticleStride * i + 2]);
  };
  const std::size_t n = triangles.size();
  std::vector<std::array<Vec3, 3>> corners(n);
  std::vector<Vec3> lo(n), hi(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (int j = 0; j < 3; ++j)
      corners[k][static_cast<std::size_t>(j)] = point(triangles[k][static_cast<std::size_t>(j)]);
    lo[k] = corners[k][0].cwiseMin(corners[k][1]).cwiseMin(corners[k][2]);
    hi[k] = corners[k][0].cwiseMax(corners[k][1]).cwiseMax(corners[k][2]);
  }
  // Sweep along x: after sorting by the boxes' low x, a box meets only those that start
  // before it ends.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return lo[a].x() < lo[b].x(); });
  std::vector<std::array<std::size_t, 2>> pairs;
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t i = order[s];
    for (std::size_t r = s + 1; r < n && lo[order[r]].x() <= hi[i].x(); ++r) {
      const std::size_t j = order[r];
      if ((lo[j].array() > hi[i].array()).any() || (lo[i].array() > hi[j].array()).any()) continue;
      bool shared = false;
      for (auto a : triangles[i]) {
        for (auto b : triangles[j])
          shared = shared || a == b;
      }
      if (shared || !trianglesIntersect(corners[i], corners[j])) continue;
      pairs.push_back({std::min(i, j), std::max(i, j)});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace phase
