// `phase systems`: the built-in systems, their parameters with defaults, and the integrators
// with their settings and defaults.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include "commands.hpp"
#include "phase/ode/stepper.hpp"

namespace phase::cli {

int systemsCommand(std::ostream& out) {
  fmt::print(out, "Systems (phase run SYSTEM --set name=value):\n");
  for (const SystemSpec& spec : builtinSystems()) {
    fmt::print(out, "\n  {}{}: {}\n", spec.name, spec.name == kDefaultSystem ? " (default)" : "",
               spec.description);
    for (const ParameterSpec& p : spec.parameters) {
      fmt::print(out, "    {:<10} = {:<8} {}\n", p.name, p.defaultValue, p.description);
    }
  }
  fmt::print(out, "\nIntegrators (--integrator NAME; settings --option NAME=VALUE, default {}):\n",
             kDefaultIntegrator);
  for (const StepperInfo& info : stepperInfos()) {
    fmt::print(out, "  {:<12} {}{}\n", info.name, info.description,
               info.name == kDefaultIntegrator ? " (default)" : "");
    for (const MethodOptionSpec& o : info.options)
      fmt::print(out, "    {:<18} = {:<10} {}\n", o.name, o.defaultValue, o.description);
  }
  return 0;
}

}  // namespace phase::cli
