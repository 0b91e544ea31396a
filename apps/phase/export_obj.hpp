#pragma once
// Wavefront OBJ for Blender and Houdini, one file per frame: the points as vertices, springs as
// line elements, triangles as faces.
#include <string>

#include "frame_data.hpp"

namespace phase::cli {

/// The text of one .obj file at time t.
std::string objText(const FrameData& frame, double t);

}  // namespace phase::cli
