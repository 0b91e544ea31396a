#include "phase/ode/jacobian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "phase/ode/second_order_system.hpp"
#include "sparse_util.hpp"

namespace phase {

std::string_view toString(JacobianSource source) {
  switch (source) {
    case JacobianSource::automatic:
      return "automatic";
    case JacobianSource::analytic:
      return "analytic";
    case JacobianSource::colouredDifferences:
      return "coloured differences";
    case JacobianSource::denseDifferences:
      return "dense differences";
    case JacobianSource::definite:
      return "definite";
  }
  return "?";
}

std::string_view toString(DifferenceScheme scheme) {
  switch (scheme) {
    case DifferenceScheme::automatic:
      return "automatic";
    case DifferenceScheme::forward:
      return "forward";
    case DifferenceScheme::central:
      return "central";
  }
  return "?";
}

using Sparse = Eigen::SparseMatrix<double>;
using detail::entryIndex;

struct JacobianEvaluator::Impl {
  JacobianSource requested;
  JacobianSource used = JacobianSource::automatic;
  const OdeSystem* system = nullptr;
  std::size_t n = std::numeric_limits<std::size_t>::max();
  Sparse J;  // the result: the source's structure plus the diagonal
  std::uint64_t evaluations = 0;

  // Analytic, from a JacobianProvider: its own matrix and where each entry goes in J.
  const JacobianProvider* provider = nullptr;
  bool fromProvider = false;  // analytic values come from provider->jacobian
  Sparse Jsystem;
  std::vector<Eigen::Index> systemToJ;

  // Analytic, from a MechanicalSystem: J = [[0, S], [S M^-1 dF/dq, S M^-1 dF/dv]] by blocks.
  const MechanicalSystem* mechanical = nullptr;
  Sparse dFdq, dFdv;
  std::vector<Eigen::Index> kRow, toQ, toV, identity;
  std::vector<double> mass, filter;

  // Finite differences: columns grouped by colour.
  std::vector<std::size_t> groupStart, groupColumns;
  std::vector<double> xp, fp, fm, delta;
  DifferenceScheme scheme = DifferenceScheme::forward;
  std::vector<double> weights;  // setScale's; empty: unscaled increments
  double h = 0;
  double rtol = 0;  // setScale's; 0: no typical-size floor

  void setUp(const OdeSystem& sys);
  void setUpMechanical();
  void setUpColouring();
  void evaluateDifferences(const OdeSystem& sys, std::span<const double> X, double t,
                           std::span<const double> f0);
  double increment(double x, double w, double minInc, bool scaled, double root) const;
  bool central() const {
    return scheme == DifferenceScheme::central ||
           (scheme == DifferenceScheme::automatic && rtol > 0 && rtol <= kCentralDifferencesRtol);
  }
};

namespace {

Sparse withDiagonal(const Sparse& pattern) {
  Sparse identity(pattern.rows(), pattern.cols());
  identity.setIdentity();
  Sparse sum = pattern.cwiseAbs() + identity;  // structure of both (values irrelevant)
  sum.makeCompressed();
  return sum;
}

}  // namespace

void JacobianEvaluator::Impl::setUp(const OdeSystem& sys) {
  system = &sys;
  n = sys.dimension();
  // setScale's copy must not allocate on a later step (the first Jacobian may be unweighted).
  weights.reserve(n);
  provider = dynamic_cast<const JacobianProvider*>(&sys);
  mechanical = dynamic_cast<const MechanicalSystem*>(&sys);
  fromProvider = false;
  const bool providerAnalytic = provider != nullptr && provider->hasJacobian();
  const bool mechanicalAnalytic = mechanical != nullptr && mechanical->hasForceJacobians();
  used = requested;
  if (requested == JacobianSource::automatic) {
    used = (providerAnalytic || mechanicalAnalytic) ? JacobianSource::analytic
           : provider != nullptr                    ? JacobianSource::colouredDifferences
                                                    : JacobianSource::denseDifferences;
  }
  if (used == JacobianSource::analytic && !providerAnalytic && !mechanicalAnalytic) {
    throw std::invalid_argument(
        "analytic Jacobian requested, but the system offers none (implement JacobianProvider "
        "or MechanicalSystem force Jacobians, or use finite differences)");
  }
  if (used == JacobianSource::definite && !mechanicalAnalytic) {
    throw std::invalid_argument(
        "definite Jacobian requested, but the system is not a mechanical system with force "
        "Jacobians (MechanicalSystem)");
  }
  if (used == JacobianSource::colouredDifferences && provider == nullptr && !mechanicalAnalytic) {
    throw std::invalid_argument(
        "coloured finite-difference Jacobian requested, but the system offers no sparsity "
        "pattern (implement JacobianProvider::jacobianPattern, or use dense differences)");
  }
  groupStart.clear();
  groupColumns.clear();
  const auto N = static_cast<Eigen::Index>(n);
  if (used == JacobianSource::analytic && providerAnalytic) {
    mechanical = nullptr;
    Jsystem = provider->jacobianPattern();
    if (Jsystem.rows() != N || Jsystem.cols() != N) {
      throw std::invalid_argument("jacobianPattern() must be dimension() x dimension()");
    }
    Jsystem.makeCompressed();
    J = withDiagonal(Jsystem);
    systemToJ.resize(static_cast<std::size_t>(Jsystem.nonZeros()));
    std::size_t k = 0;
    for (Eigen::Index c = 0; c < N; ++c) {
      for (Sparse::InnerIterator it(Jsystem, c); it; ++it)
        systemToJ[k++] = entryIndex(J, it.row(), c);
    }
    fromProvider = true;
    return;
  }
  if (mechanicalAnalytic && used != JacobianSource::denseDifferences &&
      (used == JacobianSource::analytic || used == JacobianSource::definite ||
       provider == nullptr)) {
    setUpMechanical();  // the structure of J (and, for differences, the pattern to colour)
    if (used == JacobianSource::colouredDifferences) {
      mechanical = nullptr;
      setUpColouring();
    }
    return;
  }
  mechanical = nullptr;
  if (used == JacobianSource::colouredDifferences) {
    Sparse pattern = provider->jacobianPattern();
    if (pattern.rows() != N || pattern.cols() != N) {
      throw std::invalid_argument("jacobianPattern() must be dimension() x dimension()");
    }
    J = withDiagonal(pattern);
  } else {
    Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(N, N);
    J = ones.sparseView();
    J.makeCompressed();
  }
  setUpColouring();
}

void JacobianEvaluator::Impl::setUpMechanical() {
  const std::size_t w = mechanical->blockWidth();
  if (w == 0 || n % (2 * w) != 0) {
    throw std::invalid_argument("mechanical system: dimension is not a multiple of 2 w");
  }
  const std::size_t dofs = n / 2;
  auto q = [w](Eigen::Index d) {
    return (d / static_cast<Eigen::Index>(w)) * 2 * static_cast<Eigen::Index>(w) +
           d % static_cast<Eigen::Index>(w);
  };
  auto v = [w, q](Eigen::Index d) { return q(d) + static_cast<Eigen::Index>(w); };
  dFdq = mechanical->forceJacobianPattern();
  dFdq.makeCompressed();
  if (dFdq.rows() != static_cast<Eigen::Index>(dofs) || dFdq.cols() != dFdq.rows()) {
    throw std::invalid_argument("forceJacobianPattern() must be (dimension()/2) squared");
  }
  dFdv = dFdq;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(2 * static_cast<std::size_t>(dFdq.nonZeros()) + 2 * dofs + n);
  for (Eigen::Index d = 0; d < static_cast<Eigen::Index>(dofs); ++d)
    triplets.emplace_back(q(d), v(d), 1.0);
  for (Eigen::Index c = 0; c < dFdq.cols(); ++c) {
    for (Sparse::InnerIterator it(dFdq, c); it; ++it) {
      triplets.emplace_back(v(it.row()), q(c), 1.0);
      triplets.emplace_back(v(it.row()), v(c), 1.0);
    }
  }
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(n); ++i)
    triplets.emplace_back(i, i, 1.0);
  J.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  J.setFromTriplets(triplets.begin(), triplets.end());
  J.makeCompressed();
  const auto nnz = static_cast<std::size_t>(dFdq.nonZeros());
  kRow.resize(nnz);
  toQ.resize(nnz);
  toV.resize(nnz);
  std::size_t k = 0;
  for (Eigen::Index c = 0; c < dFdq.cols(); ++c) {
    for (Sparse::InnerIterator it(dFdq, c); it; ++it, ++k) {
      kRow[k] = it.row();
      toQ[k] = entryIndex(J, v(it.row()), q(c));
      toV[k] = entryIndex(J, v(it.row()), v(c));
    }
  }
  identity.resize(dofs);
  for (Eigen::Index d = 0; d < static_cast<Eigen::Index>(dofs); ++d)
    identity[static_cast<std::size_t>(d)] = entryIndex(J, q(d), v(d));
  mass.resize(dofs);
  filter.resize(dofs);
}

void JacobianEvaluator::Impl::setUpColouring() {
  // Curtis, Powell & Reid (1974): columns that share no row can be perturbed together. Greedy
  // colouring in column order, using the row structure to find each column's neighbours.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = J;
  std::vector<int> colour(n, -1);
  std::vector<std::size_t> stamp;
  int colours = 0;
  for (Eigen::Index c = 0; c < static_cast<Eigen::Index>(n); ++c) {
    stamp.assign(static_cast<std::size_t>(colours) + 1, 0);
    for (Sparse::InnerIterator it(J, c); it; ++it) {
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator r(rows, it.row()); r; ++r) {
        const int g = colour[static_cast<std::size_t>(r.col())];
        if (g >= 0) stamp[static_cast<std::size_t>(g)] = 1;
      }
    }
    int g = 0;
    while (stamp[static_cast<std::size_t>(g)] != 0)
      ++g;
    colour[static_cast<std::size_t>(c)] = g;
    colours = std::max(colours, g + 1);
  }
  groupStart.assign(static_cast<std::size_t>(colours) + 1, 0);
  for (int g : colour)
    ++groupStart[static_cast<std::size_t>(g) + 1];
  for (std::size_t g = 0; g < static_cast<std::size_t>(colours); ++g)
    groupStart[g + 1] += groupStart[g];
  groupColumns.resize(n);
  std::vector<std::size_t> fill(groupStart.begin(), groupStart.end() - 1);
  for (std::size_t c = 0; c < n; ++c)
    groupColumns[fill[static_cast<std::size_t>(colour[c])]++] = c;
  xp.resize(n);
  fp.resize(n);
  fm.resize(n);
  delta.resize(n);
}

namespace {
constexpr double kRoundoff = std::numeric_limits<double>::epsilon();
// The relative increment: u^(1/2) for forward differences (truncation sigma |f''| / 2 against
// rounding u |f| / sigma), u^(1/3) for central ones (truncation sigma^2 |f^(3)| / 6).
const double kForwardRoot = std::sqrt(kRoundoff);
const double kCentralRoot = std::cbrt(kRoundoff);
// Without error weights: root max(|x|, 1), right for components of order 1 and above (a
// smaller floor, as Hairer's sqrt(u max(1e-5, |x|)), loses digits to rounding in f there).
double unscaledIncrement(double x, double root) {
  return root * std::max(std::abs(x), 1.0);
}
}  // namespace

double JacobianEvaluator::Impl::increment(double x, double w, double minInc, bool scaled,
                                          double root) const {
  if (!scaled) return unscaledIncrement(x, root);
  // CVODE's sigma_j = max(sqrt(u) |x_j|, minInc w_j): relative to x_j when it is well above
  // its weight, else a fraction of the weight, the size of what the error control resolves
  // (root = u^(1/3) for central differences).
  double sigma = std::max(root * std::abs(x), minInc * w);
  // The typical-size floor (see setScale): w / rtol = |x| + atol / rtol.
  if (rtol > 0) sigma = std::max(sigma, root * w / rtol);
  // A huge minInc (a step far beyond what f0 allows) must not push x_j out of its range: at
  // most 1 % of x_j's size (its typical size when rtol is known).
  const double size = rtol > 0 ? std::max(w / rtol, w) : std::max(std::abs(x), w);
  sigma = std::min(sigma, 0.01 * size);
  if (!(sigma > 0) || !std::isfinite(sigma)) sigma = unscaledIncrement(x, root);  // w_j = 0, NaN
  return sigma;
}

void JacobianEvaluator::Impl::evaluateDifferences(const OdeSystem& sys, std::span<const double> X,
                                                  double t, std::span<const double> f0) {
  // Forward (or central) differences with increments sigma_j (see setScale), rounded so that
  // X_j + delta_j is exact. The truncation error is sigma_j |d2f/dX_j^2| / 2 (central:
  // sigma_j^2 |d3f/dX_j^3| / 6) and the rounding error u |f| / sigma_j: the increment must
  // follow the scale of X_j, not 1.
  const bool scaled = weights.size() == n;
  double minInc = 1;
  if (scaled) {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = f0[i] / weights[i];
      sum += r * r;
    }
    const double fnorm = n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
    const double m = 1000 * std::abs(h) * kRoundoff * static_cast<double>(n) * fnorm;
    if (m > 0 && std::isfinite(m)) minInc = m;
  }
  const bool centred = central();
  const double root = centred ? kCentralRoot : kForwardRoot;
  std::copy(X.begin(), X.end(), xp.begin());
  double* values = J.valuePtr();
  const auto* outer = J.outerIndexPtr();
  const auto* inner = J.innerIndexPtr();
  const double* base = centred ? fm.data() : f0.data();
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g + 1 < groupStart.size(); ++g) {
    // Each column of a group keeps its own increment: the group shares only the evaluation.
    for (std::size_t k = groupStart[g]; k < groupStart[g + 1]; ++k) {
      const std::size_t c = groupColumns[k];
      const double step = increment(X[c], scaled ? weights[c] : 0.0, minInc, scaled, root);
      xp[c] = X[c] + step;
      if (xp[c] == X[c]) xp[c] = std::nextafter(X[c], kInfinity);
      delta[c] = xp[c] - X[c];
    }
    sys.evaluateDerivatives(xp, t, fp);
    ++evaluations;
    if (centred) {
      // The same increment the other way; delta becomes the whole (exact) span X+ - X-.
      for (std::size_t k = groupStart[g]; k < groupStart[g + 1]; ++k) {
        const std::size_t c = groupColumns[k];
        const double plus = xp[c];
        xp[c] = X[c] - delta[c];
        if (xp[c] == X[c]) xp[c] = std::nextafter(X[c], -kInfinity);
        delta[c] = plus - xp[c];
      }
      sys.evaluateDerivatives(xp, t, fm);
      ++evaluations;
    }
    for (std::size_t k = groupStart[g]; k < groupStart[g + 1]; ++k) {
      const std::size_t c = groupColumns[k];
      for (auto e = outer[c]; e < outer[c + 1]; ++e) {
        const auto r = static_cast<std::size_t>(inner[e]);
        values[e] = (fp[r] - base[r]) / delta[c];
      }
      xp[c] = X[c];
    }
  }
}

JacobianEvaluator::JacobianEvaluator(JacobianSource requested) : impl_(std::make_unique<Impl>()) {
  impl_->requested = requested;
}
JacobianEvaluator::~JacobianEvaluator() = default;
JacobianEvaluator::JacobianEvaluator(JacobianEvaluator&&) noexcept = default;
JacobianEvaluator& JacobianEvaluator::operator=(JacobianEvaluator&&) noexcept = default;

const Eigen::SparseMatrix<double>& JacobianEvaluator::evaluate(const OdeSystem& system,
                                                               std::span<const double> X, double t,
                                                               std::span<const double> f0) {
  Impl& m = *impl_;
  if (m.system != &system || m.n != system.dimension()) m.setUp(system);
  requireSize(X.size(), m.n, "JacobianEvaluator::evaluate (X)");
  requireSize(f0.size(), m.n, "JacobianEvaluator::evaluate (f0)");
  double* values = m.J.valuePtr();
  if (m.fromProvider) {
    m.provider->jacobian(X, t, m.Jsystem);
    std::fill_n(values, m.J.nonZeros(), 0.0);
    const double* source = m.Jsystem.valuePtr();
    for (std::size_t k = 0; k < m.systemToJ.size(); ++k)
      values[m.systemToJ[k]] = source[k];
  } else if (m.mechanical != nullptr) {  // analytic or definite
    m.mechanical->forceJacobians(X, t, m.dFdq, m.dFdv,
                                 m.used == JacobianSource::definite ? ForceJacobianMode::definite
                                                                    : ForceJacobianMode::exact);
    m.mechanical->massDiagonal(m.mass);
    m.mechanical->constraintFilter(m.filter);
    std::fill_n(values, m.J.nonZeros(), 0.0);
    for (std::size_t d = 0; d < m.identity.size(); ++d)
      values[m.identity[d]] = m.filter[d];
    const double* q = m.dFdq.valuePtr();
    const double* v = m.dFdv.valuePtr();
    for (std::size_t k = 0; k < m.kRow.size(); ++k) {
      const auto r = static_cast<std::size_t>(m.kRow[k]);
      const double scale = m.filter[r] / m.mass[r];
      values[m.toQ[k]] += scale * q[k];
      values[m.toV[k]] += scale * v[k];
    }
  } else {
    m.evaluateDifferences(system, X, t, f0);
  }
  return m.J;
}

void JacobianEvaluator::setScale(std::span<const double> weights, double h, double rtol) {
  impl_->weights.assign(weights.begin(), weights.end());
  impl_->h = h;
  impl_->rtol = rtol > 0 && std::isfinite(rtol) ? rtol : 0.0;
}
void JacobianEvaluator::clearScale() {
  impl_->weights.clear();
  impl_->h = 0;
  impl_->rtol = 0;
}

void JacobianEvaluator::setDifferenceScheme(DifferenceScheme scheme) {
  impl_->scheme = scheme;
}
DifferenceScheme JacobianEvaluator::differenceScheme() const {
  return impl_->central() ? DifferenceScheme::central : DifferenceScheme::forward;
}

JacobianSource JacobianEvaluator::source() const {
  return impl_->used;
}
std::uint64_t JacobianEvaluator::evaluations() const {
  return impl_->evaluations;
}
std::size_t JacobianEvaluator::colours() const {
  return impl_->groupStart.empty() ? 0 : impl_->groupStart.size() - 1;
}

}  // namespace phase
