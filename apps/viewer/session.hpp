#pragma once
// The simulation behind the viewer's window: a system advanced by a stepper that can be
// swapped between steps, with reset, divergence caught (the last good state kept), and a
// history of energies for the live plot. No graphics here.
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "interaction_forces.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/physical_system.hpp"

namespace phase::viewer {

struct EnergySample {
  float kinetic, potential, total;
};

class Session {
 public:
  using Factory = std::function<std::unique_ptr<PhysicalSystem>()>;
  /// `build` makes the system afresh (for reset); throws what makeStepper throws.
  Session(Factory build, const std::string& integrator, double dt);

  /// Steps until the simulated time has grown by `simulated` seconds (at most `maxSteps`
  /// steps); returns the steps taken. Does nothing once diverged.
  int advance(double simulated, int maxSteps);
  /// One step of size dt.
  void singleStep() { advance(dt, 1); }
  void reset();
  void setIntegrator(const std::string& name);
  void setDt(double h) { dt = h; }

  PhysicalSystem& system() { return *system_; }
  const PhysicalSystem& system() const { return *system_; }
  /// The wind and cursor forces, or null when the system is not a ParticleSystem.
  Wind* wind() { return wind_; }
  CursorSpring* cursor() const { return cursor_; }
  const std::string& integrator() const { return integrator_; }
  std::span<const double> state() const { return X_; }
  /// Evaluations of f since the last reset, over every integrator used.
  std::uint64_t totalEvaluations() const { return evaluations + stepper_->evaluations(); }

  double dt;
  double t = 0;
  std::uint64_t steps = 0;
  std::string divergence;  ///< why the run stopped; empty while it runs
  std::deque<EnergySample> history;

 private:
  std::uint64_t evaluations = 0;  // of the integrators used before the current one
  void attachForces();
  void record();

  Factory build_;
  std::unique_ptr<PhysicalSystem> system_;
  std::unique_ptr<Stepper> stepper_;
  std::string integrator_;
  std::vector<double> X_, lastGood_;
  Wind* wind_ = nullptr;
  CursorSpring* cursor_ = nullptr;
};

}  // namespace phase::viewer
