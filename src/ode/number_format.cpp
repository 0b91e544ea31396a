#include "phase/ode/number_format.hpp"

#include <charconv>
#include <cmath>

namespace phase {

std::string formatNumber(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc{} ? std::string(buffer, end) : std::to_string(value);
}

}  // namespace phase
