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

/// Creates `folder` (and parents) or throws UsageError naming it and why.
void prepareOutputFolder(const std::filesystem::path& folder);

}  // namespace phase::cli
