// Events on the dense output: the bouncing oscillator of Commons Math's TestProblem4 (impact
// times from tests/data), directions, terminal events, output around an event.
#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/tableau.hpp"
#include "support/methods.hpp"
#include "support/reference.hpp"

namespace phase {
namespace {

auto bouncing() {  // x'' = -x; x = |sin(t + 1.2)| with the bounce
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) {
        dy[0] = y[1];
        dy[1] = -y[0];
      },
      reference::numbers({"bouncing", "x0"}));
}

Event bounce() {
  Event e;
  e.g = [](double, std::span<const double> X) { return X[0]; };
  e.direction = EventDirection::falling;
  e.action = [](double, std::span<double> X) { X[1] = -X[1]; };
  return e;
}

/// Each embedded pair of the tableau registry (test::embeddedPairNames()).
class EventsPerPair : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Registry, EventsPerPair, testing::ValuesIn(test::embeddedPairNames()),
                         test::MethodName());

TEST_P(EventsPerPair, BouncingBallImpactTimesMatchTheClosedForm) {
  const auto impacts = reference::numbers({"bouncing", "impacts"});
  ASSERT_EQ(impacts.size(), 4u);
  // Methods whose continuous extension is of order 4 or more locate each impact to 1e-9; one
  // of order 3 (bs3's cubic Hermite) to what a third-order interpolant allows.
  const std::string& method = GetParam();
  const bool thirdOrder = findTableau(method)->denseOrder <= 3;
  auto system = bouncing();
  IntegrateOptions o;
  o.method = method;
  o.rtol = o.atol = 1e-12;
  o.events = {bounce()};
  // Output before and after each impact follows |sin(t + 1.2)|.
  for (int k = 0; k <= 120; ++k)
    o.outputTimes.push_back(k * 0.1);
  double worst = 0;
  o.observer = [&](double t, std::span<const double> X) {
    worst = std::max(worst, std::abs(X[0] - std::abs(std::sin(t + 1.2))));
  };
  const auto r = integrate(system, 0.0, 12.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), impacts.size());
  for (std::size_t k = 0; k < impacts.size(); ++k)
    EXPECT_NEAR(r.events[k].t, impacts[k], thirdOrder ? 1e-7 : 1e-9) << "impact " << k;
  EXPECT_LT(worst, thirdOrder ? 1e-6 : 1e-9);
  EXPECT_NEAR(system.state()[0], std::abs(std::sin(12.0 + 1.2)), thirdOrder ? 1e-6 : 1e-8);
}

auto sine() {  // x = sin t, v = cos t
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) {
        dy[0] = y[1];
        dy[1] = -y[0];
      },
      {0.0, 1.0});
}

std::vector<EventHit> crossings(EventDirection direction, bool terminal, IntegrateResult* out) {
  auto system = sine();
  IntegrateOptions o;
  o.rtol = o.atol = 1e-10;
  Event e;
  e.g = [](double, std::span<const double> X) { return X[0] - 0.5; };
  e.direction = direction;
  e.terminal = terminal;
  o.events = {e};
  const auto r = integrate(system, 0.0, 10.0, o);
  if (out) *out = r;
  return r.events;
}

TEST(Events, DirectionsSelectTheCrossings) {
  // sin t = 0.5 rising at pi/6 + 2 pi k, falling at 5 pi/6 + 2 pi k.
  const double pi = std::acos(-1.0);
  const auto rising = crossings(EventDirection::rising, false, nullptr);
  ASSERT_EQ(rising.size(), 2u);
  EXPECT_NEAR(rising[0].t, pi / 6, 1e-9);
  EXPECT_NEAR(rising[1].t, pi / 6 + 2 * pi, 1e-9);
  const auto falling = crossings(EventDirection::falling, false, nullptr);
  ASSERT_EQ(falling.size(), 2u);
  EXPECT_NEAR(falling[0].t, 5 * pi / 6, 1e-9);
  EXPECT_NEAR(falling[1].t, 5 * pi / 6 + 2 * pi, 1e-9);
  EXPECT_EQ(crossings(EventDirection::both, false, nullptr).size(), 4u);
}

TEST(Events, TerminalEventStopsThere) {
  IntegrateResult r;
  const auto hits = crossings(EventDirection::falling, true, &r);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(r.status, IntegrateStatus::event);
  const double pi = std::acos(-1.0);
  EXPECT_NEAR(r.t, 5 * pi / 6, 1e-9);
  EXPECT_EQ(r.t, hits[0].t);
}

TEST(Events, FixedStepMethodsRejectEvents) {
  auto system = sine();
  IntegrateOptions o;
  o.method = "rk4";
  o.dt = 0.1;
  o.events = {bounce()};
  EXPECT_THROW(integrate(system, 0.0, 1.0, o), std::invalid_argument);
}

}  // namespace
}  // namespace phase
