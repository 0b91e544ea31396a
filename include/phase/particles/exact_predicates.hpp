#pragma once
/// \file
/// Exact geometric predicates on double coordinates: orientation signs that rounding cannot
/// flip, and the triangle–triangle intersection test built on them.
///
/// orient3d and orient2d evaluate their determinant in floating point first and accept its sign
/// when it exceeds an error bound (a filter, Shewchuk's "Adaptive precision floating-point
/// arithmetic and fast robust geometric predicates", 1997, gives the bound); otherwise they
/// evaluate it exactly as a floating-point expansion (a sum of non-overlapping doubles, built
/// with error-free sums and fma products) and return the sign of that exact value.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "phase/particles/particle_state.hpp"

namespace phase {

/// The sign (+1, 0, -1) of det[a - d; b - d; c - d]: positive when d lies below the plane
/// through a, b, c, seen counter-clockwise from above (Shewchuk's convention), exactly.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The sign of (a - c) x (b - c) for 2-D points (counter-clockwise: positive), exactly.
int orient2d(const std::array<double, 2>& a, const std::array<double, 2>& b,
             const std::array<double, 2>& c);

/// Whether the closed segment pq and the closed triangle abc share a point, exactly.
bool segmentTriangleIntersect(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                              const Vec3& c);

/// Whether two closed triangles share a point, exactly (touching counts). Two triangles meet
/// if and only if an edge of one meets the other: the intersection of two triangles in
/// different planes is a segment of their planes' line whose ends lie on edges; coplanar ones
/// meet along an edge or one contains the other's corners.
bool trianglesIntersect(const std::array<Vec3, 3>& t, const std::array<Vec3, 3>& u);

/// The pairs of `triangles` (particle indices into the state `X`, 6 doubles a particle) that
/// share no particle and intersect (trianglesIntersect), each pair once as (i, j), i < j.
/// Pairs whose bounding boxes are apart are skipped before the exact test.
std::vector<std::array<std::size_t, 2>> intersectingTrianglePairs(
    std::span<const double> X, std::span<const std::array<std::uint32_t, 3>> triangles);

}  // namespace phase
