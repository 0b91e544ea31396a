// 1 against 2 threads (phase::setThreads) on the scenes issue 16 names: the 100 x 100 cloth
// with baraff_witkin at h = 1/60 s (its default Gauss–Seidel preconditioner, and block_diagonal,
// whose CG is all products and vector operations), and a smoke plume of many live particles
// (the smoke scene's emitter, buoyancy, drag and curl-noise turbulence) with rk4. Each run is
// repeated and the fastest kept: the machine may be shared. A plain program: it prints a
// Markdown table. Usage: phase_bench_threads [REPEATS]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "cloth_on_sphere.hpp"
#include "phase/ode/threads.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::string clothScene(const std::string& preconditioner) {
  return fmt::format(R"(
[simulation]
integrator = "baraff_witkin"
dt = {}
duration = 1
fps = 30
options = {{ preconditioner = "{}" }}

)",
                     1.0 / 60, preconditioner) +
         clothOnSphereToml(100);
}

// The smoke scene (scenes/smoke.toml) with its emitter turned up: `rate` particles per second
// for `duration` s, none expiring, so the plume ends with rate * duration live particles.
std::string smokeScene(double rate, double duration) {
  return fmt::format(R"(
[simulation]
integrator = "rk4"
dt = 0.005
duration = {}
fps = 30

[gravity]
enabled = false

[[emitter]]
position = [0, 0, 0]
radius = 0.05
rate = {}
lifetime = 100
velocity = [0, 0.5, 0]
spread = 0.2
mass = 0.001

[buoyancy]
acceleration = [0, 2, 0]

[drag]
coefficient = 0.005

[turbulence]
speed = 0.5
scale = 0.6
coefficient = 0.005
)",
                     duration, rate);
}

/// Fastest wall time of `repeats` runs of the scene on `threads` threads, and the final state.
double fastest(const std::string& text, int threads, int repeats, std::vector<double>& state,
               std::size_t& particles) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    phase::Scene scene = phase::parseScene(text, "bench");
    scene.settings.threads = threads;
    const auto start = Clock::now();
    const auto result = phase::runScene(scene, {});
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (result.status == phase::IntegrateStatus::failed) {
      fmt::print(stderr, "run failed: {}\n", result.message);
      std::exit(1);
    }
    best = std::min(best, wall);
    state.resize(scene.system->dimension());
    scene.system->getState(state);
    particles = scene.system->dimension() / 6;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  struct Case {
    std::string name, text;
  };
  const std::vector<Case> cases = {
      {"cloth 100x100, baraff_witkin, 60 steps (symmetric_gauss_seidel)",
       clothScene("symmetric_gauss_seidel")},
      {"cloth 100x100, baraff_witkin, 60 steps (block_diagonal)", clothScene("block_diagonal")},
      {"smoke, rk4, 100 steps to 2e5 live particles", smokeScene(4e5, 0.5)},
  };
  fmt::print("{} cores; fastest of {} runs\n\n", phase::hardwareThreads(), repeats);
  fmt::print(
      "| scene | particles at the end | 1 thread s | 2 threads s | speed-up | same state |\n");
  fmt::print("|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    std::vector<double> one, two;
    std::size_t particles = 0;
    const double t1 = fastest(c.text, 1, repeats, one, particles);
    const double t2 = fastest(c.text, 2, repeats, two, particles);
    fmt::print("| {} | {} | {:.3f} | {:.3f} | {:.2f} | {} |\n", c.name, particles, t1, t2, t1 / t2,
               one == two ? "yes" : "NO");
  }
}
