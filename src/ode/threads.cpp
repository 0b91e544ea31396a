#include "phase/ode/threads.hpp"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace phase {
namespace {

std::atomic<int>& threadSetting() {
  static std::atomic<int> setting{hardwareThreads()};
  return setting;
}

}  // namespace

int hardwareThreads() {
#if defined(_OPENMP)
  return std::max(1, omp_get_num_procs());
#else
  return 1;
#endif
}

void setThreads(int n) {
  if (n < 1) {
    throw std::invalid_argument("threads must be a whole number >= 1, got " + std::to_string(n));
  }
  threadSetting().store(n, std::memory_order_relaxed);
}

int threads() {
  return threadSetting().load(std::memory_order_relaxed);
}

std::size_t chunkCount(std::size_t n, std::size_t grain) {
  if (grain == 0) grain = 1;
  return std::clamp<std::size_t>(n / grain, 1, kMaxChunks);
}

namespace detail {

void runChunks(std::size_t chunks, ChunkFunction fn, void* context) {
  const int n = threads();
#if defined(_OPENMP)
  // Chunks are fixed by the loop, so whatever thread runs a chunk, it computes the same numbers.
  if (n > 1 && chunks > 1 && !omp_in_parallel()) {
    const auto count = static_cast<long>(chunks);
#pragma omp parallel for schedule(static) num_threads(n)
    for (long c = 0; c < count; ++c)
      fn(context, static_cast<std::size_t>(c));
    return;
  }
#else
  (void)n;
#endif
  for (std::size_t c = 0; c < chunks; ++c)
    fn(context, c);
}

}  // namespace detail
}  // namespace phase
