// Springs on several threads (springs.cpp): the springs are cut into fixed chunks, a chunk adds
// straight to the particles whose springs all lie in it and defers the ends at the others. The
// forces must be bit-identical to the serial loop (the 1-thread path, springs in list order)
// for every thread count, whatever the order of the springs: a chain (a few boundary
// particles), a cloth whose springs are listed kind by kind (almost all boundary), a shuffled
// chain, and after the springs or the particles change.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "phase/ode/threads.hpp"
#include "phase/particles/forces/springs.hpp"
#include "support/spring_fixtures.hpp"
#include "support/thread_count.hpp"

namespace phase {
namespace {

using test::ThreadCount;

std::vector<double> unevenState(std::size_t n) {
  return test::unevenState(n, 16);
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
  test::addSpring(springs, i, j, k);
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
  Springs springs;
  test::addClothSpringsByKind(
      columns, rows, [&](std::size_t i, std::size_t j, double k) { add(springs, i, j, k); });
  expectSameOnEveryThreadCount(springs, static_cast<std::size_t>(rows * columns));
}

TEST(SpringsChunks, ShuffledChainWithBothOrientationsIsTheSerialSum) {
  const std::size_t n = 12000;
  Springs springs;
  test::addShuffledChain(springs, n, 7);  // every third spring names its upper end first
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
  const std::size_t kept = test::removeEveryTenthParticle(springs, n);
  const auto y = unevenState(kept);
  const std::vector<double> fewer(kept, 1.0);
  EXPECT_EQ(forces(springs, y, fewer, 2), forces(springs, y, fewer, 1));
}

}  // namespace
}  // namespace phase
