// `phase run`: simulate a built-in system or a scene file and write DIR/states.csv and
// DIR/energy.csv.
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <algorithm>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "csv_writer.hpp"
#include "errors.hpp"
#include "export_npz.hpp"
#include "frame_export.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/threads.hpp"
#include "phase/scene/run_scene.hpp"
#include "progress.hpp"
#include "run_summary.hpp"
#include "states_csv.hpp"
#ifdef PHASE_HAVE_MPI
#include "phase/mpi/communicator.hpp"
#endif

namespace phase::cli {
namespace {

std::string stateHeader(std::size_t dimension) {
  std::string header = "t";
  for (std::size_t i = 0; i < dimension; ++i)
    header += fmt::format(",X{}", i);
  return header;
}

}  // namespace

void assembleStates(AtomicFile& states, const std::filesystem::path& body, std::size_t columns) {
  states.write(stateHeader(columns));
  states.write("\n");
  std::ifstream in(body);
  std::string line;
  std::string padded;
  while (std::getline(in, line)) {
    const auto fields = static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
    padded = line;
    padded.append(columns - fields, ',');
    padded.push_back('\n');
    states.write(padded);
  }
}

int runCommand(const SimulationSettings& settings, std::ostream& out,
               const std::vector<std::string>& formats, const ProgressOptions& progressOptions) {
#ifdef PHASE_HAVE_MPI
  // Started by mpirun: split the scene among the ranks (run_distributed.cpp). A plain run
  // never initialises MPI.
  if (mpi::launchedByMpirun()) return runDistributedCommand(settings, out, formats);
#endif
  Scene scene = loadSimulation(settings);
  const std::string outDir =
      !scene.settings.output.empty() ? scene.settings.output : std::string(kDefaultOutput);
  // --format adds to the formats the scene's [output] names.
  std::vector<std::string> allFormats = scene.settings.formats;
  allFormats.insert(allFormats.end(), formats.begin(), formats.end());
  FrameExport exports(allFormats, *scene.system, outDir, exportName(settings.system),
                      scene.settings.volume);

  // Every input is checked before the first byte is written.
  const std::filesystem::path folder(outDir);
  prepareOutputFolder(folder);
  AtomicFile rowsFile(folder / "states.rows");  // never committed: read back, then removed
  AtomicFile energyFile(folder / "energy.csv");
  CsvWriter rows(rowsFile);
  CsvWriter energy(energyFile);
  energy.header("t,kinetic,potential,total");
  std::unique_ptr<NpzFrames> npz;
  if (std::find(allFormats.begin(), allFormats.end(), "npz") != allFormats.end())
    npz = std::make_unique<NpzFrames>(folder / "frames.npz");

  const std::size_t initialDimension = scene.system->dimension();
  std::size_t widest = initialDimension;
  bool varied = false;
  Energy first{}, last{};
  std::size_t frames = 0;
  Progress progress(progressOptions);
  progress.start("", scene.settings.duration, plannedSteps(scene), IntegrateOptions{}.maxSteps);
  const auto start = std::chrono::steady_clock::now();
  const SceneRunResult result = runScene(
      scene,
      [&](double t, std::span<const double> X) {
        const Energy e = scene.system->energy(X);
        if (frames == 0) first = e;
        last = e;
        ++frames;
        widest = std::max(widest, X.size());
        varied = varied || X.size() != initialDimension;
        rows.row(t, X);
        exports.frame(t, X);
        const double values[] = {e.kinetic, e.potential, e.total()};
        energy.row(t, values);
        if (npz) npz->frame(t, X, values);
      },
      [&](double t) { progress.step(t); });
  progress.clear();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!result.ok()) throw RunFailure(result.message);

  rows.flush();
  energy.flush();
  rowsFile.flush();
  AtomicFile statesFile(folder / "states.csv");
  assembleStates(statesFile, rowsFile.temporaryPath(), widest);
  statesFile.commit();
  energyFile.commit();
  exports.commit();
  if (npz) npz->commit();

  const SceneSettings& s = scene.settings;
  // Scenes with colliders, emitters or cloth run every method at a fixed step (run_scene.hpp).
  const std::string stepping = isAdaptive(s.integrator) && !scene.actsBetweenSteps()
                                   ? fmt::format("adaptive, rtol = {}, atol = {}", s.rtol, s.atol)
                                   : fmt::format("dt = {} s", s.dt);
  const int threadCount = threads();
  fmt::print(out, "phase run: {} (dimension {}{}), {}, {}, duration {} s, 1 rank, {} thread{}\n",
             scene.source, initialDimension, varied ? fmt::format(", up to {}", widest) : "",
             s.integrator, stepping, s.duration, threadCount, threadCount == 1 ? "" : "s");
  fmt::print(out,
             "  steps {} ({} rejected), f evaluations {}, frames {}, wall {:.3g} s ({:.3g}x "
             "real time)\n",
             result.stats.steps, result.stats.rejected, result.stats.evaluations, frames, wall,
             wall > 0 ? s.duration / wall : 0.0);
  printSolverWork(out, result.stats);
  if (s.integrator == "auto") {
    const IntegrateStats& st = result.stats;
    fmt::print(
        out, "  auto: {} switch{}, {} of {} steps{} and {:.3g} of {} s by the stiff method\n",
        st.switches, st.switches == 1 ? "" : "es", st.stiffSteps,
        st.steps - st.splitSteps + st.splitPieces,
        st.splitSteps > 0 ? " (the pieces of split steps counted)" : "", st.stiffTime, s.duration);
  }
  if (result.stats.newtonIterations > 0) {
    fmt::print(out, "  Newton iterations {}, convergence failures {}\n",
               result.stats.newtonIterations, result.stats.convergenceFailures);
  }
  printSplitSteps(out, result.stats, s.dt);
  if (result.scene.contacts + result.scene.born + result.scene.expired > 0) {
    printContacts(
        out, result.scene,
        fmt::format(", particles born {}, expired {}", result.scene.born, result.scene.expired));
  }
  printStrainLimit(out, result.scene, result.stats.steps, "");
  if (scene.particles != nullptr && !scene.particles->selfCollision().empty())
    printSelfCollision(out, result.scene, "");
  fmt::print(out, "  energy {:.9g} J at the start, {:.9g} J at the end (change {:.3g} J)\n",
             first.total(), last.total(), last.total() - first.total());
  fmt::print(out, "  wrote {} and {}\n", (folder / "states.csv").string(),
             energyFile.path().string());
  if (npz) fmt::print(out, "  wrote {}\n", npz->path().string());
  for (const auto& written : exports.written()) {
    fmt::print(out, "  wrote {}{}\n", written.string(), std::filesystem::path::preferred_separator);
  }
  return 0;
}

}  // namespace phase::cli
