#pragma once
// The progress line of `phase run`, `render` and `compare`: simulated time, percentage, speed as
// a multiple of real time and the time left, redrawn in place on stderr when it is a terminal
// (at most ten times a second), cleared when the run ends; and the up-front warning for a run
// that plans more steps than a run may take.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

namespace phase {
struct Scene;
}

namespace phase::cli {

/// Where progress goes, decided once by runCli: `err` is stderr; `terminal` is true when it is
/// one; `quiet` (--quiet) silences the line and the warning.
struct ProgressOptions {
  std::ostream* err = nullptr;
  bool terminal = false;
  bool quiet = false;
  int columns = 0;  ///< the terminal's width (0: unknown); a longer line is cut to fit
};

/// The options for stderr itself: a terminal when isatty(2), its width from the terminal.
ProgressOptions stderrProgress(std::ostream& err);

/// Adds --quiet,-q to `command`.
void addQuietFlag(CLI::App& command, bool& quiet);

/// Seconds on a monotonic clock; tests pass a fake one.
using Clock = std::function<double()>;
double steadySeconds();

/// A span of wall time, rounded to what a person reads: "0.4 s", "12 s", "3 min 20 s",
/// "2 h 05 min", "3.2 days", "950 years".
std::string formatDuration(double seconds);

/// One progress line: "LABEL t = 1.25 s of 5 s  25.0%  2.1x real time  about 4 s left".
/// `elapsed`: wall seconds since the run started (no speed or time left while it or t is 0).
/// `toLimit` >= 0: the run will stop at the step limit that many wall seconds from now, which
/// the line says instead of the time left.
std::string progressLine(const std::string& label, double t, double duration, double elapsed,
                         double toLimit = -1);

/// The steps a scene plans: duration / dt where it steps at a fixed step (a fixed-step method,
/// or any method where colliders or emitters act); 0 where an adaptive method picks its steps.
double plannedSteps(const Scene& scene);

class Progress {
 public:
  Progress(const ProgressOptions& options, Clock clock = steadySeconds);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// A new run of `duration` simulated seconds; `label` starts the line ("rk4 (3/22)").
  /// `planned` steps (0: unknown) beyond `limit` are announced at once, and, once the first
  /// steps have been timed, with the wall time they take.
  void start(std::string label, double duration, double planned = 0, std::uint64_t limit = 0);
  /// After every step (or frame) at simulated time t: reads the clock only every stride-th
  /// call, the stride adapting so that the clock is read about a hundred times a second.
  void step(double t) {
    if (++sinceCheck_ >= stride_) check(t);
  }
  /// Clears the line, e.g. before other output to the terminal; the next check redraws it.
  void clear();

 private:
  void check(double t);
  void draw(const std::string& line);
  void announceEstimate(double now);

  ProgressOptions options_;
  Clock clock_;
  std::string label_;
  double duration_ = 0, begin_ = 0, lastCheck_ = 0, lastDraw_ = -1;
  double planned_ = 0;
  std::uint64_t limit_ = 0, steps_ = 0, sinceCheck_ = 0, stride_ = 1;
  bool estimatePending_ = false;
  std::size_t shown_ = 0;  // characters of the line now on the terminal
};

}  // namespace phase::cli
