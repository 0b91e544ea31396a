#pragma once
/// \file
/// Running a scene from t = 0 to its duration, with a frame observer.
///
/// Every scene goes through phase::integrate. Where nothing acts between steps, frames are
/// interpolated and an adaptive method runs at the scene's rtol/atol, ignoring dt. A scene with
/// colliders, emitters or cloth (its strain limit) passes actBetweenSteps as integrate's
/// between-steps hook: after each step the colliders push particles back out and respond, the
/// strain limiter shortens overstretched cloth springs, emitters add particles and expired ones
/// are removed; the step is rounded down so that a whole number of steps fills each frame,
/// and the method runs at that fixed step (an adaptive method too).

#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/scene/scene.hpp"

namespace phase {

/// Called once per frame with its time and the state then (valid during the call only).
using FrameObserver = std::function<void(double t, std::span<const double> X)>;
/// Called after every accepted step with the time it reached (a progress report); it runs in
/// the stepping loop, so it should cost next to nothing.
using StepObserver = std::function<void(double t)>;

struct SceneRunStats {
  /// Collider contacts handled: held inside an implicit step (baraff_witkin) or projected
  /// back out between steps; `failSafeProjections` of them were projections.
  std::uint64_t contacts = 0;
  /// Particles the between-step projection put back out of a collider. Under a method that
  /// holds contacts in its solve this is the fail-safe's work and should stay near zero; under
  /// any other method it is all of the contact handling.
  std::uint64_t failSafeProjections = 0;
  std::uint64_t born = 0;     ///< particles emitted
  std::uint64_t expired = 0;  ///< particles removed at the end of their lifetime
  /// The cloth strain limiter: links shortened, sweeps over the links, and steps after which
  /// it stopped at its sweep limit with a link still past its limit (see StrainLimiter).
  std::uint64_t strainCorrections = 0;
  std::uint64_t strainSweeps = 0;
  std::uint64_t strainUnconverged = 0;
  /// Cloth self-collision (SelfCollision): impulses of proximity and of collisions along the
  /// steps, and steps that needed rigid impact zones.
  std::uint64_t selfCollisionImpulses = 0;
  std::uint64_t impactZoneSteps = 0;
  /// Rounds of strain limit and self-collision of the limiter's correction run after a step's
  /// self-collision while a link was past its limit (actBetweenSteps), and steps that ran out
  /// of rounds with a link still past it (self-collision has the last word there).
  std::uint64_t strainCollisionRounds = 0;
  std::uint64_t stepsPastStrainLimit = 0;
  /// Anything acted (the state changed from outside the method).
  bool acted() const {
    return contacts + born + expired + strainCorrections + selfCollisionImpulses + impactZoneSteps >
           0;
  }
  SceneRunStats& operator+=(const SceneRunStats& o) {
    contacts += o.contacts;
    failSafeProjections += o.failSafeProjections;
    born += o.born;
    expired += o.expired;
    strainCorrections += o.strainCorrections;
    strainSweeps += o.strainSweeps;
    strainUnconverged += o.strainUnconverged;
    selfCollisionImpulses += o.selfCollisionImpulses;
    impactZoneSteps += o.impactZoneSteps;
    strainCollisionRounds += o.strainCollisionRounds;
    stepsPastStrainLimit += o.stepsPastStrainLimit;
    return *this;
  }
};

struct SceneRunResult : IntegrateResult {
  SceneRunStats scene;
};

/// What one stepScene call did.
struct SceneStep {
  /// False when the step made the state non-finite; nothing acted after it then, and the
  /// system holds the non-finite state (the caller restores a good one or stops).
  bool finite = true;
  SceneRunStats scene;  ///< what acted after the step
};

/// Thrown by actBetweenSteps when a step ended where a cloth can no longer be: the ends of a
/// strain-limited link (after the limit) moving apart or around each other by more than
/// kRunawayLinkLengths of its rest length per step. No cloth motion a method resolves does that
/// (the shipped cloth scenes stay below 0.6 under every method that runs them); an explicit
/// method past its stability limit does within a few steps, while the limiter keeps its state
/// finite, so the driver's non-finite test would never see it and self-collision would spend
/// ever longer on the wild motion. The state is the step's, after colliders and the limit.
class SceneDiverged : public std::runtime_error {
 public:
  SceneDiverged(double t, const std::string& reason) : std::runtime_error(reason), t(t) {}
  double t;  ///< the end of the step that ran away
};
inline constexpr double kRunawayLinkLengths = 10;

/// What acts on cloth after the step t0 -> t1 (part of actBetweenSteps, after the colliders):
/// the strain limit, the runaway check (SceneDiverged when a limited link's ends moved apart
/// by more than kRunawayLinkLengths rest lengths), then self-collision with the strain limit
/// again. Adds what acted to `acted`. A scene split among MPI ranks runs it on rank 0's copy of
/// the whole cloth.
void actOnCloth(ParticleSystem& particles, double t0, double t1, SceneRunStats& acted);

/// What acts on a scene between the steps t0 -> t1 and the next: the colliders push particles
/// back out at t1, the cloth strain limiter shortens overstretched springs, cloth that collides
/// with itself is kept from passing through itself (SelfCollision), the emitters add
/// those born in (t0, t1], and particles that expired by t1 are removed. runScene and the viewer
/// pass it to integrate() as the between-steps hook. Throws SceneDiverged (above).
SceneRunStats actBetweenSteps(Scene& scene, double t0, double t1);

/// One step by hand: `stepper` advances `scene.system` from t0 to t1, then, if the state is
/// finite, actBetweenSteps; anything that acted resets the stepper (it invalidates a multistep
/// history). Throws what the stepper throws (StepFailure: the state is unchanged) and
/// SceneDiverged.
SceneStep stepScene(Scene& scene, Stepper& stepper, double t0, double t1);

/// 0, 1/fps, 2/fps, ... up to the duration, the duration itself always the last.
std::vector<double> frameTimes(double duration, double fps);

/// Runs `scene` with its settings. Throws std::invalid_argument for bad settings (an unknown
/// integrator, dt <= 0, ...). A run that diverges returns status failed with the message
/// "diverged at t = ..., step ...: try a smaller step or another integrator" (followed by the
/// reason when a cloth ran away: SceneDiverged).
/// `afterStep`, when given, is called after every accepted step (and after what acts then).
SceneRunResult runScene(Scene& scene, const FrameObserver& frame,
                        const StepObserver& afterStep = {});

}  // namespace phase
