#pragma once
// Private to src/ode: how a family of methods declares its settings (MethodOptionSpec) and reads
// them from MethodOptions, with one message wording for every bad value. The defaults come from
// the family's options struct, so the text a user sees and the value used cannot disagree.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "phase/ode/method_options.hpp"
#include "phase/ode/number_format.hpp"

namespace phase::detail {

/// A name a user types for an enumerator; a family keeps its choices in a std::array of them.
template <class E>
using Choice = std::pair<std::string_view, E>;

template <class E, class Choices>
std::string choiceName(E value, const Choices& choices) {
  for (const auto& [name, v] : choices) {
    if (v == value) return std::string(name);
  }
  return "?";
}

template <class Choices>
std::string choiceList(const Choices& choices) {
  std::string text;
  for (const auto& [name, v] : choices)
    text += (text.empty() ? "" : ", ") + std::string(name);
  return text;
}

/// Reads the options of one method; each read falls back to the given default when the option
/// is absent, and throws std::invalid_argument naming method, option and value when it is bad.
class OptionReader {
 public:
  OptionReader(std::string_view method, const MethodOptions& options)
      : method_(method), options_(options) {}

  double number(std::string_view name, double fallback, double least, bool leastIncluded,
                double most = 1e300) const {
    const std::string* text = find(name);
    if (!text) return fallback;
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(*text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    const bool above = leastIncluded ? value >= least : value > least;
    if (used == 0 || used != text->size() || !above || !(value <= most)) {
      bad(name, *text,
          std::string("a number ") + (leastIncluded ? ">= " : "> ") + formatNumber(least) +
              (most < 1e300 ? " and <= " + formatNumber(most) : ""));
    }
    return value;
  }

  int whole(std::string_view name, int fallback, int least) const {
    const std::string* text = find(name);
    if (!text) return fallback;
    std::size_t used = 0;
    long value = 0;
    try {
      value = std::stol(*text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text->size() || value < least || value > 1'000'000'000) {
      bad(name, *text, "a whole number >= " + std::to_string(least));
    }
    return static_cast<int>(value);
  }

  bool boolean(std::string_view name, bool fallback) const {
    const std::string* text = find(name);
    if (!text) return fallback;
    if (*text == "true") return true;
    if (*text == "false") return false;
    bad(name, *text, "true or false");
  }

  template <class E, class Choices>
  E choice(std::string_view name, E fallback, const Choices& choices) const {
    const std::string* text = find(name);
    if (!text) return fallback;
    for (const auto& [choiceName, value] : choices) {
      if (*text == choiceName) return value;
    }
    bad(name, *text, "one of " + choiceList(choices));
  }

 private:
  const std::string* find(std::string_view name) const {
    const auto it = options_.values.find(name);
    return it == options_.values.end() ? nullptr : &it->second;
  }
  [[noreturn]] void bad(std::string_view name, const std::string& text,
                        const std::string& expected) const {
    throw std::invalid_argument("integrator '" + std::string(method_) + "', option " +
                                std::string(name) + ": expected " + expected + ", got '" + text +
                                "'");
  }

  std::string_view method_;
  const MethodOptions& options_;
};

}  // namespace phase::detail
