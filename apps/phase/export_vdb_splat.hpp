#pragma once
// Particles to a density volume: each particle's mass spread over the voxels near it. No
// OpenVDB here, so the kernel is the same (and testable) whether or not phase has OpenVDB.
//
// The kernel is the tensor product of three cubic B-splines scaled so that a particle reaches
// `kernelRadius` voxels along each axis. The cubic B-spline is C2 (no creases in the rendered
// smoke, unlike a tent) and has compact support (each particle touches at most (2R)^3 voxels).
// The weights of each axis are divided by their sum, so the grid holds exactly the particles'
// mass. At an even radius (2, 4, 6, 8: a whole number of voxels per knot) the samples at the
// voxel centres already sum to a constant and reproduce linear functions, so the centre of
// mass is exact too; at other radii it is off by a small fraction of a voxel. The default, 4
// voxels of 2 cm, was chosen by looking: at 2 the particles of scenes/smoke.toml (some 7 cm
// apart) show as separate specks, at 4 the plume is continuous.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "phase/scene/scene.hpp"

namespace phase::cli {

/// The cubic B-spline of unit knot spacing: 2/3 - q^2 + |q|^3/2 for |q| < 1, (2 - |q|)^3/6 for
/// 1 <= |q| < 2, 0 beyond. Its integer samples sum to one.
inline double cubicBSpline(double q) {
  q = std::abs(q);
  if (q < 1) return 2.0 / 3.0 - q * q + 0.5 * q * q * q;
  if (q < 2) return (2 - q) * (2 - q) * (2 - q) / 6;
  return 0;
}

/// The weights, summing to one, that a particle at index coordinate `u` gives the voxel
/// centres first, first + 1, ..., first + count - 1 along one axis.
struct AxisWeights {
  static constexpr int kMost = 17;  // integers strictly within radius 8 of any u
  long first = 0;
  int count = 0;
  std::array<double, kMost> weight{};
};

/// The voxels strictly within `radius` voxels of `u` (their kernel weight is positive).
inline AxisWeights axisWeights(double u, double radius) {
  AxisWeights a;
  const double scale = radius / 2;  // the B-spline reaches 2 knots: 2 * scale = radius voxels
  a.first = static_cast<long>(std::floor(u - radius)) + 1;
  const long last = static_cast<long>(std::ceil(u + radius)) - 1;
  double sum = 0;
  for (long i = a.first; i <= last && a.count < AxisWeights::kMost; ++i) {
    const double w = cubicBSpline((static_cast<double>(i) - u) / scale);
    a.weight[static_cast<std::size_t>(a.count++)] = w;
    sum += w;
  }
  for (int k = 0; k < a.count; ++k)
    a.weight[static_cast<std::size_t>(k)] /= sum;
  return a;
}

/// Calls add(i, j, k, density) for every voxel the particle at `position` (m) with `mass` (kg)
/// reaches, density in kg/m^3: the voxel (i, j, k) is centred at (i, j, k) * voxelSize, and the
/// densities times the voxel volume sum to `mass`. Throws std::out_of_range for a particle
/// too far out to index (beyond 2^30 voxels).
template <class Add>
void splatParticle(const std::array<double, 3>& position, double mass, const VolumeSettings& volume,
                   Add&& add) {
  std::array<AxisWeights, 3> axes;
  for (int d = 0; d < 3; ++d) {
    const double u = position[static_cast<std::size_t>(d)] / volume.voxelSize;
    if (!(std::abs(u) < 1 << 30)) {
      throw std::out_of_range(fmt::format(
          "a particle at ({}, {}, {}) m is more than 2^30 voxels of {} m from the origin, "
          "beyond what a grid can index: use a larger voxel size",
          position[0], position[1], position[2], volume.voxelSize));
    }
    axes[static_cast<std::size_t>(d)] = axisWeights(u, volume.kernelRadius);
  }
  const double voxelVolume = volume.voxelSize * volume.voxelSize * volume.voxelSize;
  const double density = mass / voxelVolume;
  const auto& [x, y, z] = axes;
  for (int a = 0; a < x.count; ++a) {
    const double wx = density * x.weight[static_cast<std::size_t>(a)];
    for (int b = 0; b < y.count; ++b) {
      const double wxy = wx * y.weight[static_cast<std::size_t>(b)];
      for (int c = 0; c < z.count; ++c)
        add(x.first + a, y.first + b, z.first + c, wxy * z.weight[static_cast<std::size_t>(c)]);
    }
  }
}

}  // namespace phase::cli
