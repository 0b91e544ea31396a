// Integrates y' = -y from y(0) = 1 to t = 1 with rk4 and checks y(1) = e^-1.
#include <cmath>
#include <cstdio>
#include <phase/phase.hpp>

int main() {
  auto system = phase::makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) { dy[0] = -y[0]; }, {1.0});
  phase::IntegrateOptions options;
  options.method = "rk4";
  options.dt = 0.01;
  const auto result = phase::integrate(system, 0.0, 1.0, options);
  const double error = std::abs(system.state()[0] - std::exp(-1.0));
  std::printf("y(1) error %.3g after %llu steps\n", error,
              static_cast<unsigned long long>(result.stats.steps));
  return result.ok() && error < 1e-9 ? 0 : 1;
}
