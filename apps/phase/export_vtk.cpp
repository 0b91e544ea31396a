#include "export_vtk.hpp"

#include <fmt/format.h>

#include <span>

namespace phase::cli {
namespace {

template <class Range, class Format>
void dataArray(std::string& out, const char* attributes, const Range& values, Format format) {
  out += fmt::format("        <DataArray {} format=\"ascii\">\n         ", attributes);
  for (const auto& v : values)
    out += format(v);
  out += "\n        </DataArray>\n";
}

std::string numbers(std::span<const double> v) {
  std::string s;
  for (double x : v)
    s += fmt::format(" {}", x);
  return s;
}

const auto kTriple = [](const std::array<double, 3>& v) { return numbers(v); };
const auto kPair = [](const std::array<double, 2>& v) { return numbers(v); };
const auto kNumber = [](double v) { return fmt::format(" {}", v); };

/// A cell block (Verts, Lines, Polys): connectivity and the running end offset of each cell.
/// An empty block is left out (VTK reads a missing block as no cells).
template <std::size_t K>
void cells(std::string& out, const char* name, const std::vector<std::array<std::uint32_t, K>>& c) {
  if (c.empty()) return;
  out += fmt::format("      <{}>\n", name);
  dataArray(out, "type=\"Int64\" Name=\"connectivity\"", c, [](const auto& cell) {
    std::string s;
    for (auto i : cell)
      s += fmt::format(" {}", i);
    return s;
  });
  std::vector<std::size_t> offsets;
  for (std::size_t k = 1; k <= c.size(); ++k)
    offsets.push_back(k * K);
  dataArray(out, "type=\"Int64\" Name=\"offsets\"", offsets,
            [](std::size_t o) { return fmt::format(" {}", o); });
  out += fmt::format("      </{}>\n", name);
}

}  // namespace

std::string vtpText(const FrameData& frame, const PieceArrays* piece) {
  std::vector<std::array<std::uint32_t, 1>> verts;
  for (auto i : frame.freePoints)
    verts.push_back({i});
  std::vector<Index3> polys;
  for (const FrameSurface& s : frame.surfaces)
    polys.insert(polys.end(), s.triangles.begin(), s.triangles.end());

  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n";
  out += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
      frame.positions.size(), verts.size(), frame.lines.size(), polys.size());
  const bool surfaces = !frame.normals.empty();
  out += fmt::format("      <PointData Vectors=\"velocity\"{}>\n",
                     surfaces ? " Normals=\"Normals\" TCoords=\"uv\"" : "");
  dataArray(out, "type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"", frame.velocities,
            kTriple);
  if (frame.hasMasses) {
    dataArray(out, "type=\"Float64\" Name=\"mass\"", frame.masses, kNumber);
    dataArray(out, "type=\"UInt8\" Name=\"pinned\"", frame.pinned,
              [](std::uint8_t p) { return fmt::format(" {}", p); });
  }
  if (frame.hasAges) dataArray(out, "type=\"Float64\" Name=\"age\"", frame.ages, kNumber);
  if (surfaces) {
    dataArray(out, "type=\"Float64\" Name=\"Normals\" NumberOfComponents=\"3\"", frame.normals,
              kTriple);
    dataArray(out, "type=\"Float64\" Name=\"uv\" NumberOfComponents=\"2\"", frame.uvs, kPair);
  }
  if (piece != nullptr) {
    dataArray(out, "type=\"Int64\" Name=\"id\"", piece->ids,
              [](std::uint64_t id) { return fmt::format(" {}", id); });
    dataArray(out, "type=\"UInt8\" Name=\"vtkGhostType\"", piece->ghost,
              [](std::uint8_t g) { return fmt::format(" {}", g); });
  }
  out += "      </PointData>\n      <Points>\n";
  dataArray(out, "type=\"Float64\" NumberOfComponents=\"3\"", frame.positions, kTriple);
  out += "      </Points>\n";
  cells(out, "Verts", verts);
  cells(out, "Lines", frame.lines);
  cells(out, "Polys", polys);
  out += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

std::string pvdText(const std::vector<std::string>& files, const std::vector<double>& times) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (std::size_t k = 0; k < files.size(); ++k) {
    out +=
        fmt::format("    <DataSet timestep=\"{}\" part=\"0\" file=\"{}\"/>\n", times[k], files[k]);
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace phase::cli
