#include <string>

#include "phase/ode/explicit_rk.hpp"
#include "phase/ode/tableau.hpp"
#include "stepper_families.hpp"

namespace phase::detail {

void addExplicitSteppers(std::vector<StepperEntry>& registry) {
  for (const auto& t : explicitTableaux()) {
    const ButcherTableau* tableau = &t;
    std::string description = "explicit Runge-Kutta, " + std::to_string(t.stages) + " stage" +
                              (t.stages == 1 ? "" : "s") + ", order " + std::to_string(t.order);
    if (!t.bEmbedded.empty()) {
      description += ", embedded order " + std::to_string(t.embeddedOrder);
    }
    registry.push_back({{t.name, t.order, description, !t.bEmbedded.empty(), "", {}},
                        [tableau](const MethodOptions&) {
                          return std::make_unique<ExplicitRungeKutta>(*tableau);
                        }});
  }
}

}  // namespace phase::detail
