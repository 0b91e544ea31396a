#pragma once
/// \file
/// Where a force adds its 3x3 Jacobian blocks dF_i/dx_j and dF_i/dv_j. The two matrices are
/// over the 3N degrees of freedom and already have their structure (see
/// Force::addJacobianCouplings); adding a block only changes values, never allocates.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>

#include "phase/ode/second_order_system.hpp"

namespace phase {

using Mat3 = Eigen::Matrix3d;

class ForceJacobian {
 public:
  ForceJacobian(Eigen::SparseMatrix<double>& dFdx, Eigen::SparseMatrix<double>& dFdv,
                ForceJacobianMode mode)
      : dFdx_(dFdx), dFdv_(dFdv), mode_(mode) {}

  /// exact, or the symmetric negative semi-definite approximation (see ForceJacobianMode).
  ForceJacobianMode mode() const { return mode_; }

  /// dF_i/dx_j += block (N/m). Throws std::logic_error when (i, j) is not in the structure.
  void addPosition(std::size_t i, std::size_t j, const Mat3& block) { add(dFdx_, i, j, block); }
  /// dF_i/dv_j += block (N s/m). Throws std::logic_error when (i, j) is not in the structure.
  void addVelocity(std::size_t i, std::size_t j, const Mat3& block) { add(dFdv_, i, j, block); }

 private:
  static void add(Eigen::SparseMatrix<double>& m, std::size_t i, std::size_t j, const Mat3& block);
  Eigen::SparseMatrix<double>& dFdx_;
  Eigen::SparseMatrix<double>& dFdv_;
  ForceJacobianMode mode_;
};

}  // namespace phase
