#pragma once
// What `phase run` and `phase compare` are asked to simulate: a built-in system or a scene
// file, with command-line values that override the scene's own.
#include <string>
#include <utility>
#include <vector>

#include "phase/scene/builtin_scenes.hpp"
#include "phase/scene/scene.hpp"

namespace phase::cli {

struct SimulationSettings {
  std::string system{kDefaultSystem};    ///< a built-in system's name or a scene file
  std::vector<std::string> assignments;  ///< --set name=value (built-in systems)
  SettingsOverrides overrides;           ///< what the command line gave over the scene's own
  /// Applied to a built-in system before the overrides (compare's shorter span and step).
  SettingsOverrides builtinDefaults;
};

/// "name=value" pairs split at the first '='; throws UsageError naming `flag` for a malformed
/// one.
std::vector<std::pair<std::string, std::string>> splitAssignments(
    const std::vector<std::string>& assignments, const std::string& flag);

/// A name for files made from `system`: the built-in name, or the scene file's stem.
std::string exportName(const std::string& system);

/// True when `system` names a scene file rather than a built-in system.
bool isSceneFile(const std::string& system);

/// "name=value" pairs to parameters; throws UsageError for a malformed one.
Parameters parseAssignments(const std::vector<std::string>& assignments);

/// The scene (loaded from the file, or the built-in system), with the command line's overrides
/// applied over its own settings and checked (applyOverrides). Throws UsageError naming the first
/// problem: an unknown system or parameter, a scene file error (file:line:column), a bad number or
/// integrator.
Scene loadSimulation(const SimulationSettings& settings);

/// For `phase compare`: the scene with `method` as its integrator (the other overrides
/// applied) and, of the options given in the scene file and on the command line, those
/// `method` has. Throws UsageError as loadSimulation, and for an option no method has.
Scene loadSimulationFor(const SimulationSettings& settings, const std::string& method);

}  // namespace phase::cli
