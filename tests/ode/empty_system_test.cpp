// A system with no components (a smoke scene before its first particle is born) integrates with
// every method: nothing to do, no NaN from a norm over zero components.
#include <gtest/gtest.h>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {
namespace {

TEST(EmptySystem, EveryMethodIntegratesIt) {
  for (const StepperInfo& info : stepperInfos()) {
    if (!info.needs.empty()) continue;  // a plain OdeSystem
    auto system = makeOdeSystem([](std::span<const double>, double, std::span<double>) {}, {});
    IntegrateOptions options;
    options.method = info.name;
    options.dt = 0.01;
    const IntegrateResult r = integrate(system, 0.0, 0.1, options);
    EXPECT_TRUE(r.ok()) << info.name << ": " << r.message;
    EXPECT_EQ(r.t, 0.1) << info.name;
  }
}

}  // namespace
}  // namespace phase
