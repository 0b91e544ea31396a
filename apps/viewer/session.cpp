#include "session.hpp"

#include <cmath>

#include <fmt/format.h>

#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/scene/run_scene.hpp"

namespace phase::viewer {
namespace {

constexpr std::size_t kHistory = 600;  // samples in the energy plot

}  // namespace

Session::Session(Factory build, const SessionSettings& settings)
    : build_(std::move(build)), settings_(settings) {
  setIntegrator(settings.integrator);
  setTolerances(settings.rtol, settings.atol);
  reset();
}

void Session::attachForces() {
  aerodynamics_.clear();
  wind_ = nullptr;
  cursor_ = nullptr;
  ParticleSystem* particles = scene_.particles;
  if (particles == nullptr) return;
  for (const auto& force : particles->forces()) {
    if (auto* air = dynamic_cast<Aerodynamics*>(force.get())) aerodynamics_.push_back(air);
  }
  // A scene with air of its own switches that; a uniform push on top would be a second wind.
  if (aerodynamics_.empty()) wind_ = &particles->addForce(std::make_unique<Wind>());
  cursor_ = &particles->addForce(std::make_unique<CursorSpring>());
}

bool Session::windOn() const {
  if (!aerodynamics_.empty()) return aerodynamics_.front()->windEnabled();
  return wind_ != nullptr && wind_->on;
}

void Session::setWind(bool on) {
  for (Aerodynamics* air : aerodynamics_)
    air->setWindEnabled(on);
  if (wind_ != nullptr) wind_->on = on;
}

void Session::reset() {
  // The switch keeps its position over a reset; the first build starts as the scene says.
  const bool keepWind = scene_.system != nullptr;
  const bool windWasOn = windOn();
  scene_ = build_();
  attachForces();
  if (keepWind) setWind(windWasOn);
  X_.resize(scene_.system->dimension());
  scene_.system->getState(X_);
  t = 0;
  target_ = 0;
  steps = 0;
  evaluations_ = 0;
  stepper_->reset();
  stepper_->resetEvaluations();
  divergence.clear();
  refused_ = false;
  history.clear();
  record();
}

void Session::setIntegrator(const std::string& name) {
  // Throws before anything changes.
  auto stepper = makeStepper(name, settings_.options.only(stepperInfo(name).options));
  if (stepper_) evaluations_ += stepper_->evaluations();
  stepper_ = std::move(stepper);
  settings_.integrator = name;
  adaptive_ = isAdaptive(name);
  if (refused_) {  // the last method refused to start: the next one may run from here
    divergence.clear();
    refused_ = false;
  }
}

void Session::setTolerances(double rtol, double atol) {
  if (!(rtol > 0) || !(atol > 0) || !std::isfinite(rtol) || !std::isfinite(atol))
    throw std::invalid_argument("rtol and atol must be positive and finite");
  settings_.rtol = rtol;
  settings_.atol = atol;
}

int Session::advance(double simulated, int maxSteps) {
  if (!divergence.empty() || !(simulated > 0)) return 0;
  // Towards a target rather than by `simulated` from t: a step that overshoots one frame's end
  // is taken off the next frame, so the simulated time keeps pace with the frames.
  target_ = std::max(target_ + simulated, t);
  int taken = 0;
  try {
    taken = errorControlled() ? integrateInterval(maxSteps) : stepByStep(maxSteps);
  } catch (const SceneDiverged& e) {
    // A cloth ran away under a method past its stability limit, its state kept finite by the
    // strain limit (run_scene.hpp): as after a non-finite step, the window shows the last
    // frame's state and says why until a reset.
    divergence = settings_.integrator + ": " + divergenceMessage(e.t, steps + hookSteps_ + 1) +
                 "; " + e.what();
    steps += hookSteps_;
    target_ = t;
    stepper_->reset();
  } catch (const std::invalid_argument& e) {
    // A method that cannot run on this system (baraff_witkin or a symplectic one on a
    // first-order system) refuses before its first step: the state is as
    // it was, and the window stays, saying why, for another choice or a reset.
    divergence = settings_.integrator + ": " + e.what();
    refused_ = true;
    target_ = t;
  }
  // A frame that ran out of steps drops the rest of its interval instead of owing it.
  if (taken >= maxSteps) target_ = t;
  record();
  return taken;
}

int Session::stepByStep(int maxSteps) {
  // Whole steps of dt (never shortened: dt is what the panel shows) until the target is reached.
  const double h = settings_.dt;
  const double due = std::ceil((target_ - t) / h * (1 - 1e-12));
  if (!(due >= 1)) return 0;
  const auto count = static_cast<std::uint64_t>(std::min(due, static_cast<double>(maxSteps)));
  IntegrateOptions options;
  options.adaptive = false;
  options.dt = h;
  options.maxStepSplits = settings_.maxStepSplits;
  hookSteps_ = 0;
  options.betweenSteps = [this](double t0, double t1) {
    const bool acted = actBetweenSteps(scene_, t0, t1).acted();
    ++hookSteps_;
    return acted;
  };
  const double end = t + static_cast<double>(count) * h;
  const std::uint64_t before = stepper_->evaluations();
  return finish(integrate(*scene_.system, *stepper_, t, end, options), h, before);
}

int Session::integrateInterval(int maxSteps) {
  IntegrateOptions options;
  options.rtol = settings_.rtol;
  options.atol = settings_.atol;
  options.maxSteps = static_cast<std::uint64_t>(maxSteps);
  // Each interval starts afresh (the first step chosen from the tolerances): a few extra
  // evaluations per frame, and no controller state to carry over a switch or a drag.
  stepper_->reset();
  const std::uint64_t before = stepper_->evaluations();
  return finish(integrate(*scene_.system, *stepper_, t, target_, options), 0, before);
}

int Session::finish(const IntegrateResult& r, double h, std::uint64_t stepperBefore) {
  // What the driver evaluated itself (an adaptive run's first-step estimate, output), beside
  // what the stepper counts.
  evaluations_ +=
      r.stats.evaluations + r.stats.outputEvaluations - (stepper_->evaluations() - stepperBefore);
  // The system holds the last good state at r.t, also when the run failed.
  t = r.t;
  X_.resize(scene_.system->dimension());  // emitters add particles, lifetimes remove them
  scene_.system->getState(X_);
  switch (r.failure) {
    case IntegrateFailure::none:
    case IntegrateFailure::tooManySteps:  // only the frame's budget is spent
      break;
    case IntegrateFailure::diverged:  // numbered over the whole session, not this frame
      divergence =
          settings_.integrator + ": " + divergenceMessage(r.t + h, steps + r.stats.steps + 1);
      stepper_->reset();
      break;
    default:
      // A stepper's own message may name the method already ("backward_euler: Newton's ...").
      divergence = r.message.starts_with(settings_.integrator + ":")
                       ? r.message
                       : settings_.integrator + ": " + r.message;
      stepper_->reset();
      break;
  }
  steps += r.stats.steps;
  return static_cast<int>(r.stats.steps);
}

void Session::record() {
  const Energy e = scene_.system->energy(X_);
  history.push_back({static_cast<float>(e.kinetic), static_cast<float>(e.potential),
                     static_cast<float>(e.total())});
  while (history.size() > kHistory)
    history.pop_front();
}

}  // namespace phase::viewer
