#include "phase/ode/symplectic.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "phase/ode/second_order_system.hpp"
#include "stepper_families.hpp"

namespace phase {

const std::vector<SplittingMethod>& symplecticMethods() {
  // Forest & Ruth (1990) / Yoshida (1990): the triple jump theta, 1 - 2 theta, theta of
  // Stoermer–Verlet steps, theta = 1 / (2 - 2^(1/3)), written as one kick-drift sequence.
  static const double theta = 1.0 / (2.0 - std::cbrt(2.0));
  static const std::vector<SplittingMethod> methods{
      {"symplectic_euler",
       1,
       {1.0, 0.0},
       {1.0},
       "symplectic Euler (kick then drift), order 1, second-order systems"},
      {"verlet",
       2,
       {0.5, 0.5},
       {1.0},
       "velocity Verlet / Stoermer-Verlet, order 2, second-order systems"},
      {"forest_ruth",
       4,
       {theta / 2, (1 - theta) / 2, (1 - theta) / 2, theta / 2},
       {theta, 1 - 2 * theta, theta},
       "Forest-Ruth / Yoshida symplectic composition, order 4, second-order systems"},
  };
  return methods;
}

SymplecticStepper::SymplecticStepper(const SplittingMethod& method) : method_(method) {
  if (method.kick.size() != method.drift.size() + 1 || method.drift.empty()) {
    throw std::invalid_argument("splitting method '" + method.name +
                                "' needs one kick coefficient more than drift coefficients");
  }
}

void SymplecticStepper::step(OdeSystem& system, double t, double h) {
  requireStepSize(h);
  const auto* second = dynamic_cast<const SecondOrderSystem*>(&system);
  if (second == nullptr) {
    throw std::invalid_argument(
        "integrator '" + method_.name +
        "' needs a second-order system (positions and velocities, x'' = a(x, x', t)); this "
        "system is first-order only: choose a non-symplectic integrator such as rk4");
  }
  const std::size_t n = system.dimension();
  const std::size_t w = second->blockWidth();
  if (w == 0 || n % (2 * w) != 0) {
    throw std::invalid_argument("integrator '" + method_.name +
                                "': dimension is not a multiple of twice the block width");
  }
  if (x_.size() != n) {
    x_.resize(n);
    f_.resize(n);
  }
  system.getState(x_);
  double elapsed = 0;  // fraction of h drifted so far: the time of the next kick
  for (std::size_t stage = 0; stage < method_.kick.size(); ++stage) {
    const double d = method_.kick[stage];
    if (d != 0.0) {
      system.evaluateDerivatives(x_, t + elapsed * h, f_);
      ++evaluations_;
      for (std::size_t b = 0; b < n; b += 2 * w) {
        for (std::size_t c = b + w; c < b + 2 * w; ++c)
          x_[c] += d * h * f_[c];
      }
    }
    if (stage == method_.drift.size()) break;
    // Drift q += c h v: needs no evaluation of f (a fixed DOF has v = 0 and a = 0, so it
    // stays put).
    const double c = method_.drift[stage];
    for (std::size_t b = 0; b < n; b += 2 * w) {
      for (std::size_t i = b; i < b + w; ++i)
        x_[i] += c * h * x_[i + w];
    }
    elapsed += c;
  }
  system.setState(x_);
}

namespace detail {

void addSymplecticSteppers(std::vector<StepperEntry>& registry) {
  for (const auto& m : symplecticMethods()) {
    const SplittingMethod* method = &m;
    registry.push_back(
        {{m.name, m.order, m.description, false, "second-order system", {}},
         [method](const MethodOptions&) { return std::make_unique<SymplecticStepper>(*method); }});
  }
}

}  // namespace detail
}  // namespace phase
