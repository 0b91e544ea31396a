// Every built-in explicit tableau, from the tableau registry (explicitTableaux()): consistent,
// of the order it declares, FSAL exactly when it is built so, and registered as a stepper of
// that order. Each tableau shows as its own test, Registry/BuiltinTableau.*/name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "phase/ode/stepper.hpp"
#include "phase/ode/tableau.hpp"
#include "support/methods.hpp"
#include "support/rooted_trees.hpp"

namespace phase {
namespace {

class BuiltinTableau : public testing::TestWithParam<std::string> {
 protected:
  const ButcherTableau& tableau() const {
    const ButcherTableau* t = findTableau(GetParam());
    EXPECT_NE(t, nullptr) << GetParam();
    return *t;
  }
};

INSTANTIATE_TEST_SUITE_P(Registry, BuiltinTableau, testing::ValuesIn(test::tableauNames()),
                         test::MethodName());

TEST_P(BuiltinTableau, IsConsistent) {
  const ButcherTableau& t = tableau();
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

TEST_P(BuiltinTableau, WeightsSatisfyTheOrderConditionsOfTheirOrder) {
  // Every condition up to the declared order holds to rounding, and one of the next order
  // fails (embedded_tableau_test.cpp checks the embedded weights and the dense output too).
  const ButcherTableau& t = tableau();
  ASSERT_GT(t.order, 0);
  const auto n = static_cast<std::size_t>(t.totalStages());
  const auto trees = test::rootedTrees(test::fullMatrix(t), n, t.order + 1);
  test::expectOrder(trees, t.b, t.order);
}

TEST_P(BuiltinTableau, FsalExactlyWhenTheLastStageIsTheSolution) {
  // First Same As Last: the last stage is f at the new state, so c_s = 1, its row of A is b,
  // and b_s = 0. A tableau built so must say so (or it wastes an evaluation per step), and one
  // that says so must be built so (or its next step starts from a wrong stage).
  const ButcherTableau& t = tableau();
  const int s = t.stages;
  const auto last = static_cast<std::size_t>(s - 1);
  bool endsOnWeights = t.c[last] == 1.0 && t.b[last] == 0.0;
  for (int j = 0; j < s; ++j)
    endsOnWeights = endsOnWeights && t.aAt(s - 1, j) == t.b[static_cast<std::size_t>(j)];
  EXPECT_EQ(t.fsal, endsOnWeights);
  if (t.fsal) {
    EXPECT_EQ(t.c[last], 1.0);
    EXPECT_EQ(t.b[last], 0.0);
    for (int j = 0; j < s; ++j)
      EXPECT_EQ(t.aAt(s - 1, j), t.b[static_cast<std::size_t>(j)]) << "a_sj, j = " << j;
  }
}

TEST_P(BuiltinTableau, IsRegisteredAsAStepperOfItsOrder) {
  const ButcherTableau& t = tableau();
  const auto& infos = stepperInfos();
  const auto info = std::find_if(infos.begin(), infos.end(),
                                 [&t](const StepperInfo& i) { return i.name == t.name; });
  ASSERT_NE(info, infos.end());
  EXPECT_EQ(info->order, t.order);
  EXPECT_EQ(info->adaptive, !t.bEmbedded.empty());
  EXPECT_EQ(info->needs, "");
  EXPECT_EQ(makeStepper(t.name)->order(), t.order);
}

TEST(Tableau, FindsByName) {
  ASSERT_FALSE(explicitTableaux().empty());
  ASSERT_NE(findTableau("rk4"), nullptr);
  EXPECT_EQ(findTableau("rk4")->order, 4);
  EXPECT_EQ(findTableau("no-such-method"), nullptr);
}

}  // namespace
}  // namespace phase
