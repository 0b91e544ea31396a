#include "export_pvtp.hpp"

#include <fmt/format.h>

namespace phase::cli {

std::string vtpPieceText(std::span<const double> state, std::span<const double> masses,
                         std::span<const std::uint64_t> ids) {
  const std::size_t n = ids.size();
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n";
  out += fmt::format(
      "    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
      n);
  const auto triples = [&](std::size_t offset) {
    std::string s;
    for (std::size_t k = 0; k < n; ++k)
      s += fmt::format(" {} {} {}", state[6 * k + offset], state[6 * k + offset + 1],
                       state[6 * k + offset + 2]);
    return s;
  };
  out += "      <PointData Vectors=\"velocity\">\n";
  out +=
      "        <DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" "
      "format=\"ascii\">\n         " +
      triples(3) + "\n        </DataArray>\n";
  out += "        <DataArray type=\"Float64\" Name=\"mass\" format=\"ascii\">\n         ";
  for (double m : masses)
    out += fmt::format(" {}", m);
  out += "\n        </DataArray>\n";
  out += "        <DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n         ";
  for (std::uint64_t id : ids)
    out += fmt::format(" {}", id);
  out += "\n        </DataArray>\n      </PointData>\n      <Points>\n";
  out +=
      "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n         " +
      triples(0) + "\n        </DataArray>\n      </Points>\n";
  if (n > 0) {
    out +=
        "      <Verts>\n        <DataArray type=\"Int64\" Name=\"connectivity\" "
        "format=\"ascii\">\n         ";
    for (std::size_t k = 0; k < n; ++k)
      out += fmt::format(" {}", k);
    out +=
        "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" "
        "format=\"ascii\">\n         ";
    for (std::size_t k = 1; k <= n; ++k)
      out += fmt::format(" {}", k);
    out += "\n        </DataArray>\n      </Verts>\n";
  }
  out += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

std::string pvtpText(const std::vector<std::string>& pieces) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PPolyData GhostLevel=\"0\">\n"
      "    <PPointData Vectors=\"velocity\">\n"
      "      <PDataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>\n"
      "      <PDataArray type=\"Float64\" Name=\"mass\"/>\n"
      "      <PDataArray type=\"Int64\" Name=\"id\"/>\n"
      "    </PPointData>\n"
      "    <PPoints>\n      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n    "
      "</PPoints>\n";
  for (const std::string& piece : pieces)
    out += fmt::format("    <Piece Source=\"{}\"/>\n", piece);
  out += "  </PPolyData>\n</VTKFile>\n";
  return out;
}

}  // namespace phase::cli
