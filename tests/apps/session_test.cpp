// The viewer's Session without a window: it runs the whole scene (colliders act), switches a
// scene's own wind, and runs adaptive methods error-controlled only where nothing acts
// between steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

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
  // The viewer adds a cursor spring without a force Jacobian, so baraff_witkin refuses every
  // scene; the session says why, keeps its state, and runs on with the next method chosen.
  Session session(sceneFile("cloth-on-sphere.toml"), runSettings("rk4", 2e-3, 1e-6, 1e-9));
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
