#include "phase/ode/reduction.hpp"

namespace phase {
namespace {

// One per thread: a run on one thread never reduces another thread's run, and the pool's
// workers (threads.hpp) compute partial sums only; the calling thread combines them.
thread_local const Reduction* active = nullptr;

}  // namespace

const Reduction* activeReduction() {
  return active;
}

ReductionScope::ReductionScope(const Reduction* reduction) : previous_(active) {
  active = reduction;
}

ReductionScope::~ReductionScope() {
  active = previous_;
}

double globalSum(double local) {
  if (active == nullptr) return local;
  active->sumOverProcesses(std::span<double>(&local, 1));
  return local;
}

void globalSums(std::span<double> local) {
  if (active != nullptr) active->sumOverProcesses(local);
}

double globalMax(double local) {
  return active == nullptr ? local : active->maxOverProcesses(local);
}

bool globalAll(bool local) {
  return active == nullptr ? local : active->allProcesses(local);
}

double globalCount(std::size_t localCount) {
  return globalSum(static_cast<double>(localCount));
}

}  // namespace phase
