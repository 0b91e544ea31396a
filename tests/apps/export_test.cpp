// `phase run --format vtk,obj`: a ParaView collection of well-formed VTK XML PolyData files and
// an OBJ sequence, one file per frame, with the scene's points and springs.
#include <gtest/gtest.h>

#include <regex>

#include "export_obj.hpp"
#include "export_vtk.hpp"
#include "phase_process.hpp"

namespace {

namespace fs = std::filesystem;
using phase::testing::Outcome;
using phase::testing::slurp;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++n;
  return n;
}

/// The whitespace-separated numbers of a DataArray: the first after the element `marker`
/// ("<Points>"), or the one whose tag holds the attribute `marker` ("Name=\"mass\"").
std::size_t valuesAfter(const std::string& text, const std::string& marker) {
  auto at = text.find(marker);
  if (marker.starts_with("<")) at = text.find("<DataArray", at);
  const auto start = text.find('>', at) + 1;
  std::istringstream values(text.substr(start, text.find("</DataArray>", start) - start));
  std::size_t n = 0;
  for (double v; values >> v;)
    ++n;
  return n;
}

class Export : public phase::testing::ScratchTest {};

TEST_F(Export, VtkCollectionAndObjSequence) {
  const fs::path out = dir_ / "result";
  const Outcome o = phase(
      "run string --set particles=4 --duration 1 --fps 10 --format vtk,obj "
      "--out " +
      out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "states.csv"));  // CSV is always written
  const std::string pvd = slurp(out / "vtk" / "string.pvd");
  EXPECT_EQ(count(pvd, "<DataSet "), 11u);  // t = 0, 0.1, ..., 1
  EXPECT_NE(pvd.find("timestep=\"1\" part=\"0\" file=\"string_00010.vtp\""), std::string::npos);

  const Outcome lint = shell("xmllint --noout " + (out / "vtk").string() + "/*.vtp " +
                             (out / "vtk" / "string.pvd").string());
  EXPECT_EQ(lint.code, 0) << lint.out << lint.err;

  std::size_t vtpFiles = 0;
  for (const auto& entry : fs::directory_iterator(out / "vtk")) {
    if (entry.path().extension() != ".vtp") continue;
    ++vtpFiles;
    const std::string vtp = slurp(entry.path());
    EXPECT_NE(vtp.find("NumberOfPoints=\"4\""), std::string::npos) << entry.path();
    EXPECT_NE(vtp.find("NumberOfLines=\"3\""), std::string::npos);  // springs of a 4-chain
    EXPECT_EQ(valuesAfter(vtp, "<Points>"), 12u);
    EXPECT_EQ(valuesAfter(vtp, "Name=\"velocity\""), 12u);
    EXPECT_EQ(valuesAfter(vtp, "Name=\"mass\""), 4u);
    EXPECT_NE(vtp.find("Name=\"pinned\" format=\"ascii\">\n          1 0 0 0"), std::string::npos);
  }
  EXPECT_EQ(vtpFiles, 11u);

  const std::string obj = slurp(out / "obj" / "string_00003.obj");
  EXPECT_EQ(count(obj, "\nv "), 4u);
  EXPECT_EQ(count(obj, "\nl "), 3u);
  EXPECT_TRUE(fs::exists(out / "obj" / "string_00010.obj"));
  EXPECT_FALSE(fs::exists(out / "obj" / "string_00011.obj"));
  for (const auto& entry : fs::directory_iterator(out))  // no staging folder left
    EXPECT_FALSE(entry.path().filename().string().starts_with(".")) << entry.path();
}

TEST_F(Export, AFailedRunLeavesNoFrames) {
  const fs::path out = dir_ / "result";
  const Outcome o = phase(
      "run string --integrator euler --dt 0.05 --duration 30 --format vtk "
      "--out " +
      out.string());
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_FALSE(fs::exists(out / "vtk"));
  if (fs::exists(out)) {
    EXPECT_TRUE(fs::is_empty(out));
  }
}

TEST_F(Export, AnUnknownFormatIsAUsageError) {
  const Outcome o = phase("run string --format stl --out " + (dir_ / "result").string());
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "result"));
}

TEST(ExportText, TrianglesBecomePolysAndFaces) {
  phase::cli::FrameData frame;
  frame.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  frame.velocities = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  frame.lines = {{0, 1}};
  frame.triangles = {{0, 1, 2}};
  const std::string vtp = phase::cli::vtpText(frame);
  EXPECT_NE(vtp.find("NumberOfPolys=\"1\""), std::string::npos);
  EXPECT_EQ(valuesAfter(vtp, "<Polys>"), 3u);
  EXPECT_EQ(vtp.find("Name=\"mass\""), std::string::npos);  // a system without masses
  const std::string obj = phase::cli::objText(frame, 0.5);
  EXPECT_NE(obj.find("\nf 1 2 3\n"), std::string::npos);
  EXPECT_NE(obj.find("\nl 1 2\n"), std::string::npos);
}

}  // namespace
