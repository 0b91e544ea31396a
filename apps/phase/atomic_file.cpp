#include "atomic_file.hpp"

#include <signal.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <string>
#include <string_view>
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
  if (text.empty()) return;  // an empty view's data() may be null, which fwrite must not get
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

namespace {

// Names are matched by hand rather than with std::regex: GCC 12's <regex> trips
// -Wmaybe-uninitialized (an error here) in the sanitizer build.

bool allOf(std::string_view s, bool (*pred)(char)) {
  return std::all_of(s.begin(), s.end(), pred);
}
bool isDigit(char c) {
  return c >= '0' && c <= '9';
}
bool isAlnum(char c) {
  return isDigit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

/// The process id that `digits` spells (1 to 10 decimal digits), or -1.
long pidOf(std::string_view digits) {
  if (digits.empty() || digits.size() > 10 || !allOf(digits, isDigit)) return -1;
  return std::stol(std::string(digits));
}

/// `NAME.tmp-PID` for the AtomicFiles of `phase run` (a new one in an output folder belongs in
/// this list): the PID, or -1.
long atomicPid(std::string_view name) {
  static constexpr std::array<std::string_view, 5> kNames = {
      "states.csv", "states.rows", "energy.csv", "frames.npz", "frames.npz.states"};
  for (std::string_view base : kNames) {
    if (name.size() > base.size() + 5 && name.substr(0, base.size()) == base &&
        name.substr(base.size(), 5) == ".tmp-") {
      return pidOf(name.substr(base.size() + 5));
    }
  }
  return -1;
}

/// The hidden staging names of the exports and render sinks, `.STEM.partial-PID[.EXT][.log]`:
/// the PID, or -1.
long partialPid(std::string_view name) {
  constexpr std::string_view kMark = ".partial-";
  if (name.empty() || name[0] != '.') return -1;
  for (auto at = name.find(kMark, 2); at != std::string_view::npos; at = name.find(kMark, at + 1)) {
    std::string_view rest = name.substr(at + kMark.size());
    const std::size_t digits = std::find_if_not(rest.begin(), rest.end(), isDigit) - rest.begin();
    std::string_view tail = rest.substr(digits);
    if (tail.size() > 4 && tail.substr(tail.size() - 4) == ".log") tail.remove_suffix(4);
    const bool tailOk = tail.empty() || tail == ".log" ||
                        (tail.size() >= 2 && tail[0] == '.' && allOf(tail.substr(1), isAlnum));
    if (tailOk) {
      const long pid = pidOf(rest.substr(0, digits));
      if (pid >= 0) return pid;
    }
  }
  return -1;
}

}  // namespace

std::size_t removeLeftovers(const std::filesystem::path& folder) {
  std::size_t removed = 0;
  std::error_code error;
  std::filesystem::directory_iterator entries(folder, error);
  if (error) return 0;
  for (const auto& entry : entries) {
    const std::string name = entry.path().filename().string();
    long pid = entry.is_regular_file(error) ? atomicPid(name) : -1;
    if (pid < 0) pid = partialPid(name);
    if (pid < 0 || processMayExist(pid)) continue;
    std::error_code ignored;
    if (std::filesystem::remove_all(entry.path(), ignored) > 0) ++removed;
  }
  return removed;
}

}  // namespace phase::cli
