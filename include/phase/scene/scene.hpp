#pragma once
/// \file
/// A scene: a system to simulate plus what acts on it between steps (colliders, emitters), and
/// how to run it. Built from a TOML file (load_scene.hpp) or from a built-in system by name
/// (builtin_scenes.hpp), through one code path.

#include <memory>
#include <string>
#include <vector>

#include "phase/particles/collider.hpp"
#include "phase/particles/emitter.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/physical_system.hpp"

namespace phase {

/// How to run a scene. Every field has a default; the command line overrides any of them.
struct SceneSettings {
  std::string integrator = "rk4";  ///< a name from stepperNames()
  double dt = 1e-3;                ///< s, the step (> 0)
  double rtol = 1e-6;              ///< relative tolerance of adaptive methods (> 0)
  double atol = 1e-9;              ///< absolute tolerance of adaptive methods (> 0)
  double duration = 5;             ///< s of simulated time (>= 0)
  double fps = 30;                 ///< frames written per simulated second (> 0)
  std::string output;              ///< output folder; empty: the command line's default
  /// Frame files written besides states.csv and energy.csv: "vtk" (ParaView), "obj".
  std::vector<std::string> formats;
};

struct Scene {
  std::string source;  ///< the file it came from, or "built-in NAME"
  std::unique_ptr<PhysicalSystem> system;
  /// The same object as `system` when it is a particle system (every scene but `circle`).
  ParticleSystem* particles = nullptr;
  Colliders colliders;
  std::vector<Emitter> emitters;
  SceneSettings settings;

  /// True when something acts between steps, so the run goes step by step.
  bool actsBetweenSteps() const { return !colliders.empty() || !emitters.empty(); }
};

}  // namespace phase
