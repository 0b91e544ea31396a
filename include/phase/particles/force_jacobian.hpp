#pragma once
/// \file
/// Where a force adds its 3x3 Jacobian blocks dF_i/dx_j and dF_i/dv_j. The two matrices are
/// over the 3N degrees of freedom and already have their structure (see
/// Force::addJacobianCouplings), the same for both, made of whole 3x3 blocks; adding a block
/// only changes values, never allocates.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>

#include "phase/ode/second_order_system.hpp"

namespace phase {

using Mat3 = Eigen::Matrix3d;

class ForceJacobian {
 public:
  /// Throws std::logic_error when the two matrices visibly differ in structure.
  ForceJacobian(Eigen::SparseMatrix<double>& dFdx, Eigen::SparseMatrix<double>& dFdv,
                ForceJacobianMode mode);

  /// exact, or the symmetric negative semi-definite approximation (see ForceJacobianMode).
  ForceJacobianMode mode() const { return mode_; }

  /// dF_i/dx_j += block (N/m). Throws std::logic_error when (i, j) is not in the structure.
  void addPosition(std::size_t i, std::size_t j, const Mat3& block) { add(dFdx_, i, j, block); }
  /// dF_i/dv_j += block (N s/m). Throws std::logic_error when (i, j) is not in the structure.
  void addVelocity(std::size_t i, std::size_t j, const Mat3& block) { add(dFdv_, i, j, block); }
  /// Both at once (one structure look-up): dF_i/dx_j += position, dF_i/dv_j += velocity.
  void add(std::size_t i, std::size_t j, const Mat3& position, const Mat3& velocity);

 private:
  static void add(Eigen::SparseMatrix<double>& m, std::size_t i, std::size_t j, const Mat3& block);
  /// Offset of block (i, j) within each of its three columns (the same in all three).
  static Eigen::Index blockOffset(const Eigen::SparseMatrix<double>& m, std::size_t i,
                                  std::size_t j);
  Eigen::SparseMatrix<double>& dFdx_;
  Eigen::SparseMatrix<double>& dFdv_;
  ForceJacobianMode mode_;
};

}  // namespace phase
