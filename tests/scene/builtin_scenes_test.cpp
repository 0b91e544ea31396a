#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "phase/ode/integrate.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/systems/pendulum.hpp"
#include "phase/scene/builtin_scenes.hpp"

namespace phase {
namespace {

TEST(Systems, BuiltinNamesAndParameters) {
  std::vector<std::string> names;
  for (const auto& s : builtinSystems())
    names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"circle", "pendulum", "string"}));
  auto string = makeBuiltinSystem("string", {{"particles", 20}, {"stiffness", 500}});
  EXPECT_EQ(string->dimension(), 120u);
  EXPECT_EQ(makeBuiltinSystem("circle")->dimension(), 3u);
  EXPECT_EQ(makeBuiltinSystem("pendulum")->dimension(), 6u);
}

TEST(Systems, BadNamesAndValuesThrowWithAMessage) {
  auto message = [](auto&& build) {
    try {
      build();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([] { makeBuiltinSystem("rope"); }).find("valid systems: circle"),
            std::string::npos);
  EXPECT_NE(message([] {
              makeBuiltinSystem("string", {{"stifness", 1}});
            }).find("stiffness"),
            std::string::npos);
  EXPECT_NE(message([] {
              makeBuiltinSystem("string", {{"mass", -1}});
            }).find("mass"),
            std::string::npos);
  EXPECT_NE(message([] {
              makeBuiltinSystem("string", {{"particles", 2.5}});
            }).find("particles"),
            std::string::npos);
  EXPECT_NE(message([] {
              makeBuiltinSystem("pendulum", {{"length", 0}});
            }).find("length"),
            std::string::npos);
}

TEST(Systems, SmallAnglePendulumPeriodWithRk4) {
  const PendulumOptions o;  // 1 m, 10 degrees, stiff spring
  auto system = makePendulum(o);
  // The period from the upward zero crossings of x, interpolated linearly between frames.
  std::vector<double> crossings;
  double previousT = 0, previousX = 0;
  IntegrateOptions options;
  options.method = "rk4";
  options.dt = 1e-3;
  options.observer = [&](double t, std::span<const double> X) {
    if (t > 0 && previousX < 0 && X[0] >= 0) {
      crossings.push_back(previousT + (t - previousT) * (-previousX) / (X[0] - previousX));
    }
    previousT = t;
    previousX = X[0];
  };
  ASSERT_TRUE(integrate(*system, 0.0, 10.0, options).ok());
  ASSERT_GE(crossings.size(), 3u);
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double expected = 2 * std::numbers::pi * std::sqrt(o.length / 9.81);
  EXPECT_NEAR(period, expected, 0.01 * expected);
}

}  // namespace
}  // namespace phase
