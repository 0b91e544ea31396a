#pragma once
/// \file
/// A scene: a system to simulate plus what acts on it between steps (colliders, emitters), and
/// how to run it. Built from a TOML file (load_scene.hpp) or from a built-in system by name
/// (builtin_scenes.hpp), through one code path.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "phase/ode/method_options.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/collider.hpp"
#include "phase/particles/emitter.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/physical_system.hpp"

namespace phase {

/// How `--format vdb` turns particles into a density volume (apps/phase/export_vdb.hpp): each
/// particle's mass spread over the voxels near it by a cubic B-spline kernel.
struct VolumeSettings {
  double voxelSize = 0.02;  ///< m, the edge of a cubic voxel (> 0); [output] voxel_size
  double kernelRadius = 4;  ///< voxels, how far a particle reaches (1 to 8); [output] kernel_radius
};

/// How to run a scene: from the scene file ([simulation], [output]) or a built-in system's
/// defaults, with the command line's SettingsOverrides applied over them, checked by
/// checkSettings, and read by runScene and the viewer. Every field has a default.
struct SceneSettings {
  std::string integrator{kDefaultIntegrator};  ///< a name from stepperNames()
  /// The integrator's own settings ([simulation.options], --option NAME=VALUE); see
  /// StepperInfo::options.
  MethodOptions options;
  double dt = 1e-3;     ///< s, the step (> 0)
  double rtol = 1e-6;   ///< relative tolerance of adaptive methods (> 0)
  double atol = 1e-9;   ///< absolute tolerance of adaptive methods (> 0)
  double duration = 5;  ///< s of simulated time (>= 0)
  double fps = 30;      ///< frames written per simulated second (> 0)
  /// Threads of the library's loops ([simulation] threads, --threads; phase/ode/threads.hpp):
  /// >= 1, or 0 for "not set", which leaves phase::threads() as it is (every core by default).
  int threads = 0;
  /// A fixed step on which the method's Newton iteration fails is taken in halves, down to
  /// 2^maxStepSplits pieces ([simulation] max_step_splits, 0 to 30; 0: the run fails there).
  /// See IntegrateOptions::maxStepSplits. `phase compare` takes every step whole.
  int maxStepSplits = kDefaultMaxStepSplits;
  std::string output;  ///< output folder; empty: the command line's default
  /// Frame files written besides states.csv and energy.csv: "vtk" (ParaView), "obj".
  std::vector<std::string> formats;
  VolumeSettings volume;  ///< for the "vdb" format
};

/// What the command line gives over a scene's own settings: each field set only when the user
/// gave it.
struct SettingsOverrides {
  std::optional<std::string> integrator;
  std::optional<double> dt, rtol, atol, duration, fps;
  std::optional<int> threads;  ///< --threads
  std::optional<std::string> output;
  std::optional<double> voxelSize;  ///< --voxel-size (run)
  /// --option NAME=VALUE, applied over the scene file's options for the same integrator.
  MethodOptions options;
};

/// A bad run setting: what() is "dt must be a positive finite step in seconds, got 0";
/// setting() names it ("dt", "integrator", ...) so that the command line can name its flag.
class SettingError : public std::invalid_argument {
 public:
  SettingError(std::string setting, const std::string& problem)
      : std::invalid_argument(setting + " " + problem), setting_(std::move(setting)) {}
  const std::string& setting() const { return setting_; }

 private:
  std::string setting_;
};

/// Throws SettingError for the first bad setting: dt, rtol or atol not positive and finite, a
/// negative or non-finite duration, fps not positive, threads negative; and std::invalid_argument
/// (makeStepper's message) for an unknown integrator or an option it does not have.
void checkSettings(const SceneSettings& settings);

/// `overrides` over `settings`, then checkSettings. A new integrator drops the scene file's
/// options, which were written for the old one; the overrides' options then apply.
void applyOverrides(SceneSettings& settings, const SettingsOverrides& overrides);

/// Where a scene file's [camera] looks from and at; without it the renderer and the viewer
/// frame the scene's objects at the start.
struct SceneCamera {
  Vec3 position = Vec3(0, 1, 5);  ///< m, the eye (never equal to target)
  Vec3 target = Vec3::Zero();     ///< m, the point at the centre of the image
  double fov = 45;                ///< degrees, vertical field of view, in (0, 180)
};

struct Scene {
  std::string source;  ///< the file it came from, or "built-in NAME"
  std::unique_ptr<PhysicalSystem> system;
  /// The same object as `system` when it is a particle system (every scene but `circle`).
  ParticleSystem* particles = nullptr;
  Colliders colliders;
  std::vector<Emitter> emitters;
  SceneSettings settings;
  /// The scene file's [camera], if it has one.
  std::optional<SceneCamera> camera;

  /// True when something acts between steps (colliders, emitters, a cloth's strain limit), so
  /// the run goes step by step.
  bool actsBetweenSteps() const {
    return !colliders.empty() || !emitters.empty() ||
           (particles != nullptr && !particles->strainLimiter().empty());
  }
};

}  // namespace phase
