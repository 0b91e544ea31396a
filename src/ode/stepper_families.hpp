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

/// symplecticMethods(), run by SymplecticStepper (second-order systems only).
void addSymplecticSteppers(std::vector<StepperEntry>& registry);

/// backward_euler, implicit_midpoint, crank_nicolson, bdf2 with default ImplicitOptions.
void addImplicitSteppers(std::vector<StepperEntry>& registry);

/// rosenbrock23 and rodas4.
void addRosenbrockSteppers(std::vector<StepperEntry>& registry);

/// baraff_witkin (mechanical systems only).
void addBaraffWitkinSteppers(std::vector<StepperEntry>& registry);

}  // namespace phase::detail
