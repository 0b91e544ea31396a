// Springs gather their Jacobian blocks into block matrices (pair_jacobian.hpp) instead of
// adding them spring by spring. The values must be bit-identical to the spring-by-spring sums
// (the compressed matrices, which still add spring by spring) on every thread count, in full
// and symmetric storage, with springs listed in any order, and after the springs or the
// matrices' structure change.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cstdint>
#include <utility>
#include <vector>

#include "phase/ode/block_sparse_matrix.hpp"
#include "phase/particles/force_jacobian.hpp"
#include "phase/particles/forces/springs.hpp"
#include "support/spring_fixtures.hpp"
#include "support/thread_count.hpp"

namespace phase {
namespace {

using test::ThreadCount;

std::vector<double> unevenState(std::size_t n) {
  return test::unevenState(n, 23);
}

// The block pattern of the springs over n particles: every diagonal block and both blocks of
// each spring.
Eigen::SparseMatrix<double> pattern(const Springs& springs, std::size_t n) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  springs.addJacobianCouplings(pairs);
  std::vector<Eigen::Triplet<double>> entries;
  const auto block = [&](std::size_t i, std::size_t j) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        entries.emplace_back(static_cast<int>(3 * i) + r, static_cast<int>(3 * j) + c, 1.0);
  };
  for (std::size_t i = 0; i < n; ++i)
    block(i, i);
  for (const auto& [i, j] : pairs) {
    block(i, j);
    block(j, i);
  }
  const auto dofs = static_cast<Eigen::Index>(3 * n);
  Eigen::SparseMatrix<double> P(dofs, dofs);
  P.setFromTriplets(entries.begin(), entries.end());
  P.makeCompressed();
  return P;
}

void add(Springs& springs, std::size_t i, std::size_t j, double k) {
  test::addSpring(springs, i, j, k);
}

// The block matrices hold exactly (bit for bit) the compressed ones' values, and not only
// zeros.
void expectSameBits(const BlockSparseMatrix& blocks, const Eigen::SparseMatrix<double>& m) {
  std::size_t compared = 0, nonZero = 0;
  for (int c = 0; c < m.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it) {
      const auto r = static_cast<std::size_t>(it.row()), col = static_cast<std::size_t>(it.col());
      if (blocks.storage() == BlockStorage::upper && r / 3 > col / 3) continue;
      const std::size_t k = blocks.find(r / 3, col / 3);
      ASSERT_NE(k, BlockSparseMatrix::npos);
      ASSERT_EQ(blocks.block(k)[3 * (r % 3) + col % 3], it.value()) << "entry " << r << ", " << col;
      ++compared;
      nonZero += it.value() != 0.0 ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 0u);
  EXPECT_GT(nonZero, compared / 2);
}

void expectGatherIsTheSpringBySpringSum(const Springs& springs, std::size_t n) {
  const auto x = unevenState(n);
  const std::vector<double> mass(n, 1.0);
  const ParticleState state(x, mass);
  const auto P = pattern(springs, n);
  for (const auto mode : {ForceJacobianMode::exact, ForceJacobianMode::definite}) {
    auto dFdx = P, dFdv = P;
    dFdx.coeffs().setZero();
    dFdv.coeffs().setZero();
    ForceJacobian compressed(dFdx, dFdv, mode);
    springs.addJacobian(state, 0.0, compressed);
    for (const auto storage : {BlockStorage::full, BlockStorage::upper}) {
      if (storage == BlockStorage::upper && mode == ForceJacobianMode::exact) continue;
      BlockSparseMatrix bx, bv;
      bx.build(P, 3, storage);
      bv.build(P, 3, storage);
      for (const int threadCount : {1, 2, 3}) {
        const ThreadCount count(threadCount);
        bx.setZero();
        bv.setZero();
        ForceJacobian blocks(bx, bv, mode);
        springs.addJacobian(state, 0.0, blocks);
        expectSameBits(bx, dFdx);
        expectSameBits(bv, dFdv);
      }
    }
  }
}

TEST(PairJacobian, ClothListedByKindGathersTheSpringBySpringSum) {
  // Springs kind by kind, as the cloth builder lists them: a particle's terms come from far
  // apart in the list, and more than one chunk of target blocks.
  const int columns = 60, rows = 50;
  Springs springs;
  test::addClothSpringsByKind(
      columns, rows, [&](std::size_t i, std::size_t j, double k) { add(springs, i, j, k); },
      /*upperEndFirst=*/true);
  add(springs, 0, 1, 7);  // a second spring on one pair of particles
  expectGatherIsTheSpringBySpringSum(springs, static_cast<std::size_t>(rows * columns));
}

TEST(PairJacobian, ShuffledChainGathersTheSpringBySpringSum) {
  const std::size_t n = 7000;
  Springs springs;
  test::addShuffledChain(springs, n, 3);
  expectGatherIsTheSpringBySpringSum(springs, n);
}

TEST(PairJacobian, FollowsNewSpringsRemovedParticlesAndNewStructures) {
  const std::size_t n = 5000;
  Springs springs;
  for (std::size_t i = 0; i + 1 < n; ++i)
    add(springs, i, i + 1, 100);
  expectGatherIsTheSpringBySpringSum(springs, n);
  add(springs, 5, n - 3, 10);  // a spring the old structure has no block for
  expectGatherIsTheSpringBySpringSum(springs, n);
  const std::size_t kept = test::removeEveryTenthParticle(springs, n);
  expectGatherIsTheSpringBySpringSum(springs, kept);
}

TEST(PairJacobian, ASpringOutsideTheStructureThrows) {
  Springs springs;
  add(springs, 0, 1, 10);
  const auto P = pattern(springs, 3);
  add(springs, 0, 2, 10);  // not in P
  const auto x = unevenState(3);
  const std::vector<double> mass(3, 1.0);
  BlockSparseMatrix bx, bv;
  bx.build(P, 3, BlockStorage::upper);
  bv.build(P, 3, BlockStorage::upper);
  ForceJacobian blocks(bx, bv, ForceJacobianMode::definite);
  EXPECT_THROW(springs.addJacobian(ParticleState(x, mass), 0.0, blocks), std::logic_error);
}

}  // namespace
}  // namespace phase
