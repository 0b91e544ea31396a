#pragma once
// Private to src/ode: each family of methods adds its entries to the makeStepper registry.
#include <functional>
#include <memory>
#include <vector>

#include "phase/ode/stepper.hpp"

namespace phase::detail {

struct StepperEntry {
  StepperInfo info;
  std::function<std::unique_ptr<Stepper>()> make;
};

/// Every ButcherTableau of explicitTableaux(), run by ExplicitRungeKutta.
void addExplicitSteppers(std::vector<StepperEntry>& registry);

}  // namespace phase::detail
