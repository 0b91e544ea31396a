// The `phase` command line (CLI11): subcommands run, compare, systems.
#include <CLI/CLI.hpp>

#include <exception>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "errors.hpp"

namespace phase::cli {
namespace {

/// The options of run and compare, and which of them the user gave.
class SimulationOptions {
 public:
  SimulationOptions(CLI::App& command, SimulationSettings& s) : settings_(s) {
    command.add_option("system", s.system, "built-in system (see 'phase systems') or scene file")
        ->capture_default_str();
    track("integrator", command.add_option("--integrator,-i", s.values.integrator,
                                           "integration method (see 'phase systems')"));
    track("dt", command.add_option("--dt", s.values.dt, "step size in seconds (> 0)"));
    track("rtol", command.add_option("--rtol", s.values.rtol, "relative tolerance (> 0)"));
    track("atol", command.add_option("--atol", s.values.atol, "absolute tolerance (> 0)"));
    track("duration", command.add_option("--duration,-T", s.values.duration,
                                         "simulated time in seconds (>= 0)"));
    track("fps",
          command.add_option("--fps", s.values.fps, "output frames per simulated second (> 0)"));
    command.add_option("--set", s.assignments, "system parameter, name=value (repeatable)")
        ->allow_extra_args(false);
  }

  void addOutput(CLI::App& command) {
    track("output", command.add_option("--out,-o", settings_.values.output,
                                       "output folder (default: the scene's, else 'out')"));
  }

  /// After parsing: records which options were given on the command line.
  void collect() {
    for (const auto& [key, option] : options_) {
      if (option->count() > 0) settings_.given.insert(key);
    }
  }

 private:
  void track(const char* key, CLI::Option* option) {
    option->capture_default_str();
    options_.emplace_back(key, option);
  }
  SimulationSettings& settings_;
  std::vector<std::pair<const char*, CLI::Option*>> options_;
};

}  // namespace

int runCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"phase: particle systems on black-box ODE solvers"};
  app.name("phase");
  app.require_subcommand(0, 1);

  SimulationSettings runSettings;
  CLI::App* run =
      app.add_subcommand("run", "simulate a system or scene file, write states.csv and energy.csv");
  SimulationOptions runOptions(*run, runSettings);
  runOptions.addOutput(*run);

  // compare's defaults for built-in systems: a step and a span that show the lesson quickly.
  SimulationSettings compareSettings;
  compareSettings.values.dt = 0.01;
  compareSettings.values.duration = 3;
  CLI::App* compare =
      app.add_subcommand("compare", "run every integrator on one system and step, side by side");
  SimulationOptions compareOptions(*compare, compareSettings);

  CLI::App* systems = app.add_subcommand("systems", "list systems, parameters and integrators");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help
    err << "phase: error: " << e.what() << " (see 'phase --help')\n";
    return kExitUsage;
  }
  runOptions.collect();
  compareOptions.collect();

  try {
    if (run->parsed()) return runCommand(runSettings, out);
    if (compare->parsed()) return compareCommand(compareSettings, out);
    if (systems->parsed()) return systemsCommand(out);
    out << app.help();
    return 0;
  } catch (const UsageError& e) {
    err << "phase: error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const RunFailure& e) {
    err << "phase: error: " << e.what() << '\n';
    return kExitFailure;
  } catch (const std::invalid_argument& e) {
    err << "phase: error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    err << "phase: error: " << e.what() << '\n';
    return kExitFailure;
  }
}

}  // namespace phase::cli
