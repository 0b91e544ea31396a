// The thread pool's contract (threads.hpp): chunks fixed by the loop alone, reductions in chunk
// order, so that every thread count gives the same bits; and the solver side's loops on it.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "phase/ode/algebra.hpp"
#include "phase/ode/block_sparse_matrix.hpp"
#include "phase/ode/threads.hpp"
#include "support/thread_count.hpp"

namespace phase {
namespace {

using test::ThreadCount;

// Values whose sums depend on the order of addition (many magnitudes).
std::vector<double> awkwardValues(std::size_t n, double seed) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = std::sin(seed * static_cast<double>(i) + 0.3) *
           std::pow(10.0, static_cast<double>(i % 17) - 8);
  return v;
}

TEST(Threads, RefusesCountsBelowOne) {
  const int before = threads();
  EXPECT_THROW(setThreads(0), std::invalid_argument);
  EXPECT_THROW(setThreads(-3), std::invalid_argument);
  EXPECT_EQ(threads(), before);
  EXPECT_GE(hardwareThreads(), 1);
  const ThreadCount three(3);
  EXPECT_EQ(threads(), 3);
}

TEST(Threads, ChunksDependOnTheLoopAlone) {
  EXPECT_EQ(chunkCount(0, 100), 1u);
  EXPECT_EQ(chunkCount(199, 100), 1u);
  EXPECT_EQ(chunkCount(200, 100), 2u);
  EXPECT_EQ(chunkCount(std::size_t{1} << 40, 100), kMaxChunks);
  // Ranges tile [0, n) in order.
  const std::size_t n = 1001, chunks = 7;
  std::size_t next = 0;
  for (std::size_t c = 0; c < chunks; ++c) {
    const auto [begin, end] = chunkRange(n, chunks, c);
    EXPECT_EQ(begin, next);
    EXPECT_GE(end - begin, n / chunks);
    next = end;
  }
  EXPECT_EQ(next, n);
}

TEST(Threads, ParallelForVisitsEveryIndexOnce) {
  const ThreadCount two(2);
  std::vector<int> visits(100'003, 0);
  parallelFor(visits.size(), 1000, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      ++visits[i];
  });
  for (int v : visits)
    ASSERT_EQ(v, 1);
}

TEST(Threads, ASumIsTheChunkedSumForEveryThreadCount) {
  const std::vector<double> x = awkwardValues(300'001, 0.7), y = awkwardValues(300'001, 1.9);
  // The reference, written out: partial sums over the chunks, added in chunk order.
  const std::size_t chunks = chunkCount(x.size(), 8192);
  ASSERT_GT(chunks, 2u);
  double reference = 0;
  for (std::size_t c = 0; c < chunks; ++c) {
    const auto [begin, end] = chunkRange(x.size(), chunks, c);
    double partial = 0;
    for (std::size_t i = begin; i < end; ++i)
      partial += x[i] * y[i];
    reference += partial;
  }
  for (int n : {1, 2, 3}) {
    const ThreadCount count(n);
    EXPECT_EQ(dotProduct(x, y), reference) << n << " threads";
  }
  // Short vectors are one chunk: the plain sum.
  double plain = 0;
  for (std::size_t i = 0; i < 1000; ++i)
    plain += x[i] * y[i];
  const ThreadCount two(2);
  EXPECT_EQ(dotProduct(std::span(x).first(1000), std::span(y).first(1000)), plain);
}

TEST(Threads, ManyLoopsInARowNestedAndFromTwoCallersGiveTheRightSums) {
  // The pool hands out chunks by ticket, loop after loop: thousands of short loops (where a
  // worker still busy with the last one could run a chunk of the next), loops inside a chunk,
  // and two threads calling at once must each get every chunk exactly once.
  const std::vector<double> values = awkwardValues(3000, 0.7);
  double expected[3] = {};
  for (std::size_t grain : {10, 100, 1000}) {
    ThreadCount one(1);
    expected[grain == 10    ? 0
             : grain == 100 ? 1
                            : 2] =
        parallelSum(values.size(), grain, [&](std::size_t b, std::size_t e) {
          double s = 0;
          for (std::size_t i = b; i < e; ++i)
            s += values[i];
          return s;
        });
  }
  const auto loops = [&](int rounds, std::atomic<int>& wrong) {
    for (int round = 0; round < rounds; ++round) {
      const std::size_t grains[3] = {10, 100, 1000};
      const std::size_t k = static_cast<std::size_t>(round) % 3;
      const double sum = parallelSum(values.size(), grains[k], [&](std::size_t b, std::size_t e) {
        double s = 0;
        for (std::size_t i = b; i < e; ++i)
          s += values[i];
        return s;
      });
      if (sum != expected[k]) ++wrong;
      if (round % 50 == 0) {  // a loop whose chunks run loops of their own
        std::atomic<std::size_t> visits{0};
        parallelFor(64, 1, [&](std::size_t, std::size_t) {
          parallelFor(100, 10, [&](std::size_t b, std::size_t e) { visits += e - b; });
        });
        if (visits != 6400) ++wrong;
      }
    }
  };
  for (int n : {2, 3, 4}) {
    ThreadCount count(n);
    std::atomic<int> wrong{0};
    loops(3000, wrong);
    std::thread other([&] { loops(1000, wrong); });
    loops(1000, wrong);
    other.join();
    EXPECT_EQ(wrong.load(), 0) << n << " threads";
  }
}

TEST(Threads, LinearCombinationIsTheSameOnEveryThreadCount) {
  const std::size_t n = 200'003;
  const std::vector<double> base = awkwardValues(n, 0.1), a = awkwardValues(n, 0.2),
                            b = awkwardValues(n, 0.3);
  const Term terms[] = {{0.25, a.data()}, {-1.5, b.data()}};
  std::vector<double> reference(n);
  for (std::size_t i = 0; i < n; ++i)
    reference[i] = base[i] + 0.25 * a[i] + -1.5 * b[i];
  for (int threadCount : {1, 2, 3}) {
    const ThreadCount count(threadCount);
    std::vector<double> out(n, -1.0);
    linearCombination(out.data(), base.data(), terms, n);
    EXPECT_EQ(out, reference) << threadCount << " threads";
    EXPECT_TRUE(allFinite(out));
    out[n - 5] = std::nan("");
    EXPECT_FALSE(allFinite(out));
  }
}

TEST(Threads, SymmetricBlockProductIsTheSameOnEveryThreadCount) {
  // A block tridiagonal-plus-far-coupling symmetric pattern, 3x3 blocks, upper storage: the
  // threaded product gathers the transposed blocks that the serial one scatters.
  const std::size_t blocks = 3000, n = 3 * blocks;
  std::vector<Eigen::Triplet<double>> entries;
  const auto couple = [&](std::size_t i, std::size_t j, double scale) {
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t c = 0; c < 3; ++c) {
        const double v = scale * std::cos(static_cast<double>(7 * i + 3 * j + 5 * r + c));
        entries.emplace_back(3 * i + r, 3 * j + c, v);
        if (i != j) entries.emplace_back(3 * j + c, 3 * i + r, v);
      }
    }
  };
  for (std::size_t b = 0; b < blocks; ++b) {
    couple(b, b, 4.0);
    if (b + 1 < blocks) couple(b, b + 1, 1.0);
    if (b + 97 < blocks) couple(b, b + 97, 0.5);
  }
  Eigen::SparseMatrix<double> m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  m.setFromTriplets(entries.begin(), entries.end());
  m.makeCompressed();
  BlockSparseMatrix A;
  A.build(m, 3, BlockStorage::upper);
  A.assign(m);
  const std::vector<double> x = awkwardValues(n, 0.9);
  std::vector<double> serial(n);
  {
    const ThreadCount one(1);
    A.multiply(x, serial);
  }
  // An independent reference: Eigen's product, to rounding.
  const Eigen::VectorXd expected =
      m * Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i)
    ASSERT_NEAR(serial[i], expected[static_cast<Eigen::Index>(i)],
                1e-12 * (1 + std::abs(expected[static_cast<Eigen::Index>(i)])));
  for (int threadCount : {2, 3}) {
    const ThreadCount count(threadCount);
    std::vector<double> y(n, 7.0);
    A.multiply(x, y);
    EXPECT_EQ(y, serial) << threadCount << " threads";
  }
}

}  // namespace
}  // namespace phase
