#include "phase/ode/ode_system.hpp"

#include <stdexcept>
#include <string>

namespace phase {

void requireSize(std::size_t size, std::size_t expected, const char* what) {
  if (size != expected) {
    throw std::invalid_argument(std::string(what) + ": span has " + std::to_string(size) +
                                " elements, the system's dimension is " + std::to_string(expected));
  }
}

}  // namespace phase
