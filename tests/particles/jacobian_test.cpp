// Analytic force Jacobians against finite differences of f, through the solver side's
// JacobianEvaluator, and the Baraff-Witkin "definite" approximation's properties.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "phase/ode/integrate.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/systems/cloth.hpp"
#include "phase/particles/systems/pendulum.hpp"
#include "phase/particles/systems/string.hpp"

namespace phase {
namespace {

// Two free particles and one pinned, at a random, stretched and moving state.
ParticleSystem threeParticles(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  ParticleSystem system;
  for (int i = 0; i < 3; ++i) {
    Particle p;
    p.position = Vec3(u(rng), u(rng), u(rng)) * 2;
    p.velocity = Vec3(u(rng), u(rng), u(rng));
    p.mass = 0.5 + 0.25 * i;
    p.pinned = (i == 2);
    system.addParticle(p);
  }
  return system;
}

Eigen::MatrixXd jacobian(const ParticleSystem& system, JacobianSource source) {
  std::vector<double> X(system.dimension()), f(system.dimension());
  system.getState(X);
  system.evaluateDerivatives(X, 0.0, f);
  JacobianEvaluator evaluator(source);
  Eigen::MatrixXd J(evaluator.evaluate(system, X, 0.0, f));
  EXPECT_EQ(evaluator.source(), source);
  return J;
}

void expectAnalyticMatchesDifferences(const ParticleSystem& system, const char* what) {
  const Eigen::MatrixXd analytic = jacobian(system, JacobianSource::analytic);
  for (auto source : {JacobianSource::denseDifferences, JacobianSource::colouredDifferences}) {
    const Eigen::MatrixXd differences = jacobian(system, source);
    const double scale = std::max(1.0, analytic.cwiseAbs().maxCoeff());
    EXPECT_LT((analytic - differences).cwiseAbs().maxCoeff() / scale, 1e-6)
        << what << " (" << toString(source) << ")";
  }
  EXPECT_GT(analytic.cwiseAbs().maxCoeff(), 0.0) << what;
}

TEST(ForceJacobian, SpringsMatchFiniteDifferences) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 5; ++trial) {
    ParticleSystem system = threeParticles(rng);
    auto springs = std::make_unique<Springs>();
    springs->add({0, 1, 40.0, 0.7, 0.5});
    springs->add({1, 2, 25.0, 0.3, 3.0});  // compressed
    system.addForce(std::move(springs));
    expectAnalyticMatchesDifferences(system, "springs");
  }
}

TEST(ForceJacobian, AnchorSpringMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 5; ++trial) {
    ParticleSystem system = threeParticles(rng);
    system.addForce(std::make_unique<AnchorSpring>(1, Vec3(0.3, -0.2, 0.1), 30.0, 0.9, 0.4));
    expectAnalyticMatchesDifferences(system, "anchor spring");
  }
}

TEST(ForceJacobian, DragMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  ParticleSystem system = threeParticles(rng);
  system.addForce(std::make_unique<ViscousDrag>(0.8));
  expectAnalyticMatchesDifferences(system, "drag");
}

TEST(ForceJacobian, GravityHasTheKinematicPartOnly) {
  std::mt19937 rng(4);
  ParticleSystem system = threeParticles(rng);
  system.addForce(std::make_unique<Gravity>());
  expectAnalyticMatchesDifferences(system, "gravity");  // dx'/dv = I for the free particles
}

TEST(ForceJacobian, ColouringNeedsFewEvaluationsOnAChain) {
  auto string = makeString({.particles = 30});
  std::vector<double> X(string->dimension()), f(string->dimension());
  string->getState(X);
  string->evaluateDerivatives(X, 0.0, f);
  JacobianEvaluator evaluator(JacobianSource::colouredDifferences);
  evaluator.evaluate(*string, X, 0.0, f);
  // A chain couples each particle to two neighbours: 3 blocks of 6 columns, far below 180.
  EXPECT_LE(evaluator.colours(), 18u);
  EXPECT_EQ(evaluator.evaluations(), evaluator.colours());
}

// Every force with a Jacobian, on three particles (one pinned) at a random state.
ParticleSystem allForces(std::mt19937& rng) {
  ParticleSystem system = threeParticles(rng);
  auto springs = std::make_unique<Springs>();
  springs->add({0, 1, 40.0, 0.7, 0.5});
  springs->add({2, 1, 25.0, 0.3, 30.0});  // compressed, and i > j
  system.addForce(std::move(springs));
  system.addForce(std::make_unique<AnchorSpring>(0, Vec3(0.5, 1, 0), 12.0, 0.4, 0.3));
  system.addForce(std::make_unique<ViscousDrag>(0.8));
  system.addForce(std::make_unique<Gravity>(Vec3(0, -9.81, 0)));
  return system;
}

// A block matrix as a dense one (an upper matrix as the symmetric matrix it stands for).
Eigen::MatrixXd dense(const BlockSparseMatrix& m, const Eigen::SparseMatrix<double>& pattern) {
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(pattern.rows(), pattern.cols());
  const std::size_t blocks = m.blockRows();
  for (std::size_t i = 0; i < blocks; ++i) {
    for (std::size_t j = 0; j < blocks; ++j) {
      const std::size_t k = m.find(i, j);
      if (k == BlockSparseMatrix::npos) continue;
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> block(m.block(k));
      result.block<3, 3>(3 * static_cast<Eigen::Index>(i), 3 * static_cast<Eigen::Index>(j)) =
          block;
      if (m.storage() == BlockStorage::upper && i != j) {
        result.block<3, 3>(3 * static_cast<Eigen::Index>(j), 3 * static_cast<Eigen::Index>(i)) =
            block.transpose();
      }
    }
  }
  return result;
}

TEST(ForceJacobian, BlocksEqualTheCompressedMatrices) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    const ParticleSystem system = allForces(rng);
    ASSERT_TRUE(system.hasForceJacobianBlocks());
    std::vector<double> X(system.dimension());
    system.getState(X);
    const auto pattern = system.forceJacobianPattern();
    for (const auto mode : {ForceJacobianMode::exact, ForceJacobianMode::definite}) {
      auto dFdx = pattern, dFdv = pattern;
      system.forceJacobians(X, 0.0, dFdx, dFdv, mode);
      const Eigen::MatrixXd K(dFdx), D(dFdv);
      for (const auto storage : {BlockStorage::full, BlockStorage::upper}) {
        if (storage == BlockStorage::upper && mode == ForceJacobianMode::exact) continue;
        BlockSparseMatrix bx, bv;
        bx.build(pattern, 3, storage);
        bv.build(pattern, 3, storage);
        bx.values()[0] = 99;  // stale values are cleared
        system.forceJacobianBlocks(X, 0.0, bx, bv, mode);
        EXPECT_LT((dense(bx, pattern) - K).cwiseAbs().maxCoeff(), 1e-12 * K.cwiseAbs().maxCoeff());
        EXPECT_LT((dense(bv, pattern) - D).cwiseAbs().maxCoeff(), 1e-12 * D.cwiseAbs().maxCoeff());
      }
    }
  }
}

TEST(ForceJacobian, SymmetricBlockStorageNeedsTheDefiniteMode) {
  std::mt19937 rng(12);
  const ParticleSystem system = allForces(rng);
  std::vector<double> X(system.dimension());
  system.getState(X);
  BlockSparseMatrix bx, bv;
  bx.build(system.forceJacobianPattern(), 3, BlockStorage::upper);
  bv = bx;
  EXPECT_THROW(system.forceJacobianBlocks(X, 0.0, bx, bv, ForceJacobianMode::exact),
               std::logic_error);
}

TEST(ForceJacobian, AddingABlockOutsideTheStructureThrows) {
  BlockSparseMatrix bx, bv;
  Eigen::SparseMatrix<double> pattern(9, 9);  // three particles, diagonal blocks only
  std::vector<Eigen::Triplet<double>> diagonal;
  for (int d = 0; d < 9; ++d)
    diagonal.emplace_back(d, d, 0.0);
  pattern.setFromTriplets(diagonal.begin(), diagonal.end());
  pattern.makeCompressed();
  for (const auto storage : {BlockStorage::full, BlockStorage::upper}) {
    bx.build(pattern, 3, storage);
    bv.build(pattern, 3, storage);
    ForceJacobian jacobian(bx, bv, ForceJacobianMode::definite);
    EXPECT_NO_THROW(jacobian.addPosition(1, 1, Mat3::Identity()));
    EXPECT_THROW(jacobian.addPosition(0, 2, Mat3::Identity()), std::logic_error);
    EXPECT_THROW(jacobian.addPair(0, 2, Mat3::Identity(), Mat3::Zero()), std::logic_error);
    EXPECT_THROW(jacobian.addVelocity(5, 5, Mat3::Identity()), std::logic_error);
    EXPECT_EQ(bx.block(bx.diagonalBlock(1))[0], 1.0);
  }
}

TEST(ForceJacobian, DefiniteModeIsSymmetricNegativeSemidefinite) {
  std::mt19937 rng(5);
  ParticleSystem system = threeParticles(rng);
  auto springs = std::make_unique<Springs>();
  springs->add({0, 1, 40.0, 0.7, 0.5});
  springs->add({1, 2, 25.0, 0.3, 30.0});  // compressed: clamped
  system.addForce(std::move(springs));
  std::vector<double> X(system.dimension());
  system.getState(X);
  auto dFdx = system.forceJacobianPattern();
  auto dFdv = dFdx;
  system.forceJacobians(X, 0.0, dFdx, dFdv, ForceJacobianMode::definite);
  const Eigen::MatrixXd K(dFdx), D(dFdv);
  EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(K);
  EXPECT_LT(eigen.eigenvalues().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace phase
