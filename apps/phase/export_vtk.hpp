#pragma once
// VTK XML PolyData for ParaView, one .vtp per frame (ASCII): every particle a point, in the
// order of states.csv; free points as Verts, springs outside surfaces as Lines, the surfaces'
// triangles as Polys; point data velocity, mass, pinned, age (emitted particles), and with
// surfaces Normals and uv (texture coordinates). A .pvd collection lists the frames.
#include <string>
#include <vector>

#include "frame_data.hpp"

namespace phase::cli {

/// The text of one .vtp file.
std::string vtpText(const FrameData& frame);

/// The .pvd collection naming each frame's file (relative to the .pvd) and its time.
std::string pvdText(const std::vector<std::string>& files, const std::vector<double>& times);

}  // namespace phase::cli
