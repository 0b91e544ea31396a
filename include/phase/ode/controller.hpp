#pragma once
/// \file
/// Step-size controllers: from the error norm of each attempt (accepted when <= 1) to the
/// factor by which the next step grows or shrinks. Objects of their own, so that I, PI and PID
/// control can be compared on the same method (HNW I, section II.4; Gustafsson, ACM TOMS 17
/// (1991); Söderlind, ACM TOMS 29 (2003)).

#include <memory>
#include <string_view>

namespace phase {

/// Bounds shared by every controller (Hairer's DOPRI5 defaults; each method has its own, see
/// ControllerSettings).
struct ControllerLimits {
  double safety = 0.9;     ///< multiplies every proposal, < 1
  double minFactor = 0.2;  ///< the step never shrinks by more than this factor at once
  double maxFactor = 10;   ///< nor grows by more than this one
};

class StepSizeController {
 public:
  explicit StepSizeController(ControllerLimits limits = {}) : limits_(limits) {}
  virtual ~StepSizeController() = default;

  /// The factor h_next / h after an accepted attempt with error norm err (<= 1), for an error
  /// estimate of order q (it shrinks as h^(q+1)). Never above 1 right after a rejection.
  double accepted(double err, int q);
  /// The factor (< 1) after a rejected attempt (err > 1): the I controller's, whatever the
  /// kind, since the history says nothing about a step that failed.
  double rejected(double err, int q);
  /// Forgets the history (after an event changed the state, or at a new start).
  void reset();

  const ControllerLimits& limits() const { return limits_; }

 protected:
  /// The ratio of the step now being judged to the last accepted one, as implied by the
  /// factors this controller returned since (the driver's cuts to hmax or t1 are not seen);
  /// 0 before the first accepted step.
  double stepRatio() const { return stepRatio_; }
  /// A last say on an accepted step's factor, after the bounds. Default: none.
  virtual double finalFactor(double factor) const { return factor; }

  /// The controller's own factor, before safety and bounds; err > 0. `previous` and
  /// `beforePrevious` are the error norms of the last two accepted steps (1 when unknown).
  virtual double rawFactor(double err, double previous, double beforePrevious, int q) const = 0;

 private:
  ControllerLimits limits_;
  double previous_ = 1, beforePrevious_ = 1;
  double stepRatio_ = 0;
  bool justRejected_ = false;
};

/// Elementary control: (1/err)^(1/(q+1)).
class IController final : public StepSizeController {
 public:
  using StepSizeController::StepSizeController;

 protected:
  double rawFactor(double err, double, double, int q) const override;
};

/// Gustafsson's PI control as in Hairer's DOPRI5: err^-(1/(q+1) - 0.75 beta) * prev^beta.
/// beta = 0.04 is DOPRI5's default; beta = 0 is the I controller.
class PIController final : public StepSizeController {
 public:
  explicit PIController(double beta = 0.04, ControllerLimits limits = {})
      : StepSizeController(limits), beta_(beta) {}

 protected:
  double rawFactor(double err, double previous, double, int q) const override;

 private:
  double beta_;
};

/// Söderlind's PID control: err^(-b1/k) prev^(-b2/k) prevprev^(-b3/k), k = q + 1.
/// The defaults are his H312 filter (1/4, 1/2, 1/4) with the signs that make it smooth.
class PIDController final : public StepSizeController {
 public:
  explicit PIDController(double b1 = 0.25, double b2 = 0.5, double b3 = 0.25,
                         ControllerLimits limits = {})
      : StepSizeController(limits), b1_(b1), b2_(b2), b3_(b3) {}

 protected:
  double rawFactor(double err, double previous, double beforePrevious, int q) const override;

 private:
  double b1_, b2_, b3_;
};

/// Gustafsson's predictive controller as in Hairer's RADAU5 (HNW II, section IV.8):
/// min(err^(-1/k), (h_n / h_{n-1}) (err_{n-1} / err_n)^(1/k) err_n^(-1/k)), k = q + 1,
/// err_{n-1} floored at 1e-2; a proposed growth by a factor in [1, 1.2] keeps the step as it
/// is (so that the method may keep its factorised matrices).
class GustafssonController final : public StepSizeController {
 public:
  using StepSizeController::StepSizeController;

 protected:
  double rawFactor(double err, double previous, double, int q) const override;
  double finalFactor(double factor) const override;
};

enum class ControllerKind { i, pi, pid, gustafsson };

/// A complete controller choice: its kind, its coefficient and its limits. Each method carries
/// the one its authors' code uses (ButcherTableau::controller); IntegrateOptions can override
/// the kind and the limits.
struct ControllerSettings {
  ControllerKind kind = ControllerKind::pi;
  /// PI only: the weight of the previous error (Hairer's DOPRI5: 0.04).
  double beta = 0.04;
  ControllerLimits limits;
};

/// The controller of that kind with default coefficients and the given limits.
std::unique_ptr<StepSizeController> makeController(ControllerKind kind, ControllerLimits limits);
/// The controller described by `settings` (PI with settings.beta).
std::unique_ptr<StepSizeController> makeController(const ControllerSettings& settings);

}  // namespace phase
