#pragma once
// VTK XML PolyData split into pieces, one per MPI rank (phase run under mpirun), a .pvtp per
// frame naming the pieces, and a .pvd collection of the .pvtp files: ParaView (and VTK's
// XMLPPolyDataReader) reads each frame as one dataset.
//
// From the whole frame's topology (rank 0's mirror of the scene), piece r holds rank r's
// particles with everything export_vtk.hpp writes for them, the triangles and lines whose
// lowest-numbered particle is rank r's, and, as ghost points (vtkGhostType 1), copies of the
// other ranks' particles that those cells reach: together the pieces hold every cell once.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "export_vtk.hpp"
#include "frame_data.hpp"

namespace phase::cli {

/// Piece `rank` of the whole frame: owners[i] is the rank of particle i, ids[i] its global id.
/// Its points are the rank's particles in their order, then the ghosts in theirs.
FrameData framePiece(const FrameData& whole, std::span<const int> owners, int rank,
                     std::span<const std::uint64_t> ids, PieceArrays& arrays);

/// The .pvtp of one frame naming its pieces (files relative to it), made by framePiece of
/// `whole` and written by vtpText.
std::string pvtpText(const std::vector<std::string>& pieces, const FrameData& whole);

}  // namespace phase::cli
