#include "phase/ode/threads.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace phase {
namespace {

std::atomic<int>& threadSetting() {
  static std::atomic<int> setting{hardwareThreads()};
  return setting;
}

void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

/// The library's workers. A loop's chunks are claimed one at a time from a shared ticket by the
/// calling thread and by whichever workers are awake, so the caller never waits for a worker
/// that has not started: on a busy machine, where a worker may not get a core for milliseconds,
/// the caller runs the chunks itself and waits only for chunks a worker has begun. (OpenMP's
/// fork-join waits for every thread of the team at the end of each loop: with other programs on
/// the cores, a String of 3,000 particles ran 15 times slower on 2 threads than on 1.) Idle
/// workers spin briefly, then sleep on an atomic wait.
///
/// Which thread runs a chunk changes nothing: chunks are fixed by the loop (threads.hpp).
class Pool {
 public:
  /// Never destroyed: the workers sleep until the process ends (joining them at exit would
  /// hang in a child of fork(), which has the pool but not its threads).
  static Pool& instance() {
    static Pool* pool = new Pool;
    return *pool;
  }

  /// Runs fn(context, c) for c < chunks with up to `helpers` workers beside the caller.
  void run(std::size_t chunks, detail::ChunkFunction fn, void* context, int helpers) {
    if (insideChunk_) {  // a loop inside a chunk
      runInline(chunks, fn, context);
      return;
    }
    std::unique_lock lock(callerMutex_, std::try_to_lock);
    if (!lock.owns_lock()) {  // another thread's loop is running
      runInline(chunks, fn, context);
      return;
    }
    grow(helpers);
    fn_.store(fn, std::memory_order_relaxed);
    context_.store(context, std::memory_order_relaxed);
    helpers_.store(helpers, std::memory_order_relaxed);
    done_.store(0, std::memory_order_relaxed);
    // The ticket holds the loop's generation, its chunk count and the next chunk. A claim
    // succeeds only on an unfinished loop, and the fields above change only once a loop is
    // finished: so a worker whose claim succeeds read this loop's fields, never a mix.
    const std::uint64_t generation = (ticket_.load(std::memory_order_relaxed) >> 32) + 1;
    ticket_.store(generation << 32 | std::uint64_t{chunks} << 16, std::memory_order_release);
    epoch_.fetch_add(1, std::memory_order_release);
    epoch_.notify_all();
    insideChunk_ = true;
    std::size_t mine = 0;
    for (std::size_t c; claim(generation, c);) {
      fn(context, c);
      ++mine;
    }
    insideChunk_ = false;
    // Wait for the chunks that workers claimed: they are running now.
    if (done_.fetch_add(mine, std::memory_order_acq_rel) + mine != chunks) {
      for (int spin = 0; done_.load(std::memory_order_acquire) != chunks; ++spin) {
        if (spin < 1000) {
          cpuRelax();
        } else {
          std::this_thread::yield();  // the worker may be waiting for this core
        }
      }
    }
  }

 private:
  static void runInline(std::size_t chunks, detail::ChunkFunction fn, void* context) {
    for (std::size_t c = 0; c < chunks; ++c)
      fn(context, c);
  }

  /// Claims the next chunk of loop `generation`; false when none is left or the loop is over.
  bool claim(std::uint64_t generation, std::size_t& chunk) {
    std::uint64_t ticket = ticket_.load(std::memory_order_acquire);
    for (;;) {
      if ((ticket >> 32) != generation) return false;
      const std::size_t chunks = (ticket >> 16) & 0xffffu, next = ticket & 0xffffu;
      if (next >= chunks) return false;
      if (ticket_.compare_exchange_weak(ticket, ticket + 1, std::memory_order_acq_rel,
                                        std::memory_order_acquire)) {
        chunk = next;
        return true;
      }
    }
  }

  void grow(int helpers) {
    while (static_cast<int>(workers_.size()) < helpers) {
      const int index = static_cast<int>(workers_.size());
      workers_.emplace_back([this, index] { work(index); });
    }
  }

  void work(int index) {
    insideChunk_ = true;  // a loop inside a chunk runs on the worker itself
    std::uint32_t seen = epoch_.load(std::memory_order_acquire);
    for (;;) {
      // Spin a little (the next loop of a step usually follows within microseconds), then sleep.
      std::uint32_t now = epoch_.load(std::memory_order_acquire);
      for (int spin = 0; now == seen && spin < 1000; ++spin) {
        cpuRelax();
        now = epoch_.load(std::memory_order_acquire);
      }
      if (now == seen) {
        epoch_.wait(seen, std::memory_order_acquire);
        continue;
      }
      seen = now;
      const std::uint64_t generation = ticket_.load(std::memory_order_acquire) >> 32;
      if (index >= helpers_.load(std::memory_order_relaxed)) continue;
      const auto fn = fn_.load(std::memory_order_relaxed);
      void* context = context_.load(std::memory_order_relaxed);
      // fn and context belong to `generation` if a claim on it succeeds (see run()).
      std::size_t mine = 0;
      for (std::size_t c; claim(generation, c);) {
        fn(context, c);
        ++mine;
      }
      if (mine > 0) done_.fetch_add(mine, std::memory_order_acq_rel);
    }
  }

  std::mutex callerMutex_;
  std::vector<std::thread> workers_;
  std::atomic<std::uint32_t> epoch_{0};   // bumped for each loop; idle workers wait on it
  std::atomic<std::uint64_t> ticket_{0};  // generation << 32 | chunks << 16 | next chunk
  std::atomic<detail::ChunkFunction> fn_{nullptr};
  std::atomic<void*> context_{nullptr};
  std::atomic<std::size_t> done_{0};
  std::atomic<int> helpers_{0};
  static thread_local bool insideChunk_;
};

thread_local bool Pool::insideChunk_ = false;

}  // namespace

int hardwareThreads() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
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
  if (n > 1 && chunks > 1) {
    Pool::instance().run(chunks, fn, context, std::min<int>(n, static_cast<int>(chunks)) - 1);
    return;
  }
  for (std::size_t c = 0; c < chunks; ++c)
    fn(context, c);
}

}  // namespace detail
}  // namespace phase
