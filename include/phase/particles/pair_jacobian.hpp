#pragma once
/// \file
/// The Jacobian blocks of many pair forces (springs) added to block matrices at once, by
/// gathering instead of scattering. A pair (i, j) with blocks P = dG/dl and V = dG/dw adds
/// +P, +V to blocks (i, i) and (j, j) and -P, -V to (i, j) and (j, i) (ForceJacobian::addPair).
/// Done pair by pair, that is four read-modify-writes at scattered places of two large
/// arrays, a cache miss each, and it cannot be shared among threads without races.
///
/// Here the pairs' blocks are first written to a buffer, in the order of the rows they land
/// in, and then every target block sums its own contributions: writes in storage order, each
/// block owned by one chunk, so the gather runs on several threads. Each block receives the
/// same terms in the same order (ascending pair index) as the pair-by-pair loop, so the
/// result is bit-identical to it and to itself on any thread count.
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "phase/ode/block_sparse_matrix.hpp"

namespace phase {

class PairJacobianScatter {
 public:
  using Pair = std::pair<std::uint32_t, std::uint32_t>;

  /// True when built for `pairs` pairs and for the structure of `m`.
  bool matches(const BlockSparseMatrix& m, std::size_t pairs) const {
    return structureId_ != 0 && structureId_ == m.structureId() && pairs == pairs_;
  }
  /// Works out where each pair's blocks go in `m` (and in any matrix of its structure).
  /// Pairs must have i != j. Throws std::logic_error when a block is not in the structure.
  void build(std::span<const Pair> pairs, const BlockSparseMatrix& m);
  /// Forget the build (the pairs changed).
  void reset() { structureId_ = 0; }

  /// The buffer slots, in the order the gather reads them: slot s holds pair pairOfSlot(s).
  std::size_t pairOfSlot(std::size_t slot) const { return pairOfSlot_[slot]; }
  /// Pair pairOfSlot(slot)'s blocks, row-major: 9 values of P, then 9 of V.
  double* slot(std::size_t slot) { return blocks_.data() + kSlotSize * slot; }

  /// dFdx += the pairs' P blocks, dFdv += their V blocks (both of the structure built for).
  void addTo(BlockSparseMatrix& dFdx, BlockSparseMatrix& dFdv) const;

 private:
  static constexpr std::size_t kSlotSize = 18;
  std::uint64_t structureId_ = 0;
  std::size_t pairs_ = 0;
  std::vector<std::uint32_t> pairOfSlot_;
  std::vector<double> blocks_;
  // Target t is stored block targetBlock_[t]; it sums the slots
  // contribution_[targetStart_[t] .. targetStart_[t + 1]), added (diagonal) or subtracted.
  std::vector<std::size_t> targetBlock_;
  std::vector<std::uint32_t> targetStart_;
  std::vector<unsigned char> targetSubtracts_;
  std::vector<std::uint32_t> contribution_;
};

}  // namespace phase
