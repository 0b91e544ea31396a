#include "phase/ode/explicit_rk.hpp"

#include <stdexcept>

namespace phase {

ExplicitRungeKutta::ExplicitRungeKutta(const ButcherTableau& tableau) : tableau_(tableau) {
  const int s = tableau.stages;
  if (s <= 0 || tableau.a.size() != static_cast<std::size_t>(s * s) ||
      tableau.b.size() != static_cast<std::size_t>(s) ||
      tableau.c.size() != static_cast<std::size_t>(s)) {
    throw std::invalid_argument("tableau '" + tableau.name + "' has inconsistent sizes");
  }
  // Zero coefficients are skipped once here, so a stage reads only the vectors it needs
  // (rk4's stages each read one previous derivative, not all of them).
  stageCoefficients_.resize(static_cast<std::size_t>(s));
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) {
      const double a = tableau.aAt(i, j);
      if (a == 0.0) continue;
      if (j >= i) {
        throw std::invalid_argument("tableau '" + tableau.name + "' is not explicit");
      }
      stageCoefficients_[static_cast<std::size_t>(i)].push_back({j, a});
    }
    const double b = tableau.b[static_cast<std::size_t>(i)];
    if (b != 0.0) weights_.push_back({i, b});
  }
  terms_.reserve(static_cast<std::size_t>(s));
}

void ExplicitRungeKutta::resize(std::size_t n) {
  if (n == n_) return;
  n_ = n;
  x_.resize(n);
  y_.resize(n);
  k_.resize(n * static_cast<std::size_t>(tableau_.stages));
}

std::span<double> ExplicitRungeKutta::stageBuffer(int i) {
  return {k_.data() + static_cast<std::size_t>(i) * n_, n_};
}

std::span<const double> ExplicitRungeKutta::stage(int i) const {
  if (i < 0 || i >= tableau_.stages) throw std::out_of_range("stage index out of range");
  return {k_.data() + static_cast<std::size_t>(i) * n_, n_};
}

std::span<const Term> ExplicitRungeKutta::scaledTerms(const std::vector<Coefficient>& coefficients,
                                                      double h) {
  terms_.clear();
  for (const auto& c : coefficients) {
    terms_.push_back({h * c.value, k_.data() + static_cast<std::size_t>(c.stage) * n_});
  }
  return terms_;
}

void ExplicitRungeKutta::advance(const OdeSystem& system, std::span<const double> x, double t,
                                 double h, std::span<double> xOut) {
  requireStepSize(h);
  resize(x.size());
  requireSize(xOut.size(), n_, "ExplicitRungeKutta::advance (xOut)");
  for (int i = 0; i < tableau_.stages; ++i) {
    const auto& row = stageCoefficients_[static_cast<std::size_t>(i)];
    std::span<const double> argument = x;
    if (!row.empty()) {
      linearCombination(y_.data(), x.data(), scaledTerms(row, h), n_);
      argument = y_;
    }
    system.evaluateDerivatives(argument, t + tableau_.c[static_cast<std::size_t>(i)] * h,
                               stageBuffer(i));
  }
  evaluations_ += static_cast<std::uint64_t>(tableau_.stages);
  linearCombination(xOut.data(), x.data(), scaledTerms(weights_, h), n_);
}

void ExplicitRungeKutta::step(OdeSystem& system, double t, double h) {
  resize(system.dimension());
  system.getState(x_);
  advance(system, x_, t, h, x_);
  system.setState(x_);
}

}  // namespace phase
