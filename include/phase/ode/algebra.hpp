#pragma once
/// \file
/// Vector algebra kept apart from the methods (as in Boost.Odeint): the one kernel a
/// Runge–Kutta stage needs, out = base + sum_j coeff_j * vec_j, in a single fused pass.

#include <cstddef>
#include <span>

namespace phase {

/// One term coeff * vec of a linear combination; vec points at n contiguous doubles.
struct Term {
  double coeff;
  const double* vec;
};

/// out[i] = base[i] + sum_j terms[j].coeff * terms[j].vec[i] for i < n, in one pass over memory
/// (the cost of a stage is memory traffic, so terms are fused rather than added one by one),
/// shared among threads for long vectors (threads.hpp).
/// `out` may be the same array as `base`; it must not overlap any term's vector.
void linearCombination(double* out, const double* base, std::span<const Term> terms, std::size_t n);

/// to = from (same sizes), shared among threads for long vectors.
void copyVector(std::span<const double> from, std::span<double> to);

/// sum_i (error_i / scale_i)^2, in fixed chunks (threads.hpp): the same for every thread count.
double weightedSquareSum(std::span<const double> error, std::span<const double> scale);

/// sqrt(mean_i (error_i / scale_i)^2), the mean over the global dimension when the state is
/// split among processes (reduction.hpp: one reduction for the sum and the count); 0 for n = 0.
double weightedRmsNorm(std::span<const double> error, std::span<const double> scale);

/// sum_i x_i y_i, in fixed chunks (threads.hpp): the same for every thread count.
double dotProduct(std::span<const double> x, std::span<const double> y);

/// True when every one of the n values is finite (no NaN, no infinity).
bool allFinite(std::span<const double> values);

}  // namespace phase
