#pragma once
/// \file
/// The implicit step of Baraff & Witkin, "Large Steps in Cloth Simulation" (SIGGRAPH 1998):
/// one linearised backward-Euler step on the velocities of a MechanicalSystem,
///   (M - h dF/dv - h^2 dF/dq) dv = h (F0 + h dF/dq v0),   v1 = v0 + dv,   q1 = q0 + h v1,
/// solved by their modified preconditioned conjugate gradient (section 5.3), which keeps fixed
/// degrees of freedom exactly fixed by filtering the iterates instead of giving them huge
/// masses. A system with block constraints (MechanicalSystem::blockConstraints: contacts)
/// gets them in the same solve, as in section 5: per block a 3 x 3 filter S_b (I - n n^T on a
/// surface), a prescribed velocity change z (the initial dv; the PCG only chooses S y), and
/// section 6's position alteration y (q1 = q0 + h v1 + y, seen by the forces through
/// h dF/dq y). When the system adds constraints for the state the step would end in (a
/// particle that it would take into a collider), the step is solved again, up to three passes;
/// after the step the system gets the constraints' impulses (constraintImpulses), from which
/// it releases contacts that pull (section 5.3). The force Jacobians are taken in
/// ForceJacobianMode::definite, so the matrix is symmetric positive definite. Order 1; stable at
/// frame-sized steps for stiff springs. Forces the system leaves out of its definite Jacobians (a
/// ParticleSystem's forces without Force::hasJacobian, the aerodynamic lift, the turbulence) are
/// treated explicitly: in F0, evaluated at the start of the step, and not in the matrix. The step
/// stays first order, but such a force is integrated as by forward Euler, so a stiff one limits the
/// stable step. The matrix is kept in a block layout built once per system (one w x w block per
/// coupled pair of blocks), its values rewritten in place each step; nothing allocates after setup.
/// A system split among processes (SplitMechanicalSystem: phase::mpi::DistributedScene) is
/// solved as the whole system: each process's rows, the coupling to its halo multiplied beside
/// them (one exchange per product), every sum, count and choice taken over all processes
/// (reduction.hpp). The preconditioner is each process's own blocks, so Gauss–Seidel's sweeps
/// stop at the cut (block Jacobi between the processes).

#include <cstdint>
#include <memory>
#include <vector>

#include "phase/ode/implicit.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {

/// The preconditioner P of the filtered PCG.
enum class BaraffWitkinPreconditioner {
  diagonal,       ///< P = diag(A), as in the paper
  blockDiagonal,  ///< P = the w x w diagonal blocks of A (one per particle), inverted
  /// P = (D + L) D^-1 (D + L^T), block symmetric Gauss–Seidel (SSOR with omega = 1; D the
  /// diagonal blocks, L the blocks below them), run in Eisenstat's form: an iteration costs one
  /// forward and one backward sweep, more than a blockDiagonal iteration, and cloth needs fewer
  /// of them (measured in docs/stiff.md and docs/benchmarks.md). Falls back to blockDiagonal
  /// for a step whose diagonal blocks are not positive definite.
  symmetricGaussSeidel,
};

struct BaraffWitkinOptions {
  /// CG stops when r^T P^-1 r <= cgTolerance^2 * b^T P^-1 b (r, b filtered): the residual,
  /// measured in the preconditioner's norm, relative to the right-hand side.
  double cgTolerance = 1e-3;
  /// With block constraints (contacts): the first pass stops CG at this looser tolerance, since
  /// its dv only serves to find the constraints the step would need; when the next trial adds
  /// none, the same system is solved on to cgTolerance (lastRefinements()) and its end state
  /// tried once more. 0, or any value up to cgTolerance: every pass to cgTolerance. On the
  /// cloth bench's 100 x 100 cloth on the ball, 1e-2 takes 27 % fewer CG iterations than
  /// solving every pass to cgTolerance (docs/cloth.md).
  double cgTrialTolerance = 1e-2;
  /// CG stops after this many iterations (the step is then taken with the last iterate, and
  /// the stepper counts it in cgLimitHits()); 0: the number of degrees of freedom
  /// (dimension() / 2), but at least 10.
  int cgMaxIterations = 0;
  /// Default symmetricGaussSeidel.
  BaraffWitkinPreconditioner preconditioner = BaraffWitkinPreconditioner::symmetricGaussSeidel;
  /// Start CG from the previous step's dv (scaled by the ratio of the steps) instead of 0.
  /// Default true; the first step, and the first after a change of system, start from 0.
  bool warmStart = true;
};

class BaraffWitkin final : public Stepper, public CountsSolverWork {
 public:
  explicit BaraffWitkin(const BaraffWitkinOptions& options = {});

  /// Throws std::invalid_argument when `system` is not a MechanicalSystem with force
  /// Jacobians (hasForceJacobians(); a ParticleSystem always has them).
  void step(OdeSystem& system, double t, double h) override;
  std::string_view name() const override { return "baraff_witkin"; }
  int order() const override { return 1; }
  const SolverCounters& solverCounters() const override { return counters_; }

  /// CG iterations of the last step.
  int lastIterations() const { return lastIterations_; }
  /// Steps whose CG stopped at cgMaxIterations (or met a direction of non-positive curvature)
  /// before reaching cgTolerance.
  std::uint64_t cgLimitHits() const { return limitHits_; }
  /// Blocks the last step held by a block constraint of the system (MechanicalSystem::
  /// blockConstraints: a general filter block, a contact) besides the fixed ones.
  std::size_t lastConstrainedBlocks() const { return lastConstrainedBlocks_; }
  /// Passes the last step took: 1, or with block constraints up to 3 (a pass after which the
  /// system added constraints for the state the step would end in is solved again);
  /// lastIterations() sums the passes and the refinements.
  int lastConstraintPasses() const { return lastConstraintPasses_; }
  /// Solves of the last step that took a pass solved to cgTrialTolerance on to cgTolerance
  /// (its constraints unchanged; not counted as passes).
  int lastRefinements() const { return lastRefinements_; }

 private:
  void setUp(const class MechanicalSystem& system, std::size_t n);
  void assemble(double h);  // A and b from the force Jacobians
  void filterMatrix();      // A = S A S + (I - S)
  void filterHalo();        // the coupling C of a split system to S_b C S_h
  struct Solved {
    int iterations = 0;
    bool reachedCgTolerance = false;  // a looser solve may have reached it anyway
  };
  Solved solve(double tolerance);           // the modified PCG on A dv = b
  Solved solveEisenstat(double tolerance);  // the same with the symmetric Gauss–Seidel one
  int maxIterations() const;

  BaraffWitkinOptions options_;
  std::size_t n_ = 0;
  const void* system_ = nullptr;
  double lastStep_ = 0;  // h of the step whose dv_ is kept for the warm start; 0: none
  struct Matrices;
  std::vector<double> X_, f_, mass_, filter_, v_, force_, b_, dv_, kv_, r_, c_, q_, s_, y_, t_;
  // Kept behind a pointer so that this header does not need Eigen's sparse module.
  std::shared_ptr<Matrices> matrices_;
  SolverCounters counters_;
  int lastIterations_ = 0;
  std::uint64_t limitHits_ = 0;
  std::size_t lastConstrainedBlocks_ = 0;
  int lastConstraintPasses_ = 0;
  int lastRefinements_ = 0;
};

}  // namespace phase
