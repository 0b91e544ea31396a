#pragma once
// Wavefront OBJ for Blender, Houdini and meshio, one file per frame. Every particle is a `v`
// line, in the order of states.csv (so OBJ vertex k + 1 is particle k). When the frame has
// surfaces, every particle also has a `vt` (its cloth's grid uv) and a `vn` (its area-weighted
// normal), zero for particles in no surface, so that v, vt and vn share one index (meshio
// requires as many as there are v). Then one object (`o`) per surface with its faces
// (`f v/vt/vn`), an object `particles` with the free points (`p`) and an object `springs`
// with the springs outside surfaces (`l`).
#include <string>

#include "frame_data.hpp"

namespace phase::cli {

/// The text of one .obj file at time t.
std::string objText(const FrameData& frame, double t);

}  // namespace phase::cli
