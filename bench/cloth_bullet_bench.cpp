// The cloth bench's scene (bench/cloth_on_sphere.hpp: a 1 m square of n x n particles, 0.5 kg,
// dropped from 1 m onto a ball of radius 0.3 m) run by phase's baraff_witkin at h = 1/60 s with
// its contacts in the solve and its strain limit on, and by Bullet's soft-body cloth
// (btSoftBodyHelpers::CreatePatch, 10 position iterations, the ball a static rigid sphere) at
// 1, 4 and 10 substeps per 1/60 s frame, in one binary. For each: wall seconds per simulated
// second on one thread and the largest stretch of a structural or shear link (length over rest
// length, minus one) at any frame, measured the same way from node positions for both.
//
//   phase_bench_cloth_bullet [--duration S] [n ...]      (default: 2 s, n = 32 64 100)
//
// Bullet is a peer measured here, never a dependency of the library. Its cloth is built in
// single precision (Debian's default libBullet*), as its users run it.
#include <btBulletDynamicsCommon.h>

#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "cloth_on_sphere.hpp"
#include "phase/ode/threads.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kFrame = 1.0 / 60;

struct Point {
  double x, y, z;
};

// The largest stretch of the grid's structural (4-neighbour) and shear (diagonal) links, for
// a cloth whose node (r, c) is at position(r, c) and whose links rest at spacing 1 / (n - 1).
double gridStretch(int n, const std::function<Point(int, int)>& position) {
  const double spacing = 1.0 / (n - 1);
  double worst = 0;
  auto link = [&](int r0, int c0, int r1, int c1) {
    if (r1 < 0 || r1 >= n || c1 < 0 || c1 >= n) return;
    const Point a = position(r0, c0), b = position(r1, c1);
    const double length = std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                                    (a.z - b.z) * (a.z - b.z));
    const double rest = spacing * std::hypot(r1 - r0, c1 - c0);
    worst = std::max(worst, length / rest - 1);
  };
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      link(r, c, r, c + 1);
      link(r, c, r + 1, c);
      link(r, c, r + 1, c + 1);
      link(r, c, r + 1, c - 1);
    }
  }
  return worst;
}

struct Result {
  double wallPerSecond = 0;
  double stretch = 0;
  double centreHeight = 0;  ///< m, the middle node's y at the end: about 0.6 on the ball
  bool finite = true;
};

Result runPhase(int n, double duration) {
  const std::string text = fmt::format(
                               "[simulation]\nintegrator = \"baraff_witkin\"\ndt = {}\nduration = "
                               "{}\nfps = 60\nthreads = 1\n",
                               kFrame, duration) +
                           clothOnSphereToml(n);
  phase::Scene scene = phase::parseScene(text, fmt::format("cloth {}x{}", n, n));
  Result result;
  const int columns = n;
  const auto start = Clock::now();
  const phase::SceneRunResult run = phase::runScene(scene, [&](double, std::span<const double> X) {
    result.stretch = std::max(result.stretch, gridStretch(n, [&](int r, int c) {
                                const std::size_t i = 6 * static_cast<std::size_t>(r * columns + c);
                                return Point{X[i], X[i + 1], X[i + 2]};
                              }));
    result.centreHeight = X[6 * static_cast<std::size_t>((n / 2) * columns + n / 2) + 1];
  });
  result.wallPerSecond = std::chrono::duration<double>(Clock::now() - start).count() / duration;
  result.finite = run.ok();
  return result;
}

Result runBullet(int n, int substeps, double duration) {
  btSoftBodyRigidBodyCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btSoftRigidDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  world.setGravity(btVector3(0, -9.81, 0));
  btSoftBodyWorldInfo& info = world.getWorldInfo();
  info.m_gravity = world.getGravity();
  info.m_sparsesdf.Initialize();

  // The ball: a static rigid sphere (mass 0) with the scene's friction.
  btSphereShape sphere(0.3);
  btDefaultMotionState motion(btTransform(btQuaternion::getIdentity(), btVector3(0, 0.3, 0)));
  btRigidBody::btRigidBodyConstructionInfo ballInfo(0, &motion, &sphere);
  btRigidBody ball(ballInfo);
  ball.setFriction(0.3);
  world.addRigidBody(&ball);

  // The cloth: n x n nodes over the 1 m square at y = 1, structural links plus diagonals
  // (gendiags), as phase's structural and shear springs; nothing pinned.
  btSoftBody* cloth = btSoftBodyHelpers::CreatePatch(
      info, btVector3(-0.5, 1, -0.5), btVector3(0.5, 1, -0.5), btVector3(-0.5, 1, 0.5),
      btVector3(0.5, 1, 0.5), n, n, 0, true);
  cloth->m_cfg.piterations = 10;
  cloth->m_cfg.kDF = 0.3;    // dynamic friction with the ball
  cloth->m_cfg.kDG = 0.001;  // air drag, as the scene's [drag]
  cloth->setTotalMass(0.5);
  // Bullet's soft bodies collide at a margin of 0.25 m by default, which holds this cloth a
  // quarter of a metre above the ball; 5 mm, a fraction of the 1 cm-3 cm link length, instead.
  cloth->getCollisionShape()->setMargin(0.005f);
  world.addSoftBody(cloth);

  // CreatePatch numbers node (ix, iy) as iy * n + ix, ix along x from corner00 to corner10, iy
  // along z: node (r, c) of phase's grid is node r * n + c here.
  auto position = [&](int r, int c) {
    const btVector3& x = cloth->m_nodes[r * n + c].m_x;
    return Point{x.x(), x.y(), x.z()};
  };
  Result result;
  const int frames = static_cast<int>(std::lround(duration / kFrame));
  const auto start = Clock::now();
  for (int k = 0; k < frames; ++k) {
    world.stepSimulation(static_cast<btScalar>(kFrame), substeps,
                         static_cast<btScalar>(kFrame / substeps));
    const double stretch = gridStretch(n, position);
    if (!std::isfinite(stretch)) {
      result.finite = false;
      break;
    }
    result.stretch = std::max(result.stretch, stretch);
    result.centreHeight = position(n / 2, n / 2).y;
  }
  result.wallPerSecond = std::chrono::duration<double>(Clock::now() - start).count() / duration;
  world.removeSoftBody(cloth);
  delete cloth;
  world.removeRigidBody(&ball);
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 2;
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--duration" && i + 1 < argc) {
      duration = std::atof(argv[++i]);
    } else {
      sizes.push_back(std::atoi(arg.c_str()));
      if (sizes.back() < 2) {
        std::fprintf(stderr, "phase_bench_cloth_bullet: a size must be at least 2, not '%s'\n",
                     arg.c_str());
        return 2;
      }
    }
  }
  if (!(duration > 0)) {
    std::fprintf(stderr, "phase_bench_cloth_bullet: --duration must be > 0\n");
    return 2;
  }
  if (sizes.empty()) sizes = {32, 64, 100};
  phase::setThreads(1);
  fmt::print(
      "Cloth dropped on the ball, {} s, one thread; stretch: largest of any structural or "
      "shear link at any frame\n\n",
      duration);
  fmt::print(
      "| n x n | solver | wall s / sim s | max stretch | centre height at the end (m) |\n"
      "|---|---|---:|---:|---:|\n");
  for (int n : sizes) {
    const Result p = runPhase(n, duration);
    fmt::print(
        "| {0}x{0} | phase baraff_witkin, h = 1/60 s, contacts in the solve, strain limit "
        "0.1 | {1:.3f} | {2} | {3:.3f} |\n",
        n, p.wallPerSecond, p.finite ? fmt::format("{:.1f} %", 100 * p.stretch) : "diverged",
        p.centreHeight);
    std::fflush(stdout);
    for (int substeps : {1, 4, 10}) {
      const Result b = runBullet(n, substeps, duration);
      fmt::print(
          "| {0}x{0} | Bullet soft body, {1} substep{2} per frame, 10 position iterations "
          "| {3:.3f} | {4} | {5:.3f} |\n",
          n, substeps, substeps == 1 ? "" : "s", b.wallPerSecond,
          b.finite ? fmt::format("{:.1f} %", 100 * b.stretch) : "diverged", b.centreHeight);
      std::fflush(stdout);
    }
  }
  return 0;
}
