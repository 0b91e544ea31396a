#include "phase/particles/ccd.hpp"

#include <algorithm>
#include <cmath>

namespace phase {

namespace {

double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

// A unit vector along n, or along any vector perpendicular to `fallback` when n vanishes.
Vec3 unitOr(const Vec3& n, const Vec3& fallback) {
  const double len = n.norm();
  if (len > 0 && std::isfinite(len)) return n / len;
  const Vec3 f = fallback.norm() > 0 ? fallback : Vec3::UnitX();
  const Vec3 other = std::abs(f.x()) < 0.9 * f.norm() ? Vec3::UnitX() : Vec3::UnitY();
  return f.cross(other).normalized();
}

double det(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.cross(b).dot(c);
}

}  // namespace

Proximity pointTriangleProximity(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5: the Voronoi region of p.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  double u = 1, v = 0, w = 0;  // barycentric coordinates of the nearest point
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  if (d1 <= 0 && d2 <= 0) {
    u = 1, v = 0, w = 0;
  } else if (d3 >= 0 && d4 <= d3) {
    u = 0, v = 1, w = 0;
  } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    v = d1 / (d1 - d3), u = 1 - v, w = 0;
  } else if (d6 >= 0 && d5 <= d6) {
    u = 0, v = 0, w = 1;
  } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    w = d2 / (d2 - d6), u = 1 - w, v = 0;
  } else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    w = (d4 - d3) / ((d4 - d3) + (d5 - d6)), u = 0, v = 1 - w;
  } else {
    const double denom = 1 / (va + vb + vc);
    v = vb * denom, w = vc * denom, u = 1 - v - w;
  }
  Proximity out;
  out.weights = {1, -u, -v, -w};
  const Vec3 r = p - (u * a + v * b + w * c);
  out.distance = r.norm();
  out.normal = out.distance > 0 ? Vec3(r / out.distance) : unitOr(ab.cross(ac), ab);
  return out;
}

Proximity edgeEdgeProximity(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Ericson 5.1.9: P(s) = p0 + s e1, Q(t) = q0 + t e2, s, t in [0, 1].
  const Vec3 e1 = p1 - p0, e2 = q1 - q0, r = p0 - q0;
  const double a = e1.squaredNorm(), e = e2.squaredNorm(), f = e2.dot(r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) {
    s = t = 0;
  } else if (a <= 0) {
    t = clamp01(f / e);
  } else {
    const double c = e1.dot(r);
    if (e <= 0) {
      s = clamp01(-c / a);
    } else {
      const double b = e1.dot(e2);
      const double denom = a * e - b * b;  // >= 0; about zero for parallel edges
      s = denom > 1e-14 * a * e ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0, s = clamp01(-c / a);
      } else if (t > 1) {
        t = 1, s = clamp01((b - c) / a);
      }
    }
  }
  Proximity out;
  out.weights = {1 - s, s, -(1 - t), -t};
  const Vec3 d = (p0 + s * e1) - (q0 + t * e2);
  out.distance = d.norm();
  out.normal = out.distance > 0 ? Vec3(d / out.distance) : unitOr(e1.cross(e2), e1);
  return out;
}

Proximity pairProximity(PairKind kind, const std::array<Vec3, 4>& x) {
  return kind == PairKind::pointTriangle ? pointTriangleProximity(x[0], x[1], x[2], x[3])
                                         : edgeEdgeProximity(x[0], x[1], x[2], x[3]);
}

std::array<double, 4> coplanarityCubic(PairKind kind, const std::array<Vec3, 4>& x,
                                       const std::array<Vec3, 4>& d) {
  // f(t) = det(e1 + t g1, e2 + t g2, e3 + t g3), multilinear in its three columns.
  Vec3 e1, e2, e3, g1, g2, g3;
  if (kind == PairKind::pointTriangle) {  // (p, a, b, c): ((b - a) x (c - a)) . (p - a)
    e1 = x[2] - x[1], e2 = x[3] - x[1], e3 = x[0] - x[1];
    g1 = d[2] - d[1], g2 = d[3] - d[1], g3 = d[0] - d[1];
  } else {  // (p0, p1, q0, q1): ((p1 - p0) x (q1 - q0)) . (p0 - q0)
    e1 = x[1] - x[0], e2 = x[3] - x[2], e3 = x[0] - x[2];
    g1 = d[1] - d[0], g2 = d[3] - d[2], g3 = d[0] - d[2];
  }
  return {det(e1, e2, e3), det(g1, e2, e3) + det(e1, g2, e3) + det(e1, e2, g3),
          det(e1, g2, g3) + det(g1, e2, g3) + det(g1, g2, e3), det(g1, g2, g3)};
}

int cubicRootsInUnitInterval(const std::array<double, 4>& c, std::array<double, 3>& roots) {
  const auto f = [&](double t) { return ((c[3] * t + c[2]) * t + c[1]) * t + c[0]; };
  // The ends of the monotone pieces: 0, the derivative's roots inside, 1.
  std::array<double, 4> cuts{0, 0, 0, 0};
  int ncuts = 0;
  cuts[static_cast<std::size_t>(ncuts++)] = 0;
  const double A = 3 * c[3], B = 2 * c[2], C = c[1];
  std::array<double, 2> crit{2, 2};
  if (A == 0) {
    if (B != 0) crit[0] = -C / B;
  } else {
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) {
      const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
      crit[0] = q / A;
      crit[1] = q != 0 ? C / q : -B / A;
    }
  }
  std::sort(crit.begin(), crit.end());
  for (double t : crit) {
    if (t > 0 && t < 1) cuts[static_cast<std::size_t>(ncuts++)] = t;
  }
  cuts[static_cast<std::size_t>(ncuts++)] = 1;
  int count = 0;
  const auto push = [&](double t) {
    if (count > 0 && t <= roots[static_cast<std::size_t>(count - 1)]) return;
    if (count < 3) roots[static_cast<std::size_t>(count++)] = t;
  };
  for (int k = 0; k + 1 < ncuts; ++k) {
    double lo = cuts[static_cast<std::size_t>(k)], hi = cuts[static_cast<std::size_t>(k + 1)];
    double flo = f(lo);
    const double fhi = f(hi);
    if (flo == 0) {
      push(lo);
      continue;
    }
    if (fhi == 0 || (flo < 0) == (fhi < 0)) continue;  // a zero end is the next piece's start
    for (int it = 0; it < 100 && hi - lo > 1e-14; ++it) {
      const double mid = 0.5 * (lo + hi);
      const double fm = f(mid);
      if (fm == 0) {
        lo = hi = mid;
        break;
      }
      if ((fm < 0) == (flo < 0)) {
        lo = mid, flo = fm;
      } else {
        hi = mid;
      }
    }
    push(0.5 * (lo + hi));
  }
  if (f(1) == 0) push(1);
  return count;
}

bool continuousCollision(PairKind kind, const std::array<Vec3, 4>& x, const std::array<Vec3, 4>& d,
                         double tolerance, Impact& impact) {
  const std::array<double, 4> cubic = coplanarityCubic(kind, x, d);
  std::array<double, 3> roots{};
  const int count = cubicRootsInUnitInterval(cubic, roots);
  for (int k = 0; k < count; ++k) {
    const double t = roots[static_cast<std::size_t>(k)];
    std::array<Vec3, 4> y;
    for (std::size_t j = 0; j < 4; ++j)
      y[j] = x[j] + t * d[j];
    const Proximity near = pairProximity(kind, y);
    if (!(near.distance <= tolerance)) continue;
    const Vec3 plane = kind == PairKind::pointTriangle ? Vec3((y[2] - y[1]).cross(y[3] - y[1]))
                                                       : Vec3((y[1] - y[0]).cross(y[3] - y[2]));
    Vec3 n = plane.norm() > 0 ? Vec3(plane.normalized()) : near.normal;
    Vec3 relative = Vec3::Zero();
    for (std::size_t j = 0; j < 4; ++j)
      relative += near.weights[j] * d[j];
    double side = cubic[0] > 0 ? 1.0 : (cubic[0] < 0 ? -1.0 : 0.0);
    if (side == 0) side = relative.dot(n) > 0 ? -1.0 : 1.0;
    impact.time = t;
    impact.proximity = near;
    impact.proximity.normal = side * n;
    return true;
  }
  return false;
}

}  // namespace phase
