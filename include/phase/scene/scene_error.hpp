#pragma once
/// \file
/// A mistake in a scene, located: "flag.toml:12:5: [[cloth]] rows: expected a whole number
/// >= 2, got 1".

#include <cstdint>
#include <stdexcept>
#include <string>

namespace phase {

class SceneError : public std::runtime_error {
 public:
  /// line and column count from 1; 0 when the place is not known (a built-in scene).
  SceneError(std::string source, std::uint32_t line, std::uint32_t column, std::string what);

  const std::string& source() const { return source_; }
  std::uint32_t line() const { return line_; }
  std::uint32_t column() const { return column_; }
  /// The message without the location prefix.
  const std::string& problem() const { return problem_; }

 private:
  std::string source_;
  std::uint32_t line_;
  std::uint32_t column_;
  std::string problem_;
};

}  // namespace phase
