#include "phase/scene/run_scene.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "phase/ode/algebra.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/threads.hpp"

namespace phase {

namespace {

// Rounds of strain limit and self-collision of its correction after a step's self-collision.
// On cloth-fold one round nearly always ends it (see docs/cloth.md); the bound keeps a state
// where the two keep undoing each other from costing more than a few limiter calls.
constexpr int kStrainCollisionRounds = 4;

void addStrain(SceneRunStats& acted, const StrainLimitStats& limited) {
  acted.strainCorrections += limited.corrections;
  acted.strainSweeps += limited.sweeps;
  acted.strainUnconverged += limited.unconverged;
}

void addSelfCollision(SceneRunStats& acted, const SelfCollisionStats& self) {
  acted.selfCollisionImpulses += self.proximityImpulses + self.collisionImpulses;
  acted.impactZoneSteps += self.impactZoneSteps;
}

// Self-collision, then the strain limit again wherever its impulses stretched a link past the
// limit, each limiter correction itself checked by self-collision (continuous detection of the
// correction's motion): no crossing is the guarantee that cannot be repaired later (a crossed
// cloth stays tangled), a stretch is gone by the next step, so self-collision always acts last.
// Ends when the limit holds, or when self-collision found nothing to change in the limiter's
// correction (so the limiter's result stands), or after kStrainCollisionRounds.
void resolveSelfCollisionsWithinStrainLimit(ParticleSystem& particles, double h,
                                            SceneRunStats& acted) {
  addSelfCollision(acted, particles.resolveSelfCollisions(h));
  if (particles.strainLimiter().empty()) return;
  for (int round = 0; round < kStrainCollisionRounds; ++round) {
    if (particles.strainLimiter().withinLimit(particles.state())) return;
    ++acted.strainCollisionRounds;
    addStrain(acted, particles.limitStrain());
    addSelfCollision(acted, particles.resolveSelfCollisionsOfCorrection(h));
  }
  if (!particles.strainLimiter().withinLimit(particles.state())) ++acted.stepsPastStrainLimit;
}

// Throws SceneDiverged when a strain-limited link's ends move relative to each other by more
// than kRunawayLinkLengths rest lengths in a step of length h (see run_scene.hpp).
void checkNotRunaway(const ParticleSystem& particles, double h, double t) {
  const std::span<const double> X = particles.state();
  for (const StrainLimiter::Link& link : particles.strainLimiter().links()) {
    const double* vi = X.data() + kParticleStride * link.i + 3;
    const double* vj = X.data() + kParticleStride * link.j + 3;
    const double dx = vi[0] - vj[0], dy = vi[1] - vj[1], dz = vi[2] - vj[2];
    const double reach = kRunawayLinkLengths * link.restLength / h;
    // Written so that a NaN speed fails too.
    if (!(dx * dx + dy * dy + dz * dz <= reach * reach)) {
      char reason[200];
      std::snprintf(reason, sizeof reason,
                    "particles %u and %u of a cloth moved %.3g rest lengths relative to each "
                    "other in one step (more than %g: the method is unstable at this step)",
                    link.i, link.j, std::sqrt(dx * dx + dy * dy + dz * dz) * h / link.restLength,
                    kRunawayLinkLengths);
      throw SceneDiverged(t, reason);
    }
  }
}

}  // namespace

void actOnCloth(ParticleSystem& particles, double t0, double t1, SceneRunStats& acted) {
  addStrain(acted, particles.limitStrain());
  checkNotRunaway(particles, t1 - t0, t1);
  if (!particles.selfCollision().empty()) {  // last: what moved before it is checked too
    resolveSelfCollisionsWithinStrainLimit(particles, t1 - t0, acted);
  }
}

SceneRunStats actBetweenSteps(Scene& scene, double t0, double t1) {
  SceneRunStats acted;
  ParticleSystem* particles = scene.particles;
  if (particles == nullptr) return acted;  // a system without particles: nothing can act
  // Collisions, the strain limit, self-collisions (with the strain limit again), then births
  // and deaths.
  const std::uint64_t projectedBefore = particles->contactStats().failSafeProjections;
  acted.contacts = scene.colliders.resolve(*particles, t1);
  acted.failSafeProjections = particles->contactStats().failSafeProjections - projectedBefore;
  actOnCloth(*particles, t0, t1, acted);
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
  std::uint64_t stepsActed = 0;  // for a run that SceneDiverged ends
  double lastGood = 0;
  attachContactColliders(scene);
  if (scene.actsBetweenSteps()) {
    // Colliders and emitters act after every step, at the scene's step (an adaptive method
    // too), rounded down so that whole steps fill each frame.
    options.adaptive = false;
    options.dt = scene.settings.dt;
    options.stepsEndOnOutputTimes = true;
    options.maxStepSplits = scene.settings.maxStepSplits;
    options.betweenSteps = [&](double t0, double t1) {
      const SceneRunStats acted = actBetweenSteps(scene, t0, t1);
      ++stepsActed;
      lastGood = t1;
      result.scene += acted;
      if (afterStep) afterStep(t1);
      return acted.acted();
    };
  } else {
    // An adaptive method picks its own first step from the tolerances; a fixed-step one takes dt.
    options.dt = isAdaptive(scene.settings.integrator) ? 0.0 : scene.settings.dt;
    options.maxStepSplits = scene.settings.maxStepSplits;
    // A hook that changes nothing: the output is the same as without one.
    if (afterStep) {
      options.betweenSteps = [&](double, double t1) {
        afterStep(t1);
        return false;
      };
    }
  }
  const std::uint64_t evaluationsBefore = stepper->evaluations();
  try {
    static_cast<IntegrateResult&>(result) =
        integrate(*scene.system, *stepper, 0.0, scene.settings.duration, options);
  } catch (const SceneDiverged& e) {
    // As a non-finite step ends a run, but the system holds the runaway step's state.
    result.t = lastGood;
    result.status = IntegrateStatus::failed;
    result.failure = IntegrateFailure::diverged;
    result.stats.steps = stepsActed;
    result.stats.evaluations = stepper->evaluations() - evaluationsBefore;
    result.message = divergenceMessage(e.t, stepsActed + 1) + "; " + e.what();
  }
  return result;
}

}  // namespace phase
