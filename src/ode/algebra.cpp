#include "phase/ode/algebra.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace phase {
namespace {

// Vectors at least this large (bytes) are written with streaming stores: they do not fit in
// the cache anyway, and a streaming store skips reading each cache line before writing it,
// which otherwise costs a third of a stage's memory traffic.
constexpr std::size_t kStreamingBytes = std::size_t{16} << 20;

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
void combineFixed(double* out, const double* base, const Term* terms, std::size_t n) {
  const Combination<K> f(base, terms);
  std::size_t i = 0;
#if defined(__SSE2__)
  if (n * sizeof(double) >= kStreamingBytes) {
    for (; i < n && (reinterpret_cast<std::uintptr_t>(out + i) & 15) != 0; ++i)
      out[i] = f.at(i);
    for (; i + 2 <= n; i += 2)
      _mm_stream_pd(out + i, _mm_set_pd(f.at(i + 1), f.at(i)));
    for (; i < n; ++i)
      out[i] = f.at(i);
    _mm_sfence();  // the streamed stores are visible before anyone reads `out`
    return;
  }
#endif
  // out[i] depends on element i of the inputs alone, and out is either base itself or
  // disjoint from every input: no dependence between iterations, whatever the compiler fears.
#if defined(__GNUC__) && !defined(__clang__)  // clang vectorises it without being told
#pragma GCC ivdep
#endif
  for (; i < n; ++i)
    out[i] = f.at(i);
}

void combineUpTo8(double* out, const double* base, const Term* terms, std::size_t k,
                  std::size_t n) {
  switch (k) {
    case 1:
      return combineFixed<1>(out, base, terms, n);
    case 2:
      return combineFixed<2>(out, base, terms, n);
    case 3:
      return combineFixed<3>(out, base, terms, n);
    case 4:
      return combineFixed<4>(out, base, terms, n);
    case 5:
      return combineFixed<5>(out, base, terms, n);
    case 6:
      return combineFixed<6>(out, base, terms, n);
    case 7:
      return combineFixed<7>(out, base, terms, n);
    default:
      return combineFixed<8>(out, base, terms, n);
  }
}

}  // namespace

void linearCombination(double* out, const double* base, std::span<const Term> terms,
                       std::size_t n) {
  if (terms.empty()) {
    if (out != base) {
      for (std::size_t i = 0; i < n; ++i)
        out[i] = base[i];
    }
    return;
  }
  // Eight terms per pass; a method with more stages (dop853 has 12) takes a second pass that
  // adds to the partial result.
  std::size_t done = 0;
  while (done < terms.size()) {
    const std::size_t k = std::min<std::size_t>(8, terms.size() - done);
    combineUpTo8(out, done == 0 ? base : out, terms.data() + done, k, n);
    done += k;
  }
}

bool allFinite(std::span<const double> values) {
  // Summing multiplies by zero: x * 0 is NaN exactly when x is NaN or infinite, and one pass
  // with no branch is faster than testing each value.
  double probe = 0;
  for (double x : values)
    probe += x * 0.0;
  return probe == 0.0;
}

}  // namespace phase
