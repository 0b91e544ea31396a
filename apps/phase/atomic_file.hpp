#pragma once
// A file that appears under its name only when complete: written to a temporary name in the
// same folder and renamed on commit(); removed if never committed.
#include <cstdio>
#include <filesystem>
#include <string_view>

namespace phase::cli {

class AtomicFile {
 public:
  /// Opens a temporary file beside `path`; throws UsageError if the folder cannot be written.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view text);
  /// Flushes, closes and renames onto the final path; throws RunFailure on an I/O error.
  void commit();
  const std::filesystem::path& path() const { return path_; }
  /// Pushes what was written so far to the temporary file, which can then be read back.
  void flush();
  const std::filesystem::path& temporaryPath() const { return temporary_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path temporary_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

/// Creates `folder` (and parents) or throws UsageError naming it and why; then removes what
/// runs killed there left behind (removeLeftovers).
void prepareOutputFolder(const std::filesystem::path& folder);

/// Removes from `folder` the temporary files and folders that phase writes while it runs and
/// that a killed run (SIGKILL, power cut) left behind: `NAME.tmp-PID` of the AtomicFiles of
/// `phase run` (NAME: states.csv, states.rows, energy.csv, frames.npz[.states]), the export
/// staging folders `.FORMAT.partial-PID` and the render sinks' `.NAME.partial-PID[.EXT][.log]`,
/// each only when process PID no longer exists, so a run still writing there keeps its own.
/// Nothing else is touched. Returns how many entries it removed.
std::size_t removeLeftovers(const std::filesystem::path& folder);

/// True unless process `pid` is known not to exist (kill(pid, 0) fails with ESRCH).
bool processMayExist(long pid);

}  // namespace phase::cli
