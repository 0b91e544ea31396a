#pragma once
// A square cloth patch for tests and benchmarks only (the full cloth system is issue 5's):
// an n x n grid of particles in the x-z plane joined by structural, shear and bend springs,
// the two top corners pinned, under gravity and a little drag.
#include <memory>

#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_system.hpp"

namespace phase::test {

struct ClothPatchOptions {
  int n = 8;                ///< particles per side
  double size = 1;          ///< m, side length
  double mass = 0.5;        ///< kg, whole patch
  double stiffness = 5000;  ///< N/m, structural and shear springs
  double bend = 500;        ///< N/m, springs across two cells
  double damping = 0.05;    ///< N s/m, along each spring
  double drag = 0.01;       ///< kg/s per particle
};

inline std::unique_ptr<ParticleSystem> makeClothPatch(const ClothPatchOptions& o = {}) {
  auto system = std::make_unique<ParticleSystem>();
  const double spacing = o.size / (o.n - 1);
  const auto index = [&](int i, int j) { return static_cast<std::uint32_t>(i * o.n + j); };
  for (int i = 0; i < o.n; ++i) {
    for (int j = 0; j < o.n; ++j) {
      Particle p;
      p.position = Vec3(j * spacing, 0, -i * spacing);  // row 0 is the top edge, y is up
      p.mass = o.mass / (o.n * o.n);
      p.pinned = i == 0 && (j == 0 || j == o.n - 1);
      system->addParticle(p);
    }
  }
  auto springs = std::make_unique<Springs>();
  const double diagonal = spacing * std::sqrt(2.0);
  for (int i = 0; i < o.n; ++i) {
    for (int j = 0; j < o.n; ++j) {
      if (j + 1 < o.n)
        springs->add({index(i, j), index(i, j + 1), o.stiffness, o.damping, spacing});
      if (i + 1 < o.n)
        springs->add({index(i, j), index(i + 1, j), o.stiffness, o.damping, spacing});
      if (i + 1 < o.n && j + 1 < o.n) {
        springs->add({index(i, j), index(i + 1, j + 1), o.stiffness, o.damping, diagonal});
        springs->add({index(i, j + 1), index(i + 1, j), o.stiffness, o.damping, diagonal});
      }
      if (j + 2 < o.n) springs->add({index(i, j), index(i, j + 2), o.bend, o.damping, 2 * spacing});
      if (i + 2 < o.n) springs->add({index(i, j), index(i + 2, j), o.bend, o.damping, 2 * spacing});
    }
  }
  system->addForce(std::make_unique<Gravity>(Vec3(0, -9.81, 0)));
  system->addForce(std::make_unique<ViscousDrag>(o.drag));
  system->addForce(std::move(springs));
  return system;
}

}  // namespace phase::test
