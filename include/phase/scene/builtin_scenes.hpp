#pragma once
/// \file
/// The built-in systems by name, with named numeric parameters: what `phase run circle` or
/// `phase run string --set particles=20` builds. Each is a scene description filled in from the
/// parameters and built by the scene loader, so built-in systems and scene files share one
/// code path.

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "phase/scene/scene.hpp"

namespace phase {

/// Parameter values by name; names not given keep their defaults.
using Parameters = std::map<std::string, double, std::less<>>;

struct ParameterSpec {
  std::string name;
  double defaultValue = 0;
  std::string description;  ///< with units and range
};

struct SystemSpec {
  std::string name;
  std::string description;
  std::vector<ParameterSpec> parameters;
};

/// Every built-in system with its parameters and defaults.
const std::vector<SystemSpec>& builtinSystems();

/// The default system: the String demo.
inline constexpr std::string_view kDefaultSystem = "string";

/// The built-in system `name` as a scene. Throws std::invalid_argument for an unknown system
/// (listing the valid ones), a parameter it does not have (listing its parameters), or a value
/// out of range (naming the parameter).
Scene builtinScene(std::string_view name, const Parameters& parameters = {});

/// builtinScene(name, parameters).system: the system alone.
std::unique_ptr<PhysicalSystem> makeBuiltinSystem(std::string_view name,
                                                  const Parameters& parameters = {});

}  // namespace phase
