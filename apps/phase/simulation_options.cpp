#include "simulation_options.hpp"

#include <string>

#include "errors.hpp"
#include "phase/ode/number_format.hpp"
#include "phase/ode/threads.hpp"
#include "settings.hpp"

namespace phase::cli {
namespace {

/// An option that sets `target` only when given; `shown` is the default a built-in system gets.
template <class T>
CLI::Option* optional(CLI::App& command, const std::string& flags, std::optional<T>& target,
                      const std::string& help, const std::string& shown) {
  return command
      .add_option_function<T>(
          flags, [&target](const T& value) { target = value; }, help)
      ->default_str(shown);
}

}  // namespace

SimulationOptions::SimulationOptions(CLI::App& command, SimulationSettings& s) : settings_(s) {
  const SceneSettings defaults;
  SettingsOverrides& o = s.overrides;
  command.add_option("system", s.system, "built-in system (see 'phase systems') or scene file")
      ->capture_default_str();
  optional(command, "--integrator,-i", o.integrator, "integration method (see 'phase systems')",
           defaults.integrator);
  optional(command, "--dt", o.dt, "step size in seconds (> 0)", formatNumber(defaults.dt));
  optional(command, "--rtol", o.rtol, "relative tolerance of adaptive integrators (> 0)",
           formatNumber(defaults.rtol));
  optional(command, "--atol", o.atol, "absolute tolerance of adaptive integrators (> 0)",
           formatNumber(defaults.atol));
  optional(command, "--duration,-T", o.duration, "simulated time in seconds (>= 0)",
           formatNumber(defaults.duration));
  optional(command, "--fps", o.fps, "output frames per simulated second (> 0)",
           formatNumber(defaults.fps));
  command
      .add_option_function<int>(
          "--threads",
          [&o](int n) {
            if (n < 1) {
              throw UsageError("--threads must be a whole number >= 1, got " + std::to_string(n));
            }
            o.threads = n;
          },
          "threads of the simulation's loops (>= 1; default: the scene's, else every core)")
      ->default_str(std::to_string(hardwareThreads()));
  command
      .add_option_function<std::vector<std::string>>(
          "--option",
          [&o](const std::vector<std::string>& assignments) {
            for (const auto& [name, value] : splitAssignments(assignments, "--option"))
              o.options.set(name, value);
          },
          "integrator setting, NAME=VALUE (repeatable; 'phase systems' lists them)")
      ->allow_extra_args(false);
  command.add_option("--set", s.assignments, "system parameter, name=value (repeatable)")
      ->allow_extra_args(false);
}

void SimulationOptions::addOutput(CLI::App& command) {
  optional(command, "--out,-o", settings_.overrides.output,
           "output folder (default: the scene's, else 'out')", "");
}

}  // namespace phase::cli
