#include "phase/particles/pair_jacobian.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "phase/ode/threads.hpp"

namespace phase {
namespace {

// Target blocks per chunk of the gather (a block is 2 x 9 values and 1 to 12 terms).
constexpr std::size_t kGrain = 2048;

[[noreturn]] void notInStructure(std::size_t i, std::size_t j) {
  throw std::logic_error("force Jacobian block (" + std::to_string(i) + ", " + std::to_string(j) +
                         ") is not in the structure");
}

}  // namespace

void PairJacobianScatter::build(std::span<const Pair> pairs, const BlockSparseMatrix& m) {
  if (pairs.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::logic_error("PairJacobianScatter: too many pairs");
  const std::size_t n = pairs.size();
  const bool upper = m.storage() == BlockStorage::upper;
  // Slots in the order of the row (lower end) and then the column (upper end) the pair's
  // off-diagonal block lands in: the gather then reads the buffer almost in order.
  pairOfSlot_.resize(n);
  std::iota(pairOfSlot_.begin(), pairOfSlot_.end(), 0u);
  const auto key = [&](std::uint32_t p) {
    const auto [i, j] = pairs[p];
    return std::pair{std::min(i, j), std::max(i, j)};
  };
  // std::sort with the index as the last key (stable_sort's buffer comes from the nothrow
  // operator new, which tests/allocation's counting operator new does not replace).
  std::sort(pairOfSlot_.begin(), pairOfSlot_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return std::pair{key(a), a} < std::pair{key(b), b};
  });
  std::vector<std::uint32_t> slotOfPair(n);
  for (std::uint32_t s = 0; s < n; ++s)
    slotOfPair[pairOfSlot_[s]] = s;

  struct Term {
    std::size_t block;
    std::uint32_t pair;
  };
  std::vector<Term> terms;
  terms.reserve(n * (upper ? 3 : 4));
  for (std::uint32_t p = 0; p < n; ++p) {
    const auto [i, j] = pairs[p];
    if (i == j || std::max(i, j) >= m.blockRows()) notInStructure(i, j);
    const std::size_t lo = std::min(i, j), hi = std::max(i, j);
    const std::size_t off = m.find(lo, hi);
    if (off == BlockSparseMatrix::npos) notInStructure(i, j);
    terms.push_back({m.diagonalBlock(i), p});
    terms.push_back({m.diagonalBlock(j), p});
    terms.push_back({off, p});
    if (!upper) {
      const std::size_t below = m.find(hi, lo);
      if (below == BlockSparseMatrix::npos) notInStructure(i, j);
      terms.push_back({below, p});
    }
  }
  // By block, and within a block by pair: the pair-by-pair loop's order of the terms.
  std::sort(terms.begin(), terms.end(), [](const Term& a, const Term& b) {
    return a.block != b.block ? a.block < b.block : a.pair < b.pair;
  });
  targetBlock_.clear();
  targetStart_.clear();
  targetSubtracts_.clear();
  contribution_.resize(terms.size());
  const auto columns = m.blockColumns();
  for (std::size_t e = 0; e < terms.size(); ++e) {
    if (e == 0 || terms[e].block != terms[e - 1].block) {
      targetBlock_.push_back(terms[e].block);
      targetStart_.push_back(static_cast<std::uint32_t>(e));
      // Block k is diagonal when it is the diagonal block of its own column. Pairs add to
      // the diagonal and subtract off it.
      const bool diagonal = m.diagonalBlock(columns[terms[e].block]) == terms[e].block;
      targetSubtracts_.push_back(diagonal ? 0 : 1);
    }
    contribution_[e] = slotOfPair[terms[e].pair];
  }
  targetStart_.push_back(static_cast<std::uint32_t>(terms.size()));
  blocks_.assign(kSlotSize * n, 0.0);
  pairs_ = n;
  structureId_ = m.structureId();
}

void PairJacobianScatter::addTo(BlockSparseMatrix& dFdx, BlockSparseMatrix& dFdv) const {
  parallelFor(targetBlock_.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) {
      double* x = dFdx.block(targetBlock_[t]);
      double* v = dFdv.block(targetBlock_[t]);
      const double sign = targetSubtracts_[t] != 0 ? -1.0 : 1.0;
      for (std::uint32_t c = targetStart_[t]; c < targetStart_[t + 1]; ++c) {
        const double* b = blocks_.data() + kSlotSize * contribution_[c];
        for (int e = 0; e < 9; ++e) {
          x[e] += sign * b[e];
          v[e] += sign * b[9 + e];
        }
      }
    }
  });
}

}  // namespace phase
