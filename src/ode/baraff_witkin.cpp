#include "phase/ode/baraff_witkin.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "block_matrix.hpp"
#include "phase/ode/second_order_system.hpp"
#include "sparse_util.hpp"
#include "stepper_families.hpp"

namespace phase {

struct BaraffWitkin::Matrices {
  Eigen::SparseMatrix<double> dFdq, dFdv;
  detail::BlockMatrix A;
  detail::BlockJacobi preconditioner;
};

BaraffWitkin::BaraffWitkin(const BaraffWitkinOptions& options)
    : options_(options), matrices_(std::make_shared<Matrices>()) {
  if (!(options.cgTolerance > 0))
    throw std::invalid_argument("baraff_witkin: cgTolerance must be > 0");
  if (options.cgMaxIterations < 0) {
    throw std::invalid_argument("baraff_witkin: cgMaxIterations must be >= 0");
  }
}

void BaraffWitkin::setUp(const MechanicalSystem& system, std::size_t n) {
  const std::size_t w = system.blockWidth();
  if (w == 0 || n % (2 * w) != 0) {
    throw std::invalid_argument(
        "baraff_witkin: dimension is not a multiple of twice the block width");
  }
  n_ = n;
  const std::size_t dofs = n / 2;
  Matrices& m = *matrices_;
  m.dFdq = system.forceJacobianPattern();
  m.dFdq.makeCompressed();
  if (m.dFdq.rows() != static_cast<Eigen::Index>(dofs) || m.dFdq.cols() != m.dFdq.rows()) {
    throw std::invalid_argument(
        "baraff_witkin: forceJacobianPattern() must be (dimension()/2) squared");
  }
  m.dFdv = m.dFdq;
  m.A.build(m.dFdq, w);
  X_.resize(n);
  f_.resize(n);
  for (auto* v : {&mass_, &filter_, &v_, &force_, &b_, &dv_, &kv_, &r_, &c_, &q_, &s_})
    v->assign(dofs, 0.0);
  lastStep_ = 0;  // no warm start from another system's dv
}

void BaraffWitkin::step(OdeSystem& system, double t, double h) {
  requireStepSize(h);
  const auto* mechanical = dynamic_cast<const MechanicalSystem*>(&system);
  if (mechanical == nullptr || !mechanical->hasForceJacobians()) {
    throw std::invalid_argument(
        "integrator 'baraff_witkin' needs a mechanical system (masses and force Jacobians, "
        "see MechanicalSystem); this system is not one, or a force has no Jacobian: choose "
        "backward_euler or rosenbrock23, which need only f");
  }
  const std::size_t n = system.dimension();
  if (n != n_ || system_ != &system) setUp(*mechanical, n);
  system_ = &system;
  const std::size_t w = mechanical->blockWidth();
  const std::size_t dofs = n / 2;
  auto q = [w](std::size_t d) { return (d / w) * 2 * w + d % w; };

  system.getState(X_);
  system.evaluateDerivatives(X_, t, f_);
  ++evaluations_;
  mechanical->massDiagonal(mass_);
  mechanical->constraintFilter(filter_);
  Matrices& m = *matrices_;
  mechanical->forceJacobians(X_, t, m.dFdq, m.dFdv, ForceJacobianMode::definite);
  ++counters_.jacobians;
  for (std::size_t d = 0; d < dofs; ++d) {
    v_[d] = X_[q(d) + w];
    force_[d] = mass_[d] * f_[q(d) + w];  // F = M a
  }
  assemble(h);
  ++counters_.factorizations;

  // The initial guess: the last step's dv scaled to this step (dv is about h times an
  // acceleration), or zero.
  const double scale = options_.warmStart && lastStep_ > 0 ? h / lastStep_ : 0.0;
  for (std::size_t d = 0; d < dofs; ++d)
    dv_[d] = scale == 0.0 ? 0.0 : scale * filter_[d] * dv_[d];
  lastIterations_ = solve();
  lastStep_ = h;
  ++counters_.linearSolves;
  counters_.linearIterations += static_cast<std::uint64_t>(lastIterations_);

  for (std::size_t d = 0; d < dofs; ++d) {
    if (filter_[d] == 0.0) continue;  // a fixed DOF keeps its position and velocity exactly
    const double v1 = v_[d] + dv_[d];
    X_[q(d) + w] = v1;
    X_[q(d)] += h * v1;
  }
  system.setState(X_);
}

void BaraffWitkin::assemble(double h) {
  // A = M - h dF/dv - h^2 dF/dq (one structure for all three), b = h (F0 + h dF/dq v0).
  Matrices& m = *matrices_;
  const double* kq = m.dFdq.valuePtr();
  const double* kv = m.dFdv.valuePtr();
  const auto slot = m.A.slotOfEntry();
  const auto a = m.A.values();
  for (std::size_t k = 0; k < slot.size(); ++k)
    a[slot[k]] = -h * kv[k] - h * h * kq[k];
  const std::size_t w = m.A.blockWidth(), dofs = mass_.size();
  for (std::size_t d = 0; d < dofs; ++d)
    a[m.A.diagonalSlot(d / w) + (d % w) * (w + 1)] += mass_[d];
  m.preconditioner.factor(m.A, filter_,
                          options_.preconditioner == BaraffWitkinPreconditioner::diagonal);
  detail::multiply(m.dFdq, v_, kv_);
  for (std::size_t d = 0; d < dofs; ++d)
    b_[d] = h * (force_[d] + h * kv_[d]);
}

int BaraffWitkin::solve() {
  // Baraff & Witkin 1998, section 5.3, with z = 0 (fixed DOFs keep their velocity), started
  // from dv_ (filtered) and preconditioned by P (see BaraffWitkinPreconditioner). S is the
  // filter: it zeroes the fixed components of a vector.
  const std::size_t dofs = b_.size();
  const Matrices& m = *matrices_;
  const int maxIterations = options_.cgMaxIterations > 0
                                ? options_.cgMaxIterations
                                : static_cast<int>(std::max<std::size_t>(dofs, 10));
  for (std::size_t d = 0; d < dofs; ++d)
    s_[d] = filter_[d] * b_[d];
  const double delta0 = m.preconditioner.apply(filter_, s_, c_);  // (S b)^T P^-1 (S b)
  m.A.multiply(dv_, q_);
  for (std::size_t d = 0; d < dofs; ++d)
    r_[d] = filter_[d] * (b_[d] - q_[d]);
  double deltaNew = m.preconditioner.apply(filter_, r_, c_);
  const double stop = options_.cgTolerance * options_.cgTolerance * delta0;
  int iterations = 0;
  while (deltaNew > stop) {
    if (iterations == maxIterations) {
      ++limitHits_;
      break;
    }
    ++iterations;
    m.A.multiply(c_, q_);
    double cq = 0;
    for (std::size_t d = 0; d < dofs; ++d) {
      q_[d] *= filter_[d];
      cq += c_[d] * q_[d];
    }
    if (!(cq > 0)) {  // not positive definite along c: keep the iterate so far
      ++limitHits_;
      break;
    }
    const double alpha = deltaNew / cq;
    for (std::size_t d = 0; d < dofs; ++d) {
      dv_[d] += alpha * c_[d];
      r_[d] -= alpha * q_[d];
    }
    const double deltaOld = deltaNew;
    deltaNew = m.preconditioner.apply(filter_, r_, s_);
    const double beta = deltaNew / deltaOld;
    for (std::size_t d = 0; d < dofs; ++d)
      c_[d] = filter_[d] * (s_[d] + beta * c_[d]);
  }
  return iterations;
}

namespace detail {

void addBaraffWitkinSteppers(std::vector<StepperEntry>& registry) {
  registry.push_back(
      {{"baraff_witkin", 1,
        "Baraff-Witkin linearised backward Euler on velocities, filtered PCG, order 1, "
        "mechanical systems (cloth at frame-sized steps)",
        false, "mechanical system"},
       [] { return std::make_unique<BaraffWitkin>(); }});
}

}  // namespace detail
}  // namespace phase
