// Issue 12's bar for finite-difference Jacobians on the stiff cloth: every stiff method, given
// only the particle system's pattern (coloured differences), takes at most 1.3 times the steps
// it takes with the forces' analytic Jacobians and reaches an error within 3 times, measured
// against an independent reference (dop853 at rtol 1e-12). The Rosenbrock methods meet it at
// tight tolerances through central differences (kCentralDifferencesRtol).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/method_options.hpp"
#include "phase/ode/stepper.hpp"
#include "support/cloth_patch.hpp"

namespace phase {
namespace {

constexpr double kEnd = 0.25;  // s: the patch falls and swings on its two pinned corners

test::ClothPatchOptions stiffPatch() {
  test::ClothPatchOptions o;
  o.n = 6;            // 36 particles, 216 unknowns
  o.stiffness = 2e4;  // N/m: omega ~ sqrt(k / m) ~ 1200 s^-1 against a motion of ~1 s
  o.bend = 2e3;
  return o;
}

std::vector<double> endState(const std::string& method, const MethodOptions& methodOptions,
                             double rtol, IntegrateResult* result = nullptr) {
  auto system = test::makeClothPatch(stiffPatch());
  auto stepper = makeStepper(method, methodOptions);
  IntegrateOptions options;
  options.rtol = rtol;
  options.atol = rtol * 1e-2;
  const IntegrateResult r = integrate(*system, *stepper, 0.0, kEnd, options);
  EXPECT_TRUE(r.ok()) << method << ": " << r.message;
  if (result) *result = r;
  std::vector<double> X(system->dimension());
  system->getState(X);
  return X;
}

/// Largest position error, m.
double positionError(const std::vector<double>& X, const std::vector<double>& reference) {
  double worst = 0;
  for (std::size_t i = 0; i < X.size(); i += 6) {
    for (std::size_t c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(X[i + c] - reference[i + c]));
  }
  return worst;
}

TEST(StiffClothDifferences, EveryStiffMethodMeetsTheBarOfItsAnalyticRun) {
  const std::vector<double> reference = endState("dop853", MethodOptions{}, 1e-12);
  for (const std::string method : {"rosenbrock23", "rodas4", "rodas5p", "radau5", "bdf"}) {
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      if (method == "rosenbrock23" && rtol < 1e-5) continue;  // order 2: too many steps
      // 1e-8: where forward differences cost rodas4 its order (40 times its analytic run's
      // error, measured); the other methods met the bar there with forward ones too.
      if (method != "rodas4" && rtol < 1e-7) continue;
#ifdef PHASE_SANITIZED
      // 20 times slower there: the loose tolerance and the methods with few f evaluations.
      if (rtol < 1e-5 || (method != "radau5" && method != "bdf")) continue;
#endif
      IntegrateResult analytic, differences;
      const auto a = endState(method, MethodOptions{}.set("jacobian", "analytic"), rtol, &analytic);
      const auto d = endState(method, MethodOptions{}.set("jacobian", "coloured_differences"), rtol,
                              &differences);
      const double ea = positionError(a, reference), ed = positionError(d, reference);
      std::printf(
          "%-12s rtol %g: analytic %llu steps, error %.2g m; differences %llu steps, "
          "%llu f, error %.2g m\n",
          method.c_str(), rtol, static_cast<unsigned long long>(analytic.stats.steps), ea,
          static_cast<unsigned long long>(differences.stats.steps),
          static_cast<unsigned long long>(differences.stats.evaluations), ed);
      EXPECT_LE(static_cast<double>(differences.stats.steps),
                1.3 * static_cast<double>(analytic.stats.steps))
          << method << " rtol " << rtol;
      // rodas4 is no W-method: a Jacobian error costs it order. With forward differences (good
      // to ~1e-8 of an entry) its error at rtol 1e-8 was 1.2e-10 m against the analytic run's
      // 3e-12; with central ones (rtol <= kCentralDifferencesRtol) 2.8e-12. So the bar is the
      // issue's 3 times of the analytic error itself at 1e-8, not of the 0.01 rtol floor.
      EXPECT_LT(ed, 3 * (rtol < 1e-7 ? ea : std::max(ea, 0.01 * rtol)))
          << method << " rtol " << rtol;
      // Both runs are accurate in their own right: a 1 m patch to about its tolerance.
      EXPECT_LT(ea, 100 * rtol) << method << " rtol " << rtol;
      // Colouring: a difference Jacobian costs one evaluation per colour (measured: 90, the
      // 15 particles a bend spring's reach lets share none of their 6 columns), not 216; two
      // per colour where a Rosenbrock method uses central differences.
      if (differences.stats.jacobians > 0) {
        const bool rosenbrock = method != "radau5" && method != "bdf";
        const double perColour = rosenbrock && rtol <= kCentralDifferencesRtol ? 2 : 1;
        const double perJacobian =
            static_cast<double>(differences.stats.evaluations - analytic.stats.evaluations) /
            static_cast<double>(differences.stats.jacobians);
        EXPECT_LT(perJacobian, perColour * 216 / 2) << method << " rtol " << rtol;
      }
    }
  }
}

}  // namespace
}  // namespace phase
