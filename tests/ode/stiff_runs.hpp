#pragma once
// The four stiff reference problems run through phase::integrate with one method, with the
// analytic Jacobian or with differences: the error against tests/data (VDPOL: the published
// value) and the work, for the tests of rodas5p and radau5 and for docs/stiff.md's tables.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/method_options.hpp"
#include "stiff_problems.hpp"
#include "support/reference.hpp"

namespace phase::test {

struct StiffRun {
  IntegrateResult result;
  double error = 0;  ///< worst relative error of any component at the end
  double seconds = 0;
};

inline const std::vector<std::string>& stiffProblemNames() {
  static const std::vector<std::string> names{"robertson", "hires", "orego", "vdpol"};
  return names;
}

template <class System>
StiffRun runStiff(System system, const std::string& method, const char* jacobian, double t1,
                  double rtol, std::vector<double> atol, std::span<const double> reference) {
  auto stepper = makeStepper(method, MethodOptions{}.set("jacobian", jacobian));
  IntegrateOptions options;
  options.rtol = rtol;
  options.atolPerComponent = std::move(atol);
  options.maxSteps = 200'000;
  StiffRun run;
  const auto start = std::chrono::steady_clock::now();
  run.result = integrate(system, *stepper, 0.0, t1, options);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<double> y(system.dimension());
  system.getState(y);
  for (std::size_t i = 0; i < y.size(); ++i)
    run.error = std::max(run.error, std::abs(y[i] - reference[i]) / std::abs(reference[i]));
  return run;
}

/// `problem` (one of stiffProblemNames()) with the tolerances of tests/ode/stiff_test.cpp.
inline StiffRun runStiffProblem(const std::string& problem, const std::string& method, double rtol,
                                bool analytic) {
  const char* jacobian = analytic ? "analytic" : "dense_differences";
  if (problem == "robertson") {
    const auto reference = referenceArray({"robertson", "y_end"});
    const std::vector<double> atol{rtol * 1e-10, rtol * 1e-16, rtol * 1e-4};
    return analytic ? runStiff(Robertson(), method, jacobian, 1e11, rtol, atol, reference)
                    : runStiff(robertsonWithoutJacobian(), method, jacobian, 1e11, rtol, atol,
                               reference);
  }
  if (problem == "hires") {
    const auto reference = referenceArray({"hires", "y_end"});
    const std::vector<double> atol(8, rtol * 1e-4);
    return analytic
               ? runStiff(hiresWithJacobian(), method, jacobian, 321.8122, rtol, atol, reference)
               : runStiff(hires(), method, jacobian, 321.8122, rtol, atol, reference);
  }
  if (problem == "orego") {
    const auto reference = referenceArray({"orego", "y_end"});
    const std::vector<double> atol(3, rtol * 1e-2);
    return analytic ? runStiff(oregoWithJacobian(), method, jacobian, 360.0, rtol, atol, reference)
                    : runStiff(orego(), method, jacobian, 360.0, rtol, atol, reference);
  }
  const std::vector<double> atol(2, rtol);
  return analytic
             ? runStiff(vanDerPolWithJacobian(), method, jacobian, 2.0, rtol, atol, kVanDerPolAt2)
             : runStiff(vanDerPol(), method, jacobian, 2.0, rtol, atol, kVanDerPolAt2);
}

/// One line of docs/stiff.md's table.
inline void printStiffRun(const std::string& problem, const std::string& method, double rtol,
                          const StiffRun& r) {
  const auto& s = r.result.stats;
  std::printf("| %s | %s | %g | %llu | %llu | %llu | %llu | %.2g | %.3g ms |\n", problem.c_str(),
              method.c_str(), rtol, static_cast<unsigned long long>(s.steps),
              static_cast<unsigned long long>(s.evaluations),
              static_cast<unsigned long long>(s.jacobians),
              static_cast<unsigned long long>(s.factorizations), r.error, 1e3 * r.seconds);
}

/// Issue 12's bar for finite differences, on every reference problem at rtol 1e-4 and 1e-7:
/// with and without the analytic Jacobian the global error stays under 100 rtol (OREGO's
/// oscillations amplify it most), and differences take at most 1.3 times the steps and reach an
/// error within 3 times (or within 0.01 rtol).
inline void expectReferenceProblemsWithBothJacobians(const std::string& method) {
  for (const auto& problem : stiffProblemNames()) {
    for (double rtol : {1e-4, 1e-7}) {
      const auto analytic = runStiffProblem(problem, method, rtol, true);
      const auto differences = runStiffProblem(problem, method, rtol, false);
      ASSERT_TRUE(analytic.result.ok()) << problem << ": " << analytic.result.message;
      ASSERT_TRUE(differences.result.ok()) << problem << ": " << differences.result.message;
      printStiffRun(problem, method, rtol, analytic);
      printStiffRun(problem, method + " (differences)", rtol, differences);
      EXPECT_LT(analytic.error, 100 * rtol) << problem << " rtol " << rtol;
      EXPECT_LT(differences.error, 100 * rtol) << problem << " rtol " << rtol;
      EXPECT_LE(static_cast<double>(differences.result.stats.steps),
                1.3 * static_cast<double>(analytic.result.stats.steps))
          << problem << " rtol " << rtol;
      EXPECT_LT(differences.error, 3 * std::max(analytic.error, 0.01 * rtol))
          << problem << " rtol " << rtol;
    }
  }
}

}  // namespace phase::test
