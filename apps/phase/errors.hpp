#pragma once
// How the command line reports failure: bad input exits 2, a run that failed exits 1.
#include <stdexcept>

namespace phase::cli {

/// The user asked for something invalid (exit code 2); nothing has been written. Empty: exit
/// silently, as for RunFailure.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The simulation itself failed, e.g. diverged (exit code 1); nothing has been written. An
/// empty message exits 1 silently: the failure was reported elsewhere (rank 0 under mpirun).
struct RunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

}  // namespace phase::cli
