// Empirical order of convergence of every stepper, within 0.15 of its theoretical order (0.35 for
// order 9), on the lecture's circle and on a particle harmonic oscillator.
#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/systems/circle.hpp"

namespace phase {
namespace {

constexpr double kT = 2.0;

double circleError(const std::string& method, double h) {
  CircleSystem circle;
  IntegrateOptions options;
  options.method = method;
  options.dt = h;
  options.adaptive = false;  // the embedded pairs too take fixed steps here
  EXPECT_TRUE(integrate(circle, 0.0, kT, options).ok());
  std::vector<double> X(3), exact(3);
  circle.getState(X);
  circle.exactState(kT, exact);
  return std::hypot(X[0] - exact[0], X[1] - exact[1]);
}

// A 2 kg particle on a zero-rest-length spring of stiffness 8 N/m: omega = 2, x = cos(2t).
double oscillatorError(const std::string& method, double h) {
  ParticleSystem system;
  system.addParticle({Vec3(1, 0, 0), Vec3::Zero(), 2.0, false});
  system.addForce(std::make_unique<AnchorSpring>(0, Vec3::Zero(), 8.0, 0.0, 0.0));
  IntegrateOptions options;
  options.method = method;
  options.dt = h;
  options.adaptive = false;  // the embedded pairs too take fixed steps here
  EXPECT_TRUE(integrate(system, 0.0, kT, options).ok());
  const auto p = system.particle(0);
  return std::hypot(p.position.x() - std::cos(2 * kT), p.velocity.x() + 2 * std::sin(2 * kT));
}

double observedOrder(double (*error)(const std::string&, double), const std::string& method,
                     double h) {
  return std::log2(error(method, h) / error(method, h / 2));
}

/// The coarser of the two steps: `base` for methods up to order 4; higher orders need larger
/// steps so that both errors stay well above rounding (1e-16 per step).
double stepFor(const StepperInfo& info, double base) {
  if (info.order <= 4) return base;
  // rodas5p is of order 6 on linear problems (its stability function matches e^z to z^6:
  // b (alpha + Gamma)^5 1 = 1/720 holds), so its errors reach rounding (its coefficients
  // reach 112 / h) at 5x the base step: measured at 10x, against order 6.
  if (info.name == "rodas5p") return 10 * base;
  return info.order <= 5 ? 5 * base : 40 * base;
}

/// Within 0.15 of the order, except order 9 (vern9): its rate settles from above and meets
/// rounding before it has, 9.9 then 9.3 on the circle for h = 1 -> 0.5 -> 0.25 and 8.2 (rounding)
/// below, so the margin there is 0.35.
double marginFor(int order) {
  return order >= 9 ? 0.35 : 0.15;
}

/// bdf at a fixed step starts at order 1 and raises its order from its own estimates, so its
/// global error keeps the O(h^2) of the start; its orders are measured one by one, with
/// max_order pinned, in tests/ode/bdf_test.cpp.
bool variableOrder(const StepperInfo& info) {
  return info.name == "bdf";
}

void expectOrder(double p, const StepperInfo& info) {
  const int order = info.name == "rodas5p" ? 6 : info.order;  // see stepFor
  EXPECT_NEAR(p, order, marginFor(order)) << info.name;
}

TEST(Convergence, EveryStepperOnTheCircle) {
  for (const auto& info : stepperInfos()) {
    if (!info.needs.empty()) continue;  // the circle is first-order only
    if (variableOrder(info)) continue;
    const double p = observedOrder(circleError, info.name, stepFor(info, 0.01));
    expectOrder(p, info);
  }
}

TEST(Convergence, EveryStepperOnAParticleOscillator) {
  for (const auto& info : stepperInfos()) {
    if (variableOrder(info)) continue;
    const double p = observedOrder(oscillatorError, info.name, stepFor(info, 0.005));
    expectOrder(p, info);
  }
}

}  // namespace
}  // namespace phase
