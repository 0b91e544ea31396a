#include "settings.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "errors.hpp"
#include "phase/ode/number_format.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/scene/load_scene.hpp"

namespace phase::cli {
namespace {

void requirePositive(double value, const char* flag, const char* what) {
  if (!std::isfinite(value) || value <= 0) {
    throw UsageError(std::string(flag) + " must be " + what + ", got " + formatNumber(value));
  }
}

void check(const SceneSettings& s) {
  requirePositive(s.dt, "--dt", "a positive finite step in seconds");
  if (!std::isfinite(s.duration) || s.duration < 0) {
    throw UsageError("--duration must be finite and not negative, got " + formatNumber(s.duration));
  }
  requirePositive(s.fps, "--fps", "positive and finite");
  requirePositive(s.rtol, "--rtol", "a positive finite tolerance");
  requirePositive(s.atol, "--atol", "a positive finite tolerance");
  try {
    (void)makeStepper(s.integrator);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

}  // namespace

std::string exportName(const std::string& system) {
  return isSceneFile(system) ? std::filesystem::path(system).stem().string() : system;
}

bool isSceneFile(const std::string& system) {
  return system.ends_with(".toml") || system.find('/') != std::string::npos;
}

Parameters parseAssignments(const std::vector<std::string>& assignments) {
  Parameters parameters;
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("--set expects name=value, got '" + a + "'");
    }
    const std::string name = a.substr(0, eq);
    const std::string text = a.substr(eq + 1);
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
  // Numbers given on the command line are checked first, whatever the scene says.
  check(settings.values);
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
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    // A built-in system takes every run setting from the command line, defaults included.
    scene.settings = settings.values;
  }
  SceneSettings& s = scene.settings;
  const SceneSettings& v = settings.values;
  auto given = [&](const char* key) { return settings.given.count(key) > 0; };
  if (given("integrator")) s.integrator = v.integrator;
  if (given("dt")) s.dt = v.dt;
  if (given("rtol")) s.rtol = v.rtol;
  if (given("atol")) s.atol = v.atol;
  if (given("duration")) s.duration = v.duration;
  if (given("fps")) s.fps = v.fps;
  if (given("output")) s.output = v.output;
  try {
    check(s);
  } catch (const UsageError& e) {
    throw UsageError(scene.source + ": " + e.what());
  }
  return scene;
}

}  // namespace phase::cli
