#include "iteration_matrix.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "phase/ode/second_order_system.hpp"
#include "sparse_util.hpp"

namespace phase::detail {

void IterationMatrix::evaluateJacobian(const OdeSystem& system, std::span<const double> X, double t,
                                       std::span<const double> f0) {
  if (matrixFree_) {
    throw std::invalid_argument(
        "linear solver gmres is matrix-free: only bdf's Newton iteration uses it");
  }
  J_ = &jacobian_.evaluate(system, X, t, f0);
  ++counters_.jacobians;
  const auto n = static_cast<std::size_t>(J_->rows());
  if (structure_.changed(*J_)) {
    A_ = *J_;  // J's structure includes the diagonal, so alpha I - beta J has J's structure
    diagonal_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      diagonal_[i] = entryIndex(A_, k, k);
    }
  }
  if (!solver_ || solverSize_ != n) {
    solver_ = makeLinearSolver(linearOptions_, n);
    solverSize_ = n;
  }
  // Direct solvers only: CG's preconditioners are chosen for the full matrix.
  const auto* second = dynamic_cast<const SecondOrderSystem*>(&system);
  const LinearSolverKind kind = linearOptions_.kind;
  width_ = second != nullptr ? second->blockWidth() : 0;
  reducible_ = linearOptions_.reduceSecondOrder && width_ > 0 && n % (2 * width_) == 0 && n > 0 &&
               (kind == LinearSolverKind::automatic || kind == LinearSolverKind::denseLU ||
                kind == LinearSolverKind::sparseLU);
  if (reducible_ && !reduction_.sameStructure(*J_)) {
    reduction_.analyse(*J_, width_);
    reducedSolver_ = makeLinearSolver(linearOptions_, n / 2);
    reducedX_.resize(n / 2);
  }
}

bool IterationMatrix::factorize(double alpha, double beta) {
  if (matrixFree_) {
    ++counters_.factorizations;
    preconditioner_ = linearOptions_.systemPreconditioner
                          ? dynamic_cast<const PreconditionerProvider*>(system_)
                          : nullptr;
    if (preconditioner_ == nullptr) return true;
    preconditionerScale_ = 1 / alpha;
    return preconditioner_->setupPreconditioner(preconditionerX_, preconditionerT_, beta / alpha);
  }
  reduced_ = reducible_ && reduction_.applies(*J_);
  if (reduced_) {
    reduction_.assemble(*J_, alpha, beta);
    ++counters_.factorizations;
    ++counters_.reducedFactorizations;
    return reducedSolver_->factorize(reduction_.reduced());
  }
  const double* j = J_->valuePtr();
  double* a = A_.valuePtr();
  for (Eigen::Index k = 0; k < A_.nonZeros(); ++k)
    a[k] = -beta * j[k];
  for (Eigen::Index k : diagonal_)
    a[k] += alpha;
  ++counters_.factorizations;
  return solver_->factorize(A_);
}

void IterationMatrix::setPreconditionerPoint(const OdeSystem& system, std::span<const double> X,
                                             double t) {
  system_ = &system;
  preconditionerX_.assign(X.begin(), X.end());
  preconditionerT_ = t;
}

void IterationMatrix::setLinearization(const OdeSystem& system, std::span<const double> X, double t,
                                       std::span<const double> fX, double alpha, double beta,
                                       double newtonTolerance) {
  system_ = &system;
  linearX_ = X;
  linearF_ = fX;
  linearT_ = t;
  alpha_ = alpha;
  beta_ = beta;
  krylovTolerance_ = linearOptions_.krylovTolerance * newtonTolerance;
  const std::size_t n = X.size();
  if (weights_.size() != n) weights_.assign(n, 1.0);
  if (perturbed_.size() != n) {
    perturbed_.resize(n);
    fPerturbed_.resize(n);
  }
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = X[i] / weights_[i];
    sum += r * r;
  }
  xNorm_ = n == 0 ? 1.0 : std::max(1.0, std::sqrt(sum / static_cast<double>(n)));
  gmres_.resize(n, linearOptions_.krylovDimension);
}

// J v ~ (f(X + sigma v) - f(X)) / sigma with ||sigma v||_w = sqrt(u) max(||X||_w, 1): each
// component moves by about sqrt(u) of its own size (w_i ~ rtol |X_i| + atol_i), the classical
// choice for forward differences (Brown & Saad 1990; Knoll & Keyes 2004, eq. 12), in CVODE's
// weighted norm (CVODE takes ||sigma v||_w = 1, i.e. steps of the size of the tolerance).
void IterationMatrix::KrylovOperator::apply(std::span<const double> v, std::span<double> Av) {
  IterationMatrix& m = m_;
  const std::size_t n = v.size();
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = v[i] / m.weights_[i];
    sum += r * r;
  }
  const double vNorm = n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
  if (vNorm == 0) {
    std::fill(Av.begin(), Av.end(), 0.0);
    return;
  }
  const double sigma = std::sqrt(std::numeric_limits<double>::epsilon()) * m.xNorm_ / vNorm;
  for (std::size_t i = 0; i < n; ++i)
    m.perturbed_[i] = m.linearX_[i] + sigma * v[i];
  m.system_->evaluateDerivatives(m.perturbed_, m.linearT_, m.fPerturbed_);
  ++m.directionalEvaluations_;
  const double c = m.beta_ / sigma;
  for (std::size_t i = 0; i < n; ++i)
    Av[i] = m.alpha_ * v[i] - c * (m.fPerturbed_[i] - m.linearF_[i]);
}

void IterationMatrix::KrylovOperator::precondition(std::span<const double> r, std::span<double> z) {
  IterationMatrix& m = m_;
  if (m.preconditioner_ == nullptr) {
    std::copy(r.begin(), r.end(), z.begin());
    return;
  }
  m.preconditioner_->applyPreconditioner(r, z);
  if (m.preconditionerScale_ != 1) {
    for (double& value : z)
      value *= m.preconditionerScale_;
  }
}

bool IterationMatrix::solve(std::span<const double> b, std::span<double> x) {
  if (matrixFree_) {
    if (system_ == nullptr || linearX_.size() != b.size()) {
      throw std::logic_error("iteration matrix: a matrix-free solve without setLinearization()");
    }
    KrylovOperator op(*this);
    const bool ok =
        gmres_.solve(op, weights_, b, x, krylovTolerance_, linearOptions_.krylovRestarts);
    ++counters_.linearSolves;
    counters_.linearIterations += static_cast<std::uint64_t>(gmres_.iterations());
    return ok;
  }
  if (reduced_) {
    const bool ok = reducedSolver_->solve(reduction_.reduceRhs(b), reducedX_);
    reduction_.expand(b, reducedX_, x);
    ++counters_.linearSolves;
    counters_.linearIterations += static_cast<std::uint64_t>(reducedSolver_->iterations());
    return ok;
  }
  const bool ok = solver_->solve(b, x);
  ++counters_.linearSolves;
  counters_.linearIterations += static_cast<std::uint64_t>(solver_->iterations());
  return ok;
}

}  // namespace phase::detail
