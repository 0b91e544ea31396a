#pragma once
// A child process (ffmpeg, gnuplot) started without a shell, so that no path needs quoting:
// its standard input optionally a pipe we write into, its output and errors into a log file.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace phase::cli {

/// True when `program` is an executable on PATH.
bool onPath(const std::string& program);

class Subprocess {
 public:
  /// Starts argv[0] (looked up on PATH) in `workingDir` (empty: ours). Throws RunFailure when
  /// it cannot be started.
  Subprocess(const std::vector<std::string>& argv, const std::filesystem::path& logFile,
             bool pipeInput, const std::filesystem::path& workingDir = {});
  /// Kills and reaps the process if wait() was never called.
  ~Subprocess();
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  /// Writes to its standard input; false once it has stopped reading (it exited).
  bool write(const void* data, std::size_t size);
  /// Closes its input and waits: the exit status, or 128 + signal when a signal ended it.
  int wait();

 private:
  int pid_ = -1;
  int input_ = -1;
};

/// The last non-empty line of a text file (a tool's log), or "" when there is none.
std::string lastLine(const std::filesystem::path& file);

}  // namespace phase::cli
