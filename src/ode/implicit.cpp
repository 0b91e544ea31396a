#include "phase/ode/implicit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common_options.hpp"
#include "iteration_matrix.hpp"
#include "phase/ode/integrate.hpp"
#include "stepper_families.hpp"

namespace phase {
namespace {

const double kDefaultRtol = IntegrateOptions{}.rtol;
const double kDefaultAtol = IntegrateOptions{}.atol;

enum class Method { backwardEuler, implicitMidpoint, crankNicolson, bdf2 };

struct MethodInfo {
  const char* name;
  Method method;
  int order;
  const char* description;
};

constexpr MethodInfo kMethods[] = {
    {"backward_euler", Method::backwardEuler, 1,
     "implicit (backward) Euler, Newton, order 1, L-stable: stiff problems at large steps"},
    {"implicit_midpoint", Method::implicitMidpoint, 2,
     "implicit midpoint rule, Newton, order 2, A-stable and symplectic (no damping)"},
    {"crank_nicolson", Method::crankNicolson, 2,
     "Crank-Nicolson (implicit trapezoid), Newton, order 2, A-stable (stiff modes ring)"},
    {"bdf2", Method::bdf2, 2,
     "variable-step BDF2 (backward Euler start), Newton, order 2, L-stable"},
};

std::string failureMessage(const char* method, double t, double h, int iterations,
                           double correction, double tolerance, const char* what) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "%s: Newton's method did not converge at t = %.6g (step h = %.3g): %s after %d "
                "iteration%s (last correction %.3g, tolerance %.3g); try a smaller step, an "
                "analytic Jacobian, a larger newton_iterations, or a method without Newton "
                "iterations (rosenbrock23, rodas4, baraff_witkin)",
                method, t, h, what, iterations, iterations == 1 ? "" : "s", correction, tolerance);
  return buffer;
}

class ImplicitStepper final : public Stepper, public CountsSolverWork {
 public:
  ImplicitStepper(const MethodInfo& info, const ImplicitOptions& options)
      : info_(info), options_(options), matrix_(options.jacobian, options.linear) {}

  std::string_view name() const override { return info_.name; }
  int order() const override { return info_.order; }
  void reset() override { haveHistory_ = false; }
  const SolverCounters& solverCounters() const override { return matrix_.counters(); }

  void step(OdeSystem& system, double t, double h) override {
    requireStepSize(h);
    const std::size_t n = system.dimension();
    if (n != x0_.size()) {
      for (auto* v : {&x0_, &f0_, &base_, &z_, &fz_, &r_, &dz_, &trial_, &rTrial_, &dzNext_,
                      &previous_, &last_, &weights_})
        v->resize(n);
      haveHistory_ = false;
    }
    system.getState(x0_);
    const std::uint64_t jacobianEvaluationsBefore = matrix_.jacobianEvaluations();
    system.evaluateDerivatives(x0_, t, f0_);
    ++evaluations_;

    // The method as Z = B + gamma h f(Z, tau), X1 = Z (or 2 Z - X0 for the midpoint rule).
    double gamma = 1;
    double tau = t + h;
    std::copy(x0_.begin(), x0_.end(), base_.begin());
    std::copy(x0_.begin(), x0_.end(), z_.begin());  // predictor
    const bool bdf2 = info_.method == Method::bdf2 && haveHistory_ && continues(t);
    switch (info_.method) {
      case Method::backwardEuler:
        break;
      case Method::implicitMidpoint:
        gamma = 0.5;
        tau = t + 0.5 * h;
        break;
      case Method::crankNicolson:
        gamma = 0.5;
        for (std::size_t i = 0; i < n; ++i)
          base_[i] += 0.5 * h * f0_[i];
        break;
      case Method::bdf2:
        if (bdf2) {
          // Variable-step BDF2 (Hairer, Norsett & Wanner I, III.5): with w = h_n / h_{n-1},
          // X1 - (1+w)^2/(1+2w) X0 + w^2/(1+2w) X_{-1} = h (1+w)/(1+2w) f(X1).
          const double w = h / previousStep_;
          const double a0 = (1 + w) * (1 + w) / (1 + 2 * w);
          const double a1 = w * w / (1 + 2 * w);
          gamma = (1 + w) / (1 + 2 * w);
          for (std::size_t i = 0; i < n; ++i) {
            base_[i] = a0 * x0_[i] - a1 * previous_[i];
            z_[i] = x0_[i] + w * (x0_[i] - previous_[i]);  // linear extrapolation
          }
        }
        break;
    }

    // A fixed-step method has no tolerances: finite-difference increments are scaled by the
    // error weights of IntegrateOptions' default tolerances at the step's start.
    for (std::size_t i = 0; i < n; ++i)
      weights_[i] = kDefaultRtol * std::abs(x0_[i]) + kDefaultAtol;
    matrix_.setScale(weights_, h, kDefaultRtol);
    matrix_.evaluateJacobian(system, x0_, t, f0_);
    if (!matrix_.factorize(1.0, gamma * h)) {
      throw StepFailure(failureMessage(info_.name, t, h, 0, NAN, options_.newtonTolerance,
                                       "the iteration matrix I - gamma h J is singular"),
                        StepFailureKind::singularMatrix);
    }
    solveNewton(system, t, h, gamma, tau);
    evaluations_ += matrix_.jacobianEvaluations() - jacobianEvaluationsBefore;

    if (info_.method == Method::implicitMidpoint) {
      for (std::size_t i = 0; i < n; ++i)
        z_[i] = 2 * z_[i] - x0_[i];
    }
    std::swap(previous_, x0_);  // X0 becomes X_{-1} of the next step
    previousStep_ = h;
    last_ = z_;
    lastTime_ = t + h;
    haveHistory_ = true;
    system.setState(z_);
  }

 private:
  /// The next step continues this one: same time and the state this step wrote.
  bool continues(double t) const {
    return std::abs(t - lastTime_) <= 1e-12 * std::max(1.0, std::abs(t)) &&
           std::equal(x0_.begin(), x0_.end(), last_.begin());
  }

  /// r = B + gamma h f(z) - z for fz = f(z); returns max_i |r_i|.
  double residual(std::span<const double> z, std::span<const double> fz, double gammaH,
                  std::span<double> r) const {
    double norm = 0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      r[i] = base_[i] + gammaH * fz[i] - z[i];
      norm = std::max(norm, std::abs(r[i]));
    }
    return norm;
  }

  static double maxAbs(std::span<const double> v) {
    double m = 0;
    for (double x : v)
      m = std::max(m, std::abs(x));
    return m;
  }

  /// Newton's tolerance on max |dZ| at the iterate z (newton_tolerance, relative above 1).
  double toleranceAt(std::span<const double> z) const {
    return options_.newtonTolerance * std::max(1.0, maxAbs(z));
  }

  void solveOrFail(std::span<const double> r, std::span<double> dz, double t, double h, int k) {
    if (!matrix_.solve(r, dz)) {
      throw StepFailure(failureMessage(info_.name, t, h, k, NAN, options_.newtonTolerance,
                                       "the linear solver did not converge"),
                        StepFailureKind::linearSolver);
    }
  }

  /// Newton on Z = B + gamma h f(Z, tau), damped by the affine-invariant monotonicity test of
  /// Deuflhard ("Newton Methods for Nonlinear Problems", 2004, section 3.3): a step z + l dz
  /// is taken when its simplified Newton correction is smaller than dz, else l is halved (at
  /// most six times). A poor predictor on a strongly nonlinear step (a stiff chain whipping
  /// round) then converges instead of running away. The test's correction is the next
  /// iteration's one, so it costs no extra solve unless J is re-evaluated.
  void solveNewton(const OdeSystem& system, double t, double h, double gamma, double tau) {
    const std::size_t n = z_.size();
    const double gammaH = gamma * h;
    system.evaluateDerivatives(z_, tau, fz_);
    ++evaluations_;
    residual(z_, fz_, gammaH, r_);
    solveOrFail(r_, dz_, t, h, 0);
    double previousCorrection = INFINITY;
    int growing = 0;  // consecutive full steps whose correction grew
    for (int k = 1; k <= options_.maxNewtonIterations; ++k) {
      const double full = maxAbs(dz_);
      const double tolerance = toleranceAt(z_);
      double lambda = 1;
      for (int halvings = 0;; ++halvings) {
        for (std::size_t i = 0; i < n; ++i)
          trial_[i] = z_[i] + lambda * dz_[i];
        system.evaluateDerivatives(trial_, tau, fz_);
        ++evaluations_;
        residual(trial_, fz_, gammaH, rTrial_);
        solveOrFail(rTrial_, dzNext_, t, h, k);
        const double next = maxAbs(dzNext_);
        // Near convergence rounding decides the last digits: take the full step.
        if (next <= (1 - lambda / 4) * full || full <= 1e3 * tolerance || halvings == 6 ||
            !std::isfinite(next)) {
          break;
        }
        lambda *= 0.5;
      }
      std::swap(z_, trial_);
      std::swap(r_, rTrial_);
      std::swap(dz_, dzNext_);
      const double correction = lambda * full;
      if (!std::isfinite(correction) || !std::isfinite(maxAbs(dz_))) {
        throw NewtonFailure(failureMessage(info_.name, t, h, k, correction,
                                           options_.newtonTolerance, "the iterate is not finite"));
      }
      if (lambda == 1 && correction <= tolerance) return;
      // Full steps whose corrections keep growing: Newton is diverging, not just damped.
      growing = (lambda == 1 && correction >= previousCorrection) ? growing + 1 : 0;
      if (growing >= 3) {
        throw NewtonFailure(failureMessage(info_.name, t, h, k, correction,
                                           options_.newtonTolerance,
                                           "the corrections grew three times in a row"));
      }
      // Simplified Newton contracts linearly; when an iteration shrinks the correction by less
      // than a factor 4, or needed a shorter step, J is re-evaluated at the new iterate. So it
      // is when, at the rate of this iteration, the corrections would not reach the tolerance
      // within the iterations left: after a long damped phase (a cloth whipping round) a
      // rate of 0.16 needs ten more iterations from 1e-2, a fresh J two or three.
      const double next = maxAbs(dz_);
      const double rate = next / full;
      const bool tooSlow =
          lambda == 1 && rate > 0 && rate < 1 && next > tolerance &&
          k + std::log(tolerance / next) / std::log(rate) > options_.maxNewtonIterations;
      if (options_.refreshJacobian && (lambda < 1 || next > 0.25 * full || tooSlow)) {
        matrix_.evaluateJacobian(system, z_, tau, fz_);  // fz_ = f(z_) from the last trial
        if (!matrix_.factorize(1.0, gammaH)) {
          throw StepFailure(failureMessage(info_.name, t, h, k, NAN, options_.newtonTolerance,
                                           "the iteration matrix I - gamma h J is singular"),
                            StepFailureKind::singularMatrix);
        }
        solveOrFail(r_, dz_, t, h, k);
      }
      previousCorrection = correction;
      // The last iteration allowed: its next correction, already solved for (without a refresh
      // of J it is the one the monotonicity test computed), within the tolerance means the
      // iterate plus it has converged. Take it rather than report a failure one correction
      // short (cloth-fold under backward_euler: 3.13e-8 taken, 1.2e-9 left, tolerance 3.8e-9).
      if (k == options_.maxNewtonIterations && lambda == 1 && maxAbs(dz_) <= toleranceAt(z_)) {
        for (std::size_t i = 0; i < n; ++i)
          z_[i] += dz_[i];
        return;
      }
    }
    throw NewtonFailure(failureMessage(info_.name, t, h, options_.maxNewtonIterations,
                                       previousCorrection, options_.newtonTolerance,
                                       "no convergence"));
  }

  const MethodInfo& info_;
  ImplicitOptions options_;
  detail::IterationMatrix matrix_;
  std::vector<double> x0_, f0_, base_, z_, fz_, r_, dz_, trial_, rTrial_, dzNext_, previous_, last_,
      weights_;
  double previousStep_ = 0;
  double lastTime_ = 0;
  bool haveHistory_ = false;
};

}  // namespace

std::unique_ptr<Stepper> makeImplicitStepper(std::string_view name,
                                             const ImplicitOptions& options) {
  if (options.maxNewtonIterations < 1) {
    throw std::invalid_argument("implicit options: maxNewtonIterations must be >= 1");
  }
  if (!(options.newtonTolerance > 0)) {
    throw std::invalid_argument("implicit options: newtonTolerance must be > 0");
  }
  for (const auto& m : kMethods) {
    if (name == m.name) return std::make_unique<ImplicitStepper>(m, options);
  }
  throw std::invalid_argument("unknown implicit method '" + std::string(name) +
                              "'; valid: backward_euler, implicit_midpoint, crank_nicolson, bdf2");
}

namespace detail {

void addImplicitSteppers(std::vector<StepperEntry>& registry) {
  const ImplicitOptions d;
  const auto specs =
      joined(linearAlgebraOptionSpecs(d.jacobian, d.linear),
             {{"newton_iterations", std::to_string(d.maxNewtonIterations),
               "Newton gives up after this many iterations in one step, >= 1"},
              {"newton_tolerance", formatNumber(d.newtonTolerance),
               "Newton stops when max |dZ| <= this times max(1, max |Z|), > 0"},
              {"refresh_jacobian", d.refreshJacobian ? "true" : "false",
               "re-evaluate J within a step when Newton converges slowly: true or false"}});
  for (const auto& m : kMethods) {
    const MethodInfo* info = &m;
    registry.push_back(
        {{m.name, m.order, m.description, false, "", specs}, [info](const MethodOptions& given) {
           const OptionReader r(info->name, given);
           ImplicitOptions o;
           readLinearAlgebra(r, o.jacobian, o.linear);
           o.maxNewtonIterations = r.whole("newton_iterations", o.maxNewtonIterations, 1);
           o.newtonTolerance = r.number("newton_tolerance", o.newtonTolerance, 0, false);
           o.refreshJacobian = r.boolean("refresh_jacobian", o.refreshJacobian);
           return std::make_unique<ImplicitStepper>(*info, o);
         }});
  }
}

}  // namespace detail
}  // namespace phase
