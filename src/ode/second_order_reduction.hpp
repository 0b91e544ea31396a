#pragma once
// Private to src/ode: alpha I - beta J of a second-order system solved through its velocity
// half alone.
//
// With X = [q_1 (w), v_1 (w), q_2 (w), v_2 (w), ...] (SecondOrderSystem), the position rows of
// J hold only dq'/dv = diag(p) (p = 1 for a free degree of freedom, 0 for a fixed one), and
//   [ alpha I      -beta P        ] [dq]   [bq]
//   [ -beta A   alpha I - beta B  ] [dv] = [bv],   A = da/dq, B = da/dv,
// gives dq = (bq + beta P dv) / alpha and
//   S dv = bv + (beta / alpha) A bq,   S = alpha I - beta B - (beta^2 / alpha) A P,
// one system of half the unknowns. Its LU has a fraction of the full matrix's fill (the full
// one interleaves positions and velocities): on the 20x20 cloth of cloth-fold it is what a
// Newton step of backward_euler, bdf or radau5 spends nearly all its time in.
//
// Whether J has that form is decided by its values at each factorisation (applies()), since a
// system's sparsity pattern may hold structural zeros in the position rows. Scalar is double
// for the real matrices, std::complex<double> for radau5's complex pair (beta = 1).
#include <Eigen/SparseCore>
#include <cstddef>
#include <span>
#include <vector>

#include "sparse_util.hpp"

namespace phase::detail {

template <class Scalar>
class SecondOrderReduction {
 public:
  /// Reads J's structure for block width w (J square, its size a multiple of 2 w, holding its
  /// diagonal). Allocates; call again only when the structure changed (sameStructure()).
  void analyse(const Eigen::SparseMatrix<double>& J, std::size_t w) {
    w_ = w;
    n_ = static_cast<std::size_t>(J.rows());
    const std::size_t dofs = n_ / 2;
    key_.remember(J);
    const std::span<const int> outer = key_.outer(), inner = key_.inner();
    std::vector<Eigen::Triplet<Scalar>> pattern;
    pattern.reserve(inner.size() / 2 + dofs);
    for (std::size_t d = 0; d < dofs; ++d)
      pattern.emplace_back(static_cast<int>(d), static_cast<int>(d), Scalar(0));
    entries_.clear();
    positionEntries_.clear();
    ownVelocity_.assign(dofs, -1);
    for (std::size_t c = 0; c < n_; ++c) {
      for (int k = outer[c]; k < outer[c + 1]; ++k) {
        const auto r = static_cast<std::size_t>(inner[static_cast<std::size_t>(k)]);
        if (isPosition(r)) {
          if (c == r + w_) {
            ownVelocity_[dof(r)] = k;
          } else {
            positionEntries_.push_back(k);
          }
          continue;
        }
        entries_.push_back({k, 0, static_cast<int>(dof(r)), static_cast<int>(dof(c)),
                            static_cast<int>(c), isPosition(c)});
        pattern.emplace_back(static_cast<int>(dof(r)), static_cast<int>(dof(c)), Scalar(0));
      }
    }
    S_.resize(static_cast<Eigen::Index>(dofs), static_cast<Eigen::Index>(dofs));
    S_.setFromTriplets(pattern.begin(), pattern.end());
    S_.makeCompressed();
    for (Entry& e : entries_)
      e.target = static_cast<int>(entryIndex(S_, e.rowDof, e.colDof));
    diagonal_.resize(dofs);
    for (std::size_t d = 0; d < dofs; ++d) {
      const auto i = static_cast<Eigen::Index>(d);
      diagonal_[d] = entryIndex(S_, i, i);
    }
    rhs_.resize(dofs);
    p_.resize(dofs);
    values_.resize(entries_.size());
  }

  /// True when J has the structure analyse() read.
  bool sameStructure(const Eigen::SparseMatrix<double>& J) const {
    return static_cast<std::size_t>(J.rows()) == n_ && n_ > 0 && key_.same(J);
  }

  /// True when every position row of J is zero but for dq'/dv on its own degree of freedom.
  bool applies(const Eigen::SparseMatrix<double>& J) const {
    const double* j = J.valuePtr();
    for (int k : positionEntries_) {
      if (j[k] != 0.0) return false;
    }
    return true;
  }

  /// S's values for J, alpha and beta. What the solves need of J is kept with them, so that a
  /// J evaluated before the next factorisation does not mix with this S.
  void assemble(const Eigen::SparseMatrix<double>& J, Scalar alpha, Scalar beta) {
    alpha_ = alpha;
    beta_ = beta;
    const double* j = J.valuePtr();
    for (std::size_t d = 0; d < p_.size(); ++d)
      p_[d] = ownVelocity_[d] < 0 ? 0.0 : j[ownVelocity_[d]];
    for (std::size_t k = 0; k < entries_.size(); ++k)
      values_[k] = j[entries_[k].source];
    Scalar* s = S_.valuePtr();
    std::fill(s, s + S_.nonZeros(), Scalar(0));
    const Scalar coupling = -beta * beta / alpha;
    for (std::size_t k = 0; k < entries_.size(); ++k) {
      const Entry& e = entries_[k];
      s[e.target] += e.positionColumn
                         ? coupling * values_[k] * p_[static_cast<std::size_t>(e.colDof)]
                         : -beta * values_[k];
    }
    for (Eigen::Index k : diagonal_)
      s[k] += alpha;
  }
  const Eigen::SparseMatrix<Scalar>& reduced() const { return S_; }

  /// The right-hand side bv + (beta / alpha) A bq of S dv, from b over the full state (with
  /// the J of the last assemble()).
  std::span<const Scalar> reduceRhs(std::span<const Scalar> b) {
    for (std::size_t d = 0; d < rhs_.size(); ++d)
      rhs_[d] = b[velocityIndex(d)];
    const Scalar factor = beta_ / alpha_;
    for (std::size_t k = 0; k < entries_.size(); ++k) {
      const Entry& e = entries_[k];
      if (e.positionColumn)
        rhs_[static_cast<std::size_t>(e.rowDof)] +=
            factor * values_[k] * b[static_cast<std::size_t>(e.column)];
    }
    return rhs_;
  }

  /// x over the full state from b and S's solution dv.
  void expand(std::span<const Scalar> b, std::span<const Scalar> dv, std::span<Scalar> x) const {
    for (std::size_t d = 0; d < dv.size(); ++d) {
      const std::size_t v = velocityIndex(d), q = v - w_;
      x[v] = dv[d];
      x[q] = (b[q] + beta_ * p_[d] * dv[d]) / alpha_;
    }
  }

 private:
  struct Entry {
    int source;  // index into J's values (a velocity row)
    int target;  // index into S's values
    int rowDof, colDof, column;
    bool positionColumn;  // dA/dq (true) or dA/dv
  };
  bool isPosition(std::size_t i) const { return i % (2 * w_) < w_; }
  std::size_t dof(std::size_t i) const { return i / (2 * w_) * w_ + i % w_; }
  std::size_t velocityIndex(std::size_t d) const { return d / w_ * 2 * w_ + w_ + d % w_; }

  std::size_t w_ = 1, n_ = 0;
  StructureKey key_;  // J's structure at analyse()
  std::vector<Entry> entries_;
  std::vector<int> positionEntries_;  // J's position-row entries other than dq'/dv
  std::vector<int> ownVelocity_;      // per degree of freedom: J's index of dq'/dv, or -1
  Eigen::SparseMatrix<Scalar> S_;
  std::vector<Eigen::Index> diagonal_;
  std::vector<Scalar> rhs_;
  std::vector<double> p_;       // dq'/dv of each degree of freedom at the last assemble()
  std::vector<double> values_;  // J's value of each entry at the last assemble()
  Scalar alpha_ = Scalar(1), beta_ = Scalar(0);
};

}  // namespace phase::detail
