#pragma once
/// \file
/// Where a force adds its 3x3 Jacobian blocks dF_i/dx_j and dF_i/dv_j. The two matrices are
/// over the 3N degrees of freedom and already have their structure (see
/// Force::addJacobianCouplings), the same for both, made of whole 3x3 blocks; adding a block
/// only changes values, never allocates. The matrices are either compressed Eigen matrices
/// (for Newton and Rosenbrock methods) or block matrices (for the Baraff–Witkin step); a
/// force does not see which.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>

#include "phase/ode/block_sparse_matrix.hpp"
#include "phase/ode/second_order_system.hpp"
#include "phase/particles/pair_jacobian.hpp"

namespace phase {

using Mat3 = Eigen::Matrix3d;

class ForceJacobian {
 public:
  /// Throws std::logic_error when the two matrices visibly differ in structure.
  ForceJacobian(Eigen::SparseMatrix<double>& dFdx, Eigen::SparseMatrix<double>& dFdv,
                ForceJacobianMode mode);
  /// Throws std::logic_error when the two visibly differ in structure or are not of 3x3
  /// blocks. With
  /// BlockStorage::upper (definite mode only) blocks below the diagonal are skipped.
  ForceJacobian(BlockSparseMatrix& dFdx, BlockSparseMatrix& dFdv, ForceJacobianMode mode);

  /// exact, or the symmetric negative semi-definite approximation (see ForceJacobianMode).
  ForceJacobianMode mode() const { return mode_; }

  /// dF_i/dx_j += block (N/m). Throws std::logic_error when (i, j) is not in the structure.
  void addPosition(std::size_t i, std::size_t j, const Mat3& block) { add(i, j, &block, nullptr); }
  /// dF_i/dv_j += block (N s/m). Throws std::logic_error when (i, j) is not in the structure.
  void addVelocity(std::size_t i, std::size_t j, const Mat3& block) { add(i, j, nullptr, &block); }
  /// Both at once (one structure look-up): dF_i/dx_j += position, dF_i/dv_j += velocity.
  void add(std::size_t i, std::size_t j, const Mat3& position, const Mat3& velocity) {
    add(i, j, &position, &velocity);
  }
  /// A force that acts on particles i and j through their separation: F_i = G(x_i - x_j,
  /// v_i - v_j), F_j = -F_i, with position = dG/dl and velocity = dG/dw (a spring). Adds
  /// both to blocks (i, i) and (j, j) and subtracts them from (i, j) and (j, i): the four
  /// add() calls in one, with one structure search.
  void addPair(std::size_t i, std::size_t j, const Mat3& position, const Mat3& velocity);

  /// For a force of many pairs: the block matrices' structure, or null when the matrices are
  /// compressed ones (addPair is the way then).
  const BlockSparseMatrix* blockStructure() const { return blockDFdx_; }
  /// Adds the pairs' blocks that `scatter` holds (built for blockStructure()), as addPair
  /// would pair by pair, bit for bit; shared among threads (pair_jacobian.hpp).
  void addPairs(const PairJacobianScatter& scatter) { scatter.addTo(*blockDFdx_, *blockDFdv_); }

 private:
  void add(std::size_t i, std::size_t j, const Mat3* position, const Mat3* velocity);
  void addCompressed(std::size_t i, std::size_t j, const Mat3* position, const Mat3* velocity);
  void addBlocks(std::size_t i, std::size_t j, const Mat3* position, const Mat3* velocity);
  [[noreturn]] static void notInStructure(std::size_t i, std::size_t j);

  Eigen::SparseMatrix<double>* dFdx_ = nullptr;
  Eigen::SparseMatrix<double>* dFdv_ = nullptr;
  BlockSparseMatrix* blockDFdx_ = nullptr;
  BlockSparseMatrix* blockDFdv_ = nullptr;
  ForceJacobianMode mode_;
};

}  // namespace phase
