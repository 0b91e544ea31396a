#include "phase/ode/rosenbrock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common_options.hpp"
#include "iteration_matrix.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/number_format.hpp"
#include "stepper_families.hpp"

namespace phase {
namespace {

const double kDefaultRtol = IntegrateOptions{}.rtol;
const double kDefaultAtol = IntegrateOptions{}.atol;

/// What rosenbrock23 and the RODAS methods share: J and df/dt at the step's start (kept while a
/// rejected step is retried from the same point), the linear solver, counters, and step().
class RosenbrockBase : public ErrorControlledStepper, public CountsSolverWork {
 public:
  explicit RosenbrockBase(const RosenbrockOptions& options)
      : matrix_(options.jacobian, options.linear) {
    // No W-method: a Jacobian error costs order, so central differences at tight rtol.
    matrix_.setDifferenceScheme(DifferenceScheme::automatic);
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
    // Fixed steps have no tolerances: the difference increments are scaled by the error
    // weights of IntegrateOptions' default ones (an adaptive run passes its own to errorNorm).
    if (weights_.size() != n) weights_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      weights_[i] = kDefaultRtol * std::abs(state_[i]) + kDefaultAtol;
    weightsRtol_ = kDefaultRtol;
    haveWeights_ = true;
    attempt(system, t, state_, h, next_, error_);
    accept(system);
    system.setState(next_);
  }

  void reset() override {
    haveJacobian_ = false;
    haveFsal_ = false;
    haveWeights_ = false;
  }
  const SolverCounters& solverCounters() const override { return matrix_.counters(); }

  /// The driver's rtol: that of the weights errorNorm() keeps (JacobianEvaluator::setScale).
  void setTolerances(double rtol, double, std::span<const double>) override { weightsRtol_ = rtol; }

  /// The default norm. The driver hands its error weights atol_i + rtol max(|x_i|, |xNew_i|)
  /// to every attempt's norm: they are kept as the scale of the next finite-difference
  /// Jacobian's increments (JacobianEvaluator::setScale), so that a component far below 1 is
  /// perturbed by its own size. Allocates only when the dimension changes.
  double errorNorm(std::span<const double> error, std::span<const double> scale) const override {
    if (weights_.size() == scale.size()) {
      std::copy(scale.begin(), scale.end(), weights_.begin());
    } else {
      weights_.assign(scale.begin(), scale.end());
    }
    haveWeights_ = true;
    return ErrorControlledStepper::errorNorm(error, scale);
  }

 protected:
  void resize(std::size_t n, std::size_t stages) {
    if (x0_.size() == n && k_.size() == stages * n) return;
    for (auto* v : {&x0_, &f0_, &ft_, &y_, &fy_, &rhs_, &jacobianX_, &x1_, &fsal_, &fsalX_})
      v->resize(n);
    k_.resize(stages * n);
    haveJacobian_ = haveFsal_ = false;
  }
  std::span<double> k(std::size_t i) { return {k_.data() + i * x0_.size(), x0_.size()}; }
  std::span<const double> k(std::size_t i) const {
    return {k_.data() + i * x0_.size(), x0_.size()};
  }

  /// f0 = f(x, t) (reused from the last accepted step when it ended there), J and df/dt at
  /// (x, t) (reused when a rejected step is retried, unless J was differenced before the
  /// driver's error weights were known), and the factorised alpha I - beta J for step h.
  void prepare(const OdeSystem& system, double t, std::span<const double> x, double h, double alpha,
               double beta) {
    const std::uint64_t before = matrix_.jacobianEvaluations();
    std::copy(x.begin(), x.end(), x0_.begin());
    t0_ = t;
    if (haveFsal_ && t == fsalT_ && std::equal(x.begin(), x.end(), fsalX_.begin())) {
      std::copy(fsal_.begin(), fsal_.end(), f0_.begin());
    } else {
      evaluate(system, x, t, f0_);
    }
    const bool weighted = haveWeights_ && weights_.size() == x.size();
    if (!(haveJacobian_ && jacobianWeighted_ == weighted && t == jacobianT_ &&
          std::equal(x.begin(), x.end(), jacobianX_.begin()))) {
      if (weighted) {
        matrix_.setScale(weights_, h, weightsRtol_);
      } else {
        matrix_.clearScale();  // the first step of a run: Hairer's unweighted increments
      }
      matrix_.evaluateJacobian(system, x, t, f0_);
      jacobianWeighted_ = weighted;
      const auto* provider = dynamic_cast<const JacobianProvider*>(&system);
      if (provider != nullptr && provider->autonomous()) {
        std::fill(ft_.begin(), ft_.end(), 0.0);
      } else {
        const double dt =
            std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(t));
        evaluate(system, x, t + dt, ft_);
        for (std::size_t i = 0; i < ft_.size(); ++i)
          ft_[i] = (ft_[i] - f0_[i]) / dt;
      }
      std::copy(x.begin(), x.end(), jacobianX_.begin());
      jacobianT_ = t;
      haveJacobian_ = true;
    }
    evaluations_ += matrix_.jacobianEvaluations() - before;
    if (!matrix_.factorize(alpha, beta)) {
      throw StepFailure(std::string(name()) +
                            ": the matrix I - gamma h J is singular at t = " + formatNumber(t) +
                            " (h = " + formatNumber(1 / alpha) + "): try a smaller step",
                        StepFailureKind::singularMatrix);
    }
  }
  void evaluate(const OdeSystem& system, std::span<const double> x, double t,
                std::span<double> out) {
    system.evaluateDerivatives(x, t, out);
    ++evaluations_;
  }
  void solve(std::span<const double> b, std::span<double> x) {
    if (!matrix_.solve(b, x)) {
      throw StepFailure(std::string(name()) + ": the linear solver did not converge at t = " +
                            formatNumber(t0_) + ": use a direct linear solver",
                        StepFailureKind::linearSolver);
    }
  }
  /// Keeps f(x1, t1) for the next step's first stage.
  void keepFsal(double t1, std::span<const double> x1, std::span<const double> f1) {
    std::copy(x1.begin(), x1.end(), fsalX_.begin());
    std::copy(f1.begin(), f1.end(), fsal_.begin());
    fsalT_ = t1;
    haveFsal_ = true;
  }

  detail::IterationMatrix matrix_;
  std::vector<double> x0_, f0_, ft_, y_, fy_, rhs_, k_, jacobianX_, x1_, fsal_, fsalX_;
  double t0_ = 0, h_ = 0;
  double jacobianT_ = 0, fsalT_ = 0;
  bool haveJacobian_ = false, haveFsal_ = false, jacobianWeighted_ = false;
  // The driver's error weights from the last errorNorm() (see there).
  mutable std::vector<double> weights_;
  mutable bool haveWeights_ = false;
  double weightsRtol_ = kDefaultRtol;         // the rtol of weights_
  std::vector<double> state_, next_, error_;  // step()'s own buffers
};

class Rosenbrock23 final : public RosenbrockBase {
 public:
  using RosenbrockBase::RosenbrockBase;
  std::string_view name() const override { return "rosenbrock23"; }
  int order() const override { return 2; }
  int errorOrder() const override { return 2; }

  void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
               std::span<double> xNew, std::span<double> error) override {
    requireStepSize(h);
    const std::size_t n = x.size();
    requireSize(xNew.size(), n, "rosenbrock23 attempt (xNew)");
    requireSize(error.size(), n, "rosenbrock23 attempt (error)");
    resize(n, 3);
    if (f2_.size() != n) {
      f2_.resize(n);
      pendingX1_.resize(n);
      pendingF2_.resize(n);
    }
    prepare(system, t, x, h, 1.0, h * kD);  // W = I - h d J
    h_ = h;
    // Shampine & Reichelt (1997), section 3.1, as in ode23s.
    auto k1 = k(0), k2 = k(1), k3 = k(2);
    for (std::size_t i = 0; i < n; ++i)
      rhs_[i] = f0_[i] + h * kD * ft_[i];
    solve(rhs_, k1);
    for (std::size_t i = 0; i < n; ++i)
      y_[i] = x[i] + 0.5 * h * k1[i];
    evaluate(system, y_, t + 0.5 * h, fy_);  // F1
    for (std::size_t i = 0; i < n; ++i)
      rhs_[i] = fy_[i] - k1[i];
    solve(rhs_, k2);
    for (std::size_t i = 0; i < n; ++i) {
      k2[i] += k1[i];
      xNew[i] = x[i] + h * k2[i];
    }
    evaluate(system, xNew, t + h, f2_);  // F2, the next step's F0
    for (std::size_t i = 0; i < n; ++i) {
      rhs_[i] = f2_[i] - kE32 * (k2[i] - fy_[i]) - 2 * (k1[i] - f0_[i]) + h * kD * ft_[i];
    }
    solve(rhs_, k3);
    for (std::size_t i = 0; i < n; ++i)
      error[i] = h / 6 * (k1[i] - 2 * k2[i] + k3[i]);
    std::copy(xNew.begin(), xNew.end(), pendingX1_.begin());
    std::copy(f2_.begin(), f2_.end(), pendingF2_.begin());
    pendingT1_ = t + h;
  }

  void accept(const OdeSystem&) override {
    // The interpolant needs x0, h, k1, k2, all still in place from attempt().
    keepFsal(pendingT1_, pendingX1_, pendingF2_);
    accepted_ = true;
  }

  void interpolate(double tau, std::span<double> out) const override {
    if (!accepted_) throw std::logic_error("rosenbrock23: interpolate before any accepted step");
    // x(t0 + s h) = x0 + h [s (1 - s) / (1 - 2d) k1 + s (s - 2d) / (1 - 2d) k2]  (ode23s).
    const double s = (tau - t0_) / h_;
    const double a1 = s * (1 - s) / (1 - 2 * kD);
    const double a2 = s * (s - 2 * kD) / (1 - 2 * kD);
    const auto k1 = k(0), k2 = k(1);
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = x0_[i] + h_ * (a1 * k1[i] + a2 * k2[i]);
  }

 private:
  static constexpr double kSqrt2 = 1.41421356237309504880;
  static constexpr double kD = 1 / (2 + kSqrt2);
  static constexpr double kE32 = 6 + kSqrt2;
  std::vector<double> f2_, pendingX1_, pendingF2_;
  double pendingT1_ = 0;
  bool accepted_ = false;
};

/// A RODAS-type method from its tableau (RodasTableau, rodas_tableaux.cpp): stiffly accurate,
/// so the solution is the last stage's argument plus its increment, and that increment is
/// the error estimate; dense output from tableau.dense.
class RodasStepper final : public RosenbrockBase {
 public:
  RodasStepper(const RodasTableau& tableau, const RosenbrockOptions& options)
      : RosenbrockBase(options), t_(tableau) {}
  std::string_view name() const override { return t_.name; }
  int order() const override { return t_.order; }
  int errorOrder() const override { return t_.embeddedOrder; }

  void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
               std::span<double> xNew, std::span<double> error) override {
    requireStepSize(h);
    const std::size_t n = x.size();
    const auto stages = static_cast<std::size_t>(t_.stages);
    requireSize(xNew.size(), n, "rodas attempt (xNew)");
    requireSize(error.size(), n, "rodas attempt (error)");
    resize(n, stages);
    if (dense_.size() != t_.dense.size() * n) {
      dense_.resize(t_.dense.size() * n);
      pendingX1_.resize(n);
    }
    prepare(system, t, x, h, 1.0 / (t_.gamma * h), 1.0);
    h_ = h;
    for (std::size_t s = 0; s < stages; ++s) {
      std::span<const double> argument = x;
      if (s > 0) {
        for (std::size_t i = 0; i < n; ++i) {
          double sum = x[i];
          for (std::size_t j = 0; j < s; ++j)
            sum += t_.a[s][j] * k(j)[i];
          y_[i] = sum;
        }
        argument = y_;
        evaluate(system, argument, t + t_.alpha[s] * h, fy_);
      }
      const std::span<const double> f = s == 0 ? std::span<const double>(f0_) : fy_;
      for (std::size_t i = 0; i < n; ++i) {
        double sum = f[i] + t_.gammaSum[s] * h * ft_[i];
        for (std::size_t j = 0; j < s; ++j)
          sum += t_.c[s][j] / h * k(j)[i];
        rhs_[i] = sum;
      }
      solve(rhs_, k(s));
    }
    // Stiffly accurate: x1 = y_s + u_s, the embedded solution is y_s, so the error is u_s.
    const auto last = k(stages - 1);
    for (std::size_t i = 0; i < n; ++i) {
      xNew[i] = y_[i] + last[i];
      error[i] = last[i];
    }
    std::copy(xNew.begin(), xNew.end(), pendingX1_.begin());
  }

  void accept(const OdeSystem&) override {
    const std::size_t n = x0_.size();
    const auto columns = static_cast<std::size_t>(t_.denseColumns);
    for (std::size_t r = 0; r < t_.dense.size(); ++r) {
      for (std::size_t i = 0; i < n; ++i) {
        double sum = 0;
        for (std::size_t j = 0; j < columns; ++j)
          sum += t_.dense[r][j] * k(j)[i];
        dense_[r * n + i] = sum;
      }
    }
    std::copy(pendingX1_.begin(), pendingX1_.end(), x1_.begin());
    accepted_ = true;
  }

  /// x(s) = (1 - s) x0 + s (x1 + (1 - s) (d_1 + s (d_2 + s (...)))).
  void interpolate(double tau, std::span<double> out) const override {
    if (!accepted_) {
      throw std::logic_error(std::string(t_.name) + ": interpolate before any accepted step");
    }
    const double s = (tau - t0_) / h_;
    const std::size_t n = out.size(), rows = t_.dense.size();
    for (std::size_t i = 0; i < n; ++i) {
      double inner = dense_[(rows - 1) * n + i];
      for (std::size_t r = rows - 1; r-- > 0;)
        inner = dense_[r * n + i] + s * inner;
      out[i] = (1 - s) * x0_[i] + s * (x1_[i] + (1 - s) * inner);
    }
  }

 private:
  const RodasTableau& t_;
  std::vector<double> dense_, pendingX1_;
  bool accepted_ = false;
};

}  // namespace

std::unique_ptr<ErrorControlledStepper> makeRosenbrockStepper(std::string_view name,
                                                              const RosenbrockOptions& options) {
  if (name == "rosenbrock23") return std::make_unique<Rosenbrock23>(options);
  if (name == "rodas4" || name == "rodas5p") {
    return std::make_unique<RodasStepper>(rodasTableau(name), options);
  }
  throw std::invalid_argument("unknown Rosenbrock method '" + std::string(name) +
                              "'; valid: rosenbrock23, rodas4, rodas5p");
}

namespace detail {

void addRosenbrockSteppers(std::vector<StepperEntry>& registry) {
  const RosenbrockOptions defaults;
  const auto specs = linearAlgebraOptionSpecs(defaults.jacobian, defaults.linear);
  const auto read = [](std::string_view name, const MethodOptions& given) {
    RosenbrockOptions o;
    readLinearAlgebra(OptionReader(name, given), o.jacobian, o.linear);
    return o;
  };
  registry.push_back({{"rosenbrock23", 2,
                       "Rosenbrock (Shampine's ode23s), order 2, error order 3, L-stable, "
                       "linearly implicit: stiff problems at loose tolerances",
                       true, "", specs},
                      [read](const MethodOptions& given) {
                        return std::make_unique<Rosenbrock23>(read("rosenbrock23", given));
                      }});
  registry.push_back({{"rodas4", 4,
                       "Rosenbrock RODAS (Hairer-Wanner), order 4, embedded order 3, "
                       "L-stable, stiffly accurate: stiff problems at tight tolerances",
                       true, "", specs},
                      [read](const MethodOptions& given) {
                        return std::make_unique<RodasStepper>(rodasTableau("rodas4"),
                                                              read("rodas4", given));
                      }});
  registry.push_back({{"rodas5p", 5,
                       "Rosenbrock Rodas5P (Steinebach 2023), order 5, embedded order 4, "
                       "L-stable, stiffly accurate: stiff problems at 1e-8 ... 1e-2",
                       true, "", specs},
                      [read](const MethodOptions& given) {
                        return std::make_unique<RodasStepper>(rodasTableau("rodas5p"),
                                                              read("rodas5p", given));
                      }});
}

}  // namespace detail
}  // namespace phase
