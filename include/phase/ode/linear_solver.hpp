#pragma once
/// \file
/// The linear systems A x = b of implicit methods, behind one small interface: dense LU for
/// small systems, sparse LU for large ones, and preconditioned conjugate gradients for the
/// symmetric positive definite systems of mechanical problems; bdf also offers matrix-free
/// GMRES (LinearSolverKind::gmres).

#include <Eigen/SparseCore>
#include <cstddef>
#include <memory>
#include <span>
#include <string_view>

namespace phase {

enum class LinearSolverKind {
  automatic,  ///< denseLU up to LinearSolverOptions::denseLimit unknowns, sparseLU above
  denseLU,    ///< Eigen::PartialPivLU on a dense copy; allocates only when the size changes
  sparseLU,   ///< Eigen::SparseLU (COLAMD); the structure is analysed once, then refactored
  conjugateGradientDiagonal,  ///< PCG, Jacobi preconditioner; A must be symmetric positive definite
  conjugateGradientIncompleteCholesky,  ///< PCG, Eigen::IncompleteCholesky preconditioner; A SPD
  /// Matrix-free Newton–Krylov (bdf only): restarted GMRES on I - c J, with J v taken as the
  /// directional difference (f(X + sigma v) - f(X)) / sigma, right preconditioned by the
  /// system's PreconditionerProvider when it offers one. No Jacobian is evaluated or stored.
  gmres,
};

std::string_view toString(LinearSolverKind kind);

struct LinearSolverOptions {
  LinearSolverKind kind = LinearSolverKind::automatic;
  /// automatic picks denseLU for at most this many unknowns.
  std::size_t denseLimit = 200;
  /// CG stops when ||r|| <= tolerance ||b|| (2-norms).
  double cgTolerance = 1e-10;
  /// CG gives up (solve() returns false) after this many iterations; 0: the dimension, but at
  /// least 10.
  int cgMaxIterations = 0;
  /// gmres: the Krylov dimension m of GMRES(m) (iterations per cycle), >= 1.
  int krylovDimension = 20;
  /// gmres: restarts after the first cycle before the solve is given up (Newton then fails).
  int krylovRestarts = 2;
  /// gmres: GMRES stops when the weighted RMS norm of its residual is at most this fraction
  /// of Newton's tolerance on the correction (CVODE's eplifac, 0.05).
  double krylovTolerance = 0.05;
  /// gmres: use the system's PreconditionerProvider when it offers one (false: none).
  bool systemPreconditioner = true;
  /// Direct solvers (automatic, dense LU, sparse LU) on a SecondOrderSystem whose J has
  /// dq'/dv in its position rows and nothing else there: solve alpha I - beta J through its
  /// velocity half, a system of half the unknowns (the same solution up to rounding).
  /// false: always the full matrix.
  bool reduceSecondOrder = true;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string_view name() const = 0;

  /// Prepares solves with A (square, compressed column-major). A structure seen before is not
  /// analysed again. Iterative solvers keep a reference: A must stay unchanged and alive
  /// until the last solve() before the next factorize(). Returns false when A is singular
  /// (a zero pivot) or, for incomplete Cholesky, not positive definite.
  virtual bool factorize(const Eigen::SparseMatrix<double>& A) = 0;

  /// x = A^-1 b (x and b must not overlap). Returns false when an iterative solver did not
  /// reach its tolerance; x then holds its last iterate.
  virtual bool solve(std::span<const double> b, std::span<double> x) = 0;

  /// Iterations of the last solve() (1 for a direct solver).
  virtual int iterations() const { return 1; }
};

/// A solver for n unknowns (`automatic` is resolved with n). std::invalid_argument for gmres,
/// which is matrix-free and lives in bdf's iteration matrix.
std::unique_ptr<LinearSolver> makeLinearSolver(const LinearSolverOptions& options, std::size_t n);

}  // namespace phase
