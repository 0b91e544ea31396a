// The name -> method table behind makeStepper. Explicit methods come from their tableaux; a
// method family of another kind adds its entries to `registry()`.
#include <cmath>
#include <functional>
#include <stdexcept>

#include "phase/ode/explicit_rk.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/tableau.hpp"

namespace phase {
namespace {

struct Entry {
  StepperInfo info;
  std::function<std::unique_ptr<Stepper>()> make;
};

std::string describe(const ButcherTableau& t) {
  return "explicit Runge-Kutta, " + std::to_string(t.stages) + " stage" +
         (t.stages == 1 ? "" : "s") + ", order " + std::to_string(t.order);
}

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> all;
    for (const auto& t : explicitTableaux()) {
      const ButcherTableau* tableau = &t;
      all.push_back({{t.name, t.order, describe(t)},
                     [tableau] { return std::make_unique<ExplicitRungeKutta>(*tableau); }});
    }
    return all;
  }();
  return entries;
}

}  // namespace

std::unique_ptr<Stepper> makeStepper(std::string_view name) {
  for (const auto& e : registry()) {
    if (e.info.name == name) return e.make();
  }
  std::string valid;
  for (const auto& e : registry()) valid += (valid.empty() ? "" : ", ") + e.info.name;
  throw std::invalid_argument("unknown integrator '" + std::string(name) +
                              "'; valid integrators: " + valid);
}

std::vector<std::string> stepperNames() {
  std::vector<std::string> names;
  for (const auto& e : registry()) names.push_back(e.info.name);
  return names;
}

const std::vector<StepperInfo>& stepperInfos() {
  static const std::vector<StepperInfo> infos = [] {
    std::vector<StepperInfo> all;
    for (const auto& e : registry()) all.push_back(e.info);
    return all;
  }();
  return infos;
}

void requireStepSize(double h) {
  if (!std::isfinite(h) || h == 0.0) {
    throw std::invalid_argument("step size must be finite and non-zero, got " +
                                std::to_string(h));
  }
}

}  // namespace phase
