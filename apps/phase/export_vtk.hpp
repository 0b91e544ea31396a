#pragma once
// VTK XML PolyData for ParaView, one .vtp per frame (ASCII): every particle a point, in the
// order of states.csv; free points as Verts, springs outside surfaces as Lines, the surfaces'
// triangles as Polys; point data velocity, mass, pinned, age (emitted particles), and with
// surfaces Normals and uv (texture coordinates). A .pvd collection lists the frames.
#include <cstdint>
#include <string>
#include <vector>

#include "frame_data.hpp"

namespace phase::cli {

/// Point data that only the pieces of an MPI run have (export_pvtp.hpp): each point's global
/// particle id, and VTK's ghost flag (1: a copy of a point that another piece owns).
struct PieceArrays {
  std::vector<std::uint64_t> ids;
  std::vector<std::uint8_t> ghost;
};

/// The text of one .vtp file (with `piece`, its id and vtkGhostType arrays too).
std::string vtpText(const FrameData& frame, const PieceArrays* piece = nullptr);

/// The .pvd collection naming each frame's file (relative to the .pvd) and its time.
std::string pvdText(const std::vector<std::string>& files, const std::vector<double>& times);

}  // namespace phase::cli
