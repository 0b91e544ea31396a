// The `phase` command line (CLI11): subcommands run, compare, systems.
#include <CLI/CLI.hpp>

#include <exception>

#include "commands.hpp"
#include "errors.hpp"
#include "frame_export.hpp"
#include "render_command.hpp"
#include "view_command.hpp"

namespace phase::cli {

void addSimulationOptions(CLI::App& command, SimulationSettings& s) {
  command.add_option("system", s.system, "built-in system (see 'phase systems')")
      ->capture_default_str();
  command.add_option("--integrator,-i", s.integrator, "integration method")->capture_default_str();
  command.add_option("--dt", s.dt, "step size in seconds (> 0)")->capture_default_str();
  command.add_option("--duration,-T", s.duration, "simulated time in seconds (>= 0)")
      ->capture_default_str();
  command.add_option("--fps", s.fps, "output frames per simulated second (> 0)")
      ->capture_default_str();
  command.add_option("--set", s.assignments, "system parameter, name=value (repeatable)")
      ->allow_extra_args(false);
}

int runCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"phase: particle systems on black-box ODE solvers"};
  app.name("phase");
  app.require_subcommand(0, 1);

  SimulationSettings runSettings;
  std::string outDir = "out";
  CLI::App* run = app.add_subcommand("run", "simulate a system, write states.csv and energy.csv");
  addSimulationOptions(*run, runSettings);
  run->add_option("--out,-o", outDir, "output folder")->capture_default_str();
  std::vector<std::string> formats;
  addExportOptions(*run, formats);

  SimulationSettings compareSettings;
  compareSettings.dt = 0.01;
  compareSettings.duration = 3;
  CLI::App* compare =
      app.add_subcommand("compare", "run every integrator on one system and step, side by side");
  addSimulationOptions(*compare, compareSettings);
  std::string plotsDir;
  compare->add_option("--plots", plotsDir, "also write energy and convergence PNG plots here");

  CLI::App* systems = app.add_subcommand("systems", "list systems, parameters and integrators");
  const RenderCommand render(app);
  const ViewCommand view(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help
    err << "phase: error: " << e.what() << " (see 'phase --help')\n";
    return kExitUsage;
  }

  try {
    if (run->parsed()) return runCommand(runSettings, outDir, out, formats);
    if (compare->parsed()) return compareCommand(compareSettings, out, plotsDir);
    if (systems->parsed()) return systemsCommand(out);
    if (render.parsed()) return render.run(out);
    if (view.parsed()) return view.run(out);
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
