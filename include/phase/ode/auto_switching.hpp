#pragma once
/// \file
/// `auto`: an explicit pair while the problem is not stiff, a stiff method while it is, and
/// back, decided from X and f alone. Every few accepted steps the method estimates the
/// spectral radius rho of df/dX at the step's end by two steps of a power iteration on
/// differences of f (3 evaluations), started from the last error estimate (which the stiff
/// components dominate). With beta the explicit method's stability boundary on the negative
/// real axis (measured once from the method itself: its step on y' = -z y), a step h is
/// stability-limited when h rho > 0.9 beta. Three such checks in a row switch to the stiff
/// method; three in a row with h rho < 0.5 beta under the stiff method switch back (the
/// explicit method is stable at that step, and cheaper per step). The step-size controller is
/// restarted with the new method's settings at each switch.
///
/// The stiff method depends on the run's rtol: rodas5p down to 1e-8, radau5 below, where its
/// steps grow slowest (measured with phase_bench_stiff against every stiff method on Robertson,
/// HIRES, the Oregonator and Van der Pol; docs/benchmarks.md). Fixed steps use bdf.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "phase/ode/error_controlled.hpp"

namespace phase {

/// What a method that switches between others did in a run (IntegrateStats copies it).
struct MethodSwitching {
  std::uint64_t switches = 0;         ///< changes of method, either way
  std::uint64_t stiffSteps = 0;       ///< accepted steps taken by the stiff method
  double stiffTime = 0;               ///< length of t integrated by the stiff method
  std::uint64_t stiffnessChecks = 0;  ///< spectral-radius estimates made
};

/// Implemented by a stepper that changes method during a run (auto).
class SwitchesMethods {
 public:
  virtual ~SwitchesMethods() = default;
  virtual const MethodSwitching& switching() const = 0;
  /// True while the stiff method is the one stepping.
  virtual bool stiff() const = 0;
};

struct AutoOptions {
  /// The methods, by name: an adaptive explicit pair and an adaptive stiff method.
  std::string explicitMethod = "dopri5";
  std::string stiffMethod = "rodas5p";
  /// The stiff method of runs whose rtol is below tightRtol (integrate() gives the rtol
  /// through setTolerances; fixed steps use stiffMethod). Empty: stiffMethod at every rtol.
  std::string tightStiffMethod = "radau5";
  double tightRtol = 1e-8;
  /// The stiff method of fixed steps (no rtol): bdf, which goes on from its last Newton
  /// iterate where a fixed step fails, where rodas5p cannot (a Rosenbrock step has no
  /// iteration): it runs cloth-fold at 1/120 s, where rodas5p runs away at 0.225 s, and the
  /// other cloth scenes (forced stiff) 3-7 times faster. Empty: stiffMethod.
  std::string fixedStiffMethod = "bdf";
  /// Accepted steps between two stiffness checks (>= 1).
  int checkInterval = 5;
  /// Start with the stiff method (a problem known to be stiff from t0).
  bool startStiff = false;
};

/// The auto-switching stepper; std::invalid_argument when a method is not adaptive, or the
/// explicit one is stable for every step (not explicit) or the stiff one is not.
std::unique_ptr<ErrorControlledStepper> makeAutoStepper(const AutoOptions& options,
                                                        const MethodOptions& stiffOptions = {});

/// The largest z with |R(-x)| <= 1 on [0, z] for the method's stability function R, measured
/// by stepping y' = -x y with h = 1 (infinity for a method stable on (0, 1] and at 10^2 ... 10^6;
/// a step that throws StepFailure counts as stable).
double realStabilityBoundary(ErrorControlledStepper& method);

}  // namespace phase
