#include "phase/ode/linear_solver.hpp"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "sparse_util.hpp"

namespace phase {
namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Vector = Eigen::Map<Eigen::VectorXd>;
using ConstVector = Eigen::Map<const Eigen::VectorXd>;

class DenseLU final : public LinearSolver {
 public:
  std::string_view name() const override { return "dense LU"; }
  bool factorize(const Sparse& A) override {
    if (dense_.rows() != A.rows()) dense_.resize(A.rows(), A.cols());
    dense_.setZero();
    for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
      for (Sparse::InnerIterator it(A, c); it; ++it)
        dense_(it.row(), c) = it.value();
    }
    lu_.compute(dense_);
    const auto diagonal = lu_.matrixLU().diagonal();
    for (Eigen::Index i = 0; i < diagonal.size(); ++i) {
      if (diagonal(i) == 0.0 || !std::isfinite(diagonal(i))) return false;
    }
    return true;
  }
  bool solve(std::span<const double> b, std::span<double> x) override {
    const auto n = static_cast<Eigen::Index>(b.size());
    Vector(x.data(), n) = lu_.solve(ConstVector(b.data(), n));
    return true;
  }

 private:
  Eigen::MatrixXd dense_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

class SparseLU final : public LinearSolver {
 public:
  std::string_view name() const override { return "sparse LU"; }
  bool factorize(const Sparse& A) override {
    if (key_.changed(A)) lu_.analyzePattern(A);
    lu_.factorize(A);
    return lu_.info() == Eigen::Success;
  }
  bool solve(std::span<const double> b, std::span<double> x) override {
    const auto n = static_cast<Eigen::Index>(b.size());
    Vector(x.data(), n) = lu_.solve(ConstVector(b.data(), n));
    return lu_.info() == Eigen::Success;
  }

 private:
  detail::StructureKey key_;
  Eigen::SparseLU<Sparse, Eigen::COLAMDOrdering<int>> lu_;
};

/// Preconditioned conjugate gradients (Hestenes & Stiefel; Saad, "Iterative Methods for
/// Sparse Linear Systems", algorithm 9.1), with the preconditioner given by the derived class.
class ConjugateGradient : public LinearSolver {
 public:
  explicit ConjugateGradient(const LinearSolverOptions& options) : options_(options) {}
  bool factorize(const Sparse& A) override {
    A_ = &A;
    const auto n = static_cast<std::size_t>(A.rows());
    if (r_.size() != n) {
      r_.resize(n);
      z_.resize(n);
      p_.resize(n);
      q_.resize(n);
    }
    return prepare(A);
  }
  bool solve(std::span<const double> b, std::span<double> x) override {
    const std::size_t n = b.size();
    const int maxIterations = options_.cgMaxIterations > 0
                                  ? options_.cgMaxIterations
                                  : static_cast<int>(std::max<std::size_t>(n, 10));
    double bb = 0;
    for (double v : b)
      bb += v * v;
    std::fill(x.begin(), x.end(), 0.0);
    iterations_ = 0;
    if (bb == 0.0) return true;
    const double stop = options_.cgTolerance * options_.cgTolerance * bb;
    std::copy(b.begin(), b.end(), r_.begin());
    precondition(r_, z_);
    std::copy(z_.begin(), z_.end(), p_.begin());
    double rz = dot(r_, z_);
    double rr = bb;
    while (rr > stop) {
      if (iterations_ >= maxIterations) return false;
      ++iterations_;
      detail::multiply(*A_, p_, q_);
      const double pq = dot(p_, q_);
      if (!(pq > 0)) return false;  // A is not positive definite along p
      const double alpha = rz / pq;
      rr = 0;
      for (std::size_t i = 0; i < n; ++i) {
        x[i] += alpha * p_[i];
        r_[i] -= alpha * q_[i];
        rr += r_[i] * r_[i];
      }
      precondition(r_, z_);
      const double rzNew = dot(r_, z_);
      const double beta = rzNew / rz;
      rz = rzNew;
      for (std::size_t i = 0; i < n; ++i)
        p_[i] = z_[i] + beta * p_[i];
    }
    return true;
  }
  int iterations() const override { return iterations_; }

 protected:
  virtual bool prepare(const Sparse& A) = 0;
  virtual void precondition(std::span<const double> r, std::span<double> z) = 0;

 private:
  static double dot(std::span<const double> a, std::span<const double> b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      s += a[i] * b[i];
    return s;
  }
  LinearSolverOptions options_;
  const Sparse* A_ = nullptr;
  std::vector<double> r_, z_, p_, q_;
  int iterations_ = 0;
};

class DiagonalCG final : public ConjugateGradient {
 public:
  using ConjugateGradient::ConjugateGradient;
  std::string_view name() const override { return "conjugate gradient (diagonal)"; }

 protected:
  bool prepare(const Sparse& A) override {
    inverseDiagonal_.resize(static_cast<std::size_t>(A.rows()));
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      const double d = A.coeff(i, i);
      if (!(d > 0)) return false;
      inverseDiagonal_[static_cast<std::size_t>(i)] = 1.0 / d;
    }
    return true;
  }
  void precondition(std::span<const double> r, std::span<double> z) override {
    for (std::size_t i = 0; i < r.size(); ++i)
      z[i] = inverseDiagonal_[i] * r[i];
  }

 private:
  std::vector<double> inverseDiagonal_;
};

class IncompleteCholeskyCG final : public ConjugateGradient {
 public:
  using ConjugateGradient::ConjugateGradient;
  std::string_view name() const override { return "conjugate gradient (incomplete Cholesky)"; }

 protected:
  bool prepare(const Sparse& A) override {
    if (key_.changed(A)) ic_.analyzePattern(A);
    ic_.factorize(A);
    return ic_.info() == Eigen::Success;
  }
  void precondition(std::span<const double> r, std::span<double> z) override {
    const auto n = static_cast<Eigen::Index>(r.size());
    Vector(z.data(), n) = ic_.solve(ConstVector(r.data(), n));  // allocates (Eigen permutes)
  }

 private:
  detail::StructureKey key_;
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> ic_;
};

}  // namespace

std::string_view toString(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::automatic:
      return "automatic";
    case LinearSolverKind::denseLU:
      return "dense LU";
    case LinearSolverKind::sparseLU:
      return "sparse LU";
    case LinearSolverKind::conjugateGradientDiagonal:
      return "conjugate gradient (diagonal)";
    case LinearSolverKind::conjugateGradientIncompleteCholesky:
      return "conjugate gradient (incomplete Cholesky)";
    case LinearSolverKind::gmres:
      return "gmres";
  }
  return "?";
}

std::unique_ptr<LinearSolver> makeLinearSolver(const LinearSolverOptions& options, std::size_t n) {
  LinearSolverKind kind = options.kind;
  if (kind == LinearSolverKind::automatic) {
    kind = n <= options.denseLimit ? LinearSolverKind::denseLU : LinearSolverKind::sparseLU;
  }
  switch (kind) {
    case LinearSolverKind::denseLU:
      return std::make_unique<DenseLU>();
    case LinearSolverKind::sparseLU:
      return std::make_unique<SparseLU>();
    case LinearSolverKind::conjugateGradientDiagonal:
      return std::make_unique<DiagonalCG>(options);
    case LinearSolverKind::gmres:
      throw std::invalid_argument(
          "linear solver gmres is matrix-free: only bdf's Newton iteration uses it");
    default:
      return std::make_unique<IncompleteCholeskyCG>(options);
  }
}

}  // namespace phase
