#include "export_obj.hpp"

#include <fmt/format.h>

namespace phase::cli {
namespace {

// Free points per `p` line, so that a smoke frame does not make one line of thousands.
constexpr std::size_t kPointsPerLine = 16;

}  // namespace

std::string objText(const FrameData& frame, double t) {
  std::string out = fmt::format("# phase frame at t = {} s: {} particles, {} triangles\n", t,
                                frame.positions.size(), frame.triangleCount());
  for (const auto& x : frame.positions)
    out += fmt::format("v {} {} {}\n", x[0], x[1], x[2]);
  for (const auto& uv : frame.uvs)
    out += fmt::format("vt {} {}\n", uv[0], uv[1]);
  for (const auto& n : frame.normals)
    out += fmt::format("vn {} {} {}\n", n[0], n[1], n[2]);
  // OBJ counts from 1; v, vt and vn of a particle have the same index.
  for (const FrameSurface& s : frame.surfaces) {
    out += fmt::format("o {}\n", s.name);
    for (const auto& tri : s.triangles) {
      out += "f";
      for (auto v : tri)
        out += fmt::format(" {0}/{0}/{0}", v + 1);
      out += "\n";
    }
  }
  if (!frame.freePoints.empty()) {
    out += "o particles\n";
    for (std::size_t k = 0; k < frame.freePoints.size(); k += kPointsPerLine) {
      out += "p";
      for (std::size_t j = k; j < std::min(k + kPointsPerLine, frame.freePoints.size()); ++j)
        out += fmt::format(" {}", frame.freePoints[j] + 1);
      out += "\n";
    }
  }
  if (!frame.lines.empty()) {
    out += "o springs\n";
    for (const auto& [i, j] : frame.lines)
      out += fmt::format("l {} {}\n", i + 1, j + 1);
  }
  return out;
}

}  // namespace phase::cli
