#pragma once
// Reads arrays of numbers from the shared reference problems (PHASE_REFERENCE_DIR/problems.json)
// without a JSON library: the first array after a key path such as {"robertson", "y_end"}.
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace phase::test {

inline std::vector<double> referenceArray(std::initializer_list<std::string> keys) {
  std::ifstream in(std::string(PHASE_REFERENCE_DIR) + "/problems.json");
  if (!in) throw std::runtime_error("cannot open problems.json under " PHASE_REFERENCE_DIR);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t at = 0;
  for (const auto& key : keys) {
    at = text.find("\"" + key + "\"", at);
    if (at == std::string::npos) throw std::runtime_error("problems.json: no key " + key);
    at += key.size() + 2;
  }
  const std::size_t open = text.find('[', at);
  const std::size_t close = text.find(']', open);
  std::vector<double> values;
  const char* p = text.c_str() + open + 1;
  const char* end = text.c_str() + close;
  while (p < end) {
    char* next = nullptr;
    const double v = std::strtod(p, &next);
    if (next == p) {
      ++p;
      continue;
    }
    values.push_back(v);
    p = next;
  }
  return values;
}

}  // namespace phase::test
