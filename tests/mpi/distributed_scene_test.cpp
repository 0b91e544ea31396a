// DistributedScene against runScene of the same scene file on one process: every rank also
// runs the whole scene alone, and rank 0 compares the gathered frames with it. Scenes that act
// between steps run at a fixed step, where f of each particle is the same sum in the same
// order on its rank: the frames must agree bit for bit.
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "phase/mpi/distributed_scene.hpp"
#include "phase/scene/load_scene.hpp"

namespace {

struct Frames {
  std::vector<double> times;
  std::vector<std::vector<double>> states;
};

phase::Scene load(const std::string& file, double duration, const std::string& integrator) {
  phase::Scene scene = phase::loadScene(std::filesystem::path(PHASE_SCENES_DIR) / file);
  scene.settings.duration = duration;
  scene.settings.integrator = integrator;
  scene.settings.threads = 1;
  return scene;
}

void compare(const std::string& file, double duration, const std::string& integrator,
             bool expectGhosts, bool expectMigration) {
  Frames alone, split;
  phase::Scene whole = load(file, duration, integrator);
  const auto serial = phase::runScene(whole, [&](double t, std::span<const double> X) {
    alone.times.push_back(t);
    alone.states.emplace_back(X.begin(), X.end());
  });
  ASSERT_TRUE(serial.ok()) << serial.message;

  phase::Scene mine = load(file, duration, integrator);
  std::unique_ptr<phase::Scene> mirror;
  if (phase::mpi::worldRank() == 0)
    mirror = std::make_unique<phase::Scene>(load(file, duration, integrator));
  phase::mpi::DistributedScene run(mine, std::move(mirror));
  const auto result = run.run([&](const phase::mpi::DistributedFrame& f) {
    split.times.push_back(f.t);
    split.states.emplace_back(f.global.begin(), f.global.end());
  });
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.stats.steps, serial.stats.steps);
  EXPECT_EQ(result.scene.born, serial.scene.born);
  EXPECT_EQ(result.scene.expired, serial.scene.expired);
  EXPECT_EQ(result.scene.strainCorrections, serial.scene.strainCorrections);
  if (expectGhosts) {
    EXPECT_GT(run.ghostCount(), 0u);
    EXPECT_GT(run.ghostDoublesSent(), 0u);
  }
  if (expectMigration) {
    EXPECT_GT(run.migrated(), 0u);
  }
  ASSERT_EQ(split.times, alone.times);
  if (phase::mpi::worldRank() != 0) return;  // the gathered frames are rank 0's
  for (std::size_t k = 0; k < alone.states.size(); ++k)
    ASSERT_EQ(split.states[k], alone.states[k]) << file << " at t = " << alone.times[k];
}

TEST(DistributedScene, SmokeMatchesTheOneRankRunBitForBit) {
  // Births on both sides of the cut, migration, and expiry (lifetime 3 s; sanitized builds,
  // four times slower, stop before it: the CLI test covers it).
#ifdef PHASE_SANITIZED
  compare("smoke.toml", 1.0, "rk4", false, true);
#else
  compare("smoke.toml", 3.1, "rk4", false, true);
#endif
}

TEST(DistributedScene, ClothMatchesTheOneRankRunBitForBit) {
  // Springs across the cut (ghosts), colliders, the strain limit on rank 0.
  compare("cloth-on-sphere.toml", 0.2, "dopri5", true, false);
}

TEST(DistributedScene, SlabsCutAtTheQuantilesOfX) {
  phase::Scene cloth = load("cloth-on-sphere.toml", 0.1, "rk4");
  const auto slabs = phase::mpi::SlabPartition::of(cloth, 2);
  ASSERT_EQ(slabs.bounds.size(), 1u);
  // 20 columns from x = -0.8 to 0.8: the cut lies between the 10th and 11th, at x = 0.
  EXPECT_NEAR(slabs.bounds[0], 0.0, 1e-12);
  EXPECT_EQ(slabs.owner(-0.1), 0);
  EXPECT_EQ(slabs.owner(0.1), 1);
}

}  // namespace
