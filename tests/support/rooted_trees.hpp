#pragma once
// The Runge–Kutta order conditions of a tableau, one per rooted tree (HNW I, section II.2),
// for the tests that check a method's declared orders against its coefficients.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "phase/ode/tableau.hpp"

namespace phase::test {

/// The stage matrix over all stages, the dense-only ones included (totalStages() square).
inline std::vector<double> fullMatrix(const ButcherTableau& t) {
  const auto s = static_cast<std::size_t>(t.stages);
  const auto n = static_cast<std::size_t>(t.totalStages());
  std::vector<double> A(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      A[i * n + j] = i < s ? (j < s ? t.a[i * s + j] : 0.0) : t.aDense[(i - s) * n + j];
  return A;
}

/// A rooted tree with its elementary weights per stage, Phi_i, and its density gamma (HNW I,
/// section II.2): the order conditions of a weight vector w are sum_i w_i Phi_i = 1 / gamma
/// for every tree up to the order. `bound` is Phi computed with |a_ij|, to size the rounding.
struct Tree {
  int order;
  double gamma;
  std::vector<double> phi, bound;
};

/// Every rooted tree up to `maxOrder` (1, 1, 2, 4, 9, 20, 48, 115, 286 of orders 1 ... 9),
/// built as a root whose children are earlier trees, in non-decreasing index order so that
/// each tree comes once.
inline std::vector<Tree> rootedTrees(const std::vector<double>& A, std::size_t n, int maxOrder) {
  std::vector<Tree> trees = {{1, 1.0, std::vector<double>(n, 1.0), std::vector<double>(n, 1.0)}};
  // A Phi_child and |A| bound_child, cached per tree.
  std::vector<std::vector<double>> aphi, abound;
  const auto multiply = [&](const std::vector<double>& v, bool absolute) {
    std::vector<double> r(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < i; ++j)
        r[i] += (absolute ? std::abs(A[i * n + j]) : A[i * n + j]) * v[j];
    return r;
  };
  for (int order = 2; order <= maxOrder; ++order) {
    const std::size_t known = trees.size();
    for (std::size_t k = aphi.size(); k < known; ++k) {
      aphi.push_back(multiply(trees[k].phi, false));
      abound.push_back(multiply(trees[k].bound, true));
    }
    std::vector<std::size_t> children;
    // Children with orders summing to order - 1, indices non-decreasing.
    const std::function<void(std::size_t, int)> extend = [&](std::size_t from, int left) {
      if (left == 0) {
        Tree t{order, static_cast<double>(order), std::vector<double>(n, 1.0),
               std::vector<double>(n, 1.0)};
        for (std::size_t c : children) {
          t.gamma *= trees[c].gamma;
          for (std::size_t i = 0; i < n; ++i) {
            t.phi[i] *= aphi[c][i];
            t.bound[i] *= abound[c][i];
          }
        }
        trees.push_back(std::move(t));
        return;
      }
      for (std::size_t c = from; c < known; ++c) {
        if (trees[c].order > left) continue;
        children.push_back(c);
        extend(c, left - trees[c].order);
        children.pop_back();
      }
    };
    extend(0, order - 1);
  }
  return trees;
}

/// The largest defect |sum_i w_i Phi_i - theta^order / gamma| over the trees of exactly
/// `order`, each relative to its rounding scale sum_i |w_i| bound_i (so 1 means "one ulp of the
/// terms"; `wScale` replaces |w_i| where w_i itself is a rounded sum); w over the stages it
/// has, zero beyond.
inline double treeDefect(const std::vector<Tree>& trees, const std::vector<double>& w, int order,
                         double theta = 1.0, const std::vector<double>* wScale = nullptr) {
  double worst = 0;
  for (const Tree& t : trees) {
    if (t.order != order) continue;
    double sum = 0, scale = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      sum += w[i] * t.phi[i];
      scale += (wScale ? (*wScale)[i] : std::abs(w[i])) * t.bound[i];
    }
    const double exact = std::pow(theta, order) / t.gamma;
    worst = std::max(
        worst, std::abs(sum - exact) / (std::numeric_limits<double>::epsilon() * (scale + exact)));
  }
  return worst;
}

/// The largest |sum_i w_i Phi_i - theta^order / gamma| over the trees of exactly `order`.
inline double absoluteDefect(const std::vector<Tree>& trees, const std::vector<double>& w,
                             int order, double theta) {
  double worst = 0;
  for (const Tree& t : trees) {
    if (t.order != order) continue;
    double sum = 0;
    for (std::size_t i = 0; i < w.size(); ++i)
      sum += w[i] * t.phi[i];
    worst = std::max(worst, std::abs(sum - std::pow(theta, order) / t.gamma));
  }
  return worst;
}

/// Every order condition of w up to `order` holds to rounding (a few hundred ulps of the
/// terms, for decimal coefficients given to 16-40 digits); w's expansion breaks at order + 1.
/// `trees` must go up to order + 1.
inline void expectOrder(const std::vector<Tree>& trees, const std::vector<double>& w, int order) {
  for (int k = 1; k <= order; ++k)
    EXPECT_LT(treeDefect(trees, w, k), 1000) << "order " << k;
  EXPECT_GT(treeDefect(trees, w, order + 1), 1e6) << "order " << order + 1 << " should fail";
}

/// The weights b_i(theta) of t's continuous extension over all stages, and beside them
/// sum_p |dense[p][i]| theta^(p+1), the scale of their rounding.
struct DenseWeights {
  std::vector<double> w, scale;
};

inline DenseWeights denseWeights(const ButcherTableau& t, double theta) {
  const auto n = static_cast<std::size_t>(t.totalStages());
  DenseWeights d{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  for (std::size_t i = 0; i < n; ++i) {
    for (auto p = t.dense.size(); p-- > 0;) {
      d.w[i] = (d.w[i] + t.dense[p][i]) * theta;
      d.scale[i] = (d.scale[i] + std::abs(t.dense[p][i])) * theta;
    }
  }
  return d;
}

}  // namespace phase::test
