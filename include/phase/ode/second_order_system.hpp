#pragma once
/// \file
/// Optional refinements of an OdeSystem for second-order systems q'' = a(q, q', t). A system
/// that also derives from these tells methods that need more than X and f (symplectic
/// splittings, the Baraff–Witkin step) how its state is laid out and, for a mechanical system,
/// its masses, force Jacobians and fixed degrees of freedom. Methods find them with
/// dynamic_cast; a plain OdeSystem offers none of them.

#include <Eigen/SparseCore>
#include <cstddef>
#include <span>

#include "phase/ode/block_sparse_matrix.hpp"

namespace phase {

/// The state of a second-order system is a sequence of blocks, each w positions followed by
/// the w matching velocities: X = [q_1 (w), v_1 (w), q_2 (w), v_2 (w), ...], so
/// dimension() = 2 w B for B blocks. In f(X, t) the position slots hold q' (= v for a free
/// degree of freedom) and the velocity slots hold the accelerations a(q, v, t).
class SecondOrderSystem {
 public:
  virtual ~SecondOrderSystem() = default;

  /// w, the number of positions (and of velocities) per block; > 0.
  virtual std::size_t blockWidth() const = 0;
};

/// How a mechanical system should linearise its forces.
enum class ForceJacobianMode {
  exact,     ///< the true derivatives (for Newton and Rosenbrock methods)
  definite,  ///< a symmetric approximation with dF/dq and dF/dv negative semi-definite, so that
             ///< M - h dF/dv - h^2 dF/dq is symmetric positive definite (for conjugate gradients)
};

/// A second-order system M q'' = F(q, v, t) with a diagonal (lumped) mass matrix. The degrees
/// of freedom (DOFs) are numbered d = w b + c for component c of block b; there are
/// dimension() / 2 of them. A fixed DOF never moves: f is zero in both of its slots.
class MechanicalSystem : public SecondOrderSystem {
 public:
  /// Writes the mass of every DOF (kg, > 0) into m (dimension() / 2 values).
  virtual void massDiagonal(std::span<double> m) const = 0;

  /// Writes 1 for a free DOF and 0 for a fixed one into s (dimension() / 2 values): the
  /// constraint filter of Baraff & Witkin (1998), section 5.3, restricted to whole DOFs.
  virtual void constraintFilter(std::span<double> s) const = 0;

  /// False when some force cannot linearise itself; then forceJacobians() must not be called.
  virtual bool hasForceJacobians() const = 0;

  /// The structure (any values) of dF/dq and dF/dv, square matrices over the DOFs; the same
  /// structure serves both and includes the diagonal. Called once per dimension change.
  virtual Eigen::SparseMatrix<double> forceJacobianPattern() const = 0;

  /// Writes dF/dq and dF/dv at state X (N/m and N s/m) into dFdq and dFdv, which have the
  /// structure of forceJacobianPattern() in compressed form; only their values change.
  virtual void forceJacobians(std::span<const double> X, double t,
                              Eigen::SparseMatrix<double>& dFdq, Eigen::SparseMatrix<double>& dFdv,
                              ForceJacobianMode mode) const = 0;

  /// True when the system also writes its force Jacobians block by block
  /// (forceJacobianBlocks()); methods that work on blocks then skip the compressed matrices.
  /// Default false.
  virtual bool hasForceJacobianBlocks() const { return false; }

  /// The same Jacobians as forceJacobians(), written as dense blockWidth() x blockWidth()
  /// blocks into dFdq and dFdv, which were built from forceJacobianPattern() with that width
  /// (BlockSparseMatrix::build); only their values change. Called only when
  /// hasForceJacobianBlocks(); the default throws std::logic_error.
  virtual void forceJacobianBlocks(std::span<const double> X, double t, BlockSparseMatrix& dFdq,
                                   BlockSparseMatrix& dFdv, ForceJacobianMode mode) const;

  /// True when the system constrains some blocks for a step beyond constraintFilter() (contacts:
  /// Baraff & Witkin 1998, section 5); methods that honour them (the Baraff–Witkin step) then
  /// call blockConstraints() once per step. Default false.
  virtual bool hasBlockConstraints() const { return false; }

  /// Where blockConstraints() writes, all of it over the DOFs (B blocks of width w).
  struct BlockConstraints {
    /// S_b, one symmetric w x w filter per block (row-major, w^2 B values): the velocity
    /// changes the step may choose for block b are S_b y; I - S_b spans the constrained
    /// directions. S_b is I for a free block, I - n n^T for a particle held on a surface with
    /// normal n, 0 for one fully held. Arrives holding diag(constraintFilter()) per block.
    std::span<double> filter;
    /// z, the prescribed velocity change per DOF, in the constrained directions only
    /// ((I - S_b) z_b = z_b). Arrives zero.
    std::span<double> velocityChange;
    /// y, a change of position per DOF made by the step besides h v1 (section 6's position
    /// alteration: q1 = q0 + h v1 + y, and the forces see it through h dF/dq y). Arrives zero.
    std::span<double> positionChange;
    /// An extra force per DOF (N) taken explicitly over the step (friction). Arrives zero.
    std::span<double> force;
    /// Empty on the first call of a step. A later call of the same step (the method solved
    /// it once with what the last call wrote) gets here the state the step would end in, and
    /// the four spans above hold what the last call wrote: the system may add constraints
    /// for what that state shows (a particle the step would take into a solid), and must not
    /// drop any; the method solves again when the number of constrained blocks grew.
    std::span<const double> trial;
  };

  /// Fills `out` for a step of size h from state X at time t, whose unconstrained derivatives
  /// f(X, t) are dXdt. A DOF fixed by constraintFilter() must stay fixed (its rows of S zero,
  /// its z, y and force zero). Called only when hasBlockConstraints(); the default throws
  /// std::logic_error.
  virtual void blockConstraints(std::span<const double> X, std::span<const double> dXdt, double t,
                                double h, const BlockConstraints& out) const;

  /// After a step with block constraints: the impulse (N s per DOF) the constraints exerted,
  /// A dv - b of the step's unfiltered system (zero, up to the solver's tolerance, in the free
  /// directions), with X the state at the start of the step. A contact whose impulse pulls
  /// the particle into the surface can then be released for the next step (Baraff & Witkin
  /// 1998, section 5.3). Default: ignored.
  virtual void constraintImpulses(std::span<const double> X, std::span<const double> impulse) {
    (void)X;
    (void)impulse;
  }
};

}  // namespace phase
