#pragma once
// Private to src/ode: each family of methods adds its entries to the makeStepper registry.
#include <functional>
#include <memory>
#include <vector>

#include "phase/ode/method_options.hpp"
#include "phase/ode/stepper.hpp"

namespace phase::detail {

/// A method: what the registry knows of it (info.options: the family's own settings; the
/// registry adds the controller's to every error-controlled method), and how to build it from
/// options whose names have been checked against info.options.
struct StepperEntry {
  StepperInfo info;
  std::function<std::unique_ptr<Stepper>(const MethodOptions&)> make;
};

/// Every ButcherTableau of explicitTableaux(), run by ExplicitRungeKutta.
void addExplicitSteppers(std::vector<StepperEntry>& registry);

/// symplecticMethods(), run by SymplecticStepper (second-order systems only).
void addSymplecticSteppers(std::vector<StepperEntry>& registry);

/// backward_euler, implicit_midpoint, crank_nicolson, bdf2 (ImplicitOptions as options).
void addImplicitSteppers(std::vector<StepperEntry>& registry);

/// rosenbrock23, rodas4 and rodas5p.
void addRosenbrockSteppers(std::vector<StepperEntry>& registry);

/// radau5 (RadauOptions as options).
void addRadauSteppers(std::vector<StepperEntry>& registry);

/// bdf (variable order 1-5, variable step).
void addBdfSteppers(std::vector<StepperEntry>& registry);

/// auto: an explicit pair and a stiff method, switched by a stiffness estimate.
void addAutoSteppers(std::vector<StepperEntry>& registry);

/// baraff_witkin (mechanical systems only).
void addBaraffWitkinSteppers(std::vector<StepperEntry>& registry);

}  // namespace phase::detail
