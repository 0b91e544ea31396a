#pragma once
// One frame of a system as the export formats see it: every particle as a point with its
// velocity, mass, pinned flag and (emitted particles) age; each surface (cloth) as a named
// group of triangles with per-point area-weighted normals and grid uv; particles in no
// triangle as free points; springs that do not join two particles of one surface as lines.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "phase/particles/physical_system.hpp"

namespace phase::cli {

using Index3 = std::array<std::uint32_t, 3>;

/// A surface of the frame: its name and its triangles (indices into FrameData::positions).
struct FrameSurface {
  std::string name;
  std::vector<Index3> triangles;
};

struct FrameData {
  std::vector<std::array<double, 3>> positions;  ///< in the order of states.csv
  std::vector<std::array<double, 3>> velocities;
  /// Whether the frame has masses and pinned flags (a ParticleSystem's, even with no particle
  /// alive), and ages. Arrays are written whenever they are had, empty or not, so that
  /// ParaView finds the same arrays in every frame of a smoke run that starts empty.
  bool hasMasses = false;
  bool hasAges = false;
  std::vector<double> masses;
  std::vector<std::uint8_t> pinned;
  /// Seconds since birth for emitted particles, t for the others (there since t = 0); had
  /// when some particle of the frame was emitted, or when none is alive.
  std::vector<double> ages;
  std::vector<FrameSurface> surfaces;
  /// Per point, when there are surfaces (else empty): the unit normal, the normalised sum of
  /// the cross products (twice the area times the normal) of the triangles around it; zero
  /// for a point in no triangle.
  std::vector<std::array<double, 3>> normals;
  /// Per point, when there are surfaces (else empty): its surface's uv, (0, 0) for others.
  std::vector<std::array<double, 2>> uvs;
  std::vector<std::uint32_t> freePoints;  ///< the points in no triangle
  std::vector<std::array<std::uint32_t, 2>> lines;

  std::size_t triangleCount() const;
};

/// The frame of `system` at (t, X). A ParticleSystem gives its particles, surfaces (its
/// triangles outside every Surface form one more, "mesh") and Springs; any other system gives a
/// free point per three coordinates, its velocity read from f(X, t).
FrameData frameData(const PhysicalSystem& system, double t, std::span<const double> X);

}  // namespace phase::cli
