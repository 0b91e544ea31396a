#include <gtest/gtest.h>

#include "phase/ode/tableau.hpp"

namespace phase {
namespace {

TEST(Tableau, EveryBuiltinTableauIsConsistent) {
  ASSERT_FALSE(explicitTableaux().empty());
  for (const auto& t : explicitTableaux()) {
    SCOPED_TRACE(t.name);
    EXPECT_EQ(t.a.size(), static_cast<std::size_t>(t.stages * t.stages));
    EXPECT_LT(consistencyDefect(t), 1e-15);
  }
}

TEST(Tableau, FindsByName) {
  ASSERT_NE(findTableau("rk4"), nullptr);
  EXPECT_EQ(findTableau("rk4")->order, 4);
  EXPECT_EQ(findTableau("no-such-method"), nullptr);
}

}  // namespace
}  // namespace phase
