#include "phase/scene/run_scene.hpp"

#include <cmath>
#include <stdexcept>

#include "phase/ode/algebra.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/threads.hpp"

namespace phase {

SceneRunStats actBetweenSteps(Scene& scene, double t0, double t1) {
  SceneRunStats acted;
  ParticleSystem* particles = scene.particles;
  if (particles == nullptr) return acted;  // a system without particles: nothing can act
  // Collisions, the strain limit, self-collisions, then births and deaths.
  const std::uint64_t projectedBefore = particles->contactStats().failSafeProjections;
  acted.contacts = scene.colliders.resolve(*particles, t1);
  acted.failSafeProjections = particles->contactStats().failSafeProjections - projectedBefore;
  const StrainLimitStats limited = particles->limitStrain();
  acted.strainCorrections = limited.corrections;
  acted.strainSweeps = limited.sweeps;
  acted.strainUnconverged = limited.unconverged;
  if (!particles->selfCollision().empty()) {  // last: what moved before it is checked too
    const SelfCollisionStats self = particles->resolveSelfCollisions(t1 - t0);
    acted.selfCollisionImpulses = self.proximityImpulses + self.collisionImpulses;
    acted.impactZoneSteps = self.impactZoneSteps;
  }
  for (Emitter& emitter : scene.emitters)
    acted.born += emitter.emit(*particles, t0, t1);
  acted.expired = particles->removeExpired(t1);
  return acted;
}

// Hands the scene's colliders to its particle system, so that a method that holds contacts in
// its solve (baraff_witkin) has them from the first step on rather than only after the first
// between-step projection. Done where a run starts, not at load: a Scene may be moved after
// loading, and the system keeps a pointer.
namespace {
void attachContactColliders(Scene& scene) {
  if (scene.particles != nullptr && !scene.colliders.empty())
    scene.particles->setContactColliders(&scene.colliders);
}
}  // namespace

SceneStep stepScene(Scene& scene, Stepper& stepper, double t0, double t1) {
  SceneStep result;
  attachContactColliders(scene);
  stepper.step(*scene.system, t0, t1 - t0);
  if (scene.particles != nullptr) {
    result.finite = allFinite(scene.particles->state());
  } else {
    std::vector<double> X(scene.system->dimension());
    scene.system->getState(X);
    result.finite = allFinite(X);
  }
  if (!result.finite) return result;
  result.scene = actBetweenSteps(scene, t0, t1);
  // Whatever changed the state from outside invalidates what a method carries from step to
  // step (a multistep history).
  if (result.scene.acted()) stepper.reset();
  return result;
}

std::vector<double> frameTimes(double duration, double fps) {
  std::vector<double> times;
  const auto frames = static_cast<std::size_t>(std::floor(duration * fps * (1 + 1e-12)));
  for (std::size_t k = 0; k <= frames; ++k)
    times.push_back(static_cast<double>(k) / fps);
  if (times.back() > duration) times.back() = duration;
  if (times.back() < duration * (1 - 1e-12)) times.push_back(duration);
  return times;
}

SceneRunResult runScene(Scene& scene, const FrameObserver& frame, const StepObserver& afterStep) {
  checkSettings(scene.settings);
  if (scene.settings.threads > 0) setThreads(scene.settings.threads);
  auto stepper = makeStepper(scene.settings.integrator, scene.settings.options);
  IntegrateOptions options;
  options.rtol = scene.settings.rtol;
  options.atol = scene.settings.atol;
  options.outputTimes = frameTimes(scene.settings.duration, scene.settings.fps);
  options.observer = frame;
  SceneRunResult result;
  attachContactColliders(scene);
  if (scene.actsBetweenSteps()) {
    // Colliders and emitters act after every step, at the scene's step (an adaptive method
    // too), rounded down so that whole steps fill each frame.
    options.adaptive = false;
    options.dt = scene.settings.dt;
    options.stepsEndOnOutputTimes = true;
    options.betweenSteps = [&](double t0, double t1) {
      const SceneRunStats acted = actBetweenSteps(scene, t0, t1);
      result.scene += acted;
      if (afterStep) afterStep(t1);
      return acted.acted();
    };
  } else {
    // An adaptive method picks its own first step from the tolerances; a fixed-step one takes dt.
    options.dt = isAdaptive(scene.settings.integrator) ? 0.0 : scene.settings.dt;
    // A hook that changes nothing: the output is the same as without one.
    if (afterStep) {
      options.betweenSteps = [&](double, double t1) {
        afterStep(t1);
        return false;
      };
    }
  }
  static_cast<IntegrateResult&>(result) =
      integrate(*scene.system, *stepper, 0.0, scene.settings.duration, options);
  return result;
}

}  // namespace phase
