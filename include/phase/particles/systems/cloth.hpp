#pragma once
/// \file
/// A rectangular cloth: a grid of particles joined by three families of damped springs
/// (Provot's mass-spring cloth): structural (to the 4 neighbours, resisting stretch), shear
/// (to the 4 diagonal neighbours) and flex (to the neighbours two apart, resisting bending).

#include <memory>
#include <string>
#include <vector>

#include "phase/particles/particle_system.hpp"

namespace phase {

struct SpringFamily {
  double stiffness = 0;  ///< N/m (> 0)
  double damping = 0;    ///< N s/m (>= 0)
};

struct ClothOptions {
  int columns = 20;     ///< particles along the width (>= 2)
  int rows = 20;        ///< particles along the height (>= 2)
  double width = 1;     ///< m
  double height = 1;    ///< m
  double mass = 0.005;  ///< kg per particle
  SpringFamily structural{400, 0.2};
  SpringFamily shear{100, 0.1};
  SpringFamily flex{20, 0.02};
  /// The structural and shear springs are never longer than (1 + maxStretch) times their rest
  /// length after a step (ParticleSystem::strainLimiter); > 0. Flex springs follow: each is at
  /// most two structural springs long.
  double maxStretch = 0.1;
  Vec3 origin = Vec3::Zero();  ///< m, position of the first particle (row 0, column 0)
  /// "vertical": rows go down -y from the origin (a hanging flag); "horizontal": rows go along
  /// +z (a sheet lying flat, to drop on something).
  std::string orientation = "vertical";
  /// A named pin set: "none", "top-edge", "top-corners", "corners", "left-edge".
  std::string pin = "none";
  std::vector<std::size_t> pinnedIndices;  ///< more pinned particles, grid indices
  /// The cloth's surface name (an OBJ object, see ParticleSystem::addSurface); empty: "cloth"
  /// for the system's first surface, "cloth_2", "cloth_3", ... for later ones.
  std::string name;
};

/// Index of the particle at (row, column) within the cloth, counted from its first particle.
inline std::size_t clothIndex(const ClothOptions& o, int row, int column) {
  return static_cast<std::size_t>(row * o.columns + column);
}

/// Grid indices of a named pin set; throws std::invalid_argument naming the valid sets.
std::vector<std::size_t> clothPinSet(const ClothOptions& options);

/// Adds the cloth's particles, springs (one Springs force), strain-limited links (a group of
/// the system's StrainLimiter), triangles and its Surface (uv of
/// the particle at (row, column): (column / (columns - 1), row / (rows - 1))) to `system` and
/// returns the index of its first particle. Throws std::invalid_argument for values out of
/// range (the message names the field).
std::size_t addCloth(ParticleSystem& system, const ClothOptions& options);

}  // namespace phase
