#include "atomic_file.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstring>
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
}

}  // namespace phase::cli
