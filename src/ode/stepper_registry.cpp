// The name -> method table behind makeStepper, filled by each family of methods.
#include <cmath>
#include <stdexcept>
#include <string>

#include "phase/ode/number_format.hpp"
#include "phase/ode/stepper.hpp"
#include "stepper_families.hpp"

namespace phase {
namespace {

const std::vector<detail::StepperEntry>& registry() {
  static const std::vector<detail::StepperEntry> entries = [] {
    std::vector<detail::StepperEntry> all;
    detail::addExplicitSteppers(all);
    detail::addSymplecticSteppers(all);
    detail::addImplicitSteppers(all);
    detail::addRosenbrockSteppers(all);
    detail::addBaraffWitkinSteppers(all);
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
  for (const auto& e : registry())
    valid += (valid.empty() ? "" : ", ") + e.info.name;
  throw std::invalid_argument("unknown integrator '" + std::string(name) +
                              "'; valid integrators: " + valid);
}

std::vector<std::string> stepperNames() {
  std::vector<std::string> names;
  for (const auto& e : registry())
    names.push_back(e.info.name);
  return names;
}

const std::vector<StepperInfo>& stepperInfos() {
  static const std::vector<StepperInfo> infos = [] {
    std::vector<StepperInfo> all;
    for (const auto& e : registry())
      all.push_back(e.info);
    return all;
  }();
  return infos;
}

bool isAdaptive(std::string_view name) {
  for (const auto& e : registry()) {
    if (e.info.name == name) return e.info.adaptive;
  }
  return false;
}

void requireStepSize(double h) {
  if (!std::isfinite(h) || h == 0.0) {
    throw std::invalid_argument("step size must be finite and non-zero, got " + formatNumber(h));
  }
}

}  // namespace phase
