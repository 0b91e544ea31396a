#pragma once
// `phase run --format vdb`: one OpenVDB file per output frame, for the volume import of
// Blender, Houdini and ParaView. Each holds a fog volume `density` (kg/m^3) splatted from the
// particles (export_vdb_splat.hpp), in world metres. OpenVDB is optional at build time
// (PHASE_WITH_OPENVDB); without it every function here refuses with a message saying so.
#include <array>
#include <cstddef>
#include <filesystem>
#include <span>

#include "phase/particles/physical_system.hpp"
#include "phase/scene/scene.hpp"

namespace phase::cli {

/// True when this phase was built with OpenVDB.
bool vdbAvailable();

/// Throws UsageError when `--format vdb` cannot be written for `system`: phase was built
/// without OpenVDB, or the system has no particles with masses (the built-in `circle`).
void requireVdb(const PhysicalSystem& system);

/// One frame's particles: positions in m, masses in kg and optionally ages in s (as many),
/// at `time` s.
struct VdbFrame {
  double time = 0;
  std::size_t index = 0;  ///< the frame's number, from 0
  std::span<const std::array<double, 3>> positions;
  std::span<const double> masses;
  std::span<const double> ages;  ///< empty: no `age` grid
};

/// Writes `path`: a FloatGrid `density`, class fog volume, a linear transform of
/// volume.voxelSize, whose values times the voxel volume sum to the particles' mass; with
/// ages, a FloatGrid `age` on the same voxels, the mass-weighted mean age there (s); file
/// metadata `time` (s), `frame`, `particles`, `mass` (kg), `voxel_size` (m) and `kernel`.
/// Throws RunFailure when the file cannot be written or a particle is too far out to index.
void writeVdb(const std::filesystem::path& path, const VdbFrame& frame,
              const VolumeSettings& volume);

}  // namespace phase::cli
