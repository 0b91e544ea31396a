// The Baraff–Witkin step on a split system (SplitMechanicalSystem), in one process: the linear
// chain of tests/support/linear_chain.hpp with the links across a cut taken out of its own
// pattern and offered as the coupling to a halo instead, the halo being the chain's own blocks
// (exchangeHalo copies them). The step must be the chain's own: a split only moves where the
// coupling's products are added, and, with Gauss–Seidel, keeps the sweeps from crossing the cut.
// The halo numbers its blocks backwards (halo block h is own block B - 1 - h), so that an own
// index used for a halo one, or the reverse, shows.
// A block constraint on the body at the cut makes the coupling's filter (S_b C S_h) matter.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/block_sparse_matrix.hpp"
#include "phase/ode/split_system.hpp"
#include "support/linear_chain.hpp"

namespace phase {
namespace {

using test::backwardEuler;
using test::LinearChain;

class CutChain final : public OdeSystem, public MechanicalSystem, public SplitMechanicalSystem {
 public:
  CutChain(LinearChain& chain, std::size_t cut) : chain_(chain), cut_(cut) {
    Eigen::SparseMatrix<double> pattern = chain.forceJacobianPattern();
    pattern.makeCompressed();
    fullDFdq_.build(pattern, chain.blockWidth());
    fullDFdv_ = fullDFdq_;
  }

  // OdeSystem and MechanicalSystem: the chain's, but for the links across the cut.
  std::size_t dimension() const override { return chain_.dimension(); }
  void getState(std::span<double> X) const override { chain_.getState(X); }
  void setState(std::span<const double> X) override { chain_.setState(X); }
  void evaluateDerivatives(std::span<const double> X, double t,
                           std::span<double> dXdt) const override {
    chain_.evaluateDerivatives(X, t, dXdt);
  }
  std::size_t blockWidth() const override { return chain_.blockWidth(); }
  void massDiagonal(std::span<double> m) const override { chain_.massDiagonal(m); }
  void constraintFilter(std::span<double> s) const override { chain_.constraintFilter(s); }
  bool hasForceJacobians() const override { return true; }
  Eigen::SparseMatrix<double> forceJacobianPattern() const override {
    Eigen::SparseMatrix<double> pattern = chain_.forceJacobianPattern();
    const std::size_t w = blockWidth();
    pattern.prune([&](Eigen::Index r, Eigen::Index c, double) {
      return !crosses(static_cast<std::size_t>(r) / w, static_cast<std::size_t>(c) / w);
    });
    pattern.makeCompressed();
    return pattern;
  }
  // The chain writes K and C at the entries it is given: those of the pruned pattern here.
  void forceJacobians(std::span<const double> X, double t, Eigen::SparseMatrix<double>& dFdq,
                      Eigen::SparseMatrix<double>& dFdv, ForceJacobianMode mode) const override {
    chain_.forceJacobians(X, t, dFdq, dFdv, mode);
  }
  bool hasForceJacobianBlocks() const override { return true; }
  void forceJacobianBlocks(std::span<const double> X, double t, BlockSparseMatrix& dFdq,
                           BlockSparseMatrix& dFdv, ForceJacobianMode mode) const override {
    chain_.forceJacobianBlocks(X, t, fullDFdq_, fullDFdv_, mode);
    const auto columns = dFdq.blockColumns();
    for (std::size_t b = 0; b < dFdq.blockRows(); ++b) {
      for (std::size_t k = dFdq.rowBegin(b); k < dFdq.rowEnd(b); ++k) {
        const std::size_t from = fullDFdq_.find(b, columns[k]);
        const std::size_t n = blockWidth() * blockWidth();
        std::copy_n(fullDFdq_.block(from), n, dFdq.block(k));
        std::copy_n(fullDFdv_.block(from), n, dFdv.block(k));
      }
    }
  }
  bool hasBlockConstraints() const override { return chain_.hasBlockConstraints(); }
  void blockConstraints(std::span<const double> X, std::span<const double> dXdt, double t, double h,
                        const BlockConstraints& out) const override {
    chain_.blockConstraints(X, dXdt, t, h, out);
  }
  void constraintImpulses(std::span<const double> X, std::span<const double> impulse) override {
    chain_.constraintImpulses(X, impulse);
  }

  // SplitMechanicalSystem: the halo is a copy of the own blocks, numbered backwards; the
  // coupling, the two blocks of the link across the cut.
  std::size_t haloBlockCount() const override { return chain_.dofs() / blockWidth(); }
  std::uint32_t haloOf(std::size_t own) const {
    return static_cast<std::uint32_t>(haloBlockCount() - 1 - own);
  }
  std::vector<std::array<std::uint32_t, 2>> haloCouplings() const override {
    const auto a = static_cast<std::uint32_t>(cut_ - 1), b = static_cast<std::uint32_t>(cut_);
    return {{a, haloOf(b)}, {b, haloOf(a)}};
  }
  void haloJacobianBlocks(std::span<const double>, double, std::span<double> dFdq,
                          std::span<double> dFdv, ForceJacobianMode) const override {
    const std::size_t n = blockWidth() * blockWidth();
    std::size_t k = 0;
    for (const auto& [own, far] : haloCouplings()) {
      const std::size_t from = fullDFdq_.find(own, haloOf(far));  // haloOf is its own inverse
      std::copy_n(fullDFdq_.block(from), n, dFdq.begin() + static_cast<std::ptrdiff_t>(k * n));
      std::copy_n(fullDFdv_.block(from), n, dFdv.begin() + static_cast<std::ptrdiff_t>(k * n));
      ++k;
    }
  }
  void exchangeHalo(std::span<const double> own, std::span<double> halo,
                    std::size_t perBlock) const override {
    EXPECT_EQ(own.size(), halo.size());
    EXPECT_EQ(halo.size(), perBlock * haloBlockCount());
    for (std::size_t h = 0; h < haloBlockCount(); ++h)
      std::copy_n(own.begin() + static_cast<std::ptrdiff_t>(haloOf(h) * perBlock), perBlock,
                  halo.begin() + static_cast<std::ptrdiff_t>(h * perBlock));
    ++exchanges;
  }

  mutable int exchanges = 0;

 private:
  bool crosses(std::size_t i, std::size_t j) const { return (i < cut_) != (j < cut_); }

  LinearChain& chain_;
  std::size_t cut_;
  mutable BlockSparseMatrix fullDFdq_, fullDFdv_;
};

void constrainBodyAtTheCut(LinearChain& chain, std::size_t body) {
  LinearChain::Constraint c;
  c.body = body;
  const auto W = static_cast<Eigen::Index>(chain.blockWidth());
  c.normal = Eigen::VectorXd::LinSpaced(W, 1.0, 2.0).normalized();
  c.extraForce = Eigen::VectorXd::Constant(W, 0.2);
  c.normalChange = -0.04;
  c.shift = 1e-3;
  chain.constraint = c;
}

double largestDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

TEST(BaraffWitkinSplit, TakesTheStepOfTheWholeSystem) {
  // Solved to 1e-13, every preconditioner: the split chain's steps are the dense backward
  // Euler steps, with and without the constraint at the cut.
  const double h = 1.0 / 60;
  const std::size_t cut = 6;
  for (const std::size_t w : {2u, 3u}) {
    for (const bool constrained : {false, true}) {
      for (const auto preconditioner :
           {BaraffWitkinPreconditioner::diagonal, BaraffWitkinPreconditioner::blockDiagonal,
            BaraffWitkinPreconditioner::symmetricGaussSeidel}) {
        LinearChain chain(12, w, true);
        if (constrained) constrainBodyAtTheCut(chain, cut);
        CutChain split(chain, cut);
        BaraffWitkin stepper({.cgTolerance = 1e-13, .preconditioner = preconditioner});
        for (int k = 0; k < 4; ++k) {
          const std::vector<double> expected = backwardEuler(chain, h);
          stepper.step(split, k * h, h);
          std::vector<double> X(chain.dimension());
          split.getState(X);
          double scale = 0;
          for (double x : expected)
            scale = std::max(scale, std::abs(x));
          EXPECT_LT(largestDifference(X, expected), 1e-10 * scale)
              << "w " << w << " constrained " << constrained << " preconditioner "
              << static_cast<int>(preconditioner) << " step " << k;
        }
        // At least one exchange per CG iteration (its product), and some for the set-up.
        EXPECT_GT(split.exchanges, stepper.lastIterations());
        EXPECT_EQ(stepper.cgLimitHits(), 0u);
      }
    }
  }
}

TEST(BaraffWitkinSplit, BlockJacobiIteratesAsOnTheWholeSystem) {
  // The block-diagonal preconditioner does not see the cut, so at the default tolerance the
  // split chain takes as many CG iterations as the whole one and ends where it does, up to the
  // order of the sums in the products.
  const double h = 1.0 / 60;
  for (const bool constrained : {false, true}) {
    LinearChain whole(40, 3, true), parted(40, 3, true);
    if (constrained) {
      constrainBodyAtTheCut(whole, 20);
      constrainBodyAtTheCut(parted, 20);
    }
    CutChain split(parted, 20);
    const BaraffWitkinOptions options{.preconditioner = BaraffWitkinPreconditioner::blockDiagonal};
    BaraffWitkin alone(options), together(options);
    for (int k = 0; k < 5; ++k) {
      alone.step(whole, k * h, h);
      together.step(split, k * h, h);
      EXPECT_EQ(together.lastIterations(), alone.lastIterations()) << "step " << k;
      std::vector<double> a(whole.dimension()), b(whole.dimension());
      whole.getState(a);
      split.getState(b);
      EXPECT_LT(largestDifference(a, b), 1e-14) << "constrained " << constrained << " step " << k;
      // The constraints' impulse, A dv - b, with the coupling's part (N s).
      EXPECT_EQ(whole.lastImpulse.size(), parted.lastImpulse.size());
      if (constrained) {
        EXPECT_LT(largestDifference(whole.lastImpulse, parted.lastImpulse), 1e-14);
      }
    }
    EXPECT_GT(alone.lastIterations(), 1);
  }
}

}  // namespace
}  // namespace phase
