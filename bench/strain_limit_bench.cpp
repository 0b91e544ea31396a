// The cloth strain limit (docs/cloth.md): the largest stretch of a structural or shear spring
// without it and with it, and its cost per step, on the cloth bench's scene (n x n dropped on
// a ball) and the shipped cloth scenes. A plain program: it prints a Markdown table.
//
// Each case is stepped as runScene steps it (stepScene: the step, the colliders, the limiter),
// here by hand so that the limiter alone can be timed.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <string>

#include "cloth_on_sphere.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

/// Largest (length - rest) / rest over the structural and shear springs (those the limiter
/// holds; the flex springs, two structural ones long, follow).
double maxStretch(const phase::ParticleSystem& system) {
  const phase::ParticleState state(system.state(), system.masses());
  double stretch = 0;
  for (const auto& link : system.strainLimiter().links()) {
    const double length = (state.position(link.i) - state.position(link.j)).norm();
    stretch = std::max(stretch, (length - link.restLength) / link.restLength);
  }
  return stretch;
}

struct Result {
  bool ok = true;
  double stretch = 0;
  double wallPerSecond = 0;
  double limiterMicrosPerStep = 0;
  double sweepsPerStep = 0;
  double correctionsPerStep = 0;
};

/// Steps `text` (a scene without [simulation]) with `method` at h for `duration` s.
Result run(const std::string& text, const std::string& name, const std::string& method, double h,
           double duration, bool limited) {
  // Off: a limit no cloth reaches, so the limiter only checks.
  const std::string cloth = limited ? "[[cloth]]\n" : "[[cloth]]\nmax_stretch = 1e9\n";
  std::string body = text;
  for (std::size_t at = body.find("[[cloth]]\n"); at != std::string::npos;
       at = body.find("[[cloth]]\n", at + cloth.size())) {
    body.replace(at, 10, cloth);
  }
  phase::Scene scene = phase::parseScene(body, name);
  auto stepper = phase::makeStepper(method);
  Result r;
  const auto steps = static_cast<long>(std::llround(duration / h));
  double limiterSeconds = 0;
  std::uint64_t sweeps = 0, corrections = 0;
  const auto start = Clock::now();
  for (long k = 0; k < steps && r.ok; ++k) {
    const double t0 = static_cast<double>(k) * h, t1 = t0 + h;
    try {
      stepper->step(*scene.system, t0, h);
    } catch (const std::exception&) {
      r.ok = false;
      break;
    }
    const std::size_t contacts = scene.colliders.resolve(*scene.particles, t1);
    const auto before = Clock::now();
    const phase::StrainLimitStats s = scene.particles->limitStrain();
    limiterSeconds += std::chrono::duration<double>(Clock::now() - before).count();
    sweeps += s.sweeps;
    corrections += s.corrections;
    if (contacts + s.corrections > 0) stepper->reset();
    r.stretch = std::max(r.stretch, maxStretch(*scene.particles));
    if (!std::isfinite(r.stretch)) r.ok = false;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  r.wallPerSecond = wall / duration;
  r.limiterMicrosPerStep = 1e6 * limiterSeconds / static_cast<double>(steps);
  r.sweepsPerStep = static_cast<double>(sweeps) / static_cast<double>(steps);
  r.correctionsPerStep = static_cast<double>(corrections) / static_cast<double>(steps);
  return r;
}

std::string withoutSimulation(const std::string& path) {
  // A shipped scene's own [simulation] table is dropped: this program sets method and step.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;)
    text.append(buffer, n);
  std::fclose(f);
  const std::size_t begin = text.find("[simulation]");
  if (begin != std::string::npos) {
    const std::size_t end = text.find("\n[", begin + 1);
    text.erase(begin, end == std::string::npos ? std::string::npos : end + 1 - begin);
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scenes = argc > 1 ? argv[1] : "scenes";
  struct Case {
    std::string name, text, method;
    double h, duration;
  };
  std::vector<Case> cases;
  for (int n : {32, 64, 100}) {
    cases.push_back(
        {fmt::format("bench {}x{}", n, n), clothOnSphereToml(n), "baraff_witkin", 1.0 / 60, 2.0});
  }
  for (const char* file : {"swinging-ball", "flag", "cloth-on-sphere"}) {
    const std::string text = withoutSimulation(scenes + "/" + file + ".toml");
    cases.push_back({file, text, "rk4", 1e-3, 2.0});
    cases.push_back({file, text, "baraff_witkin", 1.0 / 60, 2.0});
  }
  fmt::print(
      "| scene | method, h | max stretch without limit | with max_stretch = 0.1 | "
      "limiter us / step | sweeps / step | corrections / step | wall s / sim s without | "
      "with |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Case& c : cases) {
    const Result off = run(c.text, c.name, c.method, c.h, c.duration, false);
    const Result on = run(c.text, c.name, c.method, c.h, c.duration, true);
    const auto pct = [](const Result& r) {
      return r.ok ? fmt::format("{:.1f} %", 100 * r.stretch) : std::string("failed");
    };
    fmt::print("| {} | {}, {:.3g} s | {} | {} | {:.0f} | {:.2f} | {:.0f} | {:.3g} | {:.3g} |\n",
               c.name, c.method, c.h, pct(off), pct(on), on.limiterMicrosPerStep, on.sweepsPerStep,
               on.correctionsPerStep, off.wallPerSecond, on.wallPerSecond);
    std::fflush(stdout);
  }
  return 0;
}
