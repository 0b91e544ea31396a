// A built-in system and the scene file that describes the same thing build the same system.
#include <gtest/gtest.h>

#include "phase/scene/builtin_scenes.hpp"
#include "phase/scene/load_scene.hpp"

namespace phase {
namespace {

TEST(BuiltinScenes, TheStringDemoEqualsItsSceneFile) {
  Scene fromFile = loadScene(std::string(PHASE_SCENES_DIR) + "/string.toml");
  Scene builtin = builtinScene("string");
  ASSERT_EQ(fromFile.system->dimension(), builtin.system->dimension());
  std::vector<double> a(builtin.system->dimension()), b(a.size()), fa(a.size()), fb(a.size());
  fromFile.system->getState(a);
  builtin.system->getState(b);
  EXPECT_EQ(a, b);
  fromFile.system->evaluateDerivatives(a, 0.3, fa);
  builtin.system->evaluateDerivatives(b, 0.3, fb);
  EXPECT_EQ(fa, fb);
  EXPECT_EQ(fromFile.settings.dt, builtin.settings.dt);
}

TEST(BuiltinScenes, ParametersReachTheScene) {
  Scene s = builtinScene("string", {{"particles", 20}, {"stiffness", 800}});
  EXPECT_EQ(s.system->dimension(), 120u);
  EXPECT_EQ(s.source, "built-in string");
}

}  // namespace
}  // namespace phase
