// The `phase` command line (CLI11): subcommands run, compare, systems.
#include <CLI/CLI.hpp>

#include <exception>
#include <vector>

#include "commands.hpp"
#include "errors.hpp"
#include "frame_export.hpp"
#include "render_command.hpp"
#include "simulation_options.hpp"
#include "view_command.hpp"

namespace phase::cli {

int runCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"phase: particle systems on black-box ODE solvers"};
  app.name("phase");
  app.require_subcommand(0, 1);

  SimulationSettings runSettings;
  CLI::App* run =
      app.add_subcommand("run", "simulate a system or scene file, write states.csv and energy.csv");
  SimulationOptions runOptions(*run, runSettings);
  runOptions.addOutput(*run);
  std::vector<std::string> formats;
  addExportOptions(*run, formats);
  run->add_option_function<double>(
      "--voxel-size", [&runSettings](double v) { runSettings.overrides.voxelSize = v; },
      "voxel edge in metres of --format vdb's density volumes (> 0; default: the scene's "
      "[output] voxel_size, else 0.02)");
  bool runQuiet = false;
  addQuietFlag(*run, runQuiet);

  // compare's defaults for built-in systems: a step and a span that show the lesson quickly.
  SimulationSettings compareSettings;
  compareSettings.builtinDefaults.dt = 0.01;
  compareSettings.builtinDefaults.duration = 3;
  CLI::App* compare =
      app.add_subcommand("compare", "run every integrator on one system and step, side by side");
  SimulationOptions compareOptions(*compare, compareSettings);
  std::string plotsDir;
  compare->add_option("--plots", plotsDir, "also write energy and convergence PNG plots here");
  bool compareQuiet = false;
  addQuietFlag(*compare, compareQuiet);

  CLI::App* systems = app.add_subcommand("systems", "list systems, parameters and integrators");
  RenderCommand render(app);
  ViewCommand view(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help
    err << "phase: error: " << e.what() << " (see 'phase --help')\n";
    return kExitUsage;
  } catch (const UsageError& e) {  // a malformed value an option's own callback refused
    err << "phase: error: " << e.what() << '\n';
    return kExitUsage;
  }

  // The progress line goes to stderr, and only when it is a terminal.
  const auto progress = [&](bool quiet) {
    ProgressOptions p = stderrProgress(err);
    p.quiet = quiet;
    return p;
  };
  try {
    if (run->parsed()) return runCommand(runSettings, out, formats, progress(runQuiet));
    if (compare->parsed())
      return compareCommand(compareSettings, out, plotsDir, progress(compareQuiet));
    if (systems->parsed()) return systemsCommand(out);
    if (render.parsed()) return render.run(out, progress(false));
    if (view.parsed()) return view.run(out);
    out << app.help();
    return 0;
  } catch (const UsageError& e) {
    if (*e.what() != '\0') err << "phase: error: " << e.what() << '\n';  // as RunFailure
    return kExitUsage;
  } catch (const RunFailure& e) {
    // Empty: already reported (by rank 0 of an MPI run that failed alike on every rank).
    if (*e.what() != '\0') err << "phase: error: " << e.what() << '\n';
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
