#pragma once
// The viewer's scripted mode for tests and demos: actions at given frames, e.g.
// "integrator=euler@10,pause@20,step@21,reset@30,wind=on@5,dt=0.002@8,rtol=1e-4@9".
#include <string>
#include <vector>

namespace phase::viewer {

struct ScriptAction {
  int frame = 0;
  std::string action;  ///< integrator, dt, rtol, atol, pause, resume, step, reset, wind
  std::string value;   ///< after '=', or empty
};

/// Parses the script; throws std::invalid_argument naming the bad item.
std::vector<ScriptAction> parseViewScript(const std::string& script);

}  // namespace phase::viewer
