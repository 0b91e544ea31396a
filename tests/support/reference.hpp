#pragma once
// Reads published values from tests/data/problems.json (sources in tests/data/README.md),
// for the tests and the benchmarks alike. A minimal reader, no JSON library: the numbers of the
// first array or number after a chain of keys.
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace phase::reference {

inline const std::string& problemsJson() {
  static const std::string text = [] {
    std::ifstream in(std::string(PHASE_REFERENCE_DIR) + "/problems.json");
    if (!in) throw std::runtime_error("cannot open problems.json under " PHASE_REFERENCE_DIR);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}

/// The numbers after the keys, in order (e.g. {"kepler_t20", "values", "0.5"}): the array's
/// entries, or the one number. Throws std::runtime_error when a key is missing.
inline std::vector<double> numbers(std::initializer_list<std::string> keys) {
  const std::string& text = problemsJson();
  std::size_t at = 0;
  for (const auto& key : keys) {
    at = text.find("\"" + key + "\"", at);
    if (at == std::string::npos) throw std::runtime_error("problems.json has no key " + key);
    at += key.size() + 2;
  }
  at = text.find(':', at) + 1;
  std::vector<double> values;
  const bool array = text.find_first_not_of(" \n", at) == text.find('[', at);
  if (array) at = text.find('[', at) + 1;
  while (true) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str() + at, &end);
    if (end == text.c_str() + at) break;
    values.push_back(v);
    at = static_cast<std::size_t>(end - text.c_str());
    if (!array) break;
    at = text.find_first_not_of(" \n", at);
    if (text[at] != ',') break;
    ++at;
  }
  return values;
}

}  // namespace phase::reference

namespace phase::test {
/// The same reader under the name the stiff tests use.
inline std::vector<double> referenceArray(std::initializer_list<std::string> keys) {
  return reference::numbers(keys);
}
}  // namespace phase::test
