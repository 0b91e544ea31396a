// `phase compare`: every integrator on the same system and step, side by side. The lecture's
// lesson in one table: order, cost, energy drift, error, and where a method blows up.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "commands.hpp"
#include "compare_plots.hpp"
#include "errors.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/scene/run_scene.hpp"
#include "progress.hpp"

namespace phase::cli {
namespace {

/// States and energies at the frame times.
struct Trajectory {
  std::vector<std::vector<double>> states;
  std::vector<double> energy;
  SceneRunResult result;
  double wall = 0;
};

/// `label` starts the progress line while it runs.
Trajectory simulate(const SimulationSettings& settings, const std::string& method, double dt,
                    Progress& progress, const std::string& label, double rtol = 0,
                    double atol = 0) {
  Scene scene = loadSimulationFor(settings, method);
  scene.settings.dt = dt;
  scene.settings.maxStepSplits = 0;  // each method as it does at dt, whole steps or failure
  if (rtol > 0) scene.settings.rtol = rtol;
  if (atol > 0) scene.settings.atol = atol;
  Trajectory trajectory;
  progress.start(label, scene.settings.duration, plannedSteps(scene), IntegrateOptions{}.maxSteps);
  const auto start = std::chrono::steady_clock::now();
  trajectory.result = runScene(
      scene,
      [&](double, std::span<const double> X) {
        trajectory.states.emplace_back(X.begin(), X.end());
        trajectory.energy.push_back(scene.system->energy(X).total());
      },
      [&](double t) { progress.step(t); });
  trajectory.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.clear();  // before the table's row reaches the same terminal
  return trajectory;
}

/// The reference states at the frame times: the exact solution where the system has one;
/// otherwise dop853 at rtol 1e-11 (far below any method's error at a usual step); and for
/// scenes stepped at a fixed step (colliders, emitters) rk4 at a 32 times smaller step (its
/// error about 10^6 times smaller than rk4's own).
Trajectory reference(const SimulationSettings& settings, std::string& label, Progress& progress) {
  Scene scene = loadSimulationFor(settings, std::string(kDefaultIntegrator));
  std::vector<double> X(scene.system->dimension());
  if (!scene.actsBetweenSteps() && scene.system->exactState(0, X)) {
    label = "exact solution";
    Trajectory exact;
    for (double t : frameTimes(scene.settings.duration, scene.settings.fps)) {
      scene.system->exactState(t, X);
      exact.states.push_back(X);
      exact.energy.push_back(scene.system->energy(X).total());
    }
    return exact;
  }
  if (!scene.actsBetweenSteps()) {
    label = "dop853 at rtol = 1e-11, atol = 1e-12";
    return simulate(settings, "dop853", scene.settings.dt, progress, "reference dop853", 1e-11,
                    1e-12);
  }
  label = fmt::format("rk4 at dt/32 = {:.3g} s", scene.settings.dt / 32);
  return simulate(settings, "rk4", scene.settings.dt / 32, progress, "reference rk4");
}

double energyDrift(const Trajectory& t) {
  double drift = 0;
  for (double e : t.energy)
    drift = std::max(drift, std::abs(e - t.energy.front()));
  return drift;
}

/// The largest |E| along the reference: the scale against which a run's energy "blew up".
double energyScale(const Trajectory& t) {
  double scale = 0;
  for (double e : t.energy)
    scale = std::max(scale, std::abs(e));
  return scale;
}

double maxError(const Trajectory& t, const Trajectory& ref) {
  double error = 0;
  for (std::size_t f = 0; f < t.states.size() && f < ref.states.size(); ++f) {
    if (t.states[f].size() != ref.states[f].size()) continue;
    for (std::size_t i = 0; i < t.states[f].size(); ++i) {
      error = std::max(error, std::abs(t.states[f][i] - ref.states[f][i]));
    }
  }
  return error;
}

}  // namespace

int compareCommand(const SimulationSettings& settings, std::ostream& out,
                   const std::string& plotsDir, const ProgressOptions& progressOptions) {
  if (settings.overrides.integrator) {
    throw UsageError(
        "compare runs every integrator: --integrator does not apply (use 'phase run')");
  }
  const Scene scene = loadSimulationFor(
      settings, std::string(kDefaultIntegrator));  // report a bad input before any work
  const ComparePlots plots(settings, plotsDir);

  Progress progress(progressOptions);
  std::string referenceLabel;
  const Trajectory ref = reference(settings, referenceLabel, progress);
  if (!ref.result.ok()) throw RunFailure("reference run failed: " + ref.result.message);

  fmt::print(out,
             "phase compare: {}, dt = {} s (adaptive: rtol = {}, atol = {}), duration {} s; "
             "error against the {}\n",
             scene.source, scene.settings.dt, scene.settings.rtol, scene.settings.atol,
             scene.settings.duration, referenceLabel);
  fmt::print(out, "{:<18} {:>5} {:>9} {:>8} {:>12} {:>14} {:>12} {:>10}  {}\n", "integrator",
             "order", "steps", "rejected", "f evals", "energy drift", "max error", "wall s",
             "status");
  const double scale = energyScale(ref) + energyDrift(ref);
  const std::vector<StepperInfo>& methods = stepperInfos();
  for (std::size_t k = 0; k < methods.size(); ++k) {
    const StepperInfo& info = methods[k];
    Trajectory run;
    try {
      run = simulate(settings, info.name, scene.settings.dt, progress,
                     fmt::format("{} ({}/{})", info.name, k + 1, methods.size()));
    } catch (const std::invalid_argument& e) {
      progress.clear();
      // A method this system cannot run (a symplectic method on a first-order system):
      // skipped with the reason, so one unsuitable method does not end the table.
      fmt::print(out, "{:<18} {:>5} {:>9} {:>8} {:>12} {:>14} {:>12} {:>10}  skipped: {}\n",
                 info.name, info.order, "-", "-", "-", "-", "-", "-", e.what());
      continue;
    }
    const bool ok = run.result.ok();
    const double drift = ok ? energyDrift(run) : NAN;
    // Still finite at the end is not the same as stable: an energy ten times the system's
    // own scale means the method is blowing up, only not yet to infinity.
    const std::string status = !ok                  ? run.result.message
                               : drift > 10 * scale ? "unstable: energy is blowing up"
                                                    : "ok";
    const bool controlled = info.adaptive && !scene.actsBetweenSteps();
    const std::string rejected =
        controlled ? std::to_string(run.result.stats.rejected) : std::string("-");
    fmt::print(out, "{:<18} {:>5} {:>9} {:>8} {:>12} {:>14.4g} {:>12.4g} {:>10.4f}  {}\n",
               info.name, info.order, run.result.stats.steps, rejected,
               run.result.stats.evaluations, drift, ok ? maxError(run, ref) : NAN, run.wall,
               status);
  }
  fmt::print(out, "{:<18} {:>5} {:>9} {:>8} {:>12} {:>14.4g} {:>12} {:>10}  {}\n", "reference", "",
             "", "", "", energyDrift(ref), "0", "", "(physical energy loss shows here too)");
  plots.write(out);
  return 0;
}

}  // namespace phase::cli
