// Springs on several threads (springs.cpp): the springs are cut into fixed chunks, a chunk adds
// straight to the particles whose springs all lie in it and defers the ends at the others. The
// forces must be bit-identical to the serial loop (the 1-thread path, springs in list order)
// for every thread count, whatever the order of the springs: a chain (a few boundary
// particles), a cloth whose springs are listed kind by kind (almost all boundary), a shuffled
// chain, and after the springs or the particles change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "phase/ode/threads.hpp"
#include "phase/particles/forces/springs.hpp"
#include "support/thread_count.hpp"

namespace phase {
namespace {

using test::ThreadCount;

// A state of n particles with uneven positions and velocities, so that every spring is
// stretched or squeezed and moving, and the sums round differently in different orders.
std::vector<double> unevenState(std::size_t n) {
  std::mt19937_64 random(16);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<double> x(kParticleStride * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      x[kParticleStride * i + c] = static_cast<double>((i * (c + 3)) % 101) * 0.01 + jitter(random);
      x[kParticleStride * i + 3 + c] = jitter(random);
    }
  }
  return x;
}

// The springs' summed force on every particle (a ForceAccumulator on zeros, as the system
// uses it) on `threadCount` threads.
std::vector<double> forces(const Springs& springs, const std::vector<double>& x,
                           const std::vector<double>& mass, int threadCount) {
  const ThreadCount count(threadCount);
  std::vector<double> f(x.size(), 0.0);
  ForceAccumulator accumulator(f);
  springs.accumulate(ParticleState(x, mass), 0.0, accumulator);
  return f;
}

void add(Springs& springs, std::size_t i, std::size_t j, double k) {
  springs.add({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), k, 0.1 * k, 0.07});
}

// 1, 2 and 3 threads give the same bits, and the forces are not all zero.
void expectSameOnEveryThreadCount(const Springs& springs, std::size_t particles) {
  ASSERT_GT(chunkCount(springs.springs().size(), 2048), 1u) << "too few springs to chunk";
  const auto x = unevenState(particles);
  const std::vector<double> mass(particles, 1.0);
  const auto serial = forces(springs, x, mass, 1);
  EXPECT_EQ(forces(springs, x, mass, 2), serial);
  EXPECT_EQ(forces(springs, x, mass, 3), serial);
  EXPECT_EQ(forces(springs, x, mass, 2), serial);  // again, with the chunks already built
  EXPECT_NE(*std::max_element(serial.begin(), serial.end()), 0.0);
}

TEST(SpringsChunks, ChainIsTheSerialSumOnEveryThreadCount) {
  const std::size_t n = 20000;
  Springs springs;
  for (std::size_t i = 0; i + 1 < n; ++i)
    add(springs, i, i + 1, 100.0 + static_cast<double>(i % 5));
  expectSameOnEveryThreadCount(springs, n);
}

TEST(SpringsChunks, ClothListedByKindIsTheSerialSumOnEveryThreadCount) {
  // 80 x 60: all horizontal structural springs first, then vertical, shear, bend: each
  // particle's springs lie in several chunks far apart.
  const int columns = 80, rows = 60;
  const auto at = [&](int r, int c) { return static_cast<std::size_t>(r * columns + c); };
  Springs springs;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c + 1 < columns; ++c)
      add(springs, at(r, c), at(r, c + 1), 400);
  for (int r = 0; r + 1 < rows; ++r)
    for (int c = 0; c < columns; ++c)
      add(springs, at(r, c), at(r + 1, c), 400);
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < columns; ++c) {
      add(springs, at(r, c), at(r + 1, c + 1), 100);
      add(springs, at(r, c + 1), at(r + 1, c), 100);
    }
  }
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c + 2 < columns; ++c)
      add(springs, at(r, c), at(r, c + 2), 20);
  expectSameOnEveryThreadCount(springs, static_cast<std::size_t>(rows * columns));
}

TEST(SpringsChunks, ShuffledChainWithBothOrientationsIsTheSerialSum) {
  const std::size_t n = 12000;
  std::vector<std::size_t> order(n - 1);
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(7));
  Springs springs;
  for (std::size_t k : order) {
    if (k % 3 == 0) {
      add(springs, k + 1, k, 50);  // j before i: the j end is the lower particle
    } else {
      add(springs, k, k + 1, 50);
    }
  }
  expectSameOnEveryThreadCount(springs, n);
}

TEST(SpringsChunks, ChunksFollowNewSpringsAndRemovedParticles) {
  const std::size_t n = 9000;
  Springs springs;
  for (std::size_t i = 0; i + 1 < n; ++i)
    add(springs, i, i + 1, 100);
  const auto x = unevenState(n);
  const std::vector<double> mass(n, 1.0);
  EXPECT_EQ(forces(springs, x, mass, 2), forces(springs, x, mass, 1));
  // A long spring across many chunks: particle 5 is now a boundary particle.
  add(springs, 5, n - 3, 10);
  const auto withLong = forces(springs, x, mass, 1);
  EXPECT_EQ(forces(springs, x, mass, 2), withLong);
  EXPECT_NE(withLong[kParticleStride * 5 + 3], 0.0);
  // Remove every tenth particle: springs are dropped and renumbered, the chunks rebuilt.
  std::vector<std::size_t> newIndex(n);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i)
    newIndex[i] = i % 10 == 3 ? Force::kRemoved : kept++;
  springs.particlesRemoved(newIndex);
  const auto y = unevenState(kept);
  const std::vector<double> fewer(kept, 1.0);
  EXPECT_EQ(forces(springs, y, fewer, 2), forces(springs, y, fewer, 1));
}

}  // namespace
}  // namespace phase
