// DistributedScene against runScene of the same scene file on one process: every rank also
// runs the whole scene alone, and rank 0 compares the gathered frames with it. Scenes that act
// between steps run at a fixed step, where f of each particle is the same sum in the same
// order on its rank: the frames must agree bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <mpi.h>
#include "phase/mpi/distributed_scene.hpp"

#include "phase/scene/load_scene.hpp"

namespace {

struct Frames {
  std::vector<double> times;
  std::vector<std::vector<double>> states;
};

// One comparison: a scene file, cut short, under a method; dt 0: the file's step.
struct Case {
  std::string file = {};  // in scenes/, or the name of `text`
  std::string text = {};  // a scene's TOML; empty: the file
  double duration = 0;
  std::string integrator = {};
  double dt = 0;
  phase::MethodOptions options = {};
  double tolerance = 0;  // the largest difference allowed; 0: bit for bit
  bool expectGhosts = false;
  bool expectMigration = false;
};

phase::Scene load(const Case& c) {
  phase::Scene scene = c.text.empty()
                           ? phase::loadScene(std::filesystem::path(PHASE_SCENES_DIR) / c.file)
                           : phase::parseScene(c.text, c.file);
  scene.settings.duration = c.duration;
  scene.settings.integrator = c.integrator;
  scene.settings.options = c.options;
  scene.settings.threads = 1;
  if (c.dt > 0) scene.settings.dt = c.dt;
  return scene;
}

void compare(const Case& c) {
  Frames alone, split;
  phase::Scene whole = load(c);
  const auto serial = phase::runScene(whole, [&](double t, std::span<const double> X) {
    alone.times.push_back(t);
    alone.states.emplace_back(X.begin(), X.end());
  });
  ASSERT_TRUE(serial.ok()) << serial.message;

  phase::Scene mine = load(c);
  std::unique_ptr<phase::Scene> mirror;
  if (phase::mpi::worldRank() == 0) mirror = std::make_unique<phase::Scene>(load(c));
  phase::mpi::DistributedScene run(mine, std::move(mirror));
  const auto result = run.run([&](const phase::mpi::DistributedFrame& f) {
    split.times.push_back(f.t);
    split.states.emplace_back(f.global.begin(), f.global.end());
  });
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.stats.steps, serial.stats.steps);
  EXPECT_EQ(result.scene.born, serial.scene.born);
  EXPECT_EQ(result.scene.expired, serial.scene.expired);
  // A ghost's contacts are its owner's (ParticleSystem::setGhost): each is counted once.
  EXPECT_EQ(result.scene.contacts, serial.scene.contacts);
  EXPECT_EQ(result.scene.failSafeProjections, serial.scene.failSafeProjections);
  EXPECT_EQ(result.scene.strainCorrections, serial.scene.strainCorrections);
  EXPECT_EQ(result.scene.selfCollisionImpulses, serial.scene.selfCollisionImpulses);
  EXPECT_EQ(result.scene.strainCollisionRounds, serial.scene.strainCollisionRounds);
  if (c.expectGhosts) {
    EXPECT_GT(run.ghostCount(), 0u);
    EXPECT_GT(run.ghostDoublesSent(), 0u);
  }
  if (c.expectMigration) {
    EXPECT_GT(run.migrated(), 0u);
    // What the contacts remember at the end went along with the particles that migrated (a
    // ghost remembers nothing: its owner holds it): as many held, with the same impulses.
    double mineSums[2] = {0, 0}, wholeSums[2] = {0, 0};
    for (std::size_t i = 0; i < mine.particles->particleCount(); ++i) {
      const auto memory = mine.particles->contactMemory(i);
      mineSums[0] += memory.held ? 1 : 0;
      mineSums[1] += memory.impulse;
    }
    for (std::size_t i = 0; i < whole.particles->particleCount(); ++i) {
      const auto memory = whole.particles->contactMemory(i);
      wholeSums[0] += memory.held ? 1 : 0;
      wholeSums[1] += memory.impulse;
    }
    MPI_Allreduce(MPI_IN_PLACE, mineSums, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_EQ(mineSums[0], wholeSums[0]);
    EXPECT_NEAR(mineSums[1], wholeSums[1], 1e-9 + 1e-6 * std::abs(wholeSums[1]));
  }
  ASSERT_EQ(split.times, alone.times);
  if (phase::mpi::worldRank() != 0) return;  // the gathered frames are rank 0's
  for (std::size_t k = 0; k < alone.states.size(); ++k) {
    if (c.tolerance == 0) {
      ASSERT_EQ(split.states[k], alone.states[k]) << c.file << " at t = " << alone.times[k];
      continue;
    }
    ASSERT_EQ(split.states[k].size(), alone.states[k].size());
    double worst = 0;
    for (std::size_t i = 0; i < alone.states[k].size(); ++i)
      worst = std::max(worst, std::abs(split.states[k][i] - alone.states[k][i]));
    ASSERT_LE(worst, c.tolerance) << c.file << " at t = " << alone.times[k];
  }
}

TEST(DistributedScene, SmokeMatchesTheOneRankRunBitForBit) {
  // Births on both sides of the cut, migration, and expiry (lifetime 3 s; sanitized builds,
  // four times slower, stop before it: the CLI test covers it).
#ifdef PHASE_SANITIZED
  compare({.file = "smoke.toml", .duration = 1.0, .integrator = "rk4", .expectMigration = true});
#else
  compare({.file = "smoke.toml", .duration = 3.1, .integrator = "rk4", .expectMigration = true});
#endif
}

TEST(DistributedScene, ClothMatchesTheOneRankRunBitForBit) {
  // Springs across the cut (ghosts), colliders, the strain limit on rank 0.
  compare({.file = "cloth-on-sphere.toml",
           .duration = 0.2,
           .integrator = "dopri5",
           .expectGhosts = true});
  // A symplectic method needs f alone too.
  compare({.file = "cloth-on-sphere.toml",
           .duration = 0.3,
           .integrator = "verlet",
           .dt = 1e-3,
           .expectGhosts = true});
}

TEST(DistributedScene, SelfCollidingClothMatchesTheOneRankRunBitForBit) {
  // cloth-fold: self-collision (and the strain limit after it) on rank 0's whole cloth. rk4
  // runs it at 1/480 s; by t = 1 s its halves have met (hundreds of impulses).
  compare({.file = "cloth-fold.toml",
           .duration = 1.0,
           .integrator = "rk4",
           .dt = 1.0 / 480,
           .expectGhosts = true});
}

// baraff_witkin on the split state: each rank's rows of the system, the coupling to the ghosts
// exchanged at every product, CG's sums over the ranks. The sums' order differs from the
// one-rank run's (a partial sum per rank), so the runs agree to rounding, not bit for bit.
// The contacts in the solve are a discontinuous choice (held or not, sticking or sliding):
// once the cloth lies on the ball, the one-rank run itself departs by 1e-2 m within 0.25 s
// from a start raised by one unit in the last place (docs/scaling.md), so these runs stop
// at 0.3 s, 0.07 s after the cloth reached the ball.
TEST(DistributedScene, BaraffWitkinMatchesTheOneRankRunToRounding) {
  // The block-diagonal preconditioner is the same split or not.
  phase::MethodOptions blockDiagonal;
  blockDiagonal.set("preconditioner", "block_diagonal");
  compare({.file = "cloth-on-sphere.toml",
           .duration = 0.3,
           .integrator = "baraff_witkin",
           .dt = 1.0 / 60,
           .options = blockDiagonal,
           .tolerance = 1e-12,
           .expectGhosts = true});
  // cloth-fold's own method: the strain limit and self-collision on rank 0 after each step.
  compare({.file = "cloth-fold.toml",
           .duration = 0.3,
           .integrator = "baraff_witkin",
           .options = blockDiagonal,
           .tolerance = 1e-12,
           .expectGhosts = true});
}

TEST(DistributedScene, BaraffWitkinOnSmokeMatchesTheOneRankRunToRounding) {
  // Emitted particles only: every rank starts empty, births land on both sides of the cut and
  // migrate; each particle's block is its own, so CG ends where the one-rank run's does.
#ifdef PHASE_SANITIZED
  compare({.file = "smoke.toml",
           .duration = 1.0,
           .integrator = "baraff_witkin",
           .tolerance = 1e-12,
           .expectMigration = true});
#else
  compare({.file = "smoke.toml",
           .duration = 3.2,
           .integrator = "baraff_witkin",
           .tolerance = 1e-12,
           .expectMigration = true});
#endif
}

// cloth-on-sphere with a jet of particles that slides along the ground across the cut, beside
// the cloth: particles the ground holds migrate with what the contacts remember of them
// (ParticleSystem::ContactMemory), and the cloth's particles keep theirs while particles come
// and go on their rank.
std::string clothAndJet() {
  std::ifstream file(std::filesystem::path(PHASE_SCENES_DIR) / "cloth-on-sphere.toml");
  std::stringstream text;
  text << file.rdbuf() << R"(
[[emitter]]
position = [-0.3, 0.01, 0.95]
radius = 0.005
rate = 200
lifetime = 0.4
velocity = [3, 0, 0]
spread = 0.05
mass = 0.001
)";
  return text.str();
}

TEST(DistributedScene, BaraffWitkinWithGaussSeidelSolvesTheSameSystem) {
  // Gauss-Seidel sweeps run over each rank's own particles (the preconditioner is block
  // diagonal over the ranks), so CG's iterates differ from the one-rank run's by up to its
  // tolerance; solved to 1e-10, the steps agree to 1e-8 m.
  phase::MethodOptions tight;
  tight.set("cg_tolerance", "1e-10");
  tight.set("cg_trial_tolerance", "0");
  compare({.file = "cloth-on-sphere.toml",
           .duration = 0.3,
           .integrator = "baraff_witkin",
           .dt = 1.0 / 60,
           .options = tight,
           .tolerance = 1e-8,
           .expectGhosts = true});
  // With particles migrating and held. (Not with the loose first pass: its trial end state,
  // solved to 1e-2 only, differs by that between the preconditioners, and so may the contacts
  // it finds: 1e-5 m after 0.3 s here. The block-diagonal test above runs that pass.)
  compare({.file = "cloth-and-jet",
           .text = clothAndJet(),
           .duration = 0.3,
           .integrator = "baraff_witkin",
           .dt = 1.0 / 60,
           .options = tight,
           .tolerance = 1e-8,
           .expectGhosts = true,
           .expectMigration = true});
}

TEST(DistributedScene, RunawayClothEndsTheRunOnEveryRankAsOnOne) {
  // rk4 at cloth-fold's own step (1/120 s) is unstable: the strain limiter keeps the state
  // finite, and the runaway check ends the run as diverged, at the same step as on one rank.
  const Case runaway{.file = "cloth-fold.toml", .duration = 1.0, .integrator = "rk4"};
  phase::Scene whole = load(runaway);
  const auto serial = phase::runScene(whole, [](double, std::span<const double>) {});
  ASSERT_FALSE(serial.ok());
  phase::Scene mine = load(runaway);
  std::unique_ptr<phase::Scene> mirror;
  if (phase::mpi::worldRank() == 0) mirror = std::make_unique<phase::Scene>(load(runaway));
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
  phase::Scene cloth = load({.file = "cloth-on-sphere.toml", .duration = 0.1, .integrator = "rk4"});
  const auto slabs = phase::mpi::SlabPartition::of(cloth, 2);
  ASSERT_EQ(slabs.bounds.size(), 1u);
  // 20 columns from x = -0.8 to 0.8: the cut lies between the 10th and 11th, at x = 0.
  EXPECT_NEAR(slabs.bounds[0], 0.0, 1e-12);
  EXPECT_EQ(slabs.owner(-0.1), 0);
  EXPECT_EQ(slabs.owner(0.1), 1);
}

}  // namespace
