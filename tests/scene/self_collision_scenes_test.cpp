// Cloth self-collision in scenes: the [[cloth]] keys self_collision and thickness are read and
// checked like every key, and in every frame of scenes/cloth-fold.toml, and of a cloth hung
// from one corner, no two triangles of the cloth that share no particle intersect (the exact
// test of exact_predicates.hpp), while the same scenes without self-collision do show such
// pairs (the test can fail).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "phase/particles/exact_predicates.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"
#include "phase/scene/scene_error.hpp"

namespace phase {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string clothScene(const std::string& extra) {
  return "[[cloth]]\ncolumns = 4\nrows = 3\n" + extra + "\n";
}

TEST(SelfCollisionKeys, OffUnlessAsked) {
  EXPECT_TRUE(parseScene(clothScene(""), "cloth.toml").particles->selfCollision().empty());
  EXPECT_TRUE(parseScene(clothScene("self_collision = false"), "cloth.toml")
                  .particles->selfCollision()
                  .empty());
  EXPECT_FALSE(parseScene(clothScene("self_collision = true"), "cloth.toml")
                   .particles->selfCollision()
                   .empty());
  EXPECT_FALSE(parseScene(clothScene("self_collision = true\nthickness = 0.01"), "cloth.toml")
                   .particles->selfCollision()
                   .empty());
}

TEST(SelfCollisionKeys, BadValuesAreLocatedErrors) {
  // The default cloth is 1 m by 1 m: 4 x 3 particles are 1/3 m and 1/2 m apart, so a thickness
  // must stay below 1/6 m.
  for (const std::string line :
       {"thickness = 0", "thickness = -0.01", "thickness = \"thin\"", "thickness = 0.2",
        "self_collision = \"yes\"", "self_collision = 1"}) {
    SCOPED_TRACE(line);
    try {
      (void)parseScene(clothScene(line), "cloth.toml");
      FAIL() << "accepted " << line;
    } catch (const SceneError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("cloth.toml:4:"), std::string::npos) << message;
      EXPECT_NE(message.find(line.substr(0, line.find(' '))), std::string::npos) << message;
    }
  }
}

struct Crossings {
  std::size_t frames = 0;
  std::size_t framesWithCrossings = 0;
  std::size_t worst = 0;  // crossing pairs in the worst frame
  SceneRunStats stats;
};

Crossings crossingsPerFrame(Scene scene) {
  Crossings c;
  const auto& triangles = scene.particles->triangles();
  const SceneRunResult r = runScene(scene, [&](double, std::span<const double> X) {
    const std::size_t n = intersectingTrianglePairs(X, triangles).size();
    ++c.frames;
    if (n > 0) ++c.framesWithCrossings;
    c.worst = std::max(c.worst, n);
  });
  EXPECT_TRUE(r.ok()) << r.message;
  c.stats = r.scene;
  return c;
}

// The two scenes, with self-collision as shipped and without it.
void expectNoCrossingsWithAndSomeWithout(const std::string& text) {
  const Crossings with = crossingsPerFrame(parseScene(text, "with.toml"));
  const Crossings without = crossingsPerFrame(parseScene(
      replaced(text, "self_collision = true", "self_collision = false"), "without.toml"));
  std::printf("with: %zu frames, %zu with crossings, worst %zu; impulses %llu, zone steps %llu\n",
              with.frames, with.framesWithCrossings, with.worst,
              static_cast<unsigned long long>(with.stats.selfCollisionImpulses),
              static_cast<unsigned long long>(with.stats.impactZoneSteps));
  std::printf("without: %zu frames, %zu with crossings, worst %zu\n", without.frames,
              without.framesWithCrossings, without.worst);
  EXPECT_GT(with.frames, 10u);
  EXPECT_EQ(with.framesWithCrossings, 0u) << "worst frame: " << with.worst << " pairs";
  EXPECT_GT(with.stats.selfCollisionImpulses, 0u);  // it had work to do
  EXPECT_GT(without.framesWithCrossings, 0u);
  EXPECT_GT(without.worst, 10u);
}

TEST(SelfCollisionScenes, ClothFoldNeverIntersectsItself) {
  std::string text = slurp(PHASE_SCENES_DIR "/cloth-fold.toml");
#ifdef PHASE_SANITIZED
  // Debug + sanitizers run ~20x slower: the first second, the fall into the first folds.
  text = replaced(text, "duration = 3", "duration = 1");
#endif
  expectNoCrossingsWithAndSomeWithout(text);
}

TEST(SelfCollisionScenes, ClothHungFromOneCornerNeverIntersectsItself) {
  // The issue's example: a cloth held by one corner collapses through itself without
  // self-collision. Hung up by its first corner, high enough never to reach the ground.
  const std::string text = R"(
[simulation]
integrator = "baraff_witkin"
dt = 0.016666666666666666
duration = 2
fps = 30

[[cloth]]
columns = 16
rows = 16
width = 1.0
height = 1.0
mass = 0.002
origin = [-0.5, 2, -0.5]
orientation = "horizontal"
pinned = [0]
structural = { stiffness = 300, damping = 0.05 }
shear = { stiffness = 60, damping = 0.02 }
flex = { stiffness = 0.2, damping = 0.001 }
self_collision = true

[drag]
coefficient = 0.001
)";
  expectNoCrossingsWithAndSomeWithout(text);
}

}  // namespace
}  // namespace phase
