#pragma once
/// \file
/// The thread count of the library, and the one way its loops run in parallel.
///
/// Loops are cut into chunks whose boundaries depend on the loop's length alone, never on the
/// number of threads, and a reduction sums its per-chunk partials in chunk order on one thread.
/// Results are therefore bit-identical for every thread count. A loop too short to be worth
/// sharing is one chunk and runs on the calling thread, as it always did.
///
/// The pool is the library's own (src/ode/threads.cpp; docs/architecture.md says why not
/// OpenMP): the calling thread and threads() - 1 workers claim the chunks one by one, so a
/// worker that a busy machine has not scheduled yet never holds a loop up.

#include <cstddef>
#include <type_traits>
#include <utility>

namespace phase {

/// Sets how many threads the library's loops use from now on; n >= 1, else
/// std::invalid_argument. The default is every core (hardwareThreads()).
void setThreads(int n);

/// The number of threads the library's loops use.
int threads();

/// The machine's hardware threads (std::thread::hardware_concurrency, at least 1): the default
/// of setThreads.
int hardwareThreads();

/// At most this many chunks per loop, so that reductions keep their partials on the stack.
inline constexpr std::size_t kMaxChunks = 256;

/// The number of chunks of a loop over n items with at least `grain` items per chunk: 1 when
/// n < 2 grain, at most kMaxChunks. Depends on n and grain only.
std::size_t chunkCount(std::size_t n, std::size_t grain);

/// [begin, end) of chunk c of `chunks` over n items (contiguous, in order, sizes differ by 1).
inline std::pair<std::size_t, std::size_t> chunkRange(std::size_t n, std::size_t chunks,
                                                      std::size_t c) {
  return {n * c / chunks, n * (c + 1) / chunks};
}

namespace detail {
using ChunkFunction = void (*)(void* context, std::size_t chunk);
/// Calls fn(context, c) for c < chunks, on threads() threads when chunks > 1. Allocates
/// nothing after the pool's first use. fn must not throw.
void runChunks(std::size_t chunks, ChunkFunction fn, void* context);
}  // namespace detail

/// body(begin, end) over the chunks of [0, n), each at least `grain` items (see chunkCount),
/// on several threads when there is more than one chunk. body must not throw, and chunks must
/// not write to the same memory.
template <class Body>
void parallelFor(std::size_t n, std::size_t grain, Body&& body) {
  const std::size_t chunks = chunkCount(n, grain);
  if (chunks == 1) {
    if (n > 0) body(std::size_t{0}, n);
    return;
  }
  struct Context {
    std::remove_reference_t<Body>* body;
    std::size_t n, chunks;
  } context{&body, n, chunks};
  detail::runChunks(
      chunks,
      [](void* p, std::size_t c) {
        auto* ctx = static_cast<Context*>(p);
        const auto [begin, end] = chunkRange(ctx->n, ctx->chunks, c);
        (*ctx->body)(begin, end);
      },
      &context);
}

/// The sum of partial(begin, end) over the chunks of [0, n) (see parallelFor), added in chunk
/// order: the same number for every thread count. For n < 2 grain it is partial(0, n).
template <class Partial>
double parallelSum(std::size_t n, std::size_t grain, Partial&& partial) {
  const std::size_t chunks = chunkCount(n, grain);
  if (chunks == 1) return n > 0 ? partial(std::size_t{0}, n) : 0.0;
  double sums[kMaxChunks];
  struct Context {
    std::remove_reference_t<Partial>* partial;
    double* sums;
    std::size_t n, chunks;
  } context{&partial, sums, n, chunks};
  detail::runChunks(
      chunks,
      [](void* p, std::size_t c) {
        auto* ctx = static_cast<Context*>(p);
        const auto [begin, end] = chunkRange(ctx->n, ctx->chunks, c);
        ctx->sums[c] = (*ctx->partial)(begin, end);
      },
      &context);
  double sum = 0;
  for (std::size_t c = 0; c < chunks; ++c)
    sum += sums[c];
  return sum;
}

}  // namespace phase
