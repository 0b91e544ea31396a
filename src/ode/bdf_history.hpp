#pragma once
// Private to src/ode: the history of bdf, backward differences on an equally spaced grid, as
// in Shampine & Reichelt, "The MATLAB ODE Suite" (1997), section 2.3 (ode15s), and SciPy's BDF.
// Row 0 is y_n, row j the j-th backward difference of the solution at spacing h; rows k + 1
// and k + 2 keep the last corrections, from which the error estimates of orders k +- 1 come.
// When h changes, the differences are re-sampled onto the new grid (the quasi-constant step
// size form), so every step uses the constant-step formula of its order.
#include <cstddef>
#include <span>
#include <vector>

namespace phase::detail {

class BackwardDifferences {
 public:
  static constexpr int kMaxOrder = 5;
  static constexpr int kRows = kMaxOrder + 3;

  /// Allocates for n components; the history is then empty.
  void resize(std::size_t n);
  std::size_t dimension() const { return n_; }

  std::span<double> row(int j) { return {d_.data() + static_cast<std::size_t>(j) * n_, n_}; }
  std::span<const double> row(int j) const {
    return {d_.data() + static_cast<std::size_t>(j) * n_, n_};
  }

  /// Row 0 = y, row 1 = h f, the others zero: the start of an order-1 history.
  void start(std::span<const double> y, std::span<const double> f, double h);

  /// Re-samples rows 0..order onto a grid of spacing factor * h (Shampine & Reichelt's
  /// D <- (R U)^T D; row 0 does not change).
  void rescale(int order, double factor);

  /// After an accepted step of this order with correction d (y_new = prediction + d):
  /// rows k+2 = d - row k+1, k+1 = d, then rows k..0 accumulate, row 0 set to yNew.
  void update(int order, std::span<const double> d, std::span<const double> yNew);

  /// The interpolating polynomial of rows 0..order (after update()) at tau, for a last
  /// point tn and spacing h.
  void interpolate(int order, double tn, double h, double tau, std::span<double> out) const;

 private:
  std::size_t n_ = 0;
  std::vector<double> d_, work_;
};

}  // namespace phase::detail
