#include "phase/ode/bdf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bdf_history.hpp"
#include "common_options.hpp"
#include "iteration_matrix.hpp"
#include "phase/ode/algebra.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/number_format.hpp"
#include "stepper_families.hpp"

namespace phase {
namespace {

constexpr int kMaxOrder = detail::BackwardDifferences::kMaxOrder;
constexpr int kNewtonIterations = 4;  // SciPy's NEWTON_MAXITER
// A fixed step cannot be retried smaller: Newton goes on while it contracts (the first step of
// cloth-fold, from rest, contracts by 0.1 per iteration and needs 8).
constexpr int kFixedStepNewtonIterations = 20;
// A fixed step whose Newton fails goes on from its last iterate with J evaluated there, at most
// this many times, before it fails (and the driver splits it).
constexpr int kFixedStepRefreshes = 6;
constexpr double kNewtonCoefficient = 0.003;  // see newtonTolerance()
constexpr double kRefactorChange = 0.3;       // CVODE's DGMAX: |c / c_factorised - 1| above this
constexpr int kStepsPerFactorization = 20;    // CVODE's MSBP
// CVODE's MSBJ (51). Never refreshing J by age (SciPy) lost Van der Pol at rtol 1e-4 (error
// 1.75): an old J slows Newton until its first-iteration test, which trusts the contraction of
// earlier steps, lets a poor iterate through.
constexpr int kStepsPerJacobian = 50;
constexpr double kMinFactor = 0.2, kMaxFactor = 10;
constexpr double kNewtonFailureFactor = 0.25;  // CVODE's ETACF
// A step that would grow by less than this keeps its size (CVODE's THRESH is 1.5): a change
// resets the equal-step count and may cost a factorisation.
constexpr double kGrowthThreshold = 1.2;

/// gamma_k = sum_{j=1..k} 1/j (gamma_0 = 0).
constexpr std::array<double, kMaxOrder + 2> kGamma = {0,
                                                      1,
                                                      1.5,
                                                      1.5 + 1.0 / 3,
                                                      1.5 + 1.0 / 3 + 0.25,
                                                      1.5 + 1.0 / 3 + 0.25 + 0.2,
                                                      1.5 + 1.0 / 3 + 0.25 + 0.2 + 1.0 / 6};

/// The local error of order k is d / (k + 1).
double errorConstant(int k) {
  return 1.0 / (k + 1);
}

class Bdf final : public ErrorControlledStepper, public CountsSolverWork {
 public:
  explicit Bdf(const BdfOptions& options)
      : options_(options), matrix_(options.jacobian, options.linear) {}

  std::string_view name() const override { return "bdf"; }
  /// The order of the next step (1 after reset(); at most maxOrder).
  int order() const override { return order_; }
  int errorOrder() const override { return order_; }
  bool choosesOwnSteps() const override { return true; }
  const SolverCounters& solverCounters() const override { return matrix_.counters(); }

  void reset() override {
    started_ = false;
    accepted_ = false;
    order_ = 1;
  }

  void setTolerances(double rtol, double atol, std::span<const double> perComponent) override {
    rtol_ = rtol;
    atol_ = atol;
    atolPerComponent_.assign(perComponent.begin(), perComponent.end());
  }

  void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
               std::span<double> xNew, std::span<double> error) override;
  /// The weighted RMS norm with the weights atol_i + rtol |xNew_i| of SciPy's BDF (the new
  /// state only: the driver's max(|x_i|, |xNew_i|) is looser on a decaying solution).
  double errorNorm(std::span<const double> error, std::span<const double> scale) const override {
    if (y_.size() != error.size()) return ErrorControlledStepper::errorNorm(error, scale);
    double sum = 0;
    for (std::size_t i = 0; i < error.size(); ++i) {
      const double r = error[i] / (atol(i) + rtol_ * std::abs(y_[i]));
      sum += r * r;
    }
    return error.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(error.size()));
  }
  void accept(const OdeSystem& system) override;
  std::optional<double> proposeStep(double h, double err, bool accepted) override;

  void interpolate(double tau, std::span<double> out) const override {
    if (!accepted_) throw std::logic_error("bdf: interpolate before any accepted step");
    history_.interpolate(stepOrder_, tEnd_, stepH_, tau, out);
  }

  void step(OdeSystem& system, double t, double h) override {
    requireStepSize(h);
    const std::size_t n = system.dimension();
    if (state_.size() != n) {
      state_.resize(n);
      next_.resize(n);
      error_.resize(n);
      scale_.resize(n);
    }
    system.getState(state_);
    fixedStep_ = true;  // for fail()'s message
    struct Reset {
      bool& flag;
      ~Reset() { flag = false; }
    } reset{fixedStep_};
    attempt(system, t, state_, h, next_, error_);
    for (std::size_t i = 0; i < n; ++i)
      scale_[i] = atol(i) + rtol_ * std::max(std::abs(state_[i]), std::abs(next_[i]));
    const double err = errorNorm(error_, scale_);
    accept(system);
    (void)proposeStep(h, err, true);  // the order; h is the caller's
    system.setState(next_);
  }

 private:
  double atol(std::size_t i) const {
    return atolPerComponent_.size() == weights_.size() ? atolPerComponent_[i] : atol_;
  }
  void resize(std::size_t n) {
    history_.resize(n);
    for (auto* v :
         {&weights_, &predicted_, &psi_, &y_, &d_, &f_, &fPredicted_, &residual_, &delta_})
      v->assign(n, 0.0);
    started_ = accepted_ = haveJacobian_ = haveFactorization_ = false;
  }
  void evaluate(const OdeSystem& system, std::span<const double> x, double t,
                std::span<double> out) {
    system.evaluateDerivatives(x, t, out);
    ++evaluations_;
  }
  double weightedNorm(std::span<const double> v) const {
    double sum = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double r = v[i] / weights_[i];
      sum += r * r;
    }
    return v.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(v.size()));
  }
  /// Newton's tolerance on the weighted norm of the remaining correction: CVODE's form (a
  /// fraction of the largest correction the error test accepts, 1 / errorConstant), with
  /// 0.003 for CVODE's 0.1. Measured on the four stiff reference problems at rtol 1e-4 .. 1e-8:
  /// 0.1 takes 1.3 to 1.6 times the steps (Newton's leftovers disturb the estimates); 0.01 lets
  /// the result depend on J (differences reached up to 10 times the analytic error on OREGO);
  /// SciPy's max(10 eps / rtol, min(0.03, sqrt(rtol))) takes the same steps with up to 1.4
  /// times the f evaluations and 4 times the Jacobians.
  double newtonTolerance() const { return kNewtonCoefficient / errorConstant(order_); }
  /// J at (tNew, y), f(y) = fy (the prediction, or a fixed step's last iterate).
  void newJacobian(const OdeSystem& system, std::span<const double> y, std::span<const double> fy,
                   double tNew, double h);
  /// I - c J factorised; false when it is singular.
  bool tryFactorize(double c);
  /// tryFactorize, failing the attempt when it is singular.
  void factorize(double c, double t, double h);
  /// Modified Newton on d = c f(t_new, y_pred + d) - psi from d = 0; true when it converged.
  /// `resume`: from the d (and y = y_pred + d) where the last call stopped instead.
  bool newton(const OdeSystem& system, double tNew, double c, bool resume = false);
  [[noreturn]] void fail(const std::string& why, double t, double h,
                         StepFailureKind kind = StepFailureKind::newton) const {
    throw StepFailure("bdf: " + why + " at t = " + formatNumber(t) + " (h = " + formatNumber(h) +
                          ", order " + std::to_string(order_) + "): " +
                          (fixedStep_ ? "a fixed step cannot shrink: try a smaller dt"
                                      : "the step is retried smaller"),
                      kind);
  }

  BdfOptions options_;
  bool fixedStep_ = false;  // inside step(): a failure cannot be retried smaller
  detail::IterationMatrix matrix_;
  detail::BackwardDifferences history_;
  std::vector<double> weights_, predicted_, psi_, y_, d_, f_, fPredicted_, residual_, delta_;
  std::vector<double> atolPerComponent_;
  double rtol_ = IntegrateOptions{}.rtol, atol_ = IntegrateOptions{}.atol;
  int order_ = 1;       // of the next attempt
  double h_ = 0;        // the spacing of the history
  double t_ = 0;        // the time of history row 0
  int equalSteps_ = 0;  // accepted steps since h or the order last changed
  int iterations_ = 0;  // Newton iterations of the last attempt
  bool newtonFailed_ = false;
  bool started_ = false, accepted_ = false;
  // The iteration matrix: J's age and the c of the factorisation.
  bool haveJacobian_ = false, haveFactorization_ = false;
  int stepsSinceJacobian_ = 0, stepsSinceFactorization_ = 0;
  double factorizedC_ = 0;
  double rate_ = 1;  // Newton's contraction estimate, CVODE's crate
  // The last attempt, kept for accept() and interpolate().
  double tNew_ = 0, tEnd_ = 0, stepH_ = 0;
  int stepOrder_ = 1;
  std::vector<double> state_, next_, error_, scale_;  // step()'s own buffers
};

void Bdf::attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
                  std::span<double> xNew, std::span<double> error) {
  requireStepSize(h);
  const std::size_t n = x.size();
  requireSize(xNew.size(), n, "bdf attempt (xNew)");
  requireSize(error.size(), n, "bdf attempt (error)");
  if (history_.dimension() != n || weights_.size() != n) resize(n);
  newtonFailed_ = false;
  iterations_ = 0;
  // Continue the history only from the state it ended with (else start again at order 1).
  const auto y0 = history_.row(0);
  const bool continues = started_ && std::abs(t - t_) <= 1e-13 * std::max(1.0, std::abs(t)) &&
                         std::equal(x.begin(), x.end(), y0.begin());
  if (!continues) {
    evaluate(system, x, t, f_);
    history_.start(x, f_, h);
    t_ = t;
    h_ = h;
    order_ = 1;
    equalSteps_ = 0;
    started_ = true;
  } else if (h != h_) {
    history_.rescale(order_, h / h_);
    h_ = h;
    equalSteps_ = 0;
  }
  const int k = order_;
  for (std::size_t i = 0; i < n; ++i)
    weights_[i] = atol(i) + rtol_ * std::abs(x[i]);
  // Prediction y_pred = sum_{j<=k} row_j; psi = sum_{1<=j<=k} gamma_j row_j / gamma_k.
  std::copy(y0.begin(), y0.end(), predicted_.begin());
  std::fill(psi_.begin(), psi_.end(), 0.0);
  for (int j = 1; j <= k; ++j) {
    const auto dj = history_.row(j);
    const double g = kGamma[static_cast<std::size_t>(j)] / kGamma[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < n; ++i) {
      predicted_[i] += dj[i];
      psi_[i] += g * dj[i];
    }
  }
  tNew_ = t + h;
  const double c = h / kGamma[static_cast<std::size_t>(k)];
  evaluate(system, predicted_, tNew_, fPredicted_);
  bool freshJacobian = false;
  if (!haveJacobian_ || stepsSinceJacobian_ >= kStepsPerJacobian) {
    newJacobian(system, predicted_, fPredicted_, tNew_, h);
    freshJacobian = true;
  }
  while (true) {
    if (!haveFactorization_ || std::abs(c / factorizedC_ - 1) > kRefactorChange ||
        (stepsSinceFactorization_ >= kStepsPerFactorization && c != factorizedC_)) {
      factorize(c, t, h);
    }
    if (newton(system, tNew_, c)) break;
    if (fixedStep_) {
      // A fixed step cannot shrink: Newton goes on from where it stopped, with J evaluated
      // there (not at the prediction again). J at the prediction is poor when the prediction is
      // far from the solution: cloth-fold's steps start with corrections 10^4 times the
      // tolerance and contracted by only 0.4-0.7. On its 3 s this took the steps split in
      // halves from 340 of 360 to 16, and the run from 24 s to 6.3 s (docs/stiff.md).
      bool converged = false;
      for (int refresh = 0; refresh < kFixedStepRefreshes && !converged && allFinite(y_);
           ++refresh) {
        evaluate(system, y_, tNew_, f_);
        newJacobian(system, y_, f_, tNew_, h);
        if (!tryFactorize(c)) break;  // singular there: fail as below (and be split)
        converged = newton(system, tNew_, c, true);
      }
      if (converged) break;
      freshJacobian = true;  // J was evaluated at the last iterate: fail below
    }
    if (freshJacobian) {
      ++matrix_.counters().convergenceFailures;
      newtonFailed_ = true;
      fail("Newton's method did not converge with a fresh Jacobian", t, h);
    }
    newJacobian(system, predicted_, fPredicted_, tNew_, h);  // an old J: at the prediction
    freshJacobian = true;
  }
  std::copy(y_.begin(), y_.end(), xNew.begin());
  const double e = errorConstant(k);
  for (std::size_t i = 0; i < n; ++i)
    error[i] = e * d_[i];
}

void Bdf::newJacobian(const OdeSystem& system, std::span<const double> y,
                      std::span<const double> fy, double tNew, double h) {
  matrix_.setScale(weights_, h, rtol_);
  if (matrix_.matrixFree()) {
    matrix_.setPreconditionerPoint(system, y, tNew);  // no J: its products are taken
  } else {
    const std::uint64_t before = matrix_.jacobianEvaluations();
    matrix_.evaluateJacobian(system, y, tNew, fy);
    evaluations_ += matrix_.jacobianEvaluations() - before;
  }
  haveJacobian_ = true;
  haveFactorization_ = false;
  stepsSinceJacobian_ = 0;
}

bool Bdf::tryFactorize(double c) {
  haveFactorization_ = matrix_.factorize(1.0, c);
  if (!haveFactorization_) return false;
  factorizedC_ = c;
  stepsSinceFactorization_ = 0;
  rate_ = 1;
  return true;
}

void Bdf::factorize(double c, double t, double h) {
  if (!tryFactorize(c)) {
    fail("the iteration matrix I - c J is singular", t, h, StepFailureKind::singularMatrix);
  }
}

bool Bdf::newton(const OdeSystem& system, double tNew, double c, bool resume) {
  const std::size_t n = y_.size();
  const double tolerance = newtonTolerance();
  // With an older factorisation of I - c0 J, CVODE scales the correction by 2 / (1 + c / c0):
  // exact for the stiff components' c / c0 halfway to the others' 1.
  // Matrix-free, the operator is I - c J at the current iterate (inexact Newton): no scaling.
  const bool matrixFree = matrix_.matrixFree();
  const double ratio = matrixFree ? 1.0 : c / factorizedC_;
  const double scale = ratio == 1 ? 1.0 : 2 / (1 + ratio);
  if (matrixFree) matrix_.setScale(weights_, 0.0, rtol_);  // the weights of this attempt
  if (!resume) {
    std::copy(predicted_.begin(), predicted_.end(), y_.begin());
    std::fill(d_.begin(), d_.end(), 0.0);
  }
  double previous = 0;
  const int iterations = fixedStep_ ? kFixedStepNewtonIterations : kNewtonIterations;
  for (int k = 0; k < iterations; ++k) {
    // Resumed, f at y is in f_ already (the caller evaluated it for J).
    const std::span<const double> f = k == 0 && !resume ? std::span<const double>(fPredicted_) : f_;
    if (k > 0) evaluate(system, y_, tNew, f_);
    if (!allFinite(f)) return false;
    for (std::size_t i = 0; i < n; ++i)
      residual_[i] = c * f[i] - psi_[i] - d_[i];
    if (matrixFree) matrix_.setLinearization(system, y_, tNew, f, 1.0, c, tolerance);
    const std::uint64_t before = matrix_.directionalEvaluations();
    const bool solved = matrix_.solve(residual_, delta_);
    evaluations_ += matrix_.directionalEvaluations() - before;
    if (!solved) return false;
    ++matrix_.counters().newtonIterations;
    ++iterations_;
    if (scale != 1) {
      for (double& v : delta_)
        v *= scale;
    }
    const double norm = weightedNorm(delta_);
    double rate = 0;
    if (k > 0) {
      rate = norm / previous;
      rate_ = std::max(0.3 * rate_, rate);
      // Diverging, or not converging within the iterations left.
      if (!(rate < 1) || std::pow(rate, iterations - k) / (1 - rate) * norm > tolerance) {
        return false;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      y_[i] += delta_[i];
      d_[i] += delta_[i];
    }
    // The first iteration uses the contraction rate of earlier steps (CVODE).
    const double remaining = k > 0 ? rate / (1 - rate) * norm : std::min(1.0, rate_) * norm;
    if (norm == 0 || remaining <= tolerance) return allFinite(y_);
    previous = norm;
  }
  return false;
}

void Bdf::accept(const OdeSystem&) {
  history_.update(order_, d_, y_);
  t_ = tNew_;
  tEnd_ = tNew_;
  stepH_ = h_;
  stepOrder_ = order_;
  ++equalSteps_;
  ++stepsSinceJacobian_;
  ++stepsSinceFactorization_;
  accepted_ = true;
}

std::optional<double> Bdf::proposeStep(double h, double err, bool accepted) {
  // Fewer Newton iterations, more confidence (SciPy's BDF).
  const double safety =
      0.9 * (2 * kNewtonIterations + 1) / (2 * kNewtonIterations + std::max(iterations_, 1));
  const int k = order_;
  if (!accepted) {
    if (!std::isfinite(err)) return h * (newtonFailed_ ? kNewtonFailureFactor : kMinFactor);
    return h * std::max(kMinFactor, safety * std::pow(err, -1.0 / (k + 1)));
  }
  if (equalSteps_ < k + 1) return h;  // the history needs k + 1 equal steps
  // Error estimates of orders k - 1 and k + 1 from rows k and k + 2, in the new weights.
  const std::size_t n = weights_.size();
  for (std::size_t i = 0; i < n; ++i)
    weights_[i] = atol(i) + rtol_ * std::abs(y_[i]);
  const auto estimate = [&](int row, int q) {
    const auto r = history_.row(row);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = errorConstant(q) * r[i] / weights_[i];
      sum += v * v;
    }
    return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(n, 1)));
  };
  const double inf = std::numeric_limits<double>::infinity();
  const double lower = k > 1 ? estimate(k, k - 1) : inf;
  const double higher = k < options_.maxOrder ? estimate(k + 2, k + 1) : inf;
  const double factors[3] = {std::pow(lower, -1.0 / k), std::pow(err, -1.0 / (k + 1)),
                             std::pow(higher, -1.0 / (k + 2))};
  const int best = static_cast<int>(std::max_element(factors, factors + 3) - factors);
  const double factor = std::min(kMaxFactor, safety * factors[best]);
  if (best == 1 && factor >= 1 && factor < kGrowthThreshold) return h;
  order_ = k + best - 1;
  equalSteps_ = 0;
  return h * factor;
}

}  // namespace

std::unique_ptr<ErrorControlledStepper> makeBdfStepper(const BdfOptions& options) {
  if (options.maxOrder < 1 || options.maxOrder > kMaxOrder) {
    throw std::invalid_argument("bdf: maxOrder must be 1 to 5, got " +
                                std::to_string(options.maxOrder));
  }
  return std::make_unique<Bdf>(options);
}

namespace detail {

void addBdfSteppers(std::vector<StepperEntry>& registry) {
  const BdfOptions defaults;
  const auto specs =
      joined(linearAlgebraOptionSpecs(defaults.jacobian, defaults.linear, true),
             {{"max_order", std::to_string(defaults.maxOrder), "the highest order used, 1 to 5"}});
  registry.push_back(
      {{"bdf", kMaxOrder,
        "BDF, variable order 1-5 and step (quasi-constant step size, as SciPy's BDF), "
        "modified Newton reusing J and its LU: large stiff systems, any tolerance",
        true, "", specs},
       [](const MethodOptions& given) {
         const OptionReader r("bdf", given);
         BdfOptions o;
         readLinearAlgebra(r, o.jacobian, o.linear, true);
         o.maxOrder = r.whole("max_order", o.maxOrder, 1);
         if (o.maxOrder > kMaxOrder) {
           throw std::invalid_argument(
               "integrator 'bdf', option max_order: expected 1 to 5, "
               "got '" +
               std::to_string(o.maxOrder) + "'");
         }
         return makeBdfStepper(o);
       }});
}

}  // namespace detail
}  // namespace phase
