// An outside program that uses the solver side alone and links phase::ode only: the
// lecture's circle f(x, y) = (-y, x) with dopri5, against its exact solution.
#include <cmath>
#include <cstdio>
#include <phase/ode/integrate.hpp>
#include <phase/ode/ode_system.hpp>

int main() {
  auto circle = phase::makeOdeSystem(
      [](std::span<const double> X, double, std::span<double> dX) {
        dX[0] = -X[1];
        dX[1] = X[0];
      },
      {1.0, 0.0});
  phase::IntegrateOptions options;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  const auto result = phase::integrate(circle, 0.0, 1.0, options);
  const double error =
      std::hypot(circle.state()[0] - std::cos(1.0), circle.state()[1] - std::sin(1.0));
  std::printf("phase::ode alone: circle error %.3g after %llu steps\n", error,
              static_cast<unsigned long long>(result.stats.steps));
  return result.ok() && error < 1e-8 ? 0 : 1;
}
