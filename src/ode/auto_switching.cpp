#include "phase/ode/auto_switching.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <vector>

#include "common_options.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/number_format.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/rosenbrock.hpp"
#include "stepper_families.hpp"

namespace phase {

namespace {
// Power iterations of the check before a run's first fixed step (checkState).
constexpr int kFirstIterations = 12;
}  // namespace

double realStabilityBoundary(ErrorControlledStepper& method) {
  double lambda = 0;
  auto test = makeOdeSystem(
      [&lambda](std::span<const double> y, double, std::span<double> f) { f[0] = -lambda * y[0]; },
      {1.0});
  const auto amplification = [&](double x) {
    lambda = x;
    const double y0[] = {1.0};
    double y1 = 0, error = 0;
    method.reset();
    method.setTolerances(1e-6, 1e-9, {});
    method.attempt(test, 0.0, y0, 1.0, {&y1, 1}, {&error, 1});
    return std::abs(y1);
  };
  // A step that fails (a Newton method's convergence test at h = 1 and a large x) says
  // nothing against stability: only explicit methods, which never fail, are measured here.
  const auto stable = [&](double x) {
    try {
      return amplification(x) <= 1 + 1e-12;
    } catch (const StepFailure&) {
      return true;
    }
  };
  // Every explicit method's boundary is below 100 (it grows at most linearly with the number
  // of stages); a method stable at every one of these points is taken as stable throughout.
  double x = 0;
  for (int k = 1; k <= 1000; ++k) {
    const double next = 0.1 * k;
    if (!stable(next)) {
      double lo = x, hi = next;
      for (int i = 0; i < 50; ++i)
        (stable(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
      method.reset();
      return lo;
    }
    x = next;
    if (k == 10) {  // a method stable at 1 and at 10^2 ... 10^6 is not explicit: stop early
      bool all = true;
      for (double big = 100; big <= 1e6 && all; big *= 10)
        all = stable(big);
      if (all) {
        method.reset();
        return std::numeric_limits<double>::infinity();
      }
    }
  }
  method.reset();
  return x;
}

namespace {

class AutoSwitching final : public ErrorControlledStepper,
                            public CountsSolverWork,
                            public SwitchesMethods {
 public:
  /// `beta`: the explicit method's real stability boundary (realStabilityBoundary).
  /// `tightMethod` may be null (the stiff method at every rtol).
  AutoSwitching(std::unique_ptr<ErrorControlledStepper> explicitMethod,
                std::unique_ptr<ErrorControlledStepper> stiffMethod,
                std::unique_ptr<ErrorControlledStepper> tightMethod,
                std::unique_ptr<ErrorControlledStepper> fixedMethod, double beta,
                const AutoOptions& options)
      : explicit_(std::move(explicitMethod)),
        loose_(std::move(stiffMethod)),
        tight_(std::move(tightMethod)),
        fixed_(std::move(fixedMethod)),
        stiff_(loose_.get()),
        tightRtol_(options.tightRtol),
        interval_(options.checkInterval),
        current_(options.startStiff ? stiff_ : explicit_.get()),
        stepped_(current_),
        beta_(beta) {}

  std::string_view name() const override { return "auto"; }
  int order() const override { return current_->order(); }
  int errorOrder() const override { return current_->errorOrder(); }
  ControllerSettings controllerDefaults() const override { return current_->controller(); }

  void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
               std::span<double> xNew, std::span<double> error) override {
    resize(x.size());
    current_->attempt(system, t, x, h, xNew, error);
    syncEvaluations();
    lastT_ = t;
    lastH_ = h;
    lastXNew_ = xNew;
    lastError_ = error;
  }

  double errorNorm(std::span<const double> error, std::span<const double> scale) const override {
    lastScale_ = scale;
    return current_->errorNorm(error, scale);
  }

  void accept(const OdeSystem& system) override {
    current_->accept(system);
    stepped_ = current_;
    switchedAtLastAccept_ = false;
    if (current_ == stiff_) {
      ++counts_.stiffSteps;
      counts_.stiffTime += std::abs(lastH_);
    }
    if (++sinceCheck_ >= interval_) {
      sinceCheck_ = 0;
      check(system, lastT_ + lastH_, lastXNew_, lastError_, lastScale_, lastH_);
    }
    syncEvaluations();
  }

  /// The method that stepped chooses the next step if it does (bdf), unless the step was the
  /// last before a switch: the driver's restarted controller then takes over.
  std::optional<double> proposeStep(double h, double err, bool accepted) override {
    if (accepted && switchedAtLastAccept_) return std::nullopt;
    return current_->proposeStep(h, err, accepted);
  }
  /// A run's tolerances (given before its first attempt) pick its stiff method.
  void setTolerances(double rtol, double atol, std::span<const double> atolPerComponent) override {
    ErrorControlledStepper* const chosen =
        tight_ && rtol < tightRtol_ ? tight_.get() : loose_.get();
    if (current_ == stiff_) current_ = chosen;
    if (stepped_ == stiff_) stepped_ = chosen;
    stiff_ = chosen;
    explicit_->setTolerances(rtol, atol, atolPerComponent);
    stiff_->setTolerances(rtol, atol, atolPerComponent);
  }

  void prepareInterpolation(const OdeSystem& system) override {
    stepped_->prepareInterpolation(system);
    syncEvaluations();
  }
  void interpolate(double tau, std::span<double> out) const override {
    stepped_->interpolate(tau, out);
  }

  /// Fixed steps cannot shrink when the explicit method is unstable: the state is checked
  /// before the first step as well, and a step beyond the explicit method's boundary
  /// (h rho > beta) switches to the stiff method at once.
  void step(OdeSystem& system, double t, double h) override {
    requireStepSize(h);
    resize(system.dimension());
    if (fixed_ && stiff_ != fixed_.get()) {  // fixed steps: the fixed-step stiff method
      if (current_ == stiff_) current_ = fixed_.get();
      if (stepped_ == stiff_) stepped_ = fixed_.get();
      stiff_ = fixed_.get();
    }
    // A run's first step: one that does not start where the last one ended, within half a
    // step (drivers compute t as start + k h). A stepper reused for a second run is seen here;
    // reset() cannot tell, since it also comes between the steps of one run.
    if (!lastStepEnd_ || std::abs(t - *lastStepEnd_) > 0.5 * std::abs(h)) {
      checkState(system, t, h, true);
    }
    current_->step(system, t, h);
    lastStepEnd_ = t + h;
    stepped_ = current_;
    if (current_ == stiff_) {
      ++counts_.stiffSteps;
      counts_.stiffTime += std::abs(h);
    }
    if (++sinceCheck_ >= interval_) {
      sinceCheck_ = 0;
      checkState(system, t + h, h, false);
    }
    syncEvaluations();
  }

  void reset() override {
    explicit_->reset();
    loose_->reset();
    if (tight_) tight_->reset();
    if (fixed_) fixed_->reset();
    sinceCheck_ = 0;
  }

  const SolverCounters& solverCounters() const override {
    const auto* counting = dynamic_cast<const CountsSolverWork*>(stiff_);
    return counting ? counting->solverCounters() : none_;
  }
  const MethodSwitching& switching() const override { return counts_; }
  bool stiff() const override { return current_ == stiff_; }

 private:
  /// check() at the system's state before a fixed step. Between fixed steps of the explicit
  /// method: from f, in the error weights of the default tolerances, two iterations (f has by
  /// then taken up the modes the motion excites). Before a run's first fixed step (`first`) and
  /// under the stiff method: from f / |f| plus a fixed pattern of signs, in the plain norm,
  /// kFirstIterations iterations. f alone misses the stiff modes of a system that starts at rest: a
  /// chain of stiff springs held at one end, at its rest lengths under gravity, has f = g on every
  /// free mass and J f = 0 but next to the held one; it read h rho ~ 2 for h rho = 10, and dopri5
  /// had diverged by the next check. Two iterations from the signs read too much: in error
  /// weights the String of 20 masses (rho <= 141) read rho ~ 3000 or more (a spring that turns
  /// couples a position far from zero to one at zero, whose weight is atol), and in the plain
  /// norm cloth-on-sphere read h rho = 3.8 (J^2 maps positions to velocities through damping
  /// times stiffness, of other units) where 200-600 iterations converge to 0.73 and dopri5
  /// runs the scene at its step. Twelve iterations read 0.69.
  void checkState(const OdeSystem& system, double t, double h, bool first) {
    system.getState(x_);
    // Under the stiff method too: it damps the stiff modes out of f, so that f read them no
    // more (bdf on a chain of undamped stiff springs switched back to dopri5 and diverged).
    if (first || current_ == stiff_) {
      check(system, t, x_, {}, {}, h, true, kFirstIterations, true);
      return;
    }
    for (std::size_t i = 0; i < x_.size(); ++i)
      weights_[i] = IntegrateOptions{}.rtol * std::abs(x_[i]) + IntegrateOptions{}.atol;
    check(system, t, x_, {}, weights_, h, true, 2, false);
  }

  /// Estimates rho at (x, t) and switches when the last few checks agree.
  void check(const OdeSystem& system, double t, std::span<const double> x,
             std::span<const double> start, std::span<const double> weights, double h,
             bool fixedStep = false, int iterations = 2, bool signs = false) {
    ++counts_.stiffnessChecks;
    const double hRho =
        std::abs(h) * spectralRadius(system, t, x, start, weights, fixedStep, iterations, signs);
    const bool explicitNow = current_ == explicit_.get();
    const bool vote = explicitNow ? hRho > 0.9 * beta_ : hRho < 0.5 * beta_;
    votes_ = vote ? votes_ + 1 : 0;
    const bool unstable = fixedStep && explicitNow && hRho > beta_;
    if (votes_ < 3 && !unstable) return;
    votes_ = 0;
    current_ = explicitNow ? stiff_ : explicit_.get();
    current_->reset();
    ++counts_.switches;
    switchedAtLastAccept_ = true;
  }

  /// A power iteration on J v ~ (f(x + d v) - f(x)) / d, `iterations` steps (>= 2).
  /// Between adaptive steps, in the error weights and started from the error estimate (which the
  /// stiff components dominate), rho ~ |J w| / |w| of the last step, w = J v. Before fixed steps
  /// (checkState) there is no error estimate: the start is f (plus a fixed pattern of signs,
  /// `signs`), and rho ~ sqrt(|J^2 w| / |w|) over the last two steps (`twoStepGrowth`). The
  /// last ratio is a norm of J, which exceeds the spectral radius where J is far from normal in
  /// that norm: on the circle (J a rotation) at a point where y ~ 0, in error weights a
  /// thousandfold apart, it read rho ~ 1000 and fixed steps of 0.05 went stiff; J^2 = -I there
  /// in any norm, and a complex pair (a spring) makes single ratios oscillate. (Between adaptive
  /// steps the two-step growth was tried and missed stiffness: HIRES at rtol 1e-10 stayed
  /// explicit for 18,786 steps, where the last ratio switches after a few hundred.)
  double spectralRadius(const OdeSystem& system, double t, std::span<const double> x,
                        std::span<const double> start, std::span<const double> weights,
                        bool twoStepGrowth, int iterations, bool signs) {
    const std::size_t n = x.size();
    const bool weighted = weights.size() == n;
    const auto norm = [&](const std::vector<double>& v) {
      double sum = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double r = weighted ? v[i] / weights[i] : v[i];
        sum += r * r;
      }
      return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(n, 1)));
    };
    system.evaluateDerivatives(x, t, f0_);
    ++own_;
    if (start.size() == n) {
      std::copy(start.begin(), start.end(), v_.begin());
    } else if (signs) {  // in the plain norm (checkState passes no weights): of norm 1 as f / |f|
      const double nf = norm(f0_);
      const auto sign = [](std::size_t i) { return ((i * 2654435761u) >> 13) & 1u ? 1.0 : -1.0; };
      for (std::size_t i = 0; i < n; ++i)
        v_[i] = (nf > 0 && std::isfinite(nf) ? f0_[i] / nf : 0.0) + sign(i);
      // f / |f| may cancel the signs (y' = -1000 y, where both are +-1): the signs alone then.
      if (!(norm(v_) >= 0.5)) {
        for (std::size_t i = 0; i < n; ++i)
          v_[i] = sign(i);
      }
    } else {
      std::copy(f0_.begin(), f0_.end(), v_.begin());
    }
    std::copy(x.begin(), x.end(), y_.begin());
    const double size = std::max(norm(y_), 1.0);
    double rho = 0;
    double previous = 0;  // the ratio |J v| / |v| of the step before
    for (int k = 0; k < iterations; ++k) {
      const double nv = norm(v_);
      if (!(nv > 0) || !std::isfinite(nv)) break;
      const double d = std::sqrt(std::numeric_limits<double>::epsilon()) * size / nv;
      for (std::size_t i = 0; i < n; ++i)
        y_[i] = x[i] + d * v_[i];
      system.evaluateDerivatives(y_, t, f1_);
      ++own_;
      for (std::size_t i = 0; i < n; ++i)
        v_[i] = (f1_[i] - f0_[i]) / d;
      const double nJv = norm(v_);
      const double ratio = nJv / nv;
      rho = !twoStepGrowth ? ratio : k == 0 ? ratio : std::sqrt(ratio * previous);
      previous = ratio;
      if (nJv > 0 && std::isfinite(nJv)) {  // kept of norm 1: J^k v would overflow
        for (double& vi : v_)
          vi /= nJv;
      }
    }
    return std::isfinite(rho) ? rho : 0.0;
  }

  /// Work vectors, sized on the first step and when the dimension changes, so that checks
  /// allocate nothing.
  void resize(std::size_t n) {
    if (f0_.size() == n) return;
    for (auto* v : {&f0_, &f1_, &v_, &y_, &x_, &weights_})
      v->resize(n);
  }

  void syncEvaluations() {
    evaluations_ = own_ + explicit_->evaluations() + loose_->evaluations() +
                   (tight_ ? tight_->evaluations() : 0) + (fixed_ ? fixed_->evaluations() : 0);
  }

  // tight_ and fixed_ may be null (loose_ at every rtol, and at fixed steps).
  std::unique_ptr<ErrorControlledStepper> explicit_, loose_, tight_, fixed_;
  // The run's stiff method: loose_, or tight_ at a tight rtol, or fixed_ at fixed steps.
  ErrorControlledStepper* stiff_;
  double tightRtol_;
  int interval_;
  ErrorControlledStepper* current_;
  ErrorControlledStepper* stepped_;  // took the last accepted step: its interpolant is valid
  double beta_ = 0;
  int sinceCheck_ = 0;
  int votes_ = 0;
  bool switchedAtLastAccept_ = false;
  std::optional<double> lastStepEnd_;  // t + h of the last fixed step
  std::uint64_t own_ = 0;
  double lastT_ = 0, lastH_ = 0;
  std::span<const double> lastXNew_, lastError_;
  mutable std::span<const double> lastScale_;
  std::vector<double> f0_, f1_, v_, y_, x_, weights_;
  MethodSwitching counts_;
  SolverCounters none_;
};

/// The real stability boundary of a method with its default options, measured once per process
/// and method: measuring costs 60-130 us (radau5's probes throw StepFailure), more than a whole
/// small stiff run, and the number is a property of the method alone.
template <class Make>
double cachedStabilityBoundary(const std::string& name, const Make& make) {
  static std::mutex mutex;
  static std::map<std::string, double, std::less<>> boundaries;
  {
    const std::lock_guard lock(mutex);
    if (const auto it = boundaries.find(name); it != boundaries.end()) return it->second;
  }
  const auto probe = make(name, MethodOptions{});
  const double beta = realStabilityBoundary(*probe);
  const std::lock_guard lock(mutex);
  boundaries.emplace(name, beta);
  return beta;
}

}  // namespace

std::unique_ptr<ErrorControlledStepper> makeAutoStepper(const AutoOptions& options,
                                                        const MethodOptions& stiffOptions) {
  if (options.checkInterval < 1) throw std::invalid_argument("auto: check_interval must be >= 1");
  const auto adaptive = [](const std::string& name, const MethodOptions& o) {
    if (name == "auto" || !isAdaptive(name)) {
      throw std::invalid_argument("auto: '" + name +
                                  "' has no error estimate (valid: an "
                                  "adaptive method, see phase methods)");
    }
    std::unique_ptr<Stepper> stepper = makeStepper(name, o);
    if (dynamic_cast<ErrorControlledStepper*>(stepper.get()) == nullptr)
      throw std::invalid_argument("auto: '" + name + "' has no error estimate");
    return std::unique_ptr<ErrorControlledStepper>(
        static_cast<ErrorControlledStepper*>(stepper.release()));
  };
  if (!(options.tightRtol > 0)) throw std::invalid_argument("auto: tight_below must be > 0");
  const double beta = cachedStabilityBoundary(options.explicitMethod, adaptive);
  if (!std::isfinite(beta)) {
    throw std::invalid_argument("auto: '" + options.explicitMethod +
                                "' is stable at every step, so it is not explicit");
  }
  const bool tight = !options.tightStiffMethod.empty();
  const bool fixed = !options.fixedStiffMethod.empty();
  for (const std::string* stiff :
       {&options.stiffMethod, &options.tightStiffMethod, &options.fixedStiffMethod}) {
    if (stiff->empty()) continue;
    if (std::isfinite(cachedStabilityBoundary(*stiff, adaptive))) {
      throw std::invalid_argument("auto: '" + *stiff +
                                  "' is not stable on the whole negative real axis, so it "
                                  "cannot be the stiff method");
    }
  }
  return std::make_unique<AutoSwitching>(
      adaptive(options.explicitMethod, {}), adaptive(options.stiffMethod, stiffOptions),
      tight ? adaptive(options.tightStiffMethod, stiffOptions) : nullptr,
      fixed ? adaptive(options.fixedStiffMethod, stiffOptions) : nullptr, beta, options);
}

}  // namespace phase

namespace phase::detail {

void addAutoSteppers(std::vector<StepperEntry>& registry) {
  const AutoOptions defaults;
  std::vector<MethodOptionSpec> specs = {
      {"explicit", defaults.explicitMethod, "the explicit pair used while not stiff"},
      {"stiff", defaults.stiffMethod, "the stiff method used while stiff"},
      {"stiff_tight", defaults.tightStiffMethod,
       "the stiff method when rtol < tight_below ('none': stiff at every rtol; the default "
       "when stiff is given)"},
      {"tight_below", formatNumber(defaults.tightRtol), "the rtol below which stiff_tight is used"},
      {"stiff_fixed", defaults.fixedStiffMethod,
       "the stiff method of fixed steps ('none': stiff; the default when stiff is given)"},
      {"check_interval", std::to_string(defaults.checkInterval),
       "accepted steps between stiffness checks, >= 1"},
      {"start_stiff", defaults.startStiff ? "true" : "false", "start with the stiff method"}};
  const RosenbrockOptions linear;
  specs = joined(std::move(specs), linearAlgebraOptionSpecs(linear.jacobian, linear.linear));
  registry.push_back(
      {{"auto", 5,
        "switches between an explicit pair (dopri5) and a stiff method (rodas5p, radau5 "
        "below rtol 1e-8, bdf at fixed steps) as the problem's stiffness, estimated from f, "
        "changes",
        true, "", specs},
       [](const MethodOptions& given) {
         AutoOptions o;
         const auto text = [&](const char* key, std::string& out) {
           if (const auto it = given.values.find(key); it != given.values.end()) out = it->second;
         };
         text("explicit", o.explicitMethod);
         if (given.values.count("stiff") != 0) {  // the user's choice, at every rtol and step
           o.tightStiffMethod.clear();
           o.fixedStiffMethod.clear();
         }
         text("stiff", o.stiffMethod);
         text("stiff_tight", o.tightStiffMethod);
         if (o.tightStiffMethod == "none") o.tightStiffMethod.clear();
         text("stiff_fixed", o.fixedStiffMethod);
         if (o.fixedStiffMethod == "none") o.fixedStiffMethod.clear();
         const OptionReader r("auto", given);
         o.checkInterval = r.whole("check_interval", o.checkInterval, 1);
         o.startStiff = r.boolean("start_stiff", o.startStiff);
         o.tightRtol = r.number("tight_below", o.tightRtol, 0.0, false);
         const RosenbrockOptions linear;
         const MethodOptions stiffOptions =
             given.only(linearAlgebraOptionSpecs(linear.jacobian, linear.linear));
         return makeAutoStepper(o, stiffOptions);
       }});
}

}  // namespace phase::detail
