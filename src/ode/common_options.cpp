#include "common_options.hpp"

namespace phase::detail {

std::vector<MethodOptionSpec> controllerOptionSpecs(const ControllerSettings& d) {
  return {
      {"controller", choiceName(d.kind, kControllerKinds),
       "step-size controller: " + choiceList(kControllerKinds)},
      {"beta", formatNumber(d.beta), "PI controller: weight of the previous error, >= 0"},
      {"safety", formatNumber(d.limits.safety), "factor on every proposed step, in (0, 1]"},
      {"min_factor", formatNumber(d.limits.minFactor),
       "smallest ratio of one step to the previous, in (0, 1]"},
      {"max_factor", formatNumber(d.limits.maxFactor),
       "largest ratio of one step to the previous, >= 1"},
  };
}

ControllerSettings readController(const OptionReader& r, ControllerSettings d) {
  d.kind = r.choice("controller", d.kind, kControllerKinds);
  d.beta = r.number("beta", d.beta, 0, true);
  d.limits.safety = r.number("safety", d.limits.safety, 0, false, 1);
  d.limits.minFactor = r.number("min_factor", d.limits.minFactor, 0, false, 1);
  d.limits.maxFactor = r.number("max_factor", d.limits.maxFactor, 1, true);
  return d;
}

std::vector<MethodOptionSpec> linearAlgebraOptionSpecs(JacobianSource jacobian,
                                                       const LinearSolverOptions& linear) {
  return {
      {"jacobian", choiceName(jacobian, kJacobianSources),
       "where df/dX comes from: " + choiceList(kJacobianSources) +
           " (automatic: analytic when the system offers it, else differences)"},
      {"linear_solver", choiceName(linear.kind, kLinearSolvers),
       "how the iteration matrix is solved: " + choiceList(kLinearSolvers) +
           " (automatic: dense LU up to dense_limit unknowns, sparse LU above)"},
      {"dense_limit", std::to_string(linear.denseLimit),
       "automatic linear solver: the most unknowns solved densely, >= 0"},
      {"cg_tolerance", formatNumber(linear.cgTolerance),
       "cg linear solvers: relative residual at which CG stops, > 0"},
      {"cg_iterations", std::to_string(linear.cgMaxIterations),
       "cg linear solvers: iteration cap (0: the dimension, at least 10)"},
  };
}

void readLinearAlgebra(const OptionReader& r, JacobianSource& jacobian,
                       LinearSolverOptions& linear) {
  jacobian = r.choice("jacobian", jacobian, kJacobianSources);
  linear.kind = r.choice("linear_solver", linear.kind, kLinearSolvers);
  linear.denseLimit =
      static_cast<std::size_t>(r.whole("dense_limit", static_cast<int>(linear.denseLimit), 0));
  linear.cgTolerance = r.number("cg_tolerance", linear.cgTolerance, 0, false);
  linear.cgMaxIterations = r.whole("cg_iterations", linear.cgMaxIterations, 0);
}

std::vector<MethodOptionSpec> joined(std::vector<MethodOptionSpec> a,
                                     const std::vector<MethodOptionSpec>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace phase::detail
