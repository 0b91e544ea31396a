#include "view_script.hpp"

#include <set>
#include <sstream>
#include <stdexcept>

namespace phase::viewer {

std::vector<ScriptAction> parseViewScript(const std::string& script) {
  static const std::set<std::string> kWithValue = {"integrator", "dt", "rtol", "atol", "wind"};
  static const std::set<std::string> kPlain = {"pause", "resume", "step", "reset"};
  std::vector<ScriptAction> actions;
  std::stringstream items(script);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    const auto at = item.rfind('@');
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument("--script: '" + item + "': " + why +
                                   " (expected ACTION[=VALUE]@FRAME, e.g. integrator=euler@10)");
    };
    if (at == std::string::npos) throw bad("no @FRAME");
    ScriptAction a;
    std::size_t used = 0;
    try {
      a.frame = std::stoi(item.substr(at + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() - at - 1 || a.frame < 0) throw bad("bad frame number");
    const std::string head = item.substr(0, at);
    const auto eq = head.find('=');
    a.action = head.substr(0, eq);
    if (eq != std::string::npos) a.value = head.substr(eq + 1);
    if (kWithValue.count(a.action) ? a.value.empty() : !kPlain.count(a.action) || !a.value.empty())
      throw bad("unknown action or missing value");
    actions.push_back(a);
  }
  return actions;
}

}  // namespace phase::viewer
