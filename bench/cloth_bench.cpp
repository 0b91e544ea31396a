// Cloth n x n (structural, shear and flex springs) dropped on a sphere: the cost of one
// evaluation of f per particle, and the wall time per simulated second of rk4 at its largest
// stable step and of baraff_witkin (when built in) at h = 1/60 s, with the largest spring
// stretch each reached. A plain program: it prints a Markdown table.
//
// `phase_bench_cloth contacts [n ...]` prints instead, for baraff_witkin at h = 1/60 s over 2 s
// stepped by hand (stepScene, as runScene steps it), the contact figures of docs/cloth.md: the
// between-step projections (the fail-safe, SceneRunStats::contacts), CG iterations per step and
// the largest stretch after any step, over the whole run and over its second second (the cloth
// lying on the ball). It uses only what main has too, so that it measures main the same way.
// `phase_bench_cloth contacts FILE.toml ...` does the same for scene files (baraff_witkin at
// h = 1/60 s over 2 s, whatever the file says).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "cloth_on_sphere.hpp"
#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

phase::Scene clothScene(int n, const std::string& integrator, double dt, double duration,
                        bool strainLimit = true) {
  // 1 m square of 0.5 kg in all, 1 m above a ball of radius 0.3 m on the ground.
  const std::string text = fmt::format(R"(
[simulation]
integrator = "{}"
dt = {}
duration = {}
fps = 30
)",
                                       integrator, dt, duration) +
                           clothOnSphereToml(n, strainLimit ? "" : "max_stretch = 1e9");
  return phase::parseScene(text, fmt::format("cloth {}x{}", n, n));
}

double maxStretch(const phase::ParticleSystem& system, std::span<const double> X) {
  const phase::ParticleState state(X, system.masses());
  double stretch = 0;
  for (const auto& force : system.forces()) {
    if (const auto* springs = dynamic_cast<const phase::Springs*>(force.get())) {
      for (const phase::Spring& s : springs->springs()) {
        const double length = (state.position(s.i) - state.position(s.j)).norm();
        stretch = std::max(stretch, (length - s.restLength) / s.restLength);
      }
    }
  }
  return stretch;
}

struct Run {
  bool finished = false;  ///< reached the end without diverging
  bool stable = false;    ///< finished, and no spring stretched past 20 %
  double wallPerSecond = 0;
  double stretch = 0;
  std::uint64_t steps = 0;
  double iterationsPerStep = 0;  ///< linear-solver (CG) iterations per step, if any
};

Run simulate(int n, const std::string& integrator, double dt, double duration) {
  phase::Scene scene = clothScene(n, integrator, dt, duration);
  Run run;
  const auto start = Clock::now();
  const auto result = phase::runScene(scene, [&](double, std::span<const double> X) {
    run.stretch = std::max(run.stretch, maxStretch(*scene.particles, X));
  });
  run.wallPerSecond = std::chrono::duration<double>(Clock::now() - start).count() / duration;
  run.steps = result.stats.steps;
  run.iterationsPerStep = result.stats.steps == 0
                              ? 0.0
                              : static_cast<double>(result.stats.linearIterations) /
                                    static_cast<double>(result.stats.steps);
  // Stable: it finished and no spring stretched past 20 % (the cloth at small steps stays near
  // 10 %; an unstable run grows without bound, and just below the limit it already swells).
  run.finished = result.ok();
  run.stable = run.finished && run.stretch < 0.2;
  return run;
}

double nsPerParticleEvaluation(int n) {
  phase::Scene scene = clothScene(n, "rk4", 1e-3, 1);
  std::vector<double> X(scene.system->dimension()), dX(X.size());
  scene.system->getState(X);
  const int repeats = std::max(20, 2'000'000 / (n * n));
  const auto start = Clock::now();
  for (int k = 0; k < repeats; ++k)
    scene.system->evaluateDerivatives(X, 0.0, dX);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return seconds * 1e9 / (static_cast<double>(repeats) * n * n);
}

/// The largest step (to 5 %) at which rk4 keeps the falling cloth stable for 0.5 s.
double largestStableStep(int n) {
  double stable = 0, unstable = 1.0 / 60;
  if (simulate(n, "rk4", unstable, 0.5).stable) return unstable;
  double h = unstable;
  while (!simulate(n, "rk4", h, 0.5).stable) {
    unstable = h;
    h /= 2;
  }
  stable = h;
  while (unstable / stable > 1.05) {
    const double mid = std::sqrt(stable * unstable);
    (simulate(n, "rk4", mid, 0.5).stable ? stable : unstable) = mid;
  }
  return stable;
}

bool hasMethod(const std::string& name) {
  try {
    (void)phase::makeStepper(name);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

struct ContactRun {
  double wallPerSecond = 0;
  double stretch = 0, stretchLate = 0;                 // whole run, second second
  double iterations = 0, iterationsLate = 0;           // CG per step
  std::uint64_t projections = 0, projectionsLate = 0;  // fail-safe particle projections
};

/// The fail-safe projections of the last step: the particle system's counter where it has
/// one (SceneRunStats::contacts counts the contacts of the solve too), else, on main, all of
/// SceneRunStats::contacts (the projection was all the contact handling there).
template <class System>
std::uint64_t failSafe(const System& system, std::uint64_t stepContacts, std::uint64_t& last) {
  if constexpr (requires { system.contactStats().failSafeProjections; }) {
    const std::uint64_t now = system.contactStats().failSafeProjections;
    const std::uint64_t since = now - last;
    last = now;
    return since;
  } else {
    (void)last;
    return stepContacts;
  }
}

ContactRun contactRun(phase::Scene scene, double duration) {
  const double h = 1.0 / 60;
  auto stepper = phase::makeStepper("baraff_witkin");
  const auto* bw = dynamic_cast<const phase::BaraffWitkin*>(stepper.get());
  ContactRun run;
  const int steps = static_cast<int>(std::lround(duration / h));
  const int late = steps / 2;
  std::uint64_t iterations = 0, iterationsLate = 0, lastFailSafe = 0;
  const auto start = Clock::now();
  for (int k = 0; k < steps; ++k) {
    const phase::SceneStep step = phase::stepScene(scene, *stepper, k * h, (k + 1) * h);
    if (!step.finite) throw std::runtime_error("diverged");
    const double stretch = maxStretch(*scene.particles, scene.particles->state());
    run.stretch = std::max(run.stretch, stretch);
    const std::uint64_t projections = failSafe(*scene.particles, step.scene.contacts, lastFailSafe);
    run.projections += projections;
    iterations += static_cast<std::uint64_t>(bw->lastIterations());
    if (k >= late) {
      run.stretchLate = std::max(run.stretchLate, stretch);
      run.projectionsLate += projections;
      iterationsLate += static_cast<std::uint64_t>(bw->lastIterations());
    }
  }
  run.wallPerSecond = std::chrono::duration<double>(Clock::now() - start).count() / duration;
  run.iterations = static_cast<double>(iterations) / steps;
  run.iterationsLate = static_cast<double>(iterationsLate) / (steps - late);
  return run;
}

int contactScenes(const std::vector<std::string>& files) {
  fmt::print(
      "| scene | wall s / sim s | CG it / step | late CG it / step | max stretch | late max "
      "stretch | fail-safe projections | late fail-safe |\n");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& file : files) {
    const ContactRun r = contactRun(phase::loadScene(file), 2.0);
    fmt::print("| {} | {:.3g} | {:.1f} | {:.1f} | {:.1f} % | {:.1f} % | {} | {} |\n", file,
               r.wallPerSecond, r.iterations, r.iterationsLate, 100 * r.stretch,
               100 * r.stretchLate, r.projections, r.projectionsLate);
    std::fflush(stdout);
  }
  return 0;
}

int contactTable(const std::vector<int>& sizes) {
  fmt::print(
      "| case | wall s / sim s | CG it / step | late CG it / step | max stretch | late max "
      "stretch | fail-safe projections | late fail-safe |\n");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int n : sizes) {
    for (bool limit : {false, true}) {
      const ContactRun r = contactRun(clothScene(n, "baraff_witkin", 1.0 / 60, 2.0, limit), 2.0);
      fmt::print("| bench {}x{}{} | {:.3g} | {:.1f} | {:.1f} | {:.1f} % | {:.1f} % | {} | {} |\n",
                 n, n, limit ? "" : ", no strain limit", r.wallPerSecond, r.iterations,
                 r.iterationsLate, 100 * r.stretch, 100 * r.stretchLate, r.projections,
                 r.projectionsLate);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{32, 64, 128};
  if (argc > 2 && std::string(argv[1]) == "contacts" && std::string(argv[2]).ends_with(".toml")) {
    return contactScenes(std::vector<std::string>(argv + 2, argv + argc));
  }
  if (argc > 1 && std::string(argv[1]) == "contacts") {
    std::vector<int> n;
    for (int k = 2; k < argc; ++k)
      n.push_back(std::atoi(argv[k]));
    return contactTable(n.empty() ? std::vector<int>{32, 64, 100} : n);
  }
  if (argc > 1) sizes = {std::atoi(argv[1])};
  fmt::print(
      "| n x n | ns / particle / f | rk4 largest stable h (s) | rk4 wall s per sim s | "
      "rk4 max stretch | baraff_witkin h = 1/60: wall s per sim s | real-time factor | "
      "CG iterations per step | max stretch |\n");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int n : sizes) {
    const double ns = nsPerParticleEvaluation(n);
    const double h = largestStableStep(n);
    const Run rk4 = simulate(n, "rk4", h, 1.0);
    std::string implicit = "not built", implicitStretch = "-", factor = "-", iterations = "-";
    if (hasMethod("baraff_witkin")) {
      const Run bw = simulate(n, "baraff_witkin", 1.0 / 60, 1.0);
      // Reported whenever it finishes: the stretch column says how well it held the cloth.
      implicit = bw.finished ? fmt::format("{:.3g}", bw.wallPerSecond) : "failed";
      factor = bw.finished ? fmt::format("{:.2f}x", 1.0 / bw.wallPerSecond) : "-";
      iterations = fmt::format("{:.1f}", bw.iterationsPerStep);
      implicitStretch = fmt::format("{:.1f} %", 100 * bw.stretch);
    }
    fmt::print("| {}x{} | {:.1f} | {:.3g} | {:.3g} | {:.1f} % | {} | {} | {} | {} |\n", n, n, ns, h,
               rk4.wallPerSecond, 100 * rk4.stretch, implicit, factor, iterations, implicitStretch);
    std::fflush(stdout);
  }
  return 0;
}
