// The Baraff–Witkin step on a mechanical system that is not a particle system, the linear chain
// of tests/support/linear_chain.hpp. Its forces are linear, so the linearised step is backward
// Euler itself:
//   (M - h dF/dv - h^2 dF/dq) dv = h (F0 + h dF/dq v0)
// solved densely as the reference (backwardEuler). Covered: widths 1, 2 and 3 (the general and the
// specialised kernels), every preconditioner, and both ways the Jacobians arrive (blocks
// written by the system, or compressed matrices copied into blocks).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <optional>
#include <stdexcept>
#include <string>

#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/second_order_system.hpp"
#include "support/linear_chain.hpp"

namespace phase {
namespace {

using test::backwardEuler;
using test::LinearChain;

TEST(BaraffWitkin, IsBackwardEulerOnALinearChain) {
  const double h = 1.0 / 60;
  for (const std::size_t w : {1u, 2u, 3u}) {
    for (const bool offersBlocks : {true, false}) {
      for (const auto preconditioner :
           {BaraffWitkinPreconditioner::diagonal, BaraffWitkinPreconditioner::blockDiagonal,
            BaraffWitkinPreconditioner::symmetricGaussSeidel}) {
        LinearChain chain(12, w, offersBlocks);
        BaraffWitkin stepper({.cgTolerance = 1e-13, .preconditioner = preconditioner});
        for (int k = 0; k < 5; ++k) {
          const std::vector<double> expected = backwardEuler(chain, h);
          stepper.step(chain, k * h, h);
          std::vector<double> X(chain.dimension());
          chain.getState(X);
          double error = 0, scale = 0;
          for (std::size_t i = 0; i < X.size(); ++i) {
            error = std::max(error, std::abs(X[i] - expected[i]));
            scale = std::max(scale, std::abs(expected[i]));
          }
          EXPECT_LT(error, 1e-10 * scale)
              << "w " << w << " blocks " << offersBlocks << " preconditioner "
              << static_cast<int>(preconditioner) << " step " << k;
          for (std::size_t c = 0; c < 2 * w; ++c)
            EXPECT_EQ(X[c], 0.0);  // the fixed body stays exactly put
        }
        EXPECT_EQ(chain.blockCalls > 0, offersBlocks);
        EXPECT_EQ(stepper.cgLimitHits(), 0u);
      }
    }
  }
}

TEST(BaraffWitkin, BlockConstraintsAreSolvedInTheFilteredPCG) {
  // A block constraint (a contact: filter I - n n^T, velocity change z along n, position
  // alteration y, an extra force) on body 3 of the chain: the step matches the dense solve of
  // the same constrained system, for every width and preconditioner, and the constrained
  // direction gets exactly its prescribed velocity change. With a trial tolerance (the
  // default, 1e-2, looser than this cgTolerance) and without one (0).
  const double h = 1.0 / 60;
  for (const std::size_t w : {2u, 3u, 4u}) {
    for (const auto preconditioner :
         {BaraffWitkinPreconditioner::diagonal, BaraffWitkinPreconditioner::blockDiagonal,
          BaraffWitkinPreconditioner::symmetricGaussSeidel}) {
      for (const double trialTolerance : {BaraffWitkinOptions{}.cgTrialTolerance, 0.0}) {
        LinearChain chain(12, w, true);
        LinearChain::Constraint c;
        c.body = 3;
        const auto W = static_cast<Eigen::Index>(w);
        c.normal = Eigen::VectorXd::LinSpaced(W, 1.0, 2.0).normalized();
        c.extraForce = Eigen::VectorXd::Constant(W, 0.2);
        c.normalChange = -0.04;
        c.shift = 1e-3;
        chain.constraint = c;
        BaraffWitkin stepper({.cgTolerance = 1e-13,
                              .cgTrialTolerance = trialTolerance,
                              .preconditioner = preconditioner});
        for (int k = 0; k < 4; ++k) {
          const std::vector<double> expected = backwardEuler(chain, h);
          std::vector<double> X0(chain.dimension()), X(chain.dimension());
          chain.getState(X0);
          stepper.step(chain, k * h, h);
          chain.getState(X);
          double error = 0, scale = 0;
          for (std::size_t i = 0; i < X.size(); ++i) {
            error = std::max(error, std::abs(X[i] - expected[i]));
            scale = std::max(scale, std::abs(expected[i]));
          }
          EXPECT_LT(error, 1e-10 * scale) << "w " << w << " preconditioner "
                                          << static_cast<int>(preconditioner) << " step " << k;
          double normalChange = 0;
          for (std::size_t r = 0; r < w; ++r) {
            const std::size_t slot = chain.slot(c.body * w + r) + w;
            normalChange += c.normal[static_cast<Eigen::Index>(r)] * (X[slot] - X0[slot]);
          }
          EXPECT_NEAR(normalChange, c.normalChange, 1e-15);
          for (std::size_t i = 0; i < 2 * w; ++i)
            EXPECT_EQ(X[i], 0.0);  // the fixed body stays exactly put
        }
        // Per step a first call and one with the trial end state, which adds nothing: one pass.
        // With the trial tolerance that pass stopped at 1e-2, so the step is solved on to
        // cgTolerance and its end state tried once more: a third call.
        const bool refined = trialTolerance > 0;
        EXPECT_EQ(chain.constraintCalls, refined ? 12 : 8);
        EXPECT_EQ(stepper.lastConstraintPasses(), 1);
        EXPECT_EQ(stepper.lastRefinements(), refined ? 1 : 0);
        EXPECT_EQ(stepper.lastConstrainedBlocks(), 1u);
        EXPECT_EQ(stepper.cgLimitHits(), 0u);
      }
    }
  }
}

TEST(BaraffWitkin, GaussSeidelNeedsFewerIterationsThanBlockJacobi) {
  // A long chain is ill-conditioned for CG; the symmetric Gauss-Seidel preconditioner should
  // need clearly fewer iterations to the same tolerance (in its own norm).
  auto iterations = [](BaraffWitkinPreconditioner preconditioner) {
    LinearChain chain(200, 3, true);
    BaraffWitkin stepper(
        {.cgTolerance = 1e-6, .preconditioner = preconditioner, .warmStart = false});
    stepper.step(chain, 0.0, 1.0 / 60);
    return stepper.lastIterations();
  };
  const int jacobi = iterations(BaraffWitkinPreconditioner::blockDiagonal);
  const int gaussSeidel = iterations(BaraffWitkinPreconditioner::symmetricGaussSeidel);
  EXPECT_LT(gaussSeidel, 0.75 * jacobi) << gaussSeidel << " vs " << jacobi;
}

TEST(BaraffWitkin, RefusesBlocksWiderThanSixteen) {
  LinearChain chain(3, 17, true);
  BaraffWitkin stepper;
  try {
    stepper.step(chain, 0.0, 1.0 / 60);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("block width 17"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace phase
