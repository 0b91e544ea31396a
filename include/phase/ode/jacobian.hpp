#pragma once
/// \file
/// The Jacobian J = df/dX of an OdeSystem, as an Eigen::SparseMatrix. A system may offer it
/// analytically (JacobianProvider, or MechanicalSystem's force Jacobians) or only its
/// sparsity pattern; otherwise it is approximated by finite differences. JacobianEvaluator
/// picks the best source and is what implicit and Rosenbrock methods use.

#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "phase/ode/ode_system.hpp"

namespace phase {

/// Optional refinement of an OdeSystem: its Jacobian, or at least where it can be non-zero.
class JacobianProvider {
 public:
  virtual ~JacobianProvider() = default;

  /// An n x n matrix whose structural non-zeros cover every entry of df/dX that can be
  /// non-zero (values ignored). Called again only when the dimension changes.
  virtual Eigen::SparseMatrix<double> jacobianPattern() const = 0;

  /// False when the system offers only its pattern (finite differences with column colouring
  /// then need about as many evaluations of f as the densest row has non-zeros).
  virtual bool hasJacobian() const { return true; }

  /// Writes df/dX at (X, t) into J, which has the structure of jacobianPattern() in compressed
  /// form; only values change. Called only when hasJacobian().
  virtual void jacobian(std::span<const double> X, double t, Eigen::SparseMatrix<double>& J) const {
    (void)X;
    (void)t;
    (void)J;
  }

  /// True when f does not depend on t explicitly (Rosenbrock methods then skip df/dt).
  virtual bool autonomous() const { return false; }
};

/// Optional refinement of an OdeSystem for matrix-free Newton–Krylov (linear_solver = gmres):
/// a preconditioner P of the iteration matrix I - gamma J that the system can build cheaply (a
/// block diagonal, the reaction part of a reaction–diffusion system, ...). GMRES then solves
/// (I - gamma J) P^-1 y = b, x = P^-1 y (right preconditioning), so its residual is the true
/// one whatever P is.
class PreconditionerProvider {
 public:
  virtual ~PreconditionerProvider() = default;

  /// Prepares P ~ I - gamma df/dX(X, t). Called once per iteration matrix (where a direct
  /// solver would factorise), not per linear solve. The system keeps P in its own (mutable)
  /// storage and should not allocate after the first call for a dimension. Returns false when
  /// P is singular; the step then fails as with a singular iteration matrix.
  virtual bool setupPreconditioner(std::span<const double> X, double t, double gamma) const = 0;

  /// z = P^-1 r for the P of the last setupPreconditioner (r and z do not overlap).
  virtual void applyPreconditioner(std::span<const double> r, std::span<double> z) const = 0;
};

/// Where a Jacobian comes from.
enum class JacobianSource {
  automatic,  ///< analytic if offered, else coloured differences if a pattern is, else dense
  analytic,   ///< JacobianProvider::jacobian or MechanicalSystem force Jacobians (else throws)
  colouredDifferences,  ///< forward differences, columns grouped by Curtis–Powell–Reid colouring
  denseDifferences,     ///< forward differences, one evaluation of f per column
  /// A MechanicalSystem's force Jacobians in their definite form (ForceJacobianMode::definite:
  /// a compressed spring's negative transverse stiffness left out), else throws. Not df/dX:
  /// for methods that stay stable with an approximate J (Newton iterations, W-methods).
  definite,
};

std::string_view toString(JacobianSource source);

/// How finite differences approximate a column of df/dX.
enum class DifferenceScheme {
  forward,    ///< (f(X + sigma e_j) - f(X)) / sigma: one evaluation per colour, error O(sigma)
  central,    ///< (f(X + sigma e_j) - f(X - sigma e_j)) / (2 sigma): two, error O(sigma^2)
  automatic,  ///< central when the scale's rtol (setScale) is at most kCentralDifferencesRtol
};

/// DifferenceScheme::automatic uses central differences at and below this rtol. Forward
/// differences are good to about sqrt(u) ~ 1e-8 of an entry, which a Rosenbrock method (no
/// W-method: its order needs the exact J) feels at tight tolerances: with them rodas4 on the
/// stiff cloth missed its analytic run's error by 6 times at rtol 1e-7 and 40 times at 1e-8
/// (1.3 times at 1e-6), and on HIRES by 3.4 and 10 times at 1e-9 and 1e-10; with central ones
/// it is within 1.1 times there and 2 times on Robertson at 1e-10 (docs/stiff.md, Jacobians). The
/// Rosenbrock methods use automatic; bdf and radau5 (Newton iterations, which a slightly wrong J
/// only slows) keep forward differences, which cost half the evaluations of f.
inline constexpr double kCentralDifferencesRtol = 1e-7;

std::string_view toString(DifferenceScheme scheme);

/// Evaluates df/dX of one system. The result always includes the diagonal in its structure
/// (so that I - c J has the structure of J). Allocates only when the dimension changes.
class JacobianEvaluator {
 public:
  explicit JacobianEvaluator(JacobianSource requested = JacobianSource::automatic);
  ~JacobianEvaluator();
  JacobianEvaluator(JacobianEvaluator&&) noexcept;
  JacobianEvaluator& operator=(JacobianEvaluator&&) noexcept;

  /// Computes J at (X, t); f0 must be f(X, t) (finite differences start from it). Returns
  /// the matrix, valid until the next call. Throws std::invalid_argument when `analytic` was
  /// requested and the system offers no analytic Jacobian.
  const Eigen::SparseMatrix<double>& evaluate(const OdeSystem& system, std::span<const double> X,
                                              double t, std::span<const double> f0);

  /// The scale of finite-difference increments: the caller's error weights w_j = rtol |X_j| +
  /// atol_j (> 0, one per component) and the step h the Jacobian is for (0: unknown). With
  /// them, column j is perturbed by sigma_j = max(sqrt(u) |X_j|, m w_j), u the unit roundoff and
  /// m = 1000 |h| u n ||f0||_w (the weighted RMS norm; m = 1 when h or f0 is zero), as CVODE's
  /// dense difference quotient: a component far below 1 gets an increment of its own size, not
  /// of 1. Without weights (never set, clearScale(), or a number that is not the dimension),
  /// sigma_j = sqrt(u) max(|X_j|, 1), fine for components of order 1 or more. Either way sigma_j
  /// is kept below max(|X_j|, w_j) / 100 when the weighted choice would exceed it, and replaced
  /// by the unweighted one when it is not a positive finite number. The weights are copied
  /// (allocates only when their number changes); they stay until replaced.
  ///
  /// With the relative tolerance the weights were made with (rtol > 0), no increment is below
  /// sqrt(u) w_j / rtol = sqrt(u) (|X_j| + atol_j / rtol): a component near zero is perturbed
  /// by sqrt(u) times the size at which the tolerances start to count it (Dennis & Schnabel's
  /// "typical size"), not by m w_j, which on a stiff cloth at rtol 1e-6 was 10^-14 and made
  /// rounding errors of 10^4 in entries of 10^6 (rodas4 then missed its error by 10 times).
  void setScale(std::span<const double> weights, double h, double rtol = 0);
  void clearScale();

  /// Forward (the default) or central differences (automatic: central when setScale's rtol is
  /// positive and at most kCentralDifferencesRtol). Central differences cost twice the evaluations
  /// of f per Jacobian and use increments of u^(1/3) instead of u^(1/2) times the same scale (the
  /// balance of an O(sigma^2) truncation error against the rounding error u |f| / sigma), so
  /// an entry is good to about u^(2/3) ~ 4e-11 of its size instead of 1e-8.
  void setDifferenceScheme(DifferenceScheme scheme);
  /// The scheme the next difference Jacobian uses (automatic resolved with the current scale).
  DifferenceScheme differenceScheme() const;

  /// The source used by the last evaluate().
  JacobianSource source() const;
  /// Evaluations of f made by finite differences since construction.
  std::uint64_t evaluations() const;
  /// Colours (f evaluations per Jacobian) of the coloured-difference scheme; 0 if unused.
  std::size_t colours() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phase
