#pragma once
// The method registries as lists of test parameters, so that a test over "every embedded pair"
// or "every method that needs a second-order system" picks up a new method without being
// edited, and what such tests derive from a method's declared order alone.
#include <gtest/gtest.h>

#include <cctype>
#include <string>
#include <vector>

#include "phase/ode/stepper.hpp"
#include "phase/ode/tableau.hpp"

namespace phase::test {

/// The name of every built-in explicit tableau (explicitTableaux()), in registry order.
inline std::vector<std::string> tableauNames() {
  std::vector<std::string> names;
  for (const auto& t : explicitTableaux())
    names.push_back(t.name);
  return names;
}

/// The name of every embedded pair: each built-in explicit tableau with an embedded error
/// estimate (ButcherTableau::bEmbedded), the explicit methods the adaptive driver runs.
inline std::vector<std::string> embeddedPairNames() {
  std::vector<std::string> names;
  for (const auto& t : explicitTableaux())
    if (!t.bEmbedded.empty()) names.push_back(t.name);
  return names;
}

/// The name of every registered method (stepperInfos()) for which keep(info) is true.
template <class Keep>
std::vector<std::string> stepperNamesWhere(Keep keep) {
  std::vector<std::string> names;
  for (const auto& info : stepperInfos())
    if (keep(info)) names.push_back(info.name);
  return names;
}

/// A method name as the name of its test instance (letters, digits and '_' only).
struct MethodName {
  std::string operator()(const testing::TestParamInfo<std::string>& info) const {
    std::string name = info.param;
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
  }
};

/// The step for one step from the pericenter of the Kepler orbit of eccentricity 0.3 whose
/// local error, at h and at h/4, should show a method's order: as large as keeps both errors
/// in the asymptotic range and far above rounding for a method of order `order`. Measured on
/// the built-in pairs (bs3 0.05; dopri5, tsit5 0.025; vern7, dop853 0.2; vern9 0.8); an
/// order none of them has takes the step of the next higher order one has (4: 5's, 6: 7's),
/// above 9 vern9's.
inline double keplerLocalErrorStep(int order) {
  if (order <= 3) return 0.05;
  if (order <= 5) return 0.025;
  if (order <= 8) return 0.2;
  return 0.8;
}

}  // namespace phase::test
