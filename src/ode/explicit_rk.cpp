#include "phase/ode/explicit_rk.hpp"

#include <algorithm>
#include <stdexcept>

#include "phase/ode/reduction.hpp"
#include "phase/ode/state_view.hpp"

namespace phase {

ExplicitRungeKutta::ExplicitRungeKutta(const ButcherTableau& tableau) : tableau_(tableau) {
  const int s = tableau.stages;
  const int total = tableau.totalStages();
  const auto us = static_cast<std::size_t>(s), ut = static_cast<std::size_t>(total);
  const auto extra = static_cast<std::size_t>(tableau.extraStages);
  if (s <= 0 || tableau.a.size() != us * us || tableau.b.size() != us || tableau.c.size() != us ||
      (!tableau.bEmbedded.empty() && tableau.bEmbedded.size() != us) ||
      (!tableau.bEmbedded2.empty() && tableau.bEmbedded2.size() != us) ||
      tableau.aDense.size() != extra * ut || tableau.cDense.size() != extra) {
    throw std::invalid_argument("tableau '" + tableau.name + "' has inconsistent sizes");
  }
  for (const auto& row : tableau.dense) {
    if (row.size() != ut) {
      throw std::invalid_argument("tableau '" + tableau.name + "' has inconsistent sizes");
    }
  }
  // Zero coefficients are skipped once here, so a stage reads only the vectors it needs
  // (rk4's stages each read one previous derivative, not all of them).
  stageCoefficients_.resize(ut);
  for (int i = 0; i < total; ++i) {
    for (int j = 0; j < total; ++j) {
      const double a = i < s ? (j < s ? tableau.aAt(i, j) : 0.0)
                             : tableau.aDense[static_cast<std::size_t>((i - s) * total + j)];
      if (a == 0.0) continue;
      if (j >= i) {
        throw std::invalid_argument("tableau '" + tableau.name + "' is not explicit");
      }
      stageCoefficients_[static_cast<std::size_t>(i)].push_back({j, a});
    }
  }
  for (int i = 0; i < s; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double b = tableau.b[ui];
    if (b != 0.0) weights_.push_back({i, b});
    if (!tableau.bEmbedded.empty() && b != tableau.bEmbedded[ui]) {
      errorWeights_.push_back({i, b - tableau.bEmbedded[ui]});
    }
    if (!tableau.bEmbedded2.empty() && b != tableau.bEmbedded2[ui]) {
      errorWeights2_.push_back({i, b - tableau.bEmbedded2[ui]});
    }
  }
  terms_.reserve(ut);
  denseCoefficients_.reserve(ut);
  denseTerms_.reserve(ut);
}

void ExplicitRungeKutta::resize(std::size_t n) {
  if (n == n_) return;
  n_ = n;
  // resize, not assign: a smoke plume changes the dimension at every step, and zeroing every
  // work vector each time was a serial pass over the state. The vectors are scratch, written
  // before they are read (the flags below say so), except zero_, whose new entries are zero.
  for (auto* v : {&x_, &y_, &zero_, &x0_, &fsal_, &xEnd_})
    v->resize(n);
  if (!tableau_.bEmbedded2.empty()) error2_.resize(n);
  k_.resize(n * static_cast<std::size_t>(tableau_.totalStages()));
  reset();
}

void ExplicitRungeKutta::reset() {
  fsalValid_ = false;
  k0Valid_ = false;
  denseReady_ = false;
}

std::span<double> ExplicitRungeKutta::stageBuffer(int i) {
  return {k_.data() + static_cast<std::size_t>(i) * n_, n_};
}

std::span<const double> ExplicitRungeKutta::stage(int i) const {
  if (i < 0 || i >= tableau_.totalStages()) throw std::out_of_range("stage index out of range");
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

void ExplicitRungeKutta::evaluateStages(const OdeSystem& system, std::span<const double> x,
                                        double t, double h, int first, int last) {
  for (int i = first; i < last; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const auto& row = stageCoefficients_[ui];
    std::span<const double> argument = x;
    if (!row.empty()) {
      linearCombination(y_.data(), x.data(), scaledTerms(row, h), n_);
      argument = y_;
    }
    const double c = i < tableau_.stages ? tableau_.c[ui] : tableau_.cDense[ui - tableau_.c.size()];
    system.evaluateDerivatives(argument, t + c * h, stageBuffer(i));
  }
  evaluations_ += static_cast<std::uint64_t>(last - first);
}

void ExplicitRungeKutta::step(OdeSystem& system, double t, double h) {
  requireStepSize(h);
  resize(system.dimension());
  // A system that offers its state in place (StateView) is advanced there: no copy out and
  // back. Stages read it as any X (f never changes the system), and only the last pass writes.
  auto* view = dynamic_cast<StateView*>(&system);
  std::span<double> x = x_;
  if (view) {
    x = view->stateData();
    requireSize(x.size(), n_, "ExplicitRungeKutta::step (StateView::stateData)");
  } else {
    system.getState(x_);
  }
  // FSAL: f at the end of the previous step is this step's first stage, provided the step
  // starts where that one ended and nobody changed the state in between.
  const bool reuse =
      tableau_.fsal && fsalValid_ && t == fsalT_ && std::equal(x.begin(), x.end(), xEnd_.begin());
  if (reuse) std::copy(fsal_.begin(), fsal_.end(), k_.begin());
  evaluateStages(system, x, t, h, reuse ? 1 : 0, tableau_.stages);
  linearCombination(x.data(), x.data(), scaledTerms(weights_, h), n_);
  if (view) {
    view->stateChanged();
  } else {
    system.setState(x_);
  }
  if (tableau_.fsal) {
    const auto last = stage(tableau_.stages - 1);
    copyVector(last, fsal_);
    copyVector(x, xEnd_);
    fsalValid_ = true;
    fsalT_ = t + h;
  }
  k0Valid_ = false;
  denseReady_ = false;
}

int ExplicitRungeKutta::errorOrder() const {
  if (tableau_.bEmbedded.empty()) {
    throw std::logic_error("method '" + tableau_.name + "' has no embedded error estimate");
  }
  // dop853's combined estimate behaves like h^8 (Hairer's DOP853 uses the exponent 1/8).
  if (!tableau_.bEmbedded2.empty()) return tableau_.order - 1;
  return std::min(tableau_.order, tableau_.embeddedOrder);
}

void ExplicitRungeKutta::attempt(const OdeSystem& system, double t, std::span<const double> x,
                                 double h, std::span<double> xNew, std::span<double> error) {
  if (tableau_.bEmbedded.empty()) (void)errorOrder();  // throws
  requireStepSize(h);
  resize(x.size());
  requireSize(xNew.size(), n_, "ExplicitRungeKutta::attempt (xNew)");
  requireSize(error.size(), n_, "ExplicitRungeKutta::attempt (error)");
  int first = 0;
  if (k0Valid_ && t == k0T_) {
    first = 1;  // a retry from the same state: f(x, t) is still in stage 0
  } else if (tableau_.fsal && fsalValid_ && t == fsalT_) {
    std::copy(fsal_.begin(), fsal_.end(), k_.begin());
    first = 1;
  }
  std::copy(x.begin(), x.end(), x0_.begin());
  evaluateStages(system, x, t, h, first, tableau_.stages);
  linearCombination(xNew.data(), x.data(), scaledTerms(weights_, h), n_);
  linearCombination(error.data(), zero_.data(), scaledTerms(errorWeights_, h), n_);
  if (!errorWeights2_.empty()) {
    linearCombination(error2_.data(), zero_.data(), scaledTerms(errorWeights2_, h), n_);
  }
  lastT_ = t;
  lastH_ = h;
  k0Valid_ = true;
  k0T_ = t;
  denseReady_ = false;
}

double ExplicitRungeKutta::errorNorm(std::span<const double> error,
                                     std::span<const double> scale) const {
  if (errorWeights2_.empty()) return ErrorControlledStepper::errorNorm(error, scale);
  // Hairer's DOP853: err = err5^2 / sqrt(n (err5^2 + 0.01 err3^2)) in sums of squares; the
  // third-order estimate guards the fifth-order one against being accidentally small.
  double sum5 = 0, sum3 = 0;
  for (std::size_t i = 0; i < error.size(); ++i) {
    const double r5 = error[i] / scale[i], r3 = error2_[i] / scale[i];
    sum5 += r5 * r5;
    sum3 += r3 * r3;
  }
  // Over all processes when the state is split (reduction.hpp): one message for all three.
  double sums[3] = {sum5, sum3, static_cast<double>(error.size())};
  globalSums(sums);
  sum5 = sums[0];
  sum3 = sums[1];
  const double denominator = sum5 + 0.01 * sum3;
  if (denominator <= 0) return 0.0;
  return sum5 / std::sqrt(sums[2] * denominator);
}

void ExplicitRungeKutta::accept(const OdeSystem& system) {
  (void)system;
  acceptedT_ = lastT_;
  acceptedH_ = lastH_;
  if (tableau_.fsal) {
    const auto last = stage(tableau_.stages - 1);
    std::copy(last.begin(), last.end(), fsal_.begin());
    fsalValid_ = true;
    fsalT_ = lastT_ + lastH_;
  }
  k0Valid_ = false;
  denseReady_ = tableau_.extraStages == 0;
}

void ExplicitRungeKutta::prepareInterpolation(const OdeSystem& system) {
  if (denseReady_) return;
  evaluateStages(system, x0_, acceptedT_, acceptedH_, tableau_.stages, tableau_.totalStages());
  denseReady_ = true;
}

void ExplicitRungeKutta::interpolate(double tau, std::span<double> out) const {
  if (tableau_.dense.empty()) {
    throw std::logic_error("method '" + tableau_.name + "' has no dense output");
  }
  if (!denseReady_) {
    throw std::logic_error("interpolate: call accept() and prepareInterpolation() first");
  }
  requireSize(out.size(), n_, "ExplicitRungeKutta::interpolate (out)");
  const double h = acceptedH_;
  const double theta = (tau - acceptedT_) / h;
  denseCoefficients_.clear();
  for (int i = 0; i < tableau_.totalStages(); ++i) {
    // b_i(theta) = sum_p dense[p][i] theta^(p+1), by Horner's rule.
    double w = 0;
    for (auto p = tableau_.dense.size(); p-- > 0;)
      w = (w + tableau_.dense[p][static_cast<std::size_t>(i)]) * theta;
    if (w != 0.0) denseCoefficients_.push_back({i, w});
  }
  denseTerms_.clear();
  for (const auto& c : denseCoefficients_) {
    denseTerms_.push_back({h * c.value, k_.data() + static_cast<std::size_t>(c.stage) * n_});
  }
  linearCombination(out.data(), x0_.data(), denseTerms_, n_);
}

}  // namespace phase
