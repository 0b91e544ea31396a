#pragma once
// Private to src/ode: restarted GMRES(m) (Saad & Schultz 1986; Saad, "Iterative Methods for
// Sparse Linear Systems", algorithm 6.10) with modified Gram–Schmidt and Givens rotations, right
// preconditioned, in the weighted inner product <a, b> = (1/n) sum_i a_i b_i / w_i^2 of the
// error weights w (so the residual it minimises is measured as Newton measures corrections).
// The operator and the preconditioner are given by the caller; every work vector is kept, so
// solve() allocates nothing once resize() was called for n and m.
#include <cstddef>
#include <span>
#include <vector>

namespace phase::detail {

class Gmres {
 public:
  /// A x and z = P^-1 r of the system being solved (P = I for none).
  class Operator {
   public:
    virtual void apply(std::span<const double> v, std::span<double> Av) = 0;
    virtual void precondition(std::span<const double> r, std::span<double> z) = 0;

   protected:
    ~Operator() = default;
  };

  /// Work space for n unknowns and Krylov dimension m (allocates when either changes).
  void resize(std::size_t n, int m);

  /// x ~ A^-1 b from x = 0, until the weighted RMS norm of b - A x is at most `tolerance`, with
  /// at most `restarts` restarts after the first cycle of m iterations. False when it did not
  /// get there (x then holds the last iterate) or broke down on a non-finite number.
  bool solve(Operator& A, std::span<const double> weights, std::span<const double> b,
             std::span<double> x, double tolerance, int restarts);

  /// Iterations (applications of A) of the last solve().
  int iterations() const { return iterations_; }
  /// The weighted residual norm the last solve() ended with.
  double residual() const { return residual_; }

 private:
  double dot(std::span<const double> a, std::span<const double> b) const;
  std::span<double> basis(int j) { return {V_.data() + static_cast<std::size_t>(j) * n_, n_}; }

  std::size_t n_ = 0;
  int m_ = 0;
  std::vector<double> inverseSquaredWeights_;  // 1 / w_i^2 of the current solve
  std::vector<double> V_;                      // m + 1 basis vectors, one after the other
  std::vector<double> H_;  // (m + 1) x m Hessenberg matrix, column j at H_[j (m + 1)]
  std::vector<double> cs_, sn_, g_, y_;
  std::vector<double> w_, z_, r_;  // work vectors
  int iterations_ = 0;
  double residual_ = 0;
};

}  // namespace phase::detail
