#include "export_vtk.hpp"

#include <fmt/format.h>

namespace phase::cli {
namespace {

template <class Range, class Format>
void dataArray(std::string& out, const char* attributes, const Range& values, Format format) {
  out += fmt::format("        <DataArray {} format=\"ascii\">\n         ", attributes);
  for (const auto& v : values)
    out += format(v);
  out += "\n        </DataArray>\n";
}

const auto kTriple = [](const std::array<double, 3>& v) {
  return fmt::format(" {:.17g} {:.17g} {:.17g}", v[0], v[1], v[2]);
};

/// A cell block (Verts, Lines, Polys): connectivity and the running end offset of each cell.
template <std::size_t K>
void cells(std::string& out, const char* name, const std::vector<std::array<std::uint32_t, K>>& c) {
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

std::string vtpText(const FrameData& frame) {
  const std::size_t n = frame.positions.size();
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n";
  out += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
      n, n, frame.lines.size(), frame.triangles.size());
  out += "      <PointData Vectors=\"velocity\">\n";
  dataArray(out, "type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"", frame.velocities,
            kTriple);
  if (!frame.masses.empty()) {
    dataArray(out, "type=\"Float64\" Name=\"mass\"", frame.masses,
              [](double m) { return fmt::format(" {:.17g}", m); });
    dataArray(out, "type=\"UInt8\" Name=\"pinned\"", frame.pinned,
              [](std::uint8_t p) { return fmt::format(" {}", p); });
  }
  out += "      </PointData>\n      <Points>\n";
  dataArray(out, "type=\"Float64\" NumberOfComponents=\"3\"", frame.positions, kTriple);
  out += "      </Points>\n";
  // Every point is also a vertex cell, so that ParaView shows particles without springs.
  std::vector<std::array<std::uint32_t, 1>> verts(n);
  for (std::size_t i = 0; i < n; ++i)
    verts[i] = {static_cast<std::uint32_t>(i)};
  cells(out, "Verts", verts);
  cells(out, "Lines", frame.lines);
  cells(out, "Polys", frame.triangles);
  out += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

std::string pvdText(const std::vector<std::string>& files, const std::vector<double>& times) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (std::size_t k = 0; k < files.size(); ++k) {
    out += fmt::format("    <DataSet timestep=\"{:.17g}\" part=\"0\" file=\"{}\"/>\n", times[k],
                       files[k]);
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace phase::cli
