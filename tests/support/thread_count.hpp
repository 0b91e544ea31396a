#pragma once
// Sets the library's thread count for one scope and puts the old one back, so that a test
// that runs on 1, 2 or 3 threads leaves the next test as it found it.
#include "phase/ode/threads.hpp"

namespace phase::test {

class ThreadCount {
 public:
  explicit ThreadCount(int n) : saved_(threads()) { setThreads(n); }
  ~ThreadCount() { setThreads(saved_); }
  ThreadCount(const ThreadCount&) = delete;
  ThreadCount& operator=(const ThreadCount&) = delete;

 private:
  int saved_;
};

}  // namespace phase::test
