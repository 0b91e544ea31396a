// The viewer's Session without a window: it runs the whole scene (colliders act), switches a
// scene's own wind, runs adaptive methods error-controlled only where nothing acts between
// steps, and runs the implicit methods on every shipped scene.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "phase/ode/jacobian.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/scene/builtin_scenes.hpp"
#include "phase/scene/load_scene.hpp"
#include "session.hpp"

namespace phase::viewer {
namespace {

SceneSettings runSettings(const std::string& integrator, double dt, double rtol, double atol) {
  SceneSettings s;
  s.integrator = integrator;
  s.dt = dt;
  s.rtol = rtol;
  s.atol = atol;
  return s;
}

Session::Factory sceneFile(const std::string& name) {
  return [name] { return loadScene(std::string(PHASE_SOURCE_DIR) + "/scenes/" + name); };
}

TEST(Session, TheClothSettlesOnTheBallInsteadOfFallingThrough) {
  Session session(sceneFile("cloth-on-sphere.toml"), runSettings("rk4", 2e-3, 1e-6, 1e-9));
  EXPECT_FALSE(session.errorControlled());
  session.advance(1.0, 100000);
  ASSERT_TRUE(session.divergence.empty()) << session.divergence;
  EXPECT_NEAR(session.t, 1.0, 1e-9);
  // The cloth's centre particle (row 10, column 10) lies on the top of the ball (y = 1).
  const std::size_t centre = 10 * 20 + 10;
  const ParticleState state(session.state(), session.scene().particles->masses());
  EXPECT_GT(state.position(centre).y(), 0.95);
  EXPECT_LT(state.position(centre).y(), 1.05);
}

TEST(Session, AMethodThatCannotRunHereStopsTheRunNotTheWindow) {
  // baraff_witkin needs a mechanical system, which the circle (first order) is not: the
  // session says why, keeps its state, and runs on with the next method chosen.
  const auto circle = [] { return builtinScene("circle"); };
  Session session(circle, runSettings("rk4", 2e-3, 1e-6, 1e-9));
  session.advance(0.1, 1000);
  const std::vector<double> before(session.state().begin(), session.state().end());
  const double t = session.t;
  session.setIntegrator("baraff_witkin");
  EXPECT_EQ(session.advance(0.1, 1000), 0);
  EXPECT_NE(session.divergence.find("baraff_witkin: "), std::string::npos) << session.divergence;
  EXPECT_NE(session.divergence.find("mechanical system"), std::string::npos) << session.divergence;
  EXPECT_EQ(session.t, t);
  EXPECT_TRUE(std::equal(before.begin(), before.end(), session.state().begin()));
  session.setIntegrator("rk4");
  EXPECT_TRUE(session.divergence.empty()) << session.divergence;
  EXPECT_EQ(session.advance(0.1, 1000), 50);
  EXPECT_NEAR(session.t, t + 0.1, 1e-9);
}

TEST(Session, TheCursorSpringsJacobianMatchesCentralDifferences) {
  ParticleSystem system;
  system.addParticle({.position = Vec3(0.2, 1, -0.3), .velocity = Vec3(0.5, -1, 2), .mass = 0.3});
  system.addParticle({.position = Vec3(1, 0, 0), .mass = 2});
  auto& cursor = system.addForce(std::make_unique<CursorSpring>());
  cursor.setStrength(150, 4);
  cursor.grab(0, Vec3(-0.4, 0.7, 0.1));
  const std::size_t n = system.dimension();
  std::vector<double> X(n), f(n), plus(n), minus(n), fp(n), fm(n);
  system.getState(X);
  system.evaluateDerivatives(X, 0.0, f);
  JacobianEvaluator evaluator;
  const Eigen::MatrixXd J(evaluator.evaluate(system, X, 0.0, f));
  EXPECT_EQ(evaluator.source(), JacobianSource::analytic);
  for (std::size_t c = 0; c < n; ++c) {
    plus = X;
    minus = X;
    plus[c] += 1e-6;
    minus[c] -= 1e-6;
    system.evaluateDerivatives(plus, 0.0, fp);
    system.evaluateDerivatives(minus, 0.0, fm);
    for (std::size_t r = 0; r < n; ++r) {
      EXPECT_NEAR(J(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)),
                  (fp[r] - fm[r]) / 2e-6, 1e-6)
          << r << ", " << c;
    }
  }
  EXPECT_EQ(J(3, 0), -150.0);  // per kg: dv'/dx = -k_s, dv'/dv = -k_d
  EXPECT_EQ(J(3, 3), -4.0);
}

// The largest spring length over its rest length in the scene's cloth.
double largestStretch(const Session& session) {
  const ParticleState state(session.state(), session.scene().particles->masses());
  double largest = 0;
  for (const auto& force : session.scene().particles->forces()) {
    const auto* springs = dynamic_cast<const Springs*>(force.get());
    if (springs == nullptr) continue;
    for (const Spring& s : springs->springs()) {
      if (s.restLength <= 0) continue;
      const double length = (state.position(s.i) - state.position(s.j)).norm();
      largest = std::max(largest, length / s.restLength);
    }
  }
  return largest;
}

TEST(Session, ImplicitMethodsRunEveryShippedSceneWithTheCursorAndWind) {
  // The cursor spring has a Jacobian and the wind is treated explicitly, so baraff_witkin and
  // backward_euler step on cloth, on a flag in the wind, and on smoke (whose particle count
  // changes), switched to from rk4 as in the panel, with a particle dragged and the wind on.
  for (const char* scene : {"cloth-on-sphere.toml", "flag.toml", "smoke.toml"}) {
    for (const char* method : {"baraff_witkin", "backward_euler"}) {
      SCOPED_TRACE(std::string(scene) + " under " + method);
      const SceneSettings settings =
          loadScene(std::string(PHASE_SOURCE_DIR) + "/scenes/" + scene).settings;
      Session session(sceneFile(scene), runSettings("rk4", settings.dt, 1e-6, 1e-9));
      session.advance(0.02, 1000);
      session.setIntegrator(method);
      session.setDt(std::max(settings.dt, 2e-3));
      session.setWind(true);
      const ParticleState state(session.state(), session.scene().particles->masses());
      ASSERT_GT(state.size(), 0u);
      const std::size_t grabbed = state.size() - 1;
      session.cursor()->grab(grabbed, state.position(grabbed) + Vec3(0, 0.05, 0));
      const std::uint64_t steps = session.steps;
      for (int frame = 0; frame < 2; ++frame)
        session.advance(1.0 / 60, 1000);
      ASSERT_TRUE(session.divergence.empty()) << session.divergence;
      EXPECT_GE(session.steps, steps + 6);  // 1/30 s at dt <= 5 ms
      EXPECT_TRUE(std::all_of(session.state().begin(), session.state().end(),
                              [](double x) { return std::isfinite(x); }));
      // Sane: nothing flies off (speeds well below 20 m/s) and cloth stays cloth.
      const ParticleState after(session.state(), session.scene().particles->masses());
      for (std::size_t i = 0; i < after.size(); ++i)
        ASSERT_LT(after.velocity(i).norm(), 20.0) << "particle " << i;
      EXPECT_LT(largestStretch(session), 1.5);
    }
  }
}

TEST(Session, TheWindSwitchActsOnTheScenesOwnWind) {
  Session session(sceneFile("flag.toml"), runSettings("rk4", 1e-3, 1e-6, 1e-9));
  const auto& forces = session.scene().particles->forces();
  const auto* air = dynamic_cast<const Aerodynamics*>(forces[forces.size() - 2].get());
  ASSERT_NE(air, nullptr) << "no viewer wind is added beside the scene's: the cursor comes last";
  EXPECT_TRUE(session.hasWind());
  EXPECT_TRUE(session.windOn());  // as the file says
  session.setWind(false);
  EXPECT_FALSE(air->windEnabled());
  session.reset();  // the switch keeps its position
  EXPECT_FALSE(session.windOn());
}

TEST(Session, AdaptiveMethodsFollowTheirTolerancesWhereNothingActsBetweenSteps) {
  const auto string = [] { return builtinScene("string"); };
  std::uint64_t steps[2];
  for (int k = 0; k < 2; ++k) {
    Session session(string, runSettings("dopri5", 1e-3, k == 0 ? 1e-3 : 1e-8, 1e-8));
    EXPECT_TRUE(session.errorControlled());
    for (int frame = 0; frame < 30; ++frame)
      session.advance(1.0 / 60, 20000);
    EXPECT_NEAR(session.t, 0.5, 1e-12);
    steps[k] = session.steps;
  }
  EXPECT_GT(steps[1], 3 * steps[0]);
  Session withColliders(sceneFile("cloth-on-sphere.toml"), runSettings("dopri5", 5e-3, 1e-3, 1e-3));
  EXPECT_FALSE(withColliders.errorControlled());
  withColliders.advance(0.1, 1000);
  EXPECT_EQ(withColliders.steps, 20u);  // fixed steps of dt
}

}  // namespace
}  // namespace phase::viewer
