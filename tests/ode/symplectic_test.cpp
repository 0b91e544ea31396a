// Symplectic splittings on the Kepler problem (DETEST D, e = 0.5): orders against the closed
// form values of problems.json (each splitting of symplecticMethods() as its own test), bounded
// energy error over a million Verlet steps where rk4 drifts, and the registry entries that make
// first-order systems refused with the reason (stepper_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "phase/ode/integrate.hpp"
#include "phase/ode/second_order_system.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/symplectic.hpp"
#include "support/methods.hpp"
#include "support/reference.hpp"

namespace phase {
namespace {

/// q'' = -q / |q|^3 in the plane; state [q1, q2, v1, v2]: one block of width 2.
class Kepler final : public OdeSystem, public SecondOrderSystem {
 public:
  explicit Kepler(double e) : x_{1 - e, 0, 0, std::sqrt((1 + e) / (1 - e))} {}
  std::size_t dimension() const override { return 4; }
  std::size_t blockWidth() const override { return 2; }
  void getState(std::span<double> X) const override { std::copy(x_, x_ + 4, X.begin()); }
  void setState(std::span<const double> X) override { std::copy(X.begin(), X.end(), x_); }
  void evaluateDerivatives(std::span<const double> X, double, std::span<double> f) const override {
    const double r2 = X[0] * X[0] + X[1] * X[1];
    const double inv = 1 / (r2 * std::sqrt(r2));
    f[0] = X[2];
    f[1] = X[3];
    f[2] = -X[0] * inv;
    f[3] = -X[1] * inv;
  }
  double energy() const {
    return 0.5 * (x_[2] * x_[2] + x_[3] * x_[3]) - 1 / std::hypot(x_[0], x_[1]);
  }
  const double* state() const { return x_; }

 private:
  double x_[4];
};

double keplerError(const std::string& method, double h) {
  static const std::vector<double> reference =
      test::referenceArray({"kepler_t20", "values", "0.5"});
  Kepler system(0.5);
  IntegrateOptions options;
  options.method = method;
  options.dt = h;
  EXPECT_TRUE(integrate(system, 0.0, 20.0, options).ok());
  double error = 0;
  for (int i = 0; i < 4; ++i)
    error = std::max(error, std::abs(system.state()[i] - reference[static_cast<std::size_t>(i)]));
  return error;
}

/// Each splitting method of the registry (symplecticMethods()).
std::vector<std::string> splittingNames() {
  std::vector<std::string> names;
  for (const auto& m : symplecticMethods())
    names.push_back(m.name);
  return names;
}

class SymplecticMethod : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Registry, SymplecticMethod, testing::ValuesIn(splittingNames()),
                         test::MethodName());

TEST_P(SymplecticMethod, MeasuredOrderOnKepler) {
  // The global error at t = 20 against the closed form, at h and h/2, with h by the method's
  // declared order: large enough for the error to stay far above rounding, small enough for
  // the asymptotic range (chosen for symplectic_euler, verlet and forest_ruth: 0.0005, 0.005,
  // 0.01; an order 3 or above 4 takes forest_ruth's).
  const std::string& name = GetParam();
  const auto& methods = symplecticMethods();
  const auto method = std::find_if(methods.begin(), methods.end(),
                                   [&name](const SplittingMethod& m) { return m.name == name; });
  ASSERT_NE(method, methods.end());
  const int order = method->order;
  const double h = order <= 1 ? 0.0005 : order <= 2 ? 0.005 : 0.01;
  const double p = std::log2(keplerError(name, h) / keplerError(name, h / 2));
  EXPECT_NEAR(p, order, 0.2) << name;
}

/// Largest |E - E0| over the first and over the last tenth of `steps` steps of size h.
std::pair<double, double> energyErrors(const std::string& method, long steps, double h) {
  Kepler system(0.5);
  auto stepper = makeStepper(method);
  const double e0 = system.energy();
  double early = 0, late = 0;
  for (long k = 0; k < steps; ++k) {
    stepper->step(system, static_cast<double>(k) * h, h);
    const double error = std::abs(system.energy() - e0);
    if (k < steps / 10) early = std::max(early, error);
    if (k >= steps - steps / 10) late = std::max(late, error);
  }
  return {early, late};
}

bool underSanitizer() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#else
  return false;
#endif
}

void expectVerletBoundedWhereRk4Drifts(long steps) {
  const double h = 0.05;  // about 126 steps per orbit
  const auto [verletEarly, verletLate] = energyErrors("verlet", steps, h);
  const auto [rk4Early, rk4Late] = energyErrors("rk4", steps, h);
  // Verlet: the energy error oscillates with the orbit but does not grow.
  EXPECT_LT(verletLate, 1.2 * verletEarly);
  EXPECT_LT(verletLate, 0.01);  // |E0| = 0.5
  // rk4: its energy error grows linearly, so the last tenth is far worse than the first.
  EXPECT_GT(rk4Late, 5 * rk4Early);
  std::printf(
      "%ld steps of h = %.2f: verlet |dE| %.3g (first tenth) %.3g (last tenth); rk4 %.3g "
      "then %.3g\n",
      steps, h, verletEarly, verletLate, rk4Early, rk4Late);
}

TEST(Symplectic, VerletEnergyBoundedOverAMillionStepsWhileRk4Drifts) {
  if (underSanitizer())
    GTEST_SKIP() << "10^6 steps of two methods take too long under ASan; the 10^5 variant runs";
  expectVerletBoundedWhereRk4Drifts(1'000'000);
}

TEST(Symplectic, VerletEnergyBoundedOverAHundredThousandSteps) {
  expectVerletBoundedWhereRk4Drifts(100'000);
}

TEST(Symplectic, SplittingsAreTheMethodsThatNeedASecondOrderSystem) {
  // Every splitting is registered as needing a second-order system, with its order, so
  // MethodWithNeeds.FirstOrderSystemsAreRefusedWithTheReason (stepper_test.cpp) covers it.
  for (const auto& m : symplecticMethods()) {
    const auto& infos = stepperInfos();
    const auto info = std::find_if(infos.begin(), infos.end(),
                                   [&m](const StepperInfo& i) { return i.name == m.name; });
    ASSERT_NE(info, infos.end()) << m.name;
    EXPECT_EQ(info->needs, "second-order system") << m.name;
    EXPECT_EQ(info->order, m.order) << m.name;
  }
}

}  // namespace
}  // namespace phase
