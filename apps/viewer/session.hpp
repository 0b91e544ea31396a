#pragma once
// The simulation behind the viewer's window: a whole scene (its system, colliders and emitters)
// advanced by a method that can be swapped between steps, with reset, divergence caught (the
// last good state kept), and a history of energies for the live plot. No graphics here.
//
// Two ways to advance, chosen by the method and the scene:
// - step by step (fixed-step methods, and every method on a scene with colliders or emitters):
//   steps of dt through phase::integrate with actBetweenSteps as its between-steps hook, exactly
//   as `phase run` does for such scenes;
// - error-controlled (an adaptive method on a scene where nothing acts between steps): one
//   phase::integrate per frame interval at rtol/atol, dt unused, as `phase run` does.
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "interaction_forces.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/aerodynamics.hpp"
#include "phase/scene/scene.hpp"

namespace phase::viewer {

struct EnergySample {
  float kinetic, potential, total;
};

/// How the session advances: the scene's run settings (integrator, its options, dt, rtol, atol),
/// which the panel changes; the same type as everywhere else, so nothing is copied field by field.
using SessionSettings = SceneSettings;

class Session {
 public:
  using Factory = std::function<Scene()>;
  /// `build` makes the scene afresh (for reset); throws what makeStepper throws.
  Session(Factory build, const SessionSettings& settings);

  /// Advances until the simulated time has grown by `simulated` seconds (at most `maxSteps`
  /// steps; the rest of the interval is dropped, so a tiny dt slows the motion rather than the
  /// window); returns the steps taken. Does nothing once diverged. A method that cannot run on
  /// the system stops the run the same way, with its reason in `divergence`.
  int advance(double simulated, int maxSteps);
  /// One step of dt; error-controlled, one adaptive step at most dt long.
  void singleStep() { advance(settings_.dt, 1); }
  void reset();
  void setIntegrator(const std::string& name);
  void setDt(double h) { settings_.dt = h; }
  void setTolerances(double rtol, double atol);

  const SessionSettings& settings() const { return settings_; }
  /// The current method controls its step size.
  bool adaptive() const { return adaptive_; }
  /// It does here: adaptive, and nothing acts between steps (see the file comment).
  bool errorControlled() const { return adaptive_ && !scene_.actsBetweenSteps(); }

  const Scene& scene() const { return scene_; }
  const PhysicalSystem& system() const { return *scene_.system; }
  std::span<const double> state() const { return X_; }

  /// The wind switch: the scene's own Aerodynamics forces when it has any, else the viewer's
  /// uniform push; there is none for a system without particles.
  bool hasWind() const { return !aerodynamics_.empty() || wind_ != nullptr; }
  bool windOn() const;
  void setWind(bool on);
  /// The cursor spring, or null when the system is not a ParticleSystem.
  CursorSpring* cursor() const { return cursor_; }

  /// Evaluations of f since the last reset, over every integrator used.
  std::uint64_t totalEvaluations() const { return evaluations_ + stepper_->evaluations(); }

  double t = 0;
  std::uint64_t steps = 0;
  std::string divergence;  ///< why the run stopped; empty while it runs
  std::deque<EnergySample> history;

 private:
  void attachForces();
  int stepByStep(int maxSteps);
  int integrateInterval(int maxSteps);
  /// Takes in what one integrate() call did; h: its fixed step (0 for an adaptive run);
  /// stepperBefore: the stepper's evaluations before the call.
  int finish(const IntegrateResult& r, double h, std::uint64_t stepperBefore);
  void record();

  Factory build_;
  SessionSettings settings_;
  Scene scene_;
  std::unique_ptr<Stepper> stepper_;
  bool adaptive_ = false;
  double target_ = 0;
  bool refused_ = false;  // `divergence` says a method refused this system; the state is good //
                          // the simulated time the frames so far ask for
  std::uint64_t evaluations_ = 0;  // not counted by the current stepper
  std::uint64_t hookSteps_ = 0;    // steps of the stepByStep call in progress (SceneDiverged)
  std::vector<double> X_;
  std::vector<Aerodynamics*> aerodynamics_;
  Wind* wind_ = nullptr;
  CursorSpring* cursor_ = nullptr;
};

}  // namespace phase::viewer
