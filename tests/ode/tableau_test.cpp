#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "phase/ode/tableau.hpp"

namespace phase {
namespace {

TEST(Tableau, EveryBuiltinTableauIsConsistent) {
  ASSERT_FALSE(explicitTableaux().empty());
  for (const auto& t : explicitTableaux()) {
    SCOPED_TRACE(t.name);
    EXPECT_EQ(t.a.size(), static_cast<std::size_t>(t.stages * t.stages));
    // Rounding scales with the largest coefficient (dop853's dense output has some near 500).
    double largest = 1;
    for (const auto* v : {&t.a, &t.b, &t.aDense})
      for (double x : *v)
        largest = std::max(largest, std::abs(x));
    for (const auto& row : t.dense)
      for (double x : row)
        largest = std::max(largest, std::abs(x));
    EXPECT_LT(consistencyDefect(t), 8 * std::numeric_limits<double>::epsilon() * largest);
  }
}

TEST(Tableau, FindsByName) {
  ASSERT_NE(findTableau("rk4"), nullptr);
  EXPECT_EQ(findTableau("rk4")->order, 4);
  EXPECT_EQ(findTableau("no-such-method"), nullptr);
}

}  // namespace
}  // namespace phase
