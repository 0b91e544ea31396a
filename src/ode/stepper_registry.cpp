// The name -> method table behind makeStepper, filled by each family of methods.
#include <cmath>
#include <stdexcept>
#include <string>

#include "common_options.hpp"
#include "phase/ode/error_controlled.hpp"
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
    detail::addBdfSteppers(all);
    detail::addRadauSteppers(all);
    detail::addBaraffWitkinSteppers(all);
    detail::addAutoSteppers(all);
    // Every error-controlled method takes the controller's settings, its own as defaults.
    // auto builds its methods through makeStepper, not usable yet: it takes its explicit
    // method's (dopri5's, the first it runs), which then apply to both of its methods.
    ControllerSettings explicitDefaults;
    for (auto& e : all) {
      if (!e.info.adaptive) continue;
      if (e.info.name == "auto") {
        e.info.options = detail::joined(std::move(e.info.options),
                                        detail::controllerOptionSpecs(explicitDefaults));
        continue;
      }
      const auto method = e.make({});
      const auto& controlled = dynamic_cast<const ErrorControlledStepper&>(*method);
      if (e.info.name == "dopri5") explicitDefaults = controlled.controller();
      if (controlled.choosesOwnSteps()) continue;  // bdf: no controller to configure
      e.info.options = detail::joined(std::move(e.info.options),
                                      detail::controllerOptionSpecs(controlled.controller()));
    }
    return all;
  }();
  return entries;
}

const detail::StepperEntry& entry(std::string_view name) {
  for (const auto& e : registry()) {
    if (e.info.name == name) return e;
  }
  std::string valid;
  for (const auto& e : registry())
    valid += (valid.empty() ? "" : ", ") + e.info.name;
  throw std::invalid_argument("unknown integrator '" + std::string(name) +
                              "'; valid integrators: " + valid);
}

}  // namespace

const StepperInfo& stepperInfo(std::string_view name) {
  return entry(name).info;
}

std::unique_ptr<Stepper> makeStepper(std::string_view name, const MethodOptions& options) {
  const detail::StepperEntry& e = entry(name);
  for (const auto& [key, value] : options.values) {
    bool known = false;
    for (const auto& spec : e.info.options)
      known = known || spec.name == key;
    if (!known) {
      throw std::invalid_argument("integrator '" + e.info.name + "' has no option '" + key +
                                  "'; its options: " + describeOptions(e.info.options));
    }
  }
  auto stepper = e.make(options);
  if (auto* controlled = dynamic_cast<ErrorControlledStepper*>(stepper.get());
      controlled != nullptr && e.info.adaptive) {
    const detail::OptionReader r(e.info.name, options);
    const ControllerSettings chosen = detail::readController(r, controlled->controller());
    if (!options.only(detail::controllerOptionSpecs(chosen)).empty())
      controlled->setController(chosen);
  }
  return stepper;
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
