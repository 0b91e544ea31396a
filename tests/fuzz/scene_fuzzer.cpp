// libFuzzer target: any bytes given to the scene loader either build a scene or raise a
// SceneError; nothing else (a crash, a sanitizer report, another exception) is allowed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "phase/scene/load_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    phase::Scene scene = phase::parseScene(text, "fuzz.toml");
    // Evaluate f once on the built system: the builders must leave it consistent.
    std::vector<double> X(scene.system->dimension()), dX(X.size());
    scene.system->getState(X);
    scene.system->evaluateDerivatives(X, 0.0, dX);
  } catch (const phase::SceneError&) {
  }
  return 0;
}
