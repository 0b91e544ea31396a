#include "state_recorder.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <iterator>
#include <stdexcept>

namespace phase::viewer {

StateRecorder::StateRecorder(std::string path) : path_(std::move(path)) {
  if (path_.empty()) return;
  partial_ = fmt::format("{}.partial-{}", path_, ::getpid());
  file_ = std::fopen(partial_.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::invalid_argument(
        fmt::format("--record-states: cannot write '{}': {}", path_, std::strerror(errno)));
  }
}

StateRecorder::~StateRecorder() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  std::remove(partial_.c_str());
}

void StateRecorder::frame(double t, std::span<const double> X) {
  if (file_ == nullptr) return;
  std::string row;
  if (!headed_) {
    row = "t";
    for (std::size_t i = 0; i < X.size(); ++i)
      fmt::format_to(std::back_inserter(row), ",X{}", i);
    row.push_back('\n');
    headed_ = true;
  }
  fmt::format_to(std::back_inserter(row), "{}", t);
  for (double v : X)
    fmt::format_to(std::back_inserter(row), ",{}", v);
  row.push_back('\n');
  if (std::fwrite(row.data(), 1, row.size(), file_) != row.size()) failed_ = true;
}

void StateRecorder::commit() {
  if (file_ == nullptr) return;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !closed || std::rename(partial_.c_str(), path_.c_str()) != 0) {
    std::remove(partial_.c_str());
    throw std::runtime_error("--record-states: could not write '" + path_ + "'");
  }
}

}  // namespace phase::viewer
