// `phase run --format vtk,obj`: a ParaView collection of well-formed VTK XML PolyData files and
// an OBJ sequence, one file per frame, with the scene's points and springs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "export_obj.hpp"
#include "export_vtk.hpp"
#include "frame_data.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/systems/cloth.hpp"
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

TEST_F(Export, EachClothOfASceneIsAnObjectNamedByTheScene) {
  const fs::path scene = dir_ / "two.toml";
  std::ofstream(scene) << "[simulation]\nintegrator = \"rk4\"\ndt = 0.01\nduration = 0.02\n"
                          "fps = 50\n"
                          "[[cloth]]\ncolumns = 2\nrows = 3\nname = \"sail\"\n"
                          "[[cloth]]\ncolumns = 3\nrows = 2\norigin = [5, 0, 0]\n";
  const fs::path out = dir_ / "result";
  const Outcome o = phase("run " + scene.string() + " --format obj --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string obj = slurp(out / "obj" / "two_00001.obj");
  EXPECT_EQ(count(obj, "\nv "), 12u);
  EXPECT_EQ(count(obj, "\nvt "), 12u);
  EXPECT_EQ(count(obj, "\nf "), 8u);  // 4 + 4 triangles
  // The first cloth's faces use particles 1..6, the second's 7..12.
  const auto sail = obj.find("\no sail\n"), second = obj.find("\no cloth_2\n");
  ASSERT_NE(sail, std::string::npos) << obj;
  ASSERT_NE(second, std::string::npos) << obj;
  EXPECT_EQ(obj.substr(sail, second - sail).find("7/7/7"), std::string::npos);
  EXPECT_NE(obj.substr(second).find("f 7/7/7 10/10/10 11/11/11"), std::string::npos);
  EXPECT_EQ(obj.find("\no particles\n"), std::string::npos);  // no free particles
  EXPECT_EQ(obj.find("\nl "), std::string::npos);             // every spring is a cloth's
}

TEST_F(Export, AClothNameThatCannotNameAnObjectIsASceneError) {
  const fs::path scene = dir_ / "bad.toml";
  std::ofstream(scene) << "[[cloth]]\ncolumns = 2\nrows = 2\nname = \"my sail\"\n";
  const Outcome o = phase("run " + scene.string() + " --out " + (dir_ / "result").string());
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("bad.toml:1:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("'my sail'"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "result"));
}

/// A 2x2 cloth (particles 0..3 at (0, 0), (1, 0), (0, -1), (1, -1), its corner 1 lifted to
/// z = 1), a free particle 4 hung from corner 3 by a spring, and a free particle 5 alone.
phase::ParticleSystem tinyScene() {
  phase::ParticleSystem system;
  phase::ClothOptions o;
  o.columns = o.rows = 2;
  phase::addCloth(system, o);
  system.setPosition(1, {1, 0, 1});
  system.addParticle({.position = {1, -2, 0}, .velocity = {0, 0.5, 0}, .mass = 0.25});
  system.addParticle({.position = {3, 3, 3}, .mass = 2, .pinned = true});
  auto& springs = system.addForce(std::make_unique<phase::Springs>());
  springs.add({.i = 3, .j = 4, .stiffness = 10, .damping = 0, .restLength = 1});
  return system;
}

std::vector<std::string> linesStarting(const std::string& text, const std::string& start) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with(start)) out.push_back(line);
  }
  return out;
}

TEST(ExportText, ATinyClothIsAnObjectWithFacesNormalsAndUv) {
  const phase::ParticleSystem system = tinyScene();
  const auto frame = phase::cli::frameData(system, 0.5, system.state());
  const std::string obj = phase::cli::objText(frame, 0.5);
  EXPECT_EQ(linesStarting(obj, "v ").size(), 6u);
  EXPECT_EQ(linesStarting(obj, "v ")[1], "v 1 0 1");
  EXPECT_EQ(linesStarting(obj, "vt "),
            (std::vector<std::string>{"vt 0 0", "vt 1 0", "vt 0 1", "vt 1 1", "vt 0 0", "vt 0 0"}));
  // Triangles (0, 2, 3) and (0, 3, 1). Twice their areas times their normals, by hand:
  // (2 - 0) x (3 - 0) = (0, -1, 0) x (1, -1, 0) = (0, 0, 1), and
  // (3 - 0) x (1 - 0) = (1, -1, 0) x (1, 0, 1) = (-1, -1, 1). Corner 0 has both, 2 the first,
  // 1 the second, 3 both; the free particles none.
  const double r6 = 1 / std::sqrt(6.0), r3 = 1 / std::sqrt(3.0);
  const std::vector<std::array<double, 3>> normals = {
      {-r6, -r6, 2 * r6}, {-r3, -r3, r3}, {0, 0, 1}, {-r6, -r6, 2 * r6}, {0, 0, 0}, {0, 0, 0}};
  const auto vn = linesStarting(obj, "vn ");
  ASSERT_EQ(vn.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    std::istringstream in(vn[i].substr(3));
    std::array<double, 3> n{};
    in >> n[0] >> n[1] >> n[2];
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(n[c], normals[i][c], 1e-15) << "vn of particle " << i;
  }
  EXPECT_EQ(linesStarting(obj, "o "),
            (std::vector<std::string>{"o cloth", "o particles", "o springs"}));
  EXPECT_EQ(linesStarting(obj, "f "),
            (std::vector<std::string>{"f 1/1/1 3/3/3 4/4/4", "f 1/1/1 4/4/4 2/2/2"}));
  EXPECT_EQ(linesStarting(obj, "p "), (std::vector<std::string>{"p 5 6"}));
  // The cloth's 6 springs (4 structural, 2 shear) are its faces' edges; one spring remains.
  EXPECT_EQ(linesStarting(obj, "l "), (std::vector<std::string>{"l 4 5"}));
  // Objects in that order, each after every v, vt and vn.
  EXPECT_LT(obj.rfind("\nvn "), obj.find("\no cloth\n"));
  EXPECT_LT(obj.find("\no cloth\n"), obj.find("\no particles\n"));
  EXPECT_LT(obj.find("\no particles\n"), obj.find("\no springs\n"));
}

TEST(ExportText, ATinyClothIsPolysWithFreePointsAsVertsAndTheSpringAsALine) {
  const phase::ParticleSystem system = tinyScene();
  const std::string vtp = phase::cli::vtpText(phase::cli::frameData(system, 0.5, system.state()));
  EXPECT_NE(vtp.find("NumberOfPoints=\"6\" NumberOfVerts=\"2\" NumberOfLines=\"1\" "
                     "NumberOfStrips=\"0\" NumberOfPolys=\"2\""),
            std::string::npos);
  EXPECT_NE(vtp.find("<Verts>\n        <DataArray type=\"Int64\" Name=\"connectivity\" "
                     "format=\"ascii\">\n          4 5\n"),
            std::string::npos);
  EXPECT_NE(vtp.find("<Lines>\n        <DataArray type=\"Int64\" Name=\"connectivity\" "
                     "format=\"ascii\">\n          3 4\n"),
            std::string::npos);
  EXPECT_NE(vtp.find("<Polys>\n        <DataArray type=\"Int64\" Name=\"connectivity\" "
                     "format=\"ascii\">\n          0 2 3 0 3 1\n"),
            std::string::npos);
  EXPECT_NE(vtp.find("Name=\"offsets\" format=\"ascii\">\n          3 6\n"), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"uv\" NumberOfComponents=\"2\" format=\"ascii\">\n          0 0 1 0 "
                     "0 1 1 1 0 0 0 0\n"),
            std::string::npos);
  EXPECT_NE(vtp.find("Name=\"mass\" format=\"ascii\">\n          0.005 0.005 0.005 0.005 0.25 2\n"),
            std::string::npos);
  EXPECT_NE(vtp.find("Name=\"pinned\" format=\"ascii\">\n          0 0 0 0 0 1\n"),
            std::string::npos);
  EXPECT_NE(
      vtp.find("Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n          0 0 0 "
               "0 0 0 0 0 0 0 0 0 0 0.5 0 0 0 0\n"),
      std::string::npos);
  EXPECT_EQ(valuesAfter(vtp, "Name=\"Normals\""), 18u);
  EXPECT_NE(vtp.find("Normals=\"Normals\" TCoords=\"uv\""), std::string::npos);
  EXPECT_EQ(vtp.find("Name=\"age\""), std::string::npos);  // nothing was emitted
}

TEST(ExportText, EmittedParticlesHaveAnAgeAndOthersTheRunTime) {
  phase::ParticleSystem system;
  system.addParticle({});
  system.addParticle({.bornAt = 0.25});
  system.addParticle({.bornAt = 1.5});
  const auto frame = phase::cli::frameData(system, 2, system.state());
  EXPECT_TRUE(frame.hasAges);
  EXPECT_EQ(frame.ages, (std::vector<double>{2, 1.75, 0.5}));
  const std::string vtp = phase::cli::vtpText(frame);
  EXPECT_NE(vtp.find("Name=\"age\" format=\"ascii\">\n          2 1.75 0.5\n"), std::string::npos);
  EXPECT_NE(vtp.find("NumberOfVerts=\"3\" NumberOfLines=\"0\""), std::string::npos);
  EXPECT_EQ(vtp.find("<Lines>"), std::string::npos);  // no empty blocks
  const std::string obj = phase::cli::objText(frame, 2);
  EXPECT_EQ(linesStarting(obj, "p "), (std::vector<std::string>{"p 1 2 3"}));
  EXPECT_TRUE(linesStarting(obj, "vt ").empty());  // no cloth, no uv
  EXPECT_TRUE(linesStarting(obj, "vn ").empty());
}

TEST(ExportText, AFrameWithNoParticleAliveStillHasTheParticleArrays) {
  const phase::ParticleSystem empty;  // smoke before its first particle is born
  const std::string vtp = phase::cli::vtpText(phase::cli::frameData(empty, 0, empty.state()));
  EXPECT_NE(vtp.find("NumberOfPoints=\"0\""), std::string::npos);
  for (const char* name : {"Name=\"velocity\"", "Name=\"mass\"", "Name=\"pinned\"", "Name=\"age\""})
    EXPECT_EQ(valuesAfter(vtp, name), 0u) << name;
  EXPECT_NE(vtp.find("Name=\"age\""), std::string::npos);
}

TEST(ExportText, ManyFreePointsAreSplitOverPLines) {
  phase::cli::FrameData frame;
  for (std::uint32_t i = 0; i < 40; ++i) {
    frame.positions.push_back({0, 0, double(i)});
    frame.velocities.push_back({0, 0, 0});
    frame.freePoints.push_back(i);
  }
  const auto p = linesStarting(phase::cli::objText(frame, 0), "p ");
  ASSERT_EQ(p.size(), 3u);  // 16 + 16 + 8
  EXPECT_TRUE(p[0].starts_with("p 1 2 3 "));
  EXPECT_EQ(p[2], "p 33 34 35 36 37 38 39 40");
}

}  // namespace
