// A scene file's [camera]: read into Scene::camera with its default field of view; absent, the
// scene has none; each mistake is located at its value (file:line:column).
#include <gtest/gtest.h>

#include "phase/scene/builtin_scenes.hpp"
#include "phase/scene/load_scene.hpp"

namespace phase {
namespace {

TEST(SceneCamera, IsReadWithItsFieldOfView) {
  const Scene scene =
      parseScene("[[string]]\n[camera]\nposition = [1, 2.5, -4]\ntarget = [0, 0.5, 0]\nfov = 30\n",
                 "camera.toml");
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.camera->position, Vec3(1, 2.5, -4));
  EXPECT_EQ(scene.camera->target, Vec3(0, 0.5, 0));
  EXPECT_EQ(scene.camera->fov, 30);
}

TEST(SceneCamera, FieldOfViewDefaultsTo45Degrees) {
  const Scene scene =
      parseScene("[[string]]\n[camera]\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\n", "c.toml");
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.camera->fov, 45);
}

TEST(SceneCamera, AbsentMeansNone) {
  EXPECT_FALSE(parseScene("[[string]]\n", "plain.toml").camera.has_value());
  EXPECT_FALSE(builtinScene("string", {}).camera.has_value());
}

TEST(SceneCamera, ACircleSceneMayHaveOne) {
  const Scene scene =
      parseScene("[circle]\n[camera]\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\n", "c.toml");
  EXPECT_TRUE(scene.camera.has_value());
}

struct Case {
  const char* file;
  std::uint32_t line;
  std::uint32_t column;
  const char* message;
};

const Case kCases[] = {
    {"camera-fov.toml", 6, 7, "[camera] fov: expected degrees in (0, 180), got 180"},
    {"camera-fov-text.toml", 6, 7, "[camera] fov: expected a number > 0, got \"wide\""},
    {"camera-position-is-target.toml", 4, 12, "[camera] position: must differ from target"},
    {"camera-not-a-number.toml", 4, 16, "[camera] position: expected finite numbers, got \"up\""},
    {"camera-missing-target.toml", 3, 1, "[camera] is missing the required key 'target'"},
    {"camera-unknown-key.toml", 6, 1, "[camera] has no key 'zoom'"},
};

TEST(SceneCamera, EachMistakeNamesFileLineColumnAndProblem) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.file);
    const std::string path = std::string(PHASE_SCENE_ERRORS_DIR) + "/" + c.file;
    try {
      (void)loadScene(path);
      ADD_FAILURE() << "no error";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.line(), c.line);
      EXPECT_EQ(e.column(), c.column);
      const std::string prefix =
          path + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace phase
