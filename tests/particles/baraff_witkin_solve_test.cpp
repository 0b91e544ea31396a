// The linear solve inside baraff_witkin, checked from outside: the system
// (M - h dF/dv - h^2 dF/dq) dv = h (F0 + h dF/dq v0) is rebuilt here from the particle
// system's own masses and force Jacobians, and the step's dv (v1 - v0) must solve it to the
// CG tolerance, and, at a tight tolerance, agree with a direct sparse Cholesky solve.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>

#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/systems/cloth.hpp"
#include "phase/particles/systems/pendulum.hpp"
#include "phase/particles/systems/string.hpp"
#include "support/cloth_patch.hpp"

namespace phase {
namespace {

constexpr double kFrame = 1.0 / 60;

struct LinearSystem {
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd b, filter, v0;
};

// A and b at the system's current state, with the filter S (1 free, 0 pinned) per DOF.
LinearSystem rebuild(const ParticleSystem& system, double h) {
  const std::size_t n = system.dimension(), dofs = n / 2;
  std::vector<double> X(system.state().begin(), system.state().end()), f(n);
  system.evaluateDerivatives(X, 0.0, f);
  Eigen::SparseMatrix<double> dFdq = system.forceJacobianPattern(), dFdv = dFdq;
  system.forceJacobians(X, 0.0, dFdq, dFdv, ForceJacobianMode::definite);
  Eigen::VectorXd mass(dofs), force(dofs);
  LinearSystem s;
  s.v0.resize(static_cast<Eigen::Index>(dofs));
  std::vector<double> m(dofs), filter(dofs);
  system.massDiagonal(m);
  system.constraintFilter(filter);
  s.filter = Eigen::Map<Eigen::VectorXd>(filter.data(), static_cast<Eigen::Index>(dofs));
  for (std::size_t d = 0; d < dofs; ++d) {
    const std::size_t slot = (d / 3) * 6 + d % 3;
    const auto k = static_cast<Eigen::Index>(d);
    s.v0[k] = X[slot + 3];
    mass[k] = m[d];
    force[k] = m[d] * f[slot + 3];
  }
  Eigen::SparseMatrix<double> M(static_cast<Eigen::Index>(dofs), static_cast<Eigen::Index>(dofs));
  M.setIdentity();
  M = mass.asDiagonal() * M;
  s.A = M - h * dFdv - h * h * dFdq;
  s.b = h * (force + h * (dFdq * s.v0));
  return s;
}

// r^T P^-1 r with P the filtered 3x3 diagonal blocks of A (identity on pinned DOFs).
double blockNorm(const LinearSystem& s, const Eigen::VectorXd& r) {
  const Eigen::MatrixXd dense = s.A;
  double sum = 0;
  for (Eigen::Index p = 0; p < dense.rows() / 3; ++p) {
    Eigen::Matrix3d block = dense.block<3, 3>(3 * p, 3 * p);
    const Eigen::Vector3d filter = s.filter.segment<3>(3 * p);
    for (int i = 0; i < 3; ++i) {
      if (filter[i] != 0.0) continue;
      block.row(i).setZero();
      block.col(i).setZero();
      block(i, i) = 1;
    }
    const Eigen::Vector3d rp = filter.cwiseProduct(r.segment<3>(3 * p));
    sum += rp.dot(block.inverse() * rp);
  }
  return sum;
}

// r^T P^-1 r with P = (D + L) D^-1 (D + L^T) from the filtered matrix S A S + (I - S): D its
// 3x3 diagonal blocks, L the blocks below them (block symmetric Gauss-Seidel).
double gaussSeidelNorm(const LinearSystem& s, const Eigen::VectorXd& r) {
  const Eigen::Index n = s.A.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd(s.A);
  for (Eigen::Index d = 0; d < n; ++d) {
    if (s.filter[d] != 0.0) continue;
    A.row(d).setZero();
    A.col(d).setZero();
    A(d, d) = 1;
  }
  Eigen::MatrixXd lower = A, diagonal = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j / 3 > i / 3) lower(i, j) = 0;
      if (j / 3 == i / 3) diagonal(i, j) = A(i, j);
    }
  }
  const Eigen::VectorXd rs = s.filter.cwiseProduct(r);
  // Block lower triangular (full 3x3 blocks on the diagonal): a general dense solve.
  const Eigen::VectorXd y = lower.partialPivLu().solve(rs);
  return y.dot(diagonal * y);  // r^T (D + L)^-T D (D + L)^-1 r
}

Eigen::VectorXd velocities(const ParticleSystem& system) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(3 * system.particleCount()));
  for (std::size_t i = 0; i < system.particleCount(); ++i)
    v.segment<3>(static_cast<Eigen::Index>(3 * i)) = system.particle(i).velocity;
  return v;
}

TEST(BaraffWitkinSolve, DvSolvesTheLinearSystemToTheCgTolerance) {
  // The stopping test is r^T P^-1 r <= tol^2 b^T P^-1 b in the preconditioner's own norm.
  for (const auto preconditioner : {BaraffWitkinPreconditioner::blockDiagonal,
                                    BaraffWitkinPreconditioner::symmetricGaussSeidel}) {
    const auto norm =
        preconditioner == BaraffWitkinPreconditioner::blockDiagonal ? blockNorm : gaussSeidelNorm;
    for (const double tolerance : {1e-3, 1e-6}) {
      for (const bool warm : {false, true}) {
        auto cloth = test::makeClothPatch({.n = 10});
        BaraffWitkin stepper(
            {.cgTolerance = tolerance, .preconditioner = preconditioner, .warmStart = warm});
        for (int k = 0; k < 20; ++k)  // into a swinging, stretched state
          stepper.step(*cloth, k * kFrame, kFrame);
        const LinearSystem s = rebuild(*cloth, kFrame);
        stepper.step(*cloth, 20 * kFrame, kFrame);
        const Eigen::VectorXd dv = velocities(*cloth) - s.v0;
        const Eigen::VectorXd residual = s.b - s.A * dv;
        const double relative = std::sqrt(norm(s, residual) / norm(s, s.b));
        EXPECT_LE(relative, tolerance * (1 + 1e-9))
            << static_cast<int>(preconditioner) << " " << tolerance << " warm " << warm;
        EXPECT_GT(stepper.lastIterations(), 0);
        EXPECT_EQ(stepper.cgLimitHits(), 0u);
      }
    }
  }
}

TEST(BaraffWitkinSolve, TightToleranceMatchesADirectSolve) {
  for (const auto preconditioner :
       {BaraffWitkinPreconditioner::diagonal, BaraffWitkinPreconditioner::blockDiagonal,
        BaraffWitkinPreconditioner::symmetricGaussSeidel}) {
    auto cloth = test::makeClothPatch({.n = 8});
    BaraffWitkin stepper({.cgTolerance = 1e-12, .preconditioner = preconditioner});
    for (int k = 0; k < 10; ++k)
      stepper.step(*cloth, k * kFrame, kFrame);
    LinearSystem s = rebuild(*cloth, kFrame);
    stepper.step(*cloth, 10 * kFrame, kFrame);
    const Eigen::VectorXd dv = velocities(*cloth) - s.v0;
    // Pinned DOFs: dv = 0, so solve S A S x + (I - S) x = S b.
    Eigen::SparseMatrix<double> I(s.A.rows(), s.A.cols());
    I.setIdentity();
    const Eigen::SparseMatrix<double> S = s.filter.asDiagonal() * I;
    const Eigen::SparseMatrix<double> reduced = S * s.A * S + (I - S);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> direct(reduced);
    ASSERT_EQ(direct.info(), Eigen::Success);
    const Eigen::VectorXd exact = direct.solve(S * s.b);
    EXPECT_LT((dv - exact).norm(), 1e-8 * exact.norm());
    for (Eigen::Index d = 0; d < dv.size(); ++d) {
      if (s.filter[d] == 0.0) {
        EXPECT_EQ(dv[d], 0.0);
      }
    }
  }
}

TEST(BaraffWitkinSolve, BetterPreconditionersAndWarmStartSaveIterations) {
  // Same 16x16 patch, same 30 steps: total CG iterations of each variant.
  auto total = [](BaraffWitkinOptions options) {
    auto cloth = test::makeClothPatch({.n = 16});
    BaraffWitkin stepper(options);
    for (int k = 0; k < 30; ++k)
      stepper.step(*cloth, k * kFrame, kFrame);
    return stepper.solverCounters().linearIterations;
  };
  using P = BaraffWitkinPreconditioner;
  const auto diagonalCold = total({.preconditioner = P::diagonal, .warmStart = false});
  const auto blockCold = total({.preconditioner = P::blockDiagonal, .warmStart = false});
  const auto blockWarm = total({.preconditioner = P::blockDiagonal});
  const auto gaussSeidelCold =
      total({.preconditioner = P::symmetricGaussSeidel, .warmStart = false});
  const auto gaussSeidelWarm = total({});  // the default
  EXPECT_LT(blockCold, diagonalCold);
  EXPECT_LT(blockWarm, blockCold);
  EXPECT_LT(gaussSeidelCold, blockCold * 3 / 4);
  EXPECT_LT(gaussSeidelWarm, gaussSeidelCold);
}

}  // namespace
}  // namespace phase
