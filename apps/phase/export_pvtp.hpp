#pragma once
// VTK XML PolyData split into pieces, one per MPI rank (phase run under mpirun): each rank
// writes its own particles as a .vtp piece (points with Verts; point data velocity, mass and
// the particle's global id), rank 0 a .pvtp per frame naming the pieces, and a .pvd collection
// of the .pvtp files: ParaView (and VTK's XMLPPolyDataReader) reads each frame as one dataset.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace phase::cli {

/// The text of one piece: positions and velocities from `state` ([x, v] per particle).
std::string vtpPieceText(std::span<const double> state, std::span<const double> masses,
                         std::span<const std::uint64_t> ids);

/// The .pvtp of one frame naming its pieces (files relative to it).
std::string pvtpText(const std::vector<std::string>& pieces);

}  // namespace phase::cli
