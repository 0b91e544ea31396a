#include "session.hpp"

#include <cmath>

#include <fmt/format.h>

#include "phase/particles/particle_system.hpp"

namespace phase::viewer {
namespace {

constexpr std::size_t kHistory = 600;  // samples in the energy plot

}  // namespace

Session::Session(Factory build, const std::string& integrator, double h)
    : dt(h), build_(std::move(build)) {
  setIntegrator(integrator);
  reset();
}

void Session::attachForces() {
  wind_ = nullptr;
  cursor_ = nullptr;
  if (auto* particles = dynamic_cast<ParticleSystem*>(system_.get())) {
    wind_ = &particles->addForce(std::make_unique<Wind>());
    cursor_ = &particles->addForce(std::make_unique<CursorSpring>());
  }
}

void Session::reset() {
  const bool windOn = wind_ != nullptr && wind_->on;
  system_ = build_();
  attachForces();
  if (wind_ != nullptr) wind_->on = windOn;
  X_.resize(system_->dimension());
  system_->getState(X_);
  lastGood_ = X_;
  t = 0;
  steps = 0;
  evaluations = 0;
  stepper_->reset();
  stepper_->resetEvaluations();
  divergence.clear();
  history.clear();
  record();
}

void Session::setIntegrator(const std::string& name) {
  auto stepper = makeStepper(name);  // throws before anything changes
  if (stepper_) evaluations += stepper_->evaluations();
  stepper_ = std::move(stepper);
  integrator_ = name;
}

int Session::advance(double simulated, int maxSteps) {
  if (!divergence.empty()) return 0;
  const double end = t + simulated;
  int taken = 0;
  while (taken < maxSteps && t < end - 1e-12 * std::max(1.0, std::abs(end))) {
    stepper_->step(*system_, t, dt);
    system_->getState(X_);
    ++taken;
    bool finite = true;
    for (double x : X_)
      finite = finite && std::isfinite(x);
    if (!finite) {
      divergence = fmt::format(
          "{} diverged at t = {:.4g} s, step {}: reset, or try a smaller step "
          "or another integrator",
          integrator_, t, steps + 1);
      system_->setState(lastGood_);
      X_ = lastGood_;
      stepper_->reset();
      break;
    }
    t += dt;
    ++steps;
    lastGood_ = X_;
  }
  record();
  return taken;
}

void Session::record() {
  const Energy e = system_->energy(X_);
  history.push_back({static_cast<float>(e.kinetic), static_cast<float>(e.potential),
                     static_cast<float>(e.total())});
  while (history.size() > kHistory)
    history.pop_front();
}

}  // namespace phase::viewer
