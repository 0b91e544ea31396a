// `phase compare`: every integrator on the same system and step, side by side. The lecture's
// lesson in one table: order, cost, energy drift, error, and where a method blows up.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "commands.hpp"
#include "compare_plots.hpp"
#include "errors.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"

namespace phase::cli {
namespace {

/// States and energies at the frame times.
struct Trajectory {
  std::vector<std::vector<double>> states;
  std::vector<double> energy;
  IntegrateResult result;
  double wall = 0;
};

Trajectory simulate(const SimulationSettings& settings, const std::string& method, double dt,
                    const std::vector<double>& times) {
  auto system = buildSystem(settings);
  Trajectory trajectory;
  IntegrateOptions options;
  options.method = method;
  options.dt = dt;
  options.outputTimes = times;
  options.observer = [&](double, std::span<const double> X) {
    trajectory.states.emplace_back(X.begin(), X.end());
    trajectory.energy.push_back(system->energy(X).total());
  };
  const auto start = std::chrono::steady_clock::now();
  trajectory.result = integrate(*system, 0.0, settings.duration, options);
  trajectory.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return trajectory;
}

/// The reference states at the frame times: the exact solution where the system has one,
/// otherwise rk4 at a 32 times smaller step (its error is about 10^6 times smaller).
Trajectory reference(const SimulationSettings& settings, const std::vector<double>& times,
                     std::string& label) {
  auto system = buildSystem(settings);
  std::vector<double> X(system->dimension());
  if (system->exactState(0, X)) {
    label = "exact solution";
    Trajectory exact;
    for (double t : times) {
      system->exactState(t, X);
      exact.states.push_back(X);
      exact.energy.push_back(system->energy(X).total());
    }
    return exact;
  }
  label = fmt::format("rk4 at dt/32 = {:.3g} s", settings.dt / 32);
  return simulate(settings, "rk4", settings.dt / 32, times);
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
    for (std::size_t i = 0; i < t.states[f].size(); ++i) {
      error = std::max(error, std::abs(t.states[f][i] - ref.states[f][i]));
    }
  }
  return error;
}

}  // namespace

int compareCommand(const SimulationSettings& settings, std::ostream& out,
                   const std::string& plotsDir) {
  validate(settings);
  (void)buildSystem(settings);  // report a bad system or parameter before any work
  const ComparePlots plots(settings, plotsDir);
  const std::vector<double> times = frameTimes(settings.duration, settings.fps);

  std::string referenceLabel;
  const Trajectory ref = reference(settings, times, referenceLabel);
  if (!ref.result.ok()) throw RunFailure("reference run failed: " + ref.result.message);

  fmt::print(out, "phase compare: {}, dt = {} s, duration {} s; error against the {}\n",
             settings.system, settings.dt, settings.duration, referenceLabel);
  fmt::print(out, "{:<12} {:>5} {:>12} {:>14} {:>12} {:>10}  {}\n", "integrator", "order",
             "f evals", "energy drift", "max error", "wall s", "status");
  const double scale = energyScale(ref) + energyDrift(ref);
  for (const StepperInfo& info : stepperInfos()) {
    const Trajectory run = simulate(settings, info.name, settings.dt, times);
    const bool ok = run.result.ok();
    const double drift = ok ? energyDrift(run) : NAN;
    // Still finite at the end is not the same as stable: an energy ten times the system's
    // own scale means the method is blowing up, only not yet to infinity.
    const std::string status = !ok                  ? run.result.message
                               : drift > 10 * scale ? "unstable: energy is blowing up"
                                                    : "ok";
    fmt::print(out, "{:<12} {:>5} {:>12} {:>14.4g} {:>12.4g} {:>10.4f}  {}\n", info.name,
               info.order, run.result.stats.evaluations, drift, ok ? maxError(run, ref) : NAN,
               run.wall, status);
  }
  fmt::print(out, "{:<12} {:>5} {:>12} {:>14.4g} {:>12} {:>10}  {}\n", "reference", "", "",
             energyDrift(ref), "0", "", "(physical energy loss shows here too)");
  plots.write(out);
  return 0;
}

}  // namespace phase::cli
