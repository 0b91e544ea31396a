// An outside program written as the README shows: it must compile against the installed
// library and give the right numbers.
#include <cmath>
#include <cstdio>
#include <phase/phase.hpp>

int main() {
  // y' = -y from y(0) = 1 to t = 1 with rk4: y(1) = e^-1.
  auto decay = phase::makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) { dy[0] = -y[0]; }, {1.0});
  phase::IntegrateOptions options;
  options.method = "rk4";
  options.dt = 0.01;
  const auto result = phase::integrate(decay, 0.0, 1.0, options);
  const double error = std::abs(decay.state()[0] - std::exp(-1.0));
  std::printf("y(1) error %.3g after %llu steps\n", error,
              static_cast<unsigned long long>(result.stats.steps));

  // The README's particle example: a pinned particle and a bob on a spring under gravity.
  phase::ParticleSystem system;
  system.addParticle({.position = {0, 0, 0}, .mass = 1, .pinned = true});
  system.addParticle({.position = {1, 0, 0}, .mass = 1});
  auto& springs = system.addForce(std::make_unique<phase::Springs>());
  springs.add({.i = 0, .j = 1, .stiffness = 100, .damping = 0.1, .restLength = 1});
  system.addForce(std::make_unique<phase::Gravity>());
  int frames = 0;
  options.dt = 1e-3;
  options.outputTimes = {0.5, 1.0};
  options.observer = [&](double, std::span<const double>) { ++frames; };
  const auto swing = phase::integrate(system, 0.0, 1.0, options);
  const bool fell = system.particle(1).position.y() < -0.5;
  std::printf("bob at y = %.3f after %d frames\n", system.particle(1).position.y(), frames);
  return result.ok() && error < 1e-9 && swing.ok() && frames == 2 && fell ? 0 : 1;
}
