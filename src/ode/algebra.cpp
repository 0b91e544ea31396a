#include "phase/ode/algebra.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "phase/ode/reduction.hpp"
#include "phase/ode/threads.hpp"

namespace phase {
namespace {

// Vectors at least this large (bytes) are written with streaming stores: they do not fit in
// the cache anyway, and a streaming store skips reading each cache line before writing it,
// which otherwise costs a third of a stage's memory traffic.
constexpr std::size_t kStreamingBytes = std::size_t{16} << 20;

// Elements per chunk of a parallel vector operation: below twice this a vector is one chunk,
// on the calling thread (sharing out a few microseconds of work costs more than it saves).
constexpr std::size_t kGrain = 8192;

// K terms at once: with K a compile-time constant the inner sum unrolls and the loop
// vectorises.
template <std::size_t K>
struct Combination {
  std::array<double, K> c;
  std::array<const double*, K> v;
  const double* base;

  Combination(const double* b, const Term* terms) : base(b) {
    for (std::size_t j = 0; j < K; ++j) {
      c[j] = terms[j].coeff;
      v[j] = terms[j].vec;
    }
  }
  double at(std::size_t i) const {
    double sum = base[i];
    for (std::size_t j = 0; j < K; ++j)
      sum += c[j] * v[j][i];
    return sum;
  }
};

template <std::size_t K>
void combineFixed(double* out, const double* base, const Term* terms, std::size_t begin,
                  std::size_t n, bool streaming) {
  const Combination<K> f(base, terms);
  std::size_t i = begin;
#if defined(__SSE2__)
  if (streaming) {
    for (; i < n && (reinterpret_cast<std::uintptr_t>(out + i) & 15) != 0; ++i)
      out[i] = f.at(i);
    for (; i + 2 <= n; i += 2)
      _mm_stream_pd(out + i, _mm_set_pd(f.at(i + 1), f.at(i)));
    for (; i < n; ++i)
      out[i] = f.at(i);
    _mm_sfence();  // the streamed stores are visible before anyone reads `out`
    return;
  }
#else
  (void)streaming;
#endif
  // out[i] depends on element i of the inputs alone, and out is either base itself or
  // disjoint from every input: no dependence between iterations, whatever the compiler fears.
#if defined(__GNUC__) && !defined(__clang__)  // clang vectorises it without being told
#pragma GCC ivdep
#endif
  for (; i < n; ++i)
    out[i] = f.at(i);
}

// Elements [begin, n) of the combination of k <= 8 terms.
void combineUpTo8(double* out, const double* base, const Term* terms, std::size_t k,
                  std::size_t begin, std::size_t n, bool streaming) {
  switch (k) {
    case 1:
      return combineFixed<1>(out, base, terms, begin, n, streaming);
    case 2:
      return combineFixed<2>(out, base, terms, begin, n, streaming);
    case 3:
      return combineFixed<3>(out, base, terms, begin, n, streaming);
    case 4:
      return combineFixed<4>(out, base, terms, begin, n, streaming);
    case 5:
      return combineFixed<5>(out, base, terms, begin, n, streaming);
    case 6:
      return combineFixed<6>(out, base, terms, begin, n, streaming);
    case 7:
      return combineFixed<7>(out, base, terms, begin, n, streaming);
    default:
      return combineFixed<8>(out, base, terms, begin, n, streaming);
  }
}

}  // namespace

void linearCombination(double* out, const double* base, std::span<const Term> terms,
                       std::size_t n) {
  if (terms.empty()) {
    if (out != base) {
      parallelFor(n, kGrain, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i)
          out[i] = base[i];
      });
    }
    return;
  }
  // Each element depends on the same element of the inputs alone, so chunks are independent.
  const bool streaming = n * sizeof(double) >= kStreamingBytes;
  parallelFor(n, kGrain, [&](std::size_t begin, std::size_t end) {
    // Eight terms per pass; a method with more stages (dop853 has 12) takes a second pass that
    // adds to the partial result.
    std::size_t done = 0;
    while (done < terms.size()) {
      const std::size_t k = std::min<std::size_t>(8, terms.size() - done);
      combineUpTo8(out, done == 0 ? base : out, terms.data() + done, k, begin, end, streaming);
      done += k;
    }
  });
}

void copyVector(std::span<const double> from, std::span<double> to) {
  parallelFor(from.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      to[i] = from[i];
  });
}

namespace {
double localWeightedSquareSum(std::span<const double> error, std::span<const double> scale) {
  return parallelSum(error.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    double sum = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const double r = error[i] / scale[i];
      sum += r * r;
    }
    return sum;
  });
}
}  // namespace

// The reductions below are global over processes when a split system's run installed its
// Reduction (reduction.hpp); otherwise globalSum/globalSums/globalAll are the identity.
double weightedSquareSum(std::span<const double> error, std::span<const double> scale) {
  return globalSum(localWeightedSquareSum(error, scale));
}

double weightedRmsNorm(std::span<const double> error, std::span<const double> scale) {
  // The sum and the dimension in one reduction: one message per step's error test, not two.
  double sumAndCount[2] = {localWeightedSquareSum(error, scale), static_cast<double>(error.size())};
  globalSums(sumAndCount);
  return sumAndCount[1] == 0 ? 0.0 : std::sqrt(sumAndCount[0] / sumAndCount[1]);
}

double dotProduct(std::span<const double> x, std::span<const double> y) {
  return globalSum(parallelSum(x.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    double sum = 0;
    for (std::size_t i = begin; i < end; ++i)
      sum += x[i] * y[i];
    return sum;
  }));
}

bool allFinite(std::span<const double> values) {
  // Summing multiplies by zero: x * 0 is NaN exactly when x is NaN or infinite, and one pass
  // with no branch is faster than testing each value.
  const double probe = parallelSum(values.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    double sum = 0;
    for (std::size_t i = begin; i < end; ++i)
      sum += values[i] * 0.0;
    return sum;
  });
  return globalAll(probe == 0.0);
}

}  // namespace phase
