#pragma once
// A mechanical system that is not a particle system, for the Baraff–Witkin tests: a chain of P
// bodies with w degrees of freedom each, coupled to their neighbours by linear springs and
// dampers (a w x w stiffness K and damping C per link) and pulled by a constant force, body 0
// fixed, with an optional block constraint on one body. The forces are linear, so the
// linearised step is backward Euler itself, and backwardEuler() solves it densely as the
// reference.
#include <Eigen/Dense>
#include <algorithm>
#include <optional>
#include <vector>

#include "phase/ode/ode_system.hpp"
#include "phase/ode/second_order_system.hpp"

namespace phase::test {

class LinearChain final : public OdeSystem, public MechanicalSystem {
 public:
  LinearChain(std::size_t bodies, std::size_t w, bool offersBlocks)
      : bodies_(bodies), w_(w), offersBlocks_(offersBlocks) {
    const auto W = static_cast<Eigen::Index>(w);
    K_ = Eigen::MatrixXd::Identity(W, W) * 400.0;  // symmetric positive definite coupling
    for (Eigen::Index i = 0; i + 1 < W; ++i)
      K_(i, i + 1) = K_(i + 1, i) = 150.0;
    C_ = Eigen::MatrixXd::Identity(W, W) * 0.8;
    state_.resize(2 * bodies * w);
    for (std::size_t k = 0; k < state_.size(); ++k)
      state_[k] = 0.01 * static_cast<double>((k * 37) % 11) - 0.05;
    for (std::size_t c = 0; c < 2 * w; ++c)
      state_[c] = 0;  // body 0 is fixed at the origin
  }

  // OdeSystem
  std::size_t dimension() const override { return state_.size(); }
  void getState(std::span<double> X) const override {
    std::copy(state_.begin(), state_.end(), X.begin());
  }
  void setState(std::span<const double> X) override {
    std::copy(X.begin(), X.end(), state_.begin());
  }
  void evaluateDerivatives(std::span<const double> X, double,
                           std::span<double> dXdt) const override {
    const Eigen::VectorXd F = force(X);
    for (std::size_t d = 0; d < dofs(); ++d) {
      const bool fixed = d < w_;
      dXdt[slot(d)] = fixed ? 0.0 : X[slot(d) + w_];
      dXdt[slot(d) + w_] = fixed ? 0.0 : F[static_cast<Eigen::Index>(d)] / mass(d);
    }
  }

  // MechanicalSystem
  std::size_t blockWidth() const override { return w_; }
  void massDiagonal(std::span<double> m) const override {
    for (std::size_t d = 0; d < dofs(); ++d)
      m[d] = mass(d);
  }
  void constraintFilter(std::span<double> s) const override {
    for (std::size_t d = 0; d < dofs(); ++d)
      s[d] = d < w_ ? 0.0 : 1.0;
  }
  bool hasForceJacobians() const override { return true; }
  Eigen::SparseMatrix<double> forceJacobianPattern() const override {
    const Eigen::MatrixXd K = stiffness();
    Eigen::SparseMatrix<double> pattern = K.sparseView();
    pattern.makeCompressed();
    return pattern;
  }
  void forceJacobians(std::span<const double>, double, Eigen::SparseMatrix<double>& dFdq,
                      Eigen::SparseMatrix<double>& dFdv, ForceJacobianMode) const override {
    const Eigen::MatrixXd K = stiffness(), C = damping();
    for (Eigen::Index c = 0; c < dFdq.outerSize(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(dFdq, c); it; ++it)
        it.valueRef() = K(it.row(), it.col());
      for (Eigen::SparseMatrix<double>::InnerIterator it(dFdv, c); it; ++it)
        it.valueRef() = C(it.row(), it.col());
    }
  }
  bool hasForceJacobianBlocks() const override { return offersBlocks_; }
  void forceJacobianBlocks(std::span<const double>, double, BlockSparseMatrix& dFdq,
                           BlockSparseMatrix& dFdv, ForceJacobianMode) const override {
    ++blockCalls;
    const Eigen::MatrixXd K = stiffness(), C = damping();
    dFdq.setZero();
    dFdv.setZero();
    const auto W = static_cast<Eigen::Index>(w_);
    for (std::size_t i = 0; i < bodies_; ++i) {
      for (std::size_t j = 0; j < bodies_; ++j) {
        const std::size_t k = dFdq.find(i, j);
        if (k == BlockSparseMatrix::npos) continue;
        for (Eigen::Index r = 0; r < W; ++r) {
          for (Eigen::Index c = 0; c < W; ++c) {
            const auto e = static_cast<std::size_t>(r * W + c);
            dFdq.block(k)[e] =
                K(static_cast<Eigen::Index>(i) * W + r, static_cast<Eigen::Index>(j) * W + c);
            dFdv.block(k)[e] =
                C(static_cast<Eigen::Index>(i) * W + r, static_cast<Eigen::Index>(j) * W + c);
          }
        }
      }
    }
  }

  // dF/dq and dF/dv of the chain (the same for every state: the forces are linear).
  Eigen::MatrixXd stiffness() const { return assemble(K_); }
  Eigen::MatrixXd damping() const { return assemble(C_); }
  Eigen::VectorXd force(std::span<const double> X) const {
    Eigen::VectorXd q(static_cast<Eigen::Index>(dofs())), v(q.size());
    for (std::size_t d = 0; d < dofs(); ++d) {
      q[static_cast<Eigen::Index>(d)] = X[slot(d)];
      v[static_cast<Eigen::Index>(d)] = X[slot(d) + w_];
    }
    Eigen::VectorXd F = stiffness() * q + damping() * v;
    for (std::size_t d = 0; d < dofs(); ++d)
      F[static_cast<Eigen::Index>(d)] -= 9.81 * mass(d) * (d % w_ == 0 ? 1.0 : 0.5);
    return F;
  }
  std::size_t dofs() const { return bodies_ * w_; }
  std::size_t slot(std::size_t d) const { return (d / w_) * 2 * w_ + d % w_; }
  double mass(std::size_t d) const { return 0.1 + 0.02 * static_cast<double>(d / w_); }

  mutable int blockCalls = 0;

  /// A block constraint on one body (blockConstraints): its velocity along the unit `normal`
  /// changes by exactly `normalChange` over the step, its position moves by `shift` along it
  /// besides h v1, and `extraForce` (w values) acts on it over the step.
  struct Constraint {
    std::size_t body = 1;
    Eigen::VectorXd normal, extraForce;
    double normalChange = 0, shift = 0;
  };
  std::optional<Constraint> constraint;
  mutable int constraintCalls = 0;
  bool hasBlockConstraints() const override { return constraint.has_value(); }
  void blockConstraints(std::span<const double>, std::span<const double>, double, double,
                        const BlockConstraints& out) const override {
    ++constraintCalls;
    const Constraint& c = *constraint;
    const auto W = static_cast<Eigen::Index>(w_);
    const Eigen::MatrixXd S = filterBlock();
    for (Eigen::Index r = 0; r < W; ++r) {
      const std::size_t d = c.body * w_ + static_cast<std::size_t>(r);
      for (Eigen::Index k = 0; k < W; ++k)
        out.filter[c.body * w_ * w_ + static_cast<std::size_t>(r * W + k)] = S(r, k);
      out.velocityChange[d] = c.normalChange * c.normal[r];
      out.positionChange[d] = c.shift * c.normal[r];
      out.force[d] = c.extraForce[r];
    }
  }
  /// The constraints' impulse of the last step (constraintImpulses).
  std::vector<double> lastImpulse;
  void constraintImpulses(std::span<const double>, std::span<const double> impulse) override {
    lastImpulse.assign(impulse.begin(), impulse.end());
  }
  Eigen::MatrixXd filterBlock() const {
    const auto W = static_cast<Eigen::Index>(w_);
    return Eigen::MatrixXd::Identity(W, W) - constraint->normal * constraint->normal.transpose();
  }

 private:
  // Link b–(b+1) adds -K to the diagonal blocks of both and +K to the two between them.
  Eigen::MatrixXd assemble(const Eigen::MatrixXd& link) const {
    const auto W = static_cast<Eigen::Index>(w_);
    const auto n = static_cast<Eigen::Index>(dofs());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index b = 0; b + 1 < static_cast<Eigen::Index>(bodies_); ++b) {
      J.block(b * W, b * W, W, W) -= link;
      J.block((b + 1) * W, (b + 1) * W, W, W) -= link;
      J.block(b * W, (b + 1) * W, W, W) += link;
      J.block((b + 1) * W, b * W, W, W) += link;
    }
    return J;
  }

  std::size_t bodies_, w_;
  bool offersBlocks_;
  Eigen::MatrixXd K_, C_;
  std::vector<double> state_;
};

/// Backward Euler for the linear chain, solved densely: the fixed body keeps its state.
inline std::vector<double> backwardEuler(const LinearChain& chain, double h) {
  const std::size_t n = chain.dimension(), dofs = chain.dofs(), w = chain.blockWidth();
  std::vector<double> X(n);
  chain.getState(X);
  Eigen::VectorXd v0(static_cast<Eigen::Index>(dofs)), M(v0.size());
  for (std::size_t d = 0; d < dofs; ++d) {
    v0[static_cast<Eigen::Index>(d)] = X[chain.slot(d) + w];
    M[static_cast<Eigen::Index>(d)] = chain.mass(d);
  }
  const Eigen::MatrixXd K = chain.stiffness(), C = chain.damping();
  Eigen::MatrixXd A = Eigen::MatrixXd(M.asDiagonal()) - h * C - h * h * K;
  Eigen::VectorXd b = h * (chain.force(X) + h * K * v0);
  for (Eigen::Index d = 0; d < static_cast<Eigen::Index>(w); ++d) {  // dv = 0 on body 0
    A.row(d).setZero();
    A.col(d).setZero();
    A(d, d) = 1;
    b[d] = 0;
  }
  Eigen::VectorXd dv;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs));
  if (!chain.constraint) {
    dv = A.ldlt().solve(b);
  } else {
    // Baraff & Witkin section 5 with section 6's position alteration, densely: dv = z + S u
    // with S (A (z + S u) - b) = 0, b = h (F0 + f_extra + h K v0 + K y); S the identity but on
    // the constrained body (whose rows of A and b are the fixed body's, which S zeroes too).
    const auto& c = *chain.constraint;
    const auto W = static_cast<Eigen::Index>(w);
    const auto o = static_cast<Eigen::Index>(c.body * w);
    Eigen::MatrixXd S = Eigen::MatrixXd::Identity(A.rows(), A.cols());
    S.topLeftCorner(W, W).setZero();
    S.block(o, o, W, W) = chain.filterBlock();
    Eigen::VectorXd z = Eigen::VectorXd::Zero(A.rows());
    z.segment(o, W) = c.normalChange * c.normal;
    y.segment(o, W) = c.shift * c.normal;
    b.segment(o, W) += h * c.extraForce;
    b += h * K * y;
    b.head(W).setZero();
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(A.rows(), A.cols());
    const Eigen::MatrixXd filtered = S * A * S + (I - S);
    dv = z + S * filtered.ldlt().solve(S * (b - A * z));
  }
  for (std::size_t d = w; d < dofs; ++d) {
    const double v1 = v0[static_cast<Eigen::Index>(d)] + dv[static_cast<Eigen::Index>(d)];
    X[chain.slot(d) + w] = v1;
    X[chain.slot(d)] += h * v1 + y[static_cast<Eigen::Index>(d)];
  }
  return X;
}

}  // namespace phase::test
