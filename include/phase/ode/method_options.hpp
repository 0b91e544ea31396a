#pragma once
/// \file
/// A method's settings by name: what a scene's `[simulation.options]` table and the command
/// line's `--option NAME=VALUE` give, and what makeStepper(name, options) takes. Values are
/// text; each method reads the names it declares (StepperInfo::options) and makeStepper
/// refuses any other, listing the valid ones with their defaults.

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace phase {

/// One setting a method accepts.
struct MethodOptionSpec {
  std::string name;          ///< e.g. "newton_tolerance"
  std::string defaultValue;  ///< as text, e.g. "1e-09"
  std::string description;   ///< what it does, its range or choices
};

struct MethodOptions {
  /// Value by name, e.g. {"newton_tolerance", "1e-10"}, {"preconditioner", "diagonal"}.
  std::map<std::string, std::string, std::less<>> values;

  /// Sets one; a later value for the same name wins.
  MethodOptions& set(std::string name, std::string value) {
    values[std::move(name)] = std::move(value);
    return *this;
  }
  bool empty() const { return values.empty(); }
  /// Those of `specs`' names only (the options one method knows, from a set meant for several).
  MethodOptions only(const std::vector<MethodOptionSpec>& specs) const;
  /// Adds `other`'s values over these.
  void merge(const MethodOptions& other);
};

/// "name (default value)" for each, joined by ", "; "none" when there are none.
std::string describeOptions(const std::vector<MethodOptionSpec>& specs);

}  // namespace phase
