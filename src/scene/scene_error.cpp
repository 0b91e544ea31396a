#include "phase/scene/scene_error.hpp"

namespace phase {
namespace {

std::string located(const std::string& source, std::uint32_t line, std::uint32_t column,
                    const std::string& what) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a chain of + here.
  std::string text = source;
  if (line != 0) {
    text.append(":").append(std::to_string(line)).append(":").append(std::to_string(column));
  }
  text.append(": ").append(what);
  return text;
}

}  // namespace

SceneError::SceneError(std::string source, std::uint32_t line, std::uint32_t column,
                       std::string what)
    : std::runtime_error(located(source, line, column, what)),
      source_(std::move(source)),
      line_(line),
      column_(column),
      problem_(std::move(what)) {}

}  // namespace phase
