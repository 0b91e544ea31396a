#include "settings.hpp"

#include <cmath>
#include <stdexcept>

#include "errors.hpp"
#include "phase/ode/stepper.hpp"

namespace phase::cli {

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

void validate(const SimulationSettings& s) {
  if (!std::isfinite(s.dt) || s.dt <= 0) {
    throw UsageError("--dt must be a positive finite step in seconds, got " + std::to_string(s.dt));
  }
  if (!std::isfinite(s.duration) || s.duration < 0) {
    throw UsageError("--duration must be finite and not negative, got " +
                     std::to_string(s.duration));
  }
  if (!std::isfinite(s.fps) || s.fps <= 0) {
    throw UsageError("--fps must be positive and finite, got " + std::to_string(s.fps));
  }
  for (const auto& [flag, value] : {std::pair{"--rtol", s.rtol}, std::pair{"--atol", s.atol}}) {
    if (!std::isfinite(value) || value <= 0) {
      throw UsageError(std::string(flag) + " must be a positive finite tolerance, got " +
                       std::to_string(value));
    }
  }
  try {
    (void)makeStepper(s.integrator);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

bool isAdaptive(const std::string& integrator) {
  for (const auto& info : stepperInfos()) {
    if (info.name == integrator) return info.adaptive;
  }
  return false;
}

IntegrateOptions integrateOptions(const SimulationSettings& s, const std::string& method) {
  IntegrateOptions options;
  options.method = method;
  if (isAdaptive(method)) {
    options.rtol = s.rtol;
    options.atol = s.atol;
  } else {
    options.dt = s.dt;
  }
  return options;
}

std::unique_ptr<PhysicalSystem> buildSystem(const SimulationSettings& s) {
  const Parameters parameters = parseAssignments(s.assignments);
  try {
    return makeBuiltinSystem(s.system, parameters);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

std::vector<double> frameTimes(double duration, double fps) {
  std::vector<double> times;
  const auto frames = static_cast<std::size_t>(std::floor(duration * fps * (1 + 1e-12)));
  for (std::size_t k = 0; k <= frames; ++k)
    times.push_back(static_cast<double>(k) / fps);
  if (times.back() > duration) times.back() = duration;
  if (times.back() < duration * (1 - 1e-12)) times.push_back(duration);
  return times;
}

}  // namespace phase::cli
