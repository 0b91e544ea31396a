#pragma once
/// \file
/// Proximity and continuous collision detection of the two kinds of primitive pairs of
/// triangle meshes (Bridson, Fedkiw & Anderson, "Robust treatment of collisions, contact and
/// friction for cloth animation", SIGGRAPH 2002, section 6): a point and a triangle, two edges.
///
/// A pair is four points x0..x3 ((p, a, b, c) for point–triangle, (p0, p1, q0, q1) for
/// edge–edge) with weights w such that r = sum w_k x_k is the vector from the nearest point of
/// the second primitive to that of the first ((1, -u, -v, -w) with the triangle's barycentric
/// coordinates, (1 - s, s, -(1 - t), -t) with the edges' parameters). The weights sum to zero,
/// so an impulse j n on the first point set and -j n on the second, shared by the weights,
/// keeps the linear momentum.

#include <array>

#include "phase/particles/particle_state.hpp"

namespace phase {

enum class PairKind { pointTriangle, edgeEdge };

/// The nearest points of a pair.
struct Proximity {
  double distance = 0;              ///< m, |r|
  Vec3 normal = Vec3::UnitZ();      ///< r / |r| (for r = 0, the triangle's or the edges' normal)
  std::array<double, 4> weights{};  ///< w_k: r = sum w_k x_k
};

/// The nearest points of point p and the closed triangle abc.
Proximity pointTriangleProximity(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
/// The nearest points of the closed segments p0p1 and q0q1.
Proximity edgeEdgeProximity(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);
/// Either, by kind, of the four points x.
Proximity pairProximity(PairKind kind, const std::array<Vec3, 4>& x);

/// The coefficients c0..c3 of the coplanarity cubic of a pair moving as x_k + t d_k:
/// f(t) = ((x1 - x0) x (x2 - x0)) . (x3 - x0) ... for the four points reordered so that f is
/// ((b - a) x (c - a)) . (p - a) for point–triangle and ((p1 - p0) x (q1 - q0)) . (p0 - q0)
/// for edge–edge: positive when the first primitive is on the side of the normal.
std::array<double, 4> coplanarityCubic(PairKind kind, const std::array<Vec3, 4>& x,
                                       const std::array<Vec3, 4>& d);

/// The roots in [0, 1] of c0 + c1 t + c2 t^2 + c3 t^3, in increasing order (at most 3; the
/// count is returned): the interval is cut where the derivative vanishes and each monotone
/// piece whose ends differ in sign (or one is zero) is bisected to within 1e-14.
int cubicRootsInUnitInterval(const std::array<double, 4>& c, std::array<double, 3>& roots);

/// A contact found along a motion.
struct Impact {
  double time = 0;      ///< in [0, 1], the fraction of the motion
  Proximity proximity;  ///< the nearest points then; normal oriented to the first primitive's
                        ///< side at the motion's start (see continuousCollision)
};

/// Continuous collision detection of a pair moving as x_k + t d_k, t in [0, 1]: the first root
/// of the coplanarity cubic at which the pair is within `tolerance` (m), if any. The normal is
/// that of the triangle (of the two edges) then, with the sign of the cubic at t = 0, so that a
/// relative velocity sum w_k d_k along it is negative when the pair closes in; for a pair that
/// starts coplanar, the sign against the relative velocity.
bool continuousCollision(PairKind kind, const std::array<Vec3, 4>& x, const std::array<Vec3, 4>& d,
                         double tolerance, Impact& impact);

}  // namespace phase
