#pragma once
/// \file
/// Scene files (TOML, read with toml++). docs/scene-format.md describes every table and key.

#include <filesystem>
#include <string_view>

#include "phase/scene/scene.hpp"
#include "phase/scene/scene_error.hpp"

namespace phase {

/// Reads and builds the scene in `path`. Throws SceneError naming file, line and column for a
/// syntax error, an unknown table or key (a typo is never silently ignored), a value of the
/// wrong type or out of range, or a missing required key; and for a file that cannot be read.
Scene loadScene(const std::filesystem::path& path);

/// The same from text; `sourceName` is what error messages call it.
Scene parseScene(std::string_view text, std::string_view sourceName);

}  // namespace phase
