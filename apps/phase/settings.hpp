#pragma once
// What `phase run` and `phase compare` are asked to simulate: a built-in system or a scene
// file, with command-line values that override the scene's own.
#include <set>
#include <string>
#include <vector>

#include "phase/scene/builtin_scenes.hpp"
#include "phase/scene/scene.hpp"

namespace phase::cli {

struct SimulationSettings {
  std::string system{kDefaultSystem};    ///< a built-in system's name or a scene file
  std::vector<std::string> assignments;  ///< --set name=value (built-in systems)
  SceneSettings values;                  ///< the command line's values...
  std::set<std::string> given;           ///< ...of which these were given: "dt", "fps", ...
};

/// A name for files made from `system`: the built-in name, or the scene file's stem.
std::string exportName(const std::string& system);

/// True when `system` names a scene file rather than a built-in system.
bool isSceneFile(const std::string& system);

/// "name=value" pairs to parameters; throws UsageError for a malformed one.
Parameters parseAssignments(const std::vector<std::string>& assignments);

/// The scene (loaded from the file, or the built-in system), with the given command-line
/// values applied over its own, checked. Throws UsageError naming the first problem: an unknown
/// system or parameter, a scene file error (file:line:column), a bad number or integrator.
Scene loadSimulation(const SimulationSettings& settings);

}  // namespace phase::cli
