// Cloth self-collision's cost: the bench's n x n cloth dropped on the ball (cloth_on_sphere.hpp)
// under baraff_witkin at h = 1/60 s, stepped by hand as runScene steps it (stepScene), without
// and with `self_collision = true`, in one run: wall per simulated second, the share of the
// step, of the between-step actions and, within self-collision, of its proximity phase, its
// continuous passes and its impact zones; and the counts behind them. Prints a Markdown table.
//
// phase_bench_self_collision [n [seconds]]   (defaults: 100, 2)
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>

#include "cloth_on_sphere.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

void run(int n, double duration, bool selfCollision) {
  const std::string text = fmt::format(R"(
[simulation]
integrator = "baraff_witkin"
dt = {}
duration = {}
fps = 60
)",
                                       1.0 / 60, duration) +
                           clothOnSphereToml(n, selfCollision ? "self_collision = true" : "");
  phase::Scene scene = phase::parseScene(text, "bench");
  auto stepper = phase::makeStepper("baraff_witkin", scene.settings.options);
  const double h = 1.0 / 60;
  const auto steps = static_cast<int>(std::lround(duration / h));
  double stepWall = 0, actWall = 0;
  phase::SelfCollisionStats self;
  phase::SceneRunStats acted;
  const Clock::time_point start = Clock::now();
  for (int k = 0; k < steps; ++k) {
    const double t0 = k * h, t1 = (k + 1) * h;
    Clock::time_point a = Clock::now();
    stepper->step(*scene.system, t0, h);
    stepWall += since(a);
    a = Clock::now();
    // actBetweenSteps with the self-collision's own figures: the same calls in the same order.
    acted.contacts += scene.colliders.resolve(*scene.particles, t1);
    const phase::StrainLimitStats limited = scene.particles->limitStrain();
    acted.strainCorrections += limited.corrections;
    if (!scene.particles->selfCollision().empty())
      self += scene.particles->resolveSelfCollisions(h);
    actWall += since(a);
    stepper->reset();
  }
  const double wall = since(start);
  fmt::print(
      "| {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} / {:.3f} | {:.1f} | {:.1f} | "
      "{:.2f} | {} ({}) | {} |\n",
      n, selfCollision ? "on" : "off", wall / duration, stepWall / duration, actWall / duration,
      self.collisionSeconds / duration, self.zoneSeconds / duration,
      static_cast<double>(self.proximityImpulses) / steps,
      static_cast<double>(self.collisionImpulses) / steps,
      static_cast<double>(self.collisionPasses) / steps, self.impactZoneSteps,
      self.largestImpactZone, self.broadPhaseWalks);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 100;
  const double duration = argc > 2 ? std::atof(argv[2]) : 2.0;
  fmt::print(
      "| n | self_collision | wall / sim s | step | between steps | proximity + CCD / zones | "
      "proximity impulses / step | collision impulses / step | passes / step | zone steps "
      "(largest zone) | broad-phase walks |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  run(n, duration, false);
  run(n, duration, true);
}
