// The embedded pairs' coefficients against the Runge–Kutta order conditions (HNW I, section
// II.2): a mistyped digit breaks one of them far above rounding.
#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/tableau.hpp"

namespace phase {
namespace {

/// sum_i w_i c_i^(k-1) - 1/k: zero for k up to the order of the weights w.
double quadratureDefect(const ButcherTableau& t, const std::vector<double>& w, int k) {
  double sum = 0;
  for (int i = 0; i < t.stages; ++i)
    sum += w[static_cast<std::size_t>(i)] * std::pow(t.c[static_cast<std::size_t>(i)], k - 1);
  return sum - 1.0 / k;
}

/// sum_ij w_i a_ij c_j^(k-1) - 1/(k (k+1)): zero for k + 1 up to the order of w.
double stageDefect(const ButcherTableau& t, const std::vector<double>& w, int k) {
  double sum = 0;
  for (int i = 0; i < t.stages; ++i)
    for (int j = 0; j < i; ++j)
      sum += w[static_cast<std::size_t>(i)] * t.aAt(i, j) *
             std::pow(t.c[static_cast<std::size_t>(j)], k - 1);
  return sum - 1.0 / (k * (k + 1));
}

/// sum_ijl w_i a_ij a_jl c_l - 1/24: zero for order 4 and more.
double nestedDefect(const ButcherTableau& t, const std::vector<double>& w) {
  double sum = 0;
  for (int i = 0; i < t.stages; ++i)
    for (int j = 0; j < i; ++j)
      for (int l = 0; l < j; ++l)
        sum += w[static_cast<std::size_t>(i)] * t.aAt(i, j) * t.aAt(j, l) *
               t.c[static_cast<std::size_t>(l)];
  return sum - 1.0 / 24;
}

void expectOrderConditions(const ButcherTableau& t, const std::vector<double>& w, int order) {
  for (int k = 1; k <= order; ++k)
    EXPECT_NEAR(quadratureDefect(t, w, k), 0, 1e-13) << "quadrature k = " << k;
  for (int k = 1; k + 1 <= order; ++k)
    EXPECT_NEAR(stageDefect(t, w, k), 0, 1e-13) << "stage k = " << k;
  if (order >= 4) {
    EXPECT_NEAR(nestedDefect(t, w), 0, 1e-13);
  }
}

TEST(EmbeddedTableau, SolutionAndEmbeddedWeightsSatisfyTheirOrderConditions) {
  for (const char* name : {"bs3", "dopri5", "tsit5", "dop853", "vern7"}) {
    SCOPED_TRACE(name);
    const ButcherTableau* t = findTableau(name);
    ASSERT_NE(t, nullptr);
    ASSERT_FALSE(t->bEmbedded.empty());
    expectOrderConditions(*t, t->b, t->order);
    expectOrderConditions(*t, t->bEmbedded, t->embeddedOrder);
    if (!t->bEmbedded2.empty()) expectOrderConditions(*t, t->bEmbedded2, 3);
    // The embedded solution is of lower order: the order-(p) quadrature condition fails.
    EXPECT_GT(std::abs(quadratureDefect(*t, t->bEmbedded, t->order + 1)) +
                  std::abs(stageDefect(*t, t->bEmbedded, t->order)),
              1e-8);
    EXPECT_FALSE(t->dense.empty());
  }
}

TEST(EmbeddedTableau, FsalMethodsEndOnTheirWeights) {
  for (const char* name : {"bs3", "dopri5", "tsit5", "dop853"}) {
    SCOPED_TRACE(name);
    const ButcherTableau* t = findTableau(name);
    ASSERT_TRUE(t->fsal);
    const int s = t->stages;
    EXPECT_EQ(t->c[static_cast<std::size_t>(s - 1)], 1.0);
    EXPECT_EQ(t->b[static_cast<std::size_t>(s - 1)], 0.0);
    for (int j = 0; j < s; ++j)
      EXPECT_EQ(t->aAt(s - 1, j), t->b[static_cast<std::size_t>(j)]);
  }
  EXPECT_FALSE(findTableau("vern7")->fsal);
}

}  // namespace
}  // namespace phase
