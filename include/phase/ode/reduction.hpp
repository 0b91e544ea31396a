#pragma once
/// \file
/// Reductions over a state that is split among processes (MPI ranks), in the manner of
/// SUNDIALS' parallel N_Vector or PETSc's Vec: each process holds its slice of X, and what a
/// method computes from the whole state (an error norm, a dot product, a finiteness check)
/// must be summed over the slices so that every process takes the same decision.
///
/// A system whose state is split offers a Reduction (found with dynamic_cast, like StateView).
/// integrate() installs it for the run (ReductionScope), and then every reduction in
/// algebra.hpp (weightedSquareSum, dotProduct, allFinite) and every RMS norm (globalCount) is
/// global. The solver side knows nothing of MPI: the implementation lives in phase::mpi.

#include <cstddef>
#include <span>

namespace phase {

class Reduction {
 public:
  virtual ~Reduction() = default;
  /// Replaces every value by its sum over all processes (element-wise). Collective: every
  /// process calls it, with as many values, in the same order of calls.
  virtual void sumOverProcesses(std::span<double> values) const = 0;
  /// The maximum of `value` over all processes. Collective.
  virtual double maxOverProcesses(double value) const = 0;
  /// True when `value` is true on every process. Collective.
  virtual bool allProcesses(bool value) const = 0;
};

/// The reduction in effect on this thread (integrate() of a split system), or null: one
/// process, and every global* function below is the identity.
const Reduction* activeReduction();

/// Installs `reduction` (may be null) on this thread for its lifetime, restoring the previous
/// one after.
class ReductionScope {
 public:
  explicit ReductionScope(const Reduction* reduction);
  ~ReductionScope();
  ReductionScope(const ReductionScope&) = delete;
  ReductionScope& operator=(const ReductionScope&) = delete;

 private:
  const Reduction* previous_;
};

/// Sum over processes of a local partial sum (the identity without a reduction).
double globalSum(double local);
/// Sums over processes, element-wise and in one message.
void globalSums(std::span<double> local);
/// Maximum over processes.
double globalMax(double local);
/// Logical and over processes.
bool globalAll(bool local);
/// The global number of components (an RMS norm divides by it): the sum of the local counts.
double globalCount(std::size_t localCount);

}  // namespace phase
