// DistributedScene against runScene of the same scene file on one process: every rank also
// runs the whole scene alone, and rank 0 compares the gathered frames with it. Scenes that act
// between steps run at a fixed step, where f of each particle is the same sum in the same
// order on its rank: the frames must agree bit for bit.
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include <mpi.h>
#include "phase/mpi/distributed_scene.hpp"

#include "phase/scene/load_scene.hpp"

namespace {

struct Frames {
  std::vector<double> times;
  std::vector<std::vector<double>> states;
};

// dt 0: the file's step.
phase::Scene load(const std::string& file, double duration, const std::string& integrator,
                  double dt = 0) {
  phase::Scene scene = phase::loadScene(std::filesystem::path(PHASE_SCENES_DIR) / file);
  scene.settings.duration = duration;
  scene.settings.integrator = integrator;
  scene.settings.threads = 1;
  if (dt > 0) scene.settings.dt = dt;
  return scene;
}

void compare(const std::string& file, double duration, const std::string& integrator,
             bool expectGhosts, bool expectMigration, double dt = 0) {
  Frames alone, split;
  phase::Scene whole = load(file, duration, integrator, dt);
  const auto serial = phase::runScene(whole, [&](double t, std::span<const double> X) {
    alone.times.push_back(t);
    alone.states.emplace_back(X.begin(), X.end());
  });
  ASSERT_TRUE(serial.ok()) << serial.message;

  phase::Scene mine = load(file, duration, integrator, dt);
  std::unique_ptr<phase::Scene> mirror;
  if (phase::mpi::worldRank() == 0)
    mirror = std::make_unique<phase::Scene>(load(file, duration, integrator, dt));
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
  EXPECT_EQ(result.scene.selfCollisionImpulses, serial.scene.selfCollisionImpulses);
  EXPECT_EQ(result.scene.strainCollisionRounds, serial.scene.strainCollisionRounds);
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

TEST(DistributedScene, SelfCollidingClothMatchesTheOneRankRunBitForBit) {
  // cloth-fold: self-collision (and the strain limit after it) on rank 0's whole cloth. rk4
  // runs it at 1/480 s; by t = 1 s its halves have met (hundreds of impulses).
  compare("cloth-fold.toml", 1.0, "rk4", true, false, 1.0 / 480);
}

TEST(DistributedScene, RunawayClothEndsTheRunOnEveryRankAsOnOne) {
  // rk4 at cloth-fold's own step (1/120 s) is unstable: the strain limiter keeps the state
  // finite, and the runaway check ends the run as diverged, at the same step as on one rank.
  phase::Scene whole = load("cloth-fold.toml", 1.0, "rk4");
  const auto serial = phase::runScene(whole, [](double, std::span<const double>) {});
  ASSERT_FALSE(serial.ok());
  phase::Scene mine = load("cloth-fold.toml", 1.0, "rk4");
  std::unique_ptr<phase::Scene> mirror;
  if (phase::mpi::worldRank() == 0)
    mirror = std::make_unique<phase::Scene>(load("cloth-fold.toml", 1.0, "rk4"));
  phase::mpi::DistributedScene run(mine, std::move(mirror));
  const auto result = run.run([](const phase::mpi::DistributedFrame&) {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.failure, phase::IntegrateFailure::diverged);
  EXPECT_EQ(result.message, serial.message);
  EXPECT_NE(result.message.find("rest lengths relative to each other in one step"),
            std::string::npos)
      << result.message;
  EXPECT_EQ(result.t, serial.t);
  EXPECT_EQ(result.stats.steps, serial.stats.steps);
  EXPECT_EQ(result.stats.evaluations, serial.stats.evaluations);
  EXPECT_GT(result.stats.evaluations, 0u);
}

TEST(DistributedScene, ADriftingPlumeIsCutAgainAndStillMatchesTheOneRankRun) {
  // Smoke born at x = 0 (where the first cut lies, between the birth ball's halves) and blown
  // along +x at 1 m/s^2: without a new cut rank 1 would end up with nearly every particle.
  const std::string text = R"(
[simulation]
integrator = "rk4"
dt = 0.01
duration = 1.5
fps = 10
[gravity]
enabled = false
[[emitter]]
position = [0, 0, 0]
radius = 0.05
rate = 400
lifetime = 10
velocity = [0, 0.2, 0]
spread = 0.2
mass = 0.001
[buoyancy]
acceleration = [1, 0.5, 0]
)";
  const auto make = [&] {
    phase::Scene scene = phase::parseScene(text, "drifting-plume");
    scene.settings.threads = 1;
    return scene;
  };
  phase::Scene whole = make();
  std::vector<std::vector<double>> alone;
  const auto serial = phase::runScene(
      whole, [&](double, std::span<const double> X) { alone.emplace_back(X.begin(), X.end()); });
  ASSERT_TRUE(serial.ok()) << serial.message;
  phase::Scene mine = make();
  std::unique_ptr<phase::Scene> mirror;
  if (phase::mpi::worldRank() == 0) mirror = std::make_unique<phase::Scene>(make());
  phase::mpi::DistributedScene run(mine, std::move(mirror));
  std::vector<std::vector<double>> split;
  const auto result = run.run([&](const phase::mpi::DistributedFrame& f) {
    split.emplace_back(f.global.begin(), f.global.end());
  });
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_GT(run.recuts(), 0u);
  EXPECT_GT(run.slabs().bounds.at(0), 0.1);  // the cut followed the plume downwind
  // Balanced at the end: each rank within the threshold of the mean (600 particles).
  const int mine_count = static_cast<int>(run.ownedCount());
  std::vector<int> counts(static_cast<std::size_t>(phase::mpi::worldSize()));
  MPI_Allgather(&mine_count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const double mean = 600.0 / static_cast<double>(counts.size());
  for (int c : counts)
    EXPECT_LE(c, 1.25 * mean + 8) << "a rank holds " << c << " of 600";
  if (phase::mpi::worldRank() != 0) return;
  ASSERT_EQ(split.size(), alone.size());
  for (std::size_t k = 0; k < alone.size(); ++k)
    ASSERT_EQ(split[k], alone[k]) << "frame " << k;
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
