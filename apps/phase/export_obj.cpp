#include "export_obj.hpp"

#include <fmt/format.h>

namespace phase::cli {

std::string objText(const FrameData& frame, double t) {
  std::string out = fmt::format("# phase frame at t = {:.17g} s\n", t);
  for (const auto& x : frame.positions)
    out += fmt::format("v {:.17g} {:.17g} {:.17g}\n", x[0], x[1], x[2]);
  // OBJ counts vertices from 1.
  for (const auto& [i, j] : frame.lines)
    out += fmt::format("l {} {}\n", i + 1, j + 1);
  for (const auto& [a, b, c] : frame.triangles)
    out += fmt::format("f {} {} {}\n", a + 1, b + 1, c + 1);
  // A point cloud without springs or faces still shows in Blender as loose vertices; the
  // point element keeps them for tools that drop unreferenced vertices.
  if (frame.lines.empty() && frame.triangles.empty() && !frame.positions.empty()) {
    out += "p";
    for (std::size_t i = 1; i <= frame.positions.size(); ++i)
      out += fmt::format(" {}", i);
    out += "\n";
  }
  return out;
}

}  // namespace phase::cli
