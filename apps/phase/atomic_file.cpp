#include "atomic_file.hpp"

#include <signal.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <regex>
#include <string>
#include <system_error>

#include "errors.hpp"

namespace phase::cli {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  temporary_ = path_;
  temporary_ += ".tmp-" + std::to_string(::getpid());
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) {
    throw UsageError("cannot write to output folder '" + path_.parent_path().string() +
                     "': " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void AtomicFile::write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) failed_ = true;
}

void AtomicFile::flush() {
  if (std::fflush(file_) != 0) failed_ = true;
}

void AtomicFile::commit() {
  const bool closeFailed = std::fclose(file_) != 0;
  file_ = nullptr;
  std::error_code error;
  if (failed_ || closeFailed) {
    std::filesystem::remove(temporary_, error);
    throw RunFailure("could not write '" + path_.string() + "' (disk full?)");
  }
  std::filesystem::rename(temporary_, path_, error);
  if (error) {
    std::filesystem::remove(temporary_, error);
    throw RunFailure("could not create '" + path_.string() + "': " + error.message());
  }
}

void prepareOutputFolder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder)) {
    throw UsageError("cannot create output folder '" + folder.string() +
                     "': " + (error ? error.message() : std::string("not a folder")));
  }
  removeLeftovers(folder);
}

bool processMayExist(long pid) {
  if (pid <= 0 || pid != static_cast<long>(static_cast<pid_t>(pid))) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH;
}

std::size_t removeLeftovers(const std::filesystem::path& folder) {
  // The names phase gives its temporary files, with the writer's process id as group 1: the
  // AtomicFiles of `phase run` (a new one in an output folder belongs in this list), and the
  // hidden staging names of the exports and render sinks, which start with a dot.
  static const std::regex kAtomic(
      R"((?:states\.csv|states\.rows|energy\.csv|frames\.npz|frames\.npz\.states)\.tmp-([0-9]{1,10}))");
  static const std::regex kPartial(R"(\..+\.partial-([0-9]{1,10})(\.[A-Za-z0-9]+)?(\.log)?)");
  std::size_t removed = 0;
  std::error_code error;
  std::filesystem::directory_iterator entries(folder, error);
  if (error) return 0;
  for (const auto& entry : entries) {
    const std::string name = entry.path().filename().string();
    std::smatch match;
    const bool atomic = std::regex_match(name, match, kAtomic) && entry.is_regular_file(error);
    if (!atomic && !std::regex_match(name, match, kPartial)) continue;
    if (processMayExist(std::stol(match[1].str()))) continue;
    std::error_code ignored;
    if (std::filesystem::remove_all(entry.path(), ignored) > 0) ++removed;
  }
  return removed;
}

}  // namespace phase::cli
