#include "compare_plots.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "atomic_file.hpp"
#include "errors.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/scene/run_scene.hpp"
#include "subprocess.hpp"

namespace phase::cli {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kHalvings = 4;  // the error is measured at dt, dt/2, ..., dt/16

/// Total energy at `times` (NaN from where the run failed) and the final state (empty if the
/// run failed).
struct Run {
  std::vector<double> energy;
  std::vector<double> final;
};

/// Runs the scene with `method` at step dt (adaptive methods at the scene's tolerances).
Run simulate(const SimulationSettings& settings, const std::string& method, double dt) {
  Scene scene = loadSimulationFor(settings, method);
  scene.settings.dt = dt;
  scene.settings.maxStepSplits = 0;  // as the table: each method at dt itself
  Run run;
  SceneRunResult result;
  try {
    result = runScene(scene, [&](double, std::span<const double> X) {
      run.energy.push_back(scene.system->energy(X).total());
    });
  } catch (const std::invalid_argument&) {  // a method this system cannot run: no curve
    result.status = IntegrateStatus::failed;
  }
  run.energy.resize(frameTimes(scene.settings.duration, scene.settings.fps).size(), kNaN);
  if (result.ok()) {
    run.final.resize(scene.system->dimension());
    scene.system->getState(run.final);
  }
  return run;
}

/// The state at the end: exact where the system knows it, else rk4 at a step 32 times below
/// the smallest one measured.
std::vector<double> referenceFinal(const SimulationSettings& settings) {
  const Scene scene = loadSimulationFor(settings, std::string(kDefaultIntegrator));
  std::vector<double> X(scene.system->dimension());
  if (scene.system->exactState(scene.settings.duration, X)) return X;
  const double dt = scene.settings.dt / std::pow(2.0, kHalvings) / 32;
  Run run = simulate(settings, "rk4", dt);
  if (run.final.empty()) throw RunFailure("the reference run for the convergence plot failed");
  return run.final;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty()) return kNaN;
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

void writeText(const fs::path& path, const std::string& text) {
  AtomicFile file(path);
  file.write(text);
  file.commit();
}

/// gnuplot draws `script` (in the plot folder) to a temporary PNG, renamed to `png` on success.
void runGnuplot(const fs::path& folder, const std::string& script, const std::string& png) {
  const fs::path log = folder / ("." + script + ".log");
  Subprocess gnuplot({"gnuplot", script}, log, false, folder);
  const int status = gnuplot.wait();
  std::error_code ignored;
  if (status != 0) {
    const std::string why = lastLine(log);
    fs::remove(log, ignored);
    fs::remove(folder / ("." + png + ".partial"), ignored);
    throw RunFailure(fmt::format("gnuplot failed on {} (exit status {}){}",
                                 (folder / script).string(), status,
                                 why.empty() ? "" : ": " + why));
  }
  fs::remove(log, ignored);
  fs::rename(folder / ("." + png + ".partial"), folder / png);
}

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

}  // namespace

ComparePlots::ComparePlots(const SimulationSettings& settings, std::string folder)
    : settings_(settings), folder_(std::move(folder)) {
  if (folder_.empty()) return;
  if (!onPath("gnuplot")) {
    throw UsageError(
        "--plots needs gnuplot, which is not on PATH (Debian: apt-get install "
        "gnuplot-nox)");
  }
}

void ComparePlots::write(std::ostream& out) const {
  if (folder_.empty()) return;
  prepareOutputFolder(folder_);
  const Scene base = loadSimulationFor(settings_, std::string(kDefaultIntegrator));
  const SceneSettings& scene = base.settings;
  const std::vector<double> times = frameTimes(scene.duration, scene.fps);
  const auto& infos = stepperInfos();

  // Energy against time, and the energy range of the most accurate curve for the y axis: a
  // method that blows up leaves the plot instead of flattening every other curve.
  std::vector<Run> runs;
  for (const auto& info : infos)
    runs.push_back(simulate(settings_, info.name, scene.dt));
  const Run fine = simulate(settings_, "rk4", scene.dt / 32);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double e : fine.energy) {
    if (std::isfinite(e)) lo = std::min(lo, e), hi = std::max(hi, e);
  }
  const double span = std::max(hi - lo, 1e-3 * std::max(std::abs(hi), 1.0));
  std::string energy = "t";
  for (const auto& info : infos)
    energy += " " + info.name;
  energy += "\n";
  for (std::size_t k = 0; k < times.size(); ++k) {
    energy += fmt::format("{}", times[k]);
    for (const auto& run : runs)
      energy += fmt::format(" {}", run.energy[k]);
    energy += "\n";
  }
  writeText(folder_ / "energy.dat", energy);
  writeText(folder_ / "energy.gp",
            fmt::format("set terminal pngcairo size 960,600\n"
                        "set output '.energy.png.partial'\n"
                        "set title {}\n"
                        "set xlabel 'time t (s)'\nset ylabel 'total energy (J)'\n"
                        "set key outside right autotitle columnhead\nset grid\n"
                        "set yrange [{}:{}]\n"
                        "plot for [i=2:{}] 'energy.dat' using 1:i with lines lw 2\n",
                        quoted(fmt::format("{}: total energy, dt = {} s", base.source, scene.dt)),
                        lo - span, hi + span, infos.size() + 1));
  runGnuplot(folder_, "energy.gp", "energy.png");

  // Error at the end against step size, for the fixed-step methods.
  const std::vector<double> reference = referenceFinal(settings_);
  std::vector<std::string> names;
  for (const auto& info : infos) {
    if (!info.adaptive) names.push_back(info.name);
  }
  std::string convergence = "dt";
  for (const auto& name : names)
    convergence += " " + name;
  convergence += "\n";
  // A run that blew up has no meaningful error: it is left out rather than stretching the axis.
  double size = 0;
  for (double x : reference)
    size = std::max(size, std::abs(x));
  const double unstable = 1e3 * (size + 1);
  // The slopes start at the geometric mean of the errors at the smallest step, where every
  // method is closest to its asymptotic order.
  double anchor = 0;
  int anchored = 0;
  for (int k = 0; k <= kHalvings; ++k) {
    const double dt = scene.dt / std::pow(2.0, k);
    convergence += fmt::format("{}", dt);
    for (const auto& name : names) {
      double error = maxDifference(simulate(settings_, name, dt).final, reference);
      if (!(error < unstable)) error = kNaN;
      convergence += fmt::format(" {}", error);
      if (k == kHalvings && error > 0) anchor += std::log(error), ++anchored;
    }
    convergence += "\n";
  }
  anchor = anchored > 0 ? std::exp(anchor / anchored) : 1;
  writeText(folder_ / "convergence.dat", convergence);
  writeText(
      folder_ / "convergence.gp",
      fmt::format("set terminal pngcairo size 960,600\n"
                  "set output '.convergence.png.partial'\n"
                  "set title {}\n"
                  "set xlabel 'step size dt (s)'\nset ylabel 'max error at t = {} s'\n"
                  "set logscale xy\nset format y '10^{{%L}}'\nset grid\n"
                  "set key outside right autotitle columnhead\n"
                  "dt0 = {}\nanchor = {}\n"
                  "slope(x, p) = anchor * (x / dt0)**p\n"
                  "plot for [i=2:{}] 'convergence.dat' using 1:i with linespoints lw 2, \\\n"
                  "  slope(x, 1) title 'slope 1' dt 2 lc 'gray', \\\n"
                  "  slope(x, 2) title 'slope 2' dt 3 lc 'gray', \\\n"
                  "  slope(x, 4) title 'slope 4' dt 4 lc 'gray'\n",
                  quoted(fmt::format("{}: error against step size", base.source)), scene.duration,
                  scene.dt / std::pow(2.0, kHalvings), anchor, names.size() + 1));
  runGnuplot(folder_, "convergence.gp", "convergence.png");
  fmt::print(out, "plots: {} and {} (data and gnuplot scripts beside them)\n",
             (folder_ / "energy.png").string(), (folder_ / "convergence.png").string());
}

}  // namespace phase::cli
