#include "simulation_options.hpp"

namespace phase::cli {

SimulationOptions::SimulationOptions(CLI::App& command, SimulationSettings& s) : settings_(s) {
  command.add_option("system", s.system, "built-in system (see 'phase systems') or scene file")
      ->capture_default_str();
  track("integrator", command.add_option("--integrator,-i", s.values.integrator,
                                         "integration method (see 'phase systems')"));
  track("dt", command.add_option("--dt", s.values.dt, "step size in seconds (> 0)"));
  track("rtol", command.add_option("--rtol", s.values.rtol,
                                   "relative tolerance of adaptive integrators (> 0)"));
  track("atol", command.add_option("--atol", s.values.atol,
                                   "absolute tolerance of adaptive integrators (> 0)"));
  track("duration",
        command.add_option("--duration,-T", s.values.duration, "simulated time in seconds (>= 0)"));
  track("fps",
        command.add_option("--fps", s.values.fps, "output frames per simulated second (> 0)"));
  command.add_option("--set", s.assignments, "system parameter, name=value (repeatable)")
      ->allow_extra_args(false);
}

void SimulationOptions::addOutput(CLI::App& command) {
  track("output", command.add_option("--out,-o", settings_.values.output,
                                     "output folder (default: the scene's, else 'out')"));
}

void SimulationOptions::collect() {
  for (const auto& [key, option] : options_) {
    if (option->count() > 0) settings_.given.insert(key);
  }
}

void SimulationOptions::track(const char* key, CLI::Option* option) {
  option->capture_default_str();
  options_.emplace_back(key, option);
}

}  // namespace phase::cli
