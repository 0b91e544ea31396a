#pragma once
// Rows of numbers in the shortest form that reads back to the same double, buffered so that a
// frame costs one write.
#include <fmt/format.h>

#include <span>
#include <string>

#include "atomic_file.hpp"

namespace phase::cli {

class CsvWriter {
 public:
  explicit CsvWriter(AtomicFile& file) : file_(file) {}
  ~CsvWriter() = default;

  void header(std::string_view line) {
    buffer_.append(line);
    buffer_.push_back('\n');
  }
  void row(double t, std::span<const double> values) {
    fmt::format_to(std::back_inserter(buffer_), "{}", t);
    for (double v : values)
      fmt::format_to(std::back_inserter(buffer_), ",{}", v);
    buffer_.push_back('\n');
    if (buffer_.size() > (1u << 20)) flush();
  }
  void flush() {
    file_.write(buffer_);
    buffer_.clear();
  }

 private:
  AtomicFile& file_;
  std::string buffer_;
};

}  // namespace phase::cli
