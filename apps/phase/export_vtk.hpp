#pragma once
// VTK XML PolyData for ParaView: one .vtp per frame, ASCII, points with velocity, mass and
// pinned as point data, springs as lines, triangles as polygons.
#include <string>
#include <vector>

#include "frame_data.hpp"

namespace phase::cli {

/// The text of one .vtp file.
std::string vtpText(const FrameData& frame);

/// The .pvd collection naming each frame's file (relative to the .pvd) and its time.
std::string pvdText(const std::vector<std::string>& files, const std::vector<double>& times);

}  // namespace phase::cli
