#pragma once
/// \file
/// The implicit step of Baraff & Witkin, "Large Steps in Cloth Simulation" (SIGGRAPH 1998):
/// one linearised backward-Euler step on the velocities of a MechanicalSystem,
///   (M - h dF/dv - h^2 dF/dq) dv = h (F0 + h dF/dq v0),   v1 = v0 + dv,   q1 = q0 + h v1,
/// solved by their modified preconditioned conjugate gradient (section 5.3), which keeps fixed
/// degrees of freedom exactly fixed by filtering the iterates instead of giving them huge
/// masses. The force Jacobians are taken in ForceJacobianMode::definite, so the matrix is
/// symmetric positive definite. Order 1; stable at frame-sized steps for stiff springs.

#include <cstdint>
#include <memory>
#include <vector>

#include "phase/ode/implicit.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {

struct BaraffWitkinOptions {
  /// CG stops when r^T P^-1 r <= cgTolerance^2 * b^T P^-1 b (P = diag(A), filtered vectors).
  double cgTolerance = 1e-6;
  /// CG stops after this many iterations (the step is then taken with the last iterate, and
  /// the stepper counts it in cgLimitHits()); 0: the number of degrees of freedom.
  int cgMaxIterations = 0;
};

class BaraffWitkin final : public Stepper, public CountsSolverWork {
 public:
  explicit BaraffWitkin(const BaraffWitkinOptions& options = {});

  /// Throws std::invalid_argument when `system` is not a MechanicalSystem with force
  /// Jacobians (hasForceJacobians()).
  void step(OdeSystem& system, double t, double h) override;
  std::string_view name() const override { return "baraff_witkin"; }
  int order() const override { return 1; }
  const SolverCounters& solverCounters() const override { return counters_; }

  /// CG iterations of the last step.
  int lastIterations() const { return lastIterations_; }
  /// Steps whose CG stopped at cgMaxIterations (or met a direction of non-positive curvature)
  /// before reaching cgTolerance.
  std::uint64_t cgLimitHits() const { return limitHits_; }

 private:
  void setUp(const class MechanicalSystem& system, std::size_t n);
  int solve();  // the modified PCG on A dv = b, returns iterations

  BaraffWitkinOptions options_;
  std::size_t n_ = 0;
  const void* system_ = nullptr;
  struct Matrices;
  std::vector<double> X_, f_, mass_, filter_, v_, force_, b_, dv_, kv_, r_, c_, q_, s_, inverseP_;
  std::vector<long> diagonal_;
  // Kept behind a pointer so that this header does not need Eigen's sparse module.
  std::shared_ptr<Matrices> matrices_;
  SolverCounters counters_;
  int lastIterations_ = 0;
  std::uint64_t limitHits_ = 0;
};

}  // namespace phase
