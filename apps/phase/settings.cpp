#include "settings.hpp"

#include <filesystem>
#include <stdexcept>

#include "errors.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/threads.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/scene.hpp"

namespace phase::cli {

std::string exportName(const std::string& system) {
  return isSceneFile(system) ? std::filesystem::path(system).stem().string() : system;
}

bool isSceneFile(const std::string& system) {
  return system.ends_with(".toml") || system.find('/') != std::string::npos;
}

std::vector<std::pair<std::string, std::string>> splitAssignments(
    const std::vector<std::string>& assignments, const std::string& flag) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(flag + " expects name=value, got '" + a + "'");
    }
    pairs.emplace_back(a.substr(0, eq), a.substr(eq + 1));
  }
  return pairs;
}

Parameters parseAssignments(const std::vector<std::string>& assignments) {
  Parameters parameters;
  for (const auto& [name, text] : splitAssignments(assignments, "--set")) {
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size()) {
      throw UsageError("--set " + name + ": '" + text + "' is not a number");
    }
    parameters[name] = value;
  }
  return parameters;
}

Scene loadSimulation(const SimulationSettings& settings) {
  Scene scene;
  if (isSceneFile(settings.system)) {
    if (!settings.assignments.empty()) {
      throw UsageError("--set applies to built-in systems; edit the scene file '" +
                       settings.system + "' instead");
    }
    try {
      scene = loadScene(settings.system);
    } catch (const SceneError& e) {
      throw UsageError(e.what());
    }
  } else {
    try {
      scene = builtinScene(settings.system, parseAssignments(settings.assignments));
      applyOverrides(scene.settings, settings.builtinDefaults);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  try {
    applyOverrides(scene.settings, settings.overrides);
  } catch (const SettingError& e) {
    // A bad value here came from the command line (a file's are checked where they stand).
    throw UsageError(scene.source + ": --" + std::string(e.what()));
  } catch (const std::invalid_argument& e) {
    throw UsageError(scene.source + ": " + e.what());
  }
  // The library's loops take the run's thread count (scene or --threads); unset: every core.
  setThreads(scene.settings.threads > 0 ? scene.settings.threads : hardwareThreads());
  return scene;
}

Scene loadSimulationFor(const SimulationSettings& settings, const std::string& method) {
  const MethodOptions& given = settings.overrides.options;
  for (const auto& entry : given.values) {
    bool known = false;
    for (const auto& info : stepperInfos()) {
      for (const auto& spec : info.options)
        known = known || spec.name == entry.first;
    }
    if (!known) throw UsageError("--option " + entry.first + ": no integrator has this option");
  }
  SimulationSettings forMethod = settings;
  forMethod.overrides.options = {};
  forMethod.overrides.integrator.reset();
  Scene scene = loadSimulation(forMethod);
  for (const auto& info : stepperInfos()) {  // every value, by each method that reads it
    try {
      (void)makeStepper(info.name, given.only(info.options));
    } catch (const std::invalid_argument& e) {
      throw UsageError(scene.source + ": " + e.what());
    }
  }
  MethodOptions all = scene.settings.options;
  all.merge(given);
  scene.settings.integrator = method;
  scene.settings.options = all.only(stepperInfo(method).options);
  return scene;
}

}  // namespace phase::cli
