// The coefficients of the built-in explicit Runge–Kutta methods (Hairer, Nørsett & Wanner,
// "Solving Ordinary Differential Equations I", section II.1, and Butcher's book).
#include <algorithm>
#include <cmath>

#include "embedded_tableaux.hpp"
#include "phase/ode/tableau.hpp"

namespace phase {
namespace {

ButcherTableau make(std::string name, int order, std::vector<double> c, std::vector<double> a,
                    std::vector<double> b) {
  ButcherTableau t;
  t.name = std::move(name);
  t.order = order;
  t.stages = static_cast<int>(b.size());
  t.a = std::move(a);
  t.b = std::move(b);
  t.c = std::move(c);
  return t;
}

std::vector<ButcherTableau> builtins() {
  std::vector<ButcherTableau> all;
  // Forward Euler: X1 = X0 + h f(X0).
  all.push_back(make("euler", 1, {0}, {0}, {1}));
  // The lecture's midpoint method: half an Euler step, then the full step with the midpoint
  // derivative taken from the original position.
  all.push_back(make("midpoint", 2, {0, 0.5},
                     {0, 0,  //
                      0.5, 0},
                     {0, 1}));
  // Explicit trapezoid (Heun's second-order method): average of f at X and at the Euler
  // prediction.
  all.push_back(make("trapezoid", 2, {0, 1},
                     {0, 0,  //
                      1, 0},
                     {0.5, 0.5}));
  // Ralston's second-order method: the weights that minimise the truncation error bound.
  all.push_back(make("ralston", 2, {0, 2.0 / 3.0},
                     {0, 0,  //
                      2.0 / 3.0, 0},
                     {0.25, 0.75}));
  // Heun's third-order method.
  all.push_back(make("heun3", 3, {0, 1.0 / 3.0, 2.0 / 3.0},
                     {0, 0, 0,          //
                      1.0 / 3.0, 0, 0,  //
                      0, 2.0 / 3.0, 0},
                     {0.25, 0, 0.75}));
  // The classic fourth-order Runge–Kutta method.
  all.push_back(make("rk4", 4, {0, 0.5, 0.5, 1},
                     {0, 0, 0, 0,    //
                      0.5, 0, 0, 0,  //
                      0, 0.5, 0, 0,  //
                      0, 0, 1, 0},
                     {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0}));
  // Kutta's 3/8 rule.
  all.push_back(make("rk38", 4, {0, 1.0 / 3.0, 2.0 / 3.0, 1},
                     {0, 0, 0, 0,           //
                      1.0 / 3.0, 0, 0, 0,   //
                      -1.0 / 3.0, 1, 0, 0,  //
                      1, -1, 1, 0},
                     {1.0 / 8.0, 3.0 / 8.0, 3.0 / 8.0, 1.0 / 8.0}));
  detail::appendEmbeddedTableaux(all);
  return all;
}

}  // namespace

const std::vector<ButcherTableau>& explicitTableaux() {
  static const std::vector<ButcherTableau> all = builtins();
  return all;
}

const ButcherTableau* findTableau(std::string_view name) {
  for (const auto& t : explicitTableaux()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

double consistencyDefect(const ButcherTableau& t) {
  double defect = 0;
  const auto weightDefect = [&defect](const std::vector<double>& w) {
    double sum = 0;
    for (double x : w)
      sum += x;
    defect = std::max(defect, std::abs(sum - 1));
  };
  for (int i = 0; i < t.stages; ++i) {
    double rowSum = 0;
    for (int j = 0; j < t.stages; ++j)
      rowSum += t.aAt(i, j);
    defect = std::max(defect, std::abs(rowSum - t.c[static_cast<std::size_t>(i)]));
  }
  weightDefect(t.b);
  if (!t.bEmbedded.empty()) weightDefect(t.bEmbedded);
  if (!t.bEmbedded2.empty()) weightDefect(t.bEmbedded2);
  // Dense-only stages: row sums against their nodes.
  const auto total = static_cast<std::size_t>(t.totalStages());
  for (std::size_t m = 0; m < static_cast<std::size_t>(t.extraStages); ++m) {
    double rowSum = 0;
    for (std::size_t j = 0; j < total; ++j)
      rowSum += t.aDense[m * total + j];
    defect = std::max(defect, std::abs(rowSum - t.cDense[m]));
  }
  // The continuous extension at theta = 1 is the step itself: sum_p dense[p][i] = b_i.
  if (!t.dense.empty()) {
    for (std::size_t i = 0; i < total; ++i) {
      double atOne = 0;
      for (const auto& row : t.dense)
        atOne += row[i];
      const double bi = i < t.b.size() ? t.b[i] : 0.0;
      defect = std::max(defect, std::abs(atOne - bi));
    }
  }
  return defect;
}

}  // namespace phase
