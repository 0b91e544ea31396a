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
                                                       const LinearSolverOptions& linear,
                                                       bool krylov) {
  std::vector<MethodOptionSpec> specs = {
      {"jacobian", choiceName(jacobian, kJacobianSources),
       "where df/dX comes from: " + choiceList(kJacobianSources) +
           " (automatic: analytic when the system offers it, else differences; definite: a "
           "mechanical system's springs without their negative stiffness under compression)"},
      {"linear_solver",
       krylov ? choiceName(linear.kind, kKrylovLinearSolvers)
              : choiceName(linear.kind, kLinearSolvers),
       "how the iteration matrix is solved: " +
           (krylov ? choiceList(kKrylovLinearSolvers) : choiceList(kLinearSolvers)) +
           " (automatic: dense LU up to dense_limit unknowns, sparse LU above" +
           (krylov ? "; gmres: matrix-free Newton-Krylov, no Jacobian)" : ")")},
      {"dense_limit", std::to_string(linear.denseLimit),
       "automatic linear solver: the most unknowns solved densely, >= 0"},
      {"cg_tolerance", formatNumber(linear.cgTolerance),
       "cg linear solvers: relative residual at which CG stops, > 0"},
      {"cg_iterations", std::to_string(linear.cgMaxIterations),
       "cg linear solvers: iteration cap (0: the dimension, at least 10)"},
      {"reduce_second_order", linear.reduceSecondOrder ? "true" : "false",
       "direct solvers on a second-order system (particles): solve for the velocities alone, "
       "half the unknowns; true or false"},
  };
  if (krylov) {
    specs.push_back({"krylov_dimension", std::to_string(linear.krylovDimension),
                     "gmres: Krylov dimension m of GMRES(m), >= 1"});
    specs.push_back({"krylov_restarts", std::to_string(linear.krylovRestarts),
                     "gmres: restarts before a linear solve is given up, >= 0"});
    specs.push_back({"krylov_tolerance", formatNumber(linear.krylovTolerance),
                     "gmres: residual bound as a fraction of Newton's tolerance, > 0"});
    specs.push_back({"preconditioner", choiceName(linear.systemPreconditioner, kPreconditioners),
                     "gmres: " + choiceList(kPreconditioners) +
                         " (system: the system's PreconditionerProvider when it offers one)"});
  }
  return specs;
}

void readLinearAlgebra(const OptionReader& r, JacobianSource& jacobian, LinearSolverOptions& linear,
                       bool krylov) {
  jacobian = r.choice("jacobian", jacobian, kJacobianSources);
  linear.kind = krylov ? r.choice("linear_solver", linear.kind, kKrylovLinearSolvers)
                       : r.choice("linear_solver", linear.kind, kLinearSolvers);
  if (krylov) {
    linear.krylovDimension = r.whole("krylov_dimension", linear.krylovDimension, 1);
    linear.krylovRestarts = r.whole("krylov_restarts", linear.krylovRestarts, 0);
    linear.krylovTolerance = r.number("krylov_tolerance", linear.krylovTolerance, 0, false);
    linear.systemPreconditioner =
        r.choice("preconditioner", linear.systemPreconditioner, kPreconditioners);
  }
  linear.denseLimit =
      static_cast<std::size_t>(r.whole("dense_limit", static_cast<int>(linear.denseLimit), 0));
  linear.cgTolerance = r.number("cg_tolerance", linear.cgTolerance, 0, false);
  linear.cgMaxIterations = r.whole("cg_iterations", linear.cgMaxIterations, 0);
  linear.reduceSecondOrder = r.boolean("reduce_second_order", linear.reduceSecondOrder);
}

std::vector<MethodOptionSpec> joined(std::vector<MethodOptionSpec> a,
                                     const std::vector<MethodOptionSpec>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace phase::detail
