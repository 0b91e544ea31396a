#include "phase/ode/method_options.hpp"

namespace phase {

MethodOptions MethodOptions::only(const std::vector<MethodOptionSpec>& specs) const {
  MethodOptions kept;
  for (const auto& spec : specs) {
    if (auto it = values.find(spec.name); it != values.end()) kept.values.insert(*it);
  }
  return kept;
}

void MethodOptions::merge(const MethodOptions& other) {
  for (const auto& [name, value] : other.values)
    values[name] = value;
}

std::string describeOptions(const std::vector<MethodOptionSpec>& specs) {
  if (specs.empty()) return "none";
  std::string text;
  for (const auto& spec : specs)
    text += (text.empty() ? "" : ", ") + spec.name + " (default " + spec.defaultValue + ")";
  return text;
}

}  // namespace phase
