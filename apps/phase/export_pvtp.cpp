#include "export_pvtp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace phase::cli {

FrameData framePiece(const FrameData& whole, std::span<const int> owners, int rank,
                     std::span<const std::uint64_t> ids, PieceArrays& arrays) {
  const std::size_t n = whole.positions.size();
  constexpr auto kAbsent = std::numeric_limits<std::uint32_t>::max();
  // The piece's index of each whole-frame point it holds: its own first, then the ghosts.
  std::vector<std::uint32_t> local(n, kAbsent);
  std::vector<std::uint32_t> points;
  for (std::size_t i = 0; i < n; ++i) {
    if (owners[i] == rank) {
      local[i] = static_cast<std::uint32_t>(points.size());
      points.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const std::size_t owned = points.size();
  const auto mine = [&](auto cell) {
    return owners[*std::min_element(cell.begin(), cell.end())] == rank;
  };
  std::vector<std::uint32_t> ghosts;
  const auto reach = [&](auto cell) {
    for (auto i : cell) {
      if (owners[i] != rank) ghosts.push_back(i);
    }
  };
  for (const FrameSurface& s : whole.surfaces) {
    for (const Index3& t : s.triangles) {
      if (mine(t)) reach(t);
    }
  }
  for (const auto& l : whole.lines) {
    if (mine(l)) reach(l);
  }
  std::sort(ghosts.begin(), ghosts.end());
  ghosts.erase(std::unique(ghosts.begin(), ghosts.end()), ghosts.end());
  for (auto i : ghosts) {
    local[i] = static_cast<std::uint32_t>(points.size());
    points.push_back(i);
  }

  FrameData piece;
  piece.hasMasses = whole.hasMasses;
  piece.hasAges = whole.hasAges;
  arrays.ids.clear();
  arrays.ghost.clear();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::uint32_t i = points[k];
    piece.positions.push_back(whole.positions[i]);
    piece.velocities.push_back(whole.velocities[i]);
    if (whole.hasMasses) {
      piece.masses.push_back(whole.masses[i]);
      piece.pinned.push_back(whole.pinned[i]);
    }
    if (whole.hasAges) piece.ages.push_back(whole.ages[i]);
    if (!whole.normals.empty()) {
      piece.normals.push_back(whole.normals[i]);
      piece.uvs.push_back(whole.uvs[i]);
    }
    arrays.ids.push_back(ids[i]);
    arrays.ghost.push_back(k < owned ? 0 : 1);  // vtkDataSetAttributes::DUPLICATEPOINT
  }
  for (const FrameSurface& s : whole.surfaces) {
    FrameSurface part{s.name, {}};
    for (const Index3& t : s.triangles) {
      if (mine(t)) part.triangles.push_back({local[t[0]], local[t[1]], local[t[2]]});
    }
    piece.surfaces.push_back(std::move(part));
  }
  for (const auto& l : whole.lines) {
    if (mine(l)) piece.lines.push_back({local[l[0]], local[l[1]]});
  }
  for (auto i : whole.freePoints) {
    if (owners[i] == rank) piece.freePoints.push_back(local[i]);
  }
  return piece;
}

std::string pvtpText(const std::vector<std::string>& pieces, const FrameData& whole) {
  const bool surfaces = !whole.normals.empty();
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PPolyData GhostLevel=\"0\">\n";
  out += fmt::format("    <PPointData Vectors=\"velocity\"{}>\n",
                     surfaces ? " Normals=\"Normals\" TCoords=\"uv\"" : "");
  out += "      <PDataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>\n";
  if (whole.hasMasses) {
    out += "      <PDataArray type=\"Float64\" Name=\"mass\"/>\n";
    out += "      <PDataArray type=\"UInt8\" Name=\"pinned\"/>\n";
  }
  if (whole.hasAges) out += "      <PDataArray type=\"Float64\" Name=\"age\"/>\n";
  if (surfaces) {
    out += "      <PDataArray type=\"Float64\" Name=\"Normals\" NumberOfComponents=\"3\"/>\n";
    out += "      <PDataArray type=\"Float64\" Name=\"uv\" NumberOfComponents=\"2\"/>\n";
  }
  out += "      <PDataArray type=\"Int64\" Name=\"id\"/>\n";
  out += "      <PDataArray type=\"UInt8\" Name=\"vtkGhostType\"/>\n";
  out +=
      "    </PPointData>\n"
      "    <PPoints>\n      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n    "
      "</PPoints>\n";
  for (const std::string& piece : pieces)
    out += fmt::format("    <Piece Source=\"{}\"/>\n", piece);
  out += "  </PPolyData>\n</VTKFile>\n";
  return out;
}

}  // namespace phase::cli
