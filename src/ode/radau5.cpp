// radau5: Radau IIA of order 5 after Hairer & Wanner's RADAU5 (Solving ODEs II, section IV.8).
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common_options.hpp"
#include "complex_iteration_matrix.hpp"
#include "iteration_matrix.hpp"
#include "phase/ode/number_format.hpp"
#include "phase/ode/radau.hpp"
#include "stepper_families.hpp"

namespace phase {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// Radau IIA with three stages, and the real Schur-like form of A^-1 that decouples the
/// Newton system (HNW II, (IV.8.15)): T^-1 A^-1 T = [[gamma, 0, 0], [0, alpha, beta],
/// [0, -beta, alpha]], T's columns the real eigenvector and the real and imaginary parts of
/// the complex one (computed here from A, so no digits are copied).
struct RadauCoefficients {
  double c[3];
  double T[3][3], TI[3][3];
  double gamma, alpha, beta;
  /// The error estimate's weights on Z_i / h (HNW II, (IV.8.19), times gamma).
  double e[3];
};

RadauCoefficients makeCoefficients() {
  RadauCoefficients r{};
  const double s6 = std::sqrt(6.0);
  r.c[0] = (4 - s6) / 10;
  r.c[1] = (4 + s6) / 10;
  r.c[2] = 1;
  Eigen::Matrix3d A;
  A << (88 - 7 * s6) / 360, (296 - 169 * s6) / 1800, (-2 + 3 * s6) / 225,  //
      (296 + 169 * s6) / 1800, (88 + 7 * s6) / 360, (-2 - 3 * s6) / 225,   //
      (16 - s6) / 36, (16 + s6) / 36, 1.0 / 9;
  const Eigen::EigenSolver<Eigen::Matrix3d> eigen(A.inverse());
  int real = 0, complex = 0;
  for (int i = 0; i < 3; ++i) {
    const auto lambda = eigen.eigenvalues()(i);
    if (std::abs(lambda.imag()) < 1e-12) real = i;
    if (lambda.imag() > 1e-12) complex = i;
  }
  Eigen::Matrix3d T;
  T.col(0) = eigen.eigenvectors().col(real).real();
  T.col(1) = eigen.eigenvectors().col(complex).real();
  T.col(2) = eigen.eigenvectors().col(complex).imag();
  const Eigen::Matrix3d TI = T.inverse();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r.T[i][j] = T(i, j);
      r.TI[i][j] = TI(i, j);
    }
  }
  r.gamma = eigen.eigenvalues()(real).real();
  r.alpha = eigen.eigenvalues()(complex).real();
  r.beta = eigen.eigenvalues()(complex).imag();
  r.e[0] = -(13 + 7 * s6) / 3;
  r.e[1] = (-13 + 7 * s6) / 3;
  r.e[2] = -1.0 / 3;
  return r;
}

const RadauCoefficients& coefficients() {
  static const RadauCoefficients k = makeCoefficients();
  return k;
}

struct Tolerances {
  double rtol = 1e-6, atol = 1e-9;
  std::vector<double> perComponent;
  double at(std::size_t i) const { return perComponent.empty() ? atol : perComponent[i]; }
};

class Radau5 final : public ErrorControlledStepper, public CountsSolverWork {
 public:
  explicit Radau5(const RadauOptions& options)
      : options_(options), matrix_(options.jacobian, options.linear), complex_(options.linear) {
    if (options.linear.kind == LinearSolverKind::conjugateGradientDiagonal ||
        options.linear.kind == LinearSolverKind::conjugateGradientIncompleteCholesky) {
      throw std::invalid_argument(
          "radau5 needs a direct linear solver (its iteration matrices are not symmetric): "
          "choose automatic, dense_lu or sparse_lu");
    }
    if (options.maxNewtonIterations < 1) {
      throw std::invalid_argument("radau5: maxNewtonIterations must be at least 1");
    }
    // Fixed steps have no tolerances: Newton iterates to about rounding (see step()).
    fixed_.rtol = 1e-10;
    fixed_.atol = 1e-12;
  }

  std::string_view name() const override { return "radau5"; }
  int order() const override { return 5; }
  int errorOrder() const override { return 3; }
  ControllerSettings controllerDefaults() const override {
    ControllerSettings s;
    s.kind = ControllerKind::gustafsson;
    s.limits = {0.9, 0.2, 8};  // RADAU5: SAFE, 1/FACL, 1/FACR
    return s;
  }
  const SolverCounters& solverCounters() const override { return matrix_.counters(); }

  /// RADAU5 works with rtol' = 0.1 rtol^(2/3) and atol' = atol rtol' / rtol: its error
  /// estimate is of order 3 for a method of order 5, and it overestimates the error of the
  /// step by about that much (HNW II, section IV.8). The driver's scale is the user's; the
  /// norm is rescaled in errorNorm().
  void setTolerances(double rtol, double atol, std::span<const double> perComponent) override {
    const double inner = 0.1 * std::pow(rtol, 2.0 / 3.0);
    normFactor_ = rtol / inner;
    adaptive_.rtol = inner;
    adaptive_.atol = atol / normFactor_;
    adaptive_.perComponent.assign(perComponent.begin(), perComponent.end());
    for (double& a : adaptive_.perComponent)
      a /= normFactor_;
  }
  double errorNorm(std::span<const double> error, std::span<const double> scale) const override {
    // scale_i = atol_i + rtol max(...) times rtol' / rtol is RADAU5's own.
    return ErrorControlledStepper::errorNorm(error, scale) * normFactor_;
  }

  void reset() override {
    continuable_ = false;
    first_ = true;
    pending_ = false;
    haveF0_ = false;
    refreshJacobian_ = true;
    faccon_ = 1;
  }

  void step(OdeSystem& system, double t, double h) override {
    requireStepSize(h);
    const std::size_t n = system.dimension();
    if (state_.size() != n) {
      state_.resize(n);
      next_.resize(n);
      error_.resize(n);
    }
    system.getState(state_);
    tolerances_ = &fixed_;
    fixedStep_ = true;
    try {
      attempt(system, t, state_, h, next_, error_);
    } catch (...) {
      tolerances_ = &adaptive_;
      fixedStep_ = false;
      throw;
    }
    tolerances_ = &adaptive_;
    fixedStep_ = false;
    accept(system);
    system.setState(next_);
  }

  void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
               std::span<double> xNew, std::span<double> error) override {
    requireStepSize(h);
    const std::size_t n = x.size();
    requireSize(xNew.size(), n, "radau5 attempt (xNew)");
    requireSize(error.size(), n, "radau5 attempt (error)");
    resize(n);
    const Tolerances& tol = *tolerances_;
    if (!tol.perComponent.empty()) requireSize(tol.perComponent.size(), n, "radau5 atol");
    const bool retry = pending_;  // the last attempt was rejected or failed
    pending_ = true;
    std::copy(x.begin(), x.end(), x0_.begin());
    t0_ = t;
    h_ = h;
    for (std::size_t i = 0; i < n; ++i)
      scale_[i] = tol.at(i) + tol.rtol * std::abs(x[i]);
    if (!(haveF0_ && t == f0T_ && std::equal(x.begin(), x.end(), f0X_.begin()))) {
      evaluate(system, x, t, f0_);
      std::copy(x.begin(), x.end(), f0X_.begin());
      f0T_ = t;
      haveF0_ = true;
    }
    prepareMatrices(system, t, x, h, retry);
    startingValues(t, x, h);
    const double theta = newton(system, t, x, h, tol);
    for (std::size_t i = 0; i < n; ++i)
      xNew[i] = x[i] + z(2)[i];
    estimateError(system, t, x, xNew, h, tol, retry, error);
    std::copy(xNew.begin(), xNew.end(), pendingX1_.begin());
    pendingTheta_ = theta;
  }

  void accept(const OdeSystem&) override {
    std::copy(x0_.begin(), x0_.end(), acceptedX0_.begin());
    std::copy(z_.begin(), z_.end(), acceptedZ_.begin());
    std::copy(pendingX1_.begin(), pendingX1_.end(), acceptedX1_.begin());
    acceptedT0_ = t0_;
    acceptedH_ = h_;
    continuable_ = true;
    accepted_ = true;
    first_ = false;
    pending_ = false;
    // RADAU5: J is kept while Newton contracts fast (theta <= THET).
    refreshJacobian_ = !(pendingTheta_ <= options_.jacobianReuse);
  }

  /// The collocation polynomial through (t0, x0), (t0 + c_i h, x0 + Z_i).
  void interpolate(double tau, std::span<double> out) const override {
    if (!accepted_) throw std::logic_error("radau5: interpolate before any accepted step");
    polynomial(acceptedX0_, acceptedZ_, (tau - acceptedT0_) / acceptedH_, out);
  }

 private:
  std::span<double> z(std::size_t i) { return {z_.data() + i * n_, n_}; }

  void resize(std::size_t n) {
    if (n_ == n) return;
    n_ = n;
    for (auto* v : {&x0_, &f0_, &f0X_, &scale_, &y_, &rhs_, &re_, &im_, &ze_, &err_, &pendingX1_,
                    &acceptedX0_, &acceptedX1_, &jacobianX_})
      v->assign(n, 0.0);
    for (auto* v : {&z_, &w_, &dw_, &f_, &acceptedZ_, &g_})
      v->assign(3 * n, 0.0);
    haveJacobian_ = haveF0_ = continuable_ = accepted_ = false;
    first_ = true;
  }

  void evaluate(const OdeSystem& system, std::span<const double> x, double t,
                std::span<double> out) {
    system.evaluateDerivatives(x, t, out);
    ++evaluations_;
  }

  static void polynomial(std::span<const double> x0, std::span<const double> Z, double s,
                         std::span<double> out) {
    const auto& k = coefficients();
    double L[3];
    for (int i = 0; i < 3; ++i) {
      double l = s / k.c[i];
      for (int j = 0; j < 3; ++j)
        if (j != i) l *= (s - k.c[j]) / (k.c[i] - k.c[j]);
      L[i] = l;
    }
    const std::size_t n = out.size();
    for (std::size_t i = 0; i < n; ++i)
      out[i] = x0[i] + L[0] * Z[i] + L[1] * Z[n + i] + L[2] * Z[2 * n + i];
  }

  /// J (kept from an earlier point unless it must be refreshed) and the two factorisations
  /// for step h (kept when neither J nor h changed).
  void prepareMatrices(const OdeSystem& system, double t, std::span<const double> x, double h,
                       bool retry) {
    const auto& k = coefficients();
    const bool atJacobianPoint =
        haveJacobian_ && t == jacobianT_ && std::equal(x.begin(), x.end(), jacobianX_.begin());
    // After a rejection or a failure RADAU5 re-evaluates J unless it is already this point's.
    if (!haveJacobian_ || (!atJacobianPoint && (refreshJacobian_ || retry))) {
      const std::uint64_t before = matrix_.jacobianEvaluations();
      matrix_.setScale(scale_, h, tolerances_->rtol);
      matrix_.evaluateJacobian(system, x, t, f0_);
      evaluations_ += matrix_.jacobianEvaluations() - before;
      std::copy(x.begin(), x.end(), jacobianX_.begin());
      jacobianT_ = t;
      haveJacobian_ = true;
      factorised_ = false;
    }
    if (factorised_ && h == factorisedH_) return;
    factorised_ = false;
    const bool ok = matrix_.factorize(k.gamma / h, 1.0) &&
                    complex_.factorize(matrix_.jacobian(), {k.alpha / h, -k.beta / h},
                                       matrix_.secondOrderWidth());
    ++matrix_.counters().factorizations;  // the complex one
    if (complex_.reduced()) ++matrix_.counters().reducedFactorizations;
    if (!ok) {
      throw StepFailure("radau5: an iteration matrix is singular at t = " + formatNumber(t) +
                        " (h = " + formatNumber(h) + "): try a smaller step");
    }
    factorised_ = true;
    factorisedH_ = h;
  }

  /// Z from the last accepted step's collocation polynomial when this step continues it
  /// (RADAU5's extrapolated starting values), else zero; W = T^-1 Z.
  void startingValues(double t, std::span<const double> x, double h) {
    const auto& k = coefficients();
    const bool continues = continuable_ && t == acceptedT0_ + acceptedH_ &&
                           std::equal(x.begin(), x.end(), acceptedX1_.begin());
    for (std::size_t i = 0; i < 3; ++i) {
      auto zi = z(i);
      if (!continues) {
        std::fill(zi.begin(), zi.end(), 0.0);
        continue;
      }
      polynomial(acceptedX0_, acceptedZ_, (t + k.c[i] * h - acceptedT0_) / acceptedH_, zi);
      for (std::size_t j = 0; j < n_; ++j)
        zi[j] -= x[j];
    }
    transform(k.TI, z_, w_);
  }

  /// out_r = sum_j M[r][j] in_j, blockwise (three blocks of n).
  void transform(const double (&M)[3][3], std::span<const double> in, std::span<double> out) {
    for (std::size_t i = 0; i < n_; ++i) {
      const double a = in[i], b = in[n_ + i], c = in[2 * n_ + i];
      for (std::size_t r = 0; r < 3; ++r)
        out[r * n_ + i] = M[r][0] * a + M[r][1] * b + M[r][2] * c;
    }
  }

  [[noreturn]] void newtonFailed(double t, double h, const char* why) {
    ++matrix_.counters().convergenceFailures;
    throw NewtonFailure("radau5: Newton's method did not converge at t = " + formatNumber(t) +
                        " (step h = " + formatNumber(h) + "): " + why +
                        (fixedStep_ ? "; a fixed step cannot shrink: try a smaller dt"
                                    : "; the step is retried with a smaller h"));
  }

  /// Simplified Newton on the transformed stage system, RADAU5's convergence control
  /// (HNW II, section IV.8): stops when theta/(1 - theta) |dW| <= fnewt, gives up when the
  /// contraction theta reaches 0.99 or predicts no convergence within maxNewtonIterations.
  /// Returns the last contraction rate (the Jacobian-reuse test's theta).
  double newton(const OdeSystem& system, double t, std::span<const double> x, double h,
                const Tolerances& tol) {
    const auto& k = coefficients();
    // A fixed step cannot be retried with a smaller h: iterate on while Newton contracts.
    const int nit =
        fixedStep_ ? std::max(options_.maxNewtonIterations, 50) : options_.maxNewtonIterations;
    const double fnewt = std::max(10 * kEps / tol.rtol, std::min(0.03, std::sqrt(tol.rtol)));
    double faccon = std::pow(std::max(faccon_, kEps), 0.8);
    double theta = options_.jacobianReuse;
    double dynold = 0, thqold = 0;
    const std::size_t n = n_;
    for (int newt = 1;; ++newt) {
      if (newt > nit) newtonFailed(t, h, "too many iterations");
      ++matrix_.counters().newtonIterations;
      for (std::size_t i = 0; i < 3; ++i) {
        const auto zi = z(i);
        for (std::size_t j = 0; j < n; ++j)
          y_[j] = x[j] + zi[j];
        evaluate(system, y_, t + k.c[i] * h, {f_.data() + i * n, n});
      }
      if (!std::all_of(f_.begin(), f_.end(), [](double v) { return std::isfinite(v); })) {
        newtonFailed(t, h, "f is not finite at the stage values");
      }
      transform(k.TI, f_, g_);
      const double* w0 = w_.data();
      const double* w1 = w0 + n;
      const double* w2 = w1 + n;
      for (std::size_t j = 0; j < n; ++j) {
        rhs_[j] = g_[j] - k.gamma / h * w0[j];
        re_[j] = g_[n + j] - (k.alpha * w1[j] + k.beta * w2[j]) / h;
        im_[j] = g_[2 * n + j] - (-k.beta * w1[j] + k.alpha * w2[j]) / h;
      }
      if (!matrix_.solve(rhs_, {dw_.data(), n}) ||
          !complex_.solve(re_, im_, {dw_.data() + n, n}, {dw_.data() + 2 * n, n})) {
        newtonFailed(t, h, "the linear solver failed");
      }
      double sum = 0;
      for (std::size_t r = 0; r < 3; ++r) {
        for (std::size_t j = 0; j < n; ++j) {
          const double q = dw_[r * n + j] / scale_[j];
          sum += q * q;
        }
      }
      const double dyno = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(3 * n, 1)));
      if (!std::isfinite(dyno)) newtonFailed(t, h, "the correction is not finite");
      if (newt > 1) {
        const double thq = dyno / dynold;
        theta = newt == 2 ? thq : std::sqrt(thq * thqold);
        thqold = thq;
        // A fixed step iterates to rounding, where the corrections stop shrinking: once they
        // are below fixed_'s own tolerances (1e-10 relative) and shrink by less than half, the
        // iterate is as good as rounding lets it be (cloth-fold stalls at 0.013 of them).
        if (fixedStep_ && dyno <= 1 && thq >= 0.5) break;
        if (!(theta < 0.99)) newtonFailed(t, h, "the iteration does not contract");
        faccon = theta / (1 - theta);
        const double predicted = faccon * dyno * std::pow(theta, nit - 1 - newt) / fnewt;
        if (predicted >= 1 && !fixedStep_) newtonFailed(t, h, "it would not converge in time");
      }
      dynold = std::max(dyno, kEps);
      for (std::size_t i = 0; i < 3 * n; ++i)
        w_[i] += dw_[i];
      transform(k.T, w_, z_);
      if (faccon * dyno <= fnewt) break;
    }
    faccon_ = faccon;
    return theta;
  }

  /// err = (gamma/h I - J)^-1 (f(x0) + sum e_i Z_i / h); on the first step and after a
  /// rejection an estimate >= 1 is filtered once more through f(x0 + err) (HNW II, (IV.8.20)),
  /// which keeps stiff components from inflating it.
  void estimateError(const OdeSystem& system, double t, std::span<const double> x,
                     std::span<const double> xNew, double h, const Tolerances& tol, bool retry,
                     std::span<double> error) {
    const auto& k = coefficients();
    const std::size_t n = n_;
    for (std::size_t j = 0; j < n; ++j) {
      ze_[j] = (k.e[0] * z_[j] + k.e[1] * z_[n + j] + k.e[2] * z_[2 * n + j]) / h;
      rhs_[j] = f0_[j] + ze_[j];
    }
    if (!matrix_.solve(rhs_, err_)) newtonFailed(t, h, "the linear solver failed");
    if (first_ || retry) {
      double sum = 0;
      for (std::size_t j = 0; j < n; ++j) {
        const double s = tol.at(j) + tol.rtol * std::max(std::abs(x[j]), std::abs(xNew[j]));
        sum += (err_[j] / s) * (err_[j] / s);
      }
      if (std::sqrt(sum / static_cast<double>(std::max<std::size_t>(n, 1))) >= 1) {
        for (std::size_t j = 0; j < n; ++j)
          y_[j] = x[j] + err_[j];
        evaluate(system, y_, t, rhs_);
        for (std::size_t j = 0; j < n; ++j)
          rhs_[j] += ze_[j];
        if (!matrix_.solve(rhs_, err_)) newtonFailed(t, h, "the linear solver failed");
      }
    }
    std::copy(err_.begin(), err_.end(), error.begin());
  }

  RadauOptions options_;
  detail::IterationMatrix matrix_;
  detail::ComplexIterationMatrix complex_;
  Tolerances adaptive_, fixed_;
  double normFactor_ = 1;  // rtol / rtol' (see setTolerances)
  const Tolerances* tolerances_ = &adaptive_;
  std::size_t n_ = static_cast<std::size_t>(-1);
  // The attempt's data: start, stage increments Z (3 blocks of n) and their transform W.
  std::vector<double> x0_, f0_, f0X_, scale_, y_, rhs_, re_, im_, ze_, err_, pendingX1_;
  std::vector<double> z_, w_, dw_, f_, g_;
  double t0_ = 0, h_ = 0, f0T_ = 0, pendingTheta_ = 0;
  // The last accepted step, for interpolate() and the next starting values.
  std::vector<double> acceptedX0_, acceptedX1_, acceptedZ_;
  double acceptedT0_ = 0, acceptedH_ = 1;
  // Jacobian and factorisations.
  std::vector<double> jacobianX_;
  double jacobianT_ = 0, factorisedH_ = 0, faccon_ = 1;
  bool haveJacobian_ = false, refreshJacobian_ = true, factorised_ = false;
  bool fixedStep_ = false;  // inside step(): see newton()
  bool haveF0_ = false, continuable_ = false, accepted_ = false, first_ = true, pending_ = false;
  std::vector<double> state_, next_, error_;  // step()'s own buffers
};

}  // namespace

std::unique_ptr<ErrorControlledStepper> makeRadauStepper(std::string_view name,
                                                         const RadauOptions& options) {
  if (name == "radau5") return std::make_unique<Radau5>(options);
  throw std::invalid_argument("unknown Radau method '" + std::string(name) + "'; valid: radau5");
}

namespace detail {

void addRadauSteppers(std::vector<StepperEntry>& registry) {
  const RadauOptions d;
  const auto specs =
      joined(linearAlgebraOptionSpecs(d.jacobian, d.linear),
             {{"newton_iterations", std::to_string(d.maxNewtonIterations),
               "Newton gives up after this many iterations (RADAU5's NIT), >= 1"},
              {"jacobian_reuse", formatNumber(d.jacobianReuse),
               "J is kept for the next step while Newton's contraction rate stays at most "
               "this (RADAU5's THET), >= 0"}});
  registry.push_back(
      {{"radau5", 5,
        "Radau IIA (Hairer-Wanner RADAU5), order 5, implicit, L-stable, stiffly accurate, "
        "simplified Newton with Jacobian reuse: stiff problems at tight tolerances",
        true, "", specs},
       [](const MethodOptions& given) {
         RadauOptions o;
         const OptionReader r("radau5", given);
         readLinearAlgebra(r, o.jacobian, o.linear);
         o.maxNewtonIterations = r.whole("newton_iterations", o.maxNewtonIterations, 1);
         o.jacobianReuse = r.number("jacobian_reuse", o.jacobianReuse, 0, true);
         return std::make_unique<Radau5>(o);
       }});
}

}  // namespace detail
}  // namespace phase
