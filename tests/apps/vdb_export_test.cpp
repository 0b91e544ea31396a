// `phase run --format vdb`: density volumes splatted from the particles, read back with
// OpenVDB's own reader. The kernel's tests need no OpenVDB; the files' need a phase built with
// it, and a phase built without it must refuse clearly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "export_vdb.hpp"
#include "export_vdb_splat.hpp"
#include "phase_process.hpp"

#ifdef PHASE_HAVE_OPENVDB
#include <openvdb/openvdb.h>
#endif

namespace {

namespace fs = std::filesystem;
using phase::VolumeSettings;
using phase::cli::axisWeights;
using phase::cli::cubicBSpline;
using phase::cli::splatParticle;
using phase::testing::Outcome;
using Point = std::array<double, 3>;

// ---- The kernel (no OpenVDB needed) ----

TEST(VdbKernel, CubicBSplineClosedForm) {
  EXPECT_DOUBLE_EQ(cubicBSpline(0), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(cubicBSpline(1), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(cubicBSpline(-0.5), 2.0 / 3.0 - 0.25 + 0.0625);  // 23/48
  EXPECT_DOUBLE_EQ(cubicBSpline(1.5), 0.125 / 6);
  EXPECT_EQ(cubicBSpline(2), 0.0);
  EXPECT_EQ(cubicBSpline(-7), 0.0);
}

TEST(VdbKernel, AtEvenRadiiTheSamplesSumToAConstantAndKeepTheCentre) {
  // The cubic B-spline's integer samples are a partition of unity and reproduce linear
  // functions; at radius 2k voxels the samples are k interleaved such sets.
  for (double radius : {2.0, 4.0, 6.0}) {
    for (double u : {0.0, 0.3, -4.71, 12.5, 1e5 + 0.123}) {
      const auto a = axisWeights(u, radius);
      EXPECT_LE(a.count, static_cast<int>(2 * radius));
      double raw = 0, mean = 0;
      for (int k = 0; k < a.count; ++k) {
        const double i = static_cast<double>(a.first + k);
        raw += cubicBSpline((i - u) / (radius / 2));
        EXPECT_NEAR(a.weight[static_cast<std::size_t>(k)],
                    cubicBSpline((i - u) / (radius / 2)) / (radius / 2), 1e-14);
        mean += a.weight[static_cast<std::size_t>(k)] * i;
      }
      EXPECT_NEAR(raw, radius / 2, 1e-12) << radius << " " << u;
      EXPECT_NEAR(mean, u, 1e-9 * std::max(1.0, std::abs(u))) << radius << " " << u;
    }
  }
  // Not at an odd radius: there the division by the sum is what keeps the mass.
  double raw = 0;
  for (long i = -3; i <= 3; ++i)
    raw += cubicBSpline((static_cast<double>(i) - 0.3) / 1.5);
  EXPECT_GT(std::abs(raw - 1.5), 1e-4);
}

TEST(VdbKernel, WiderRadiiReachFartherAndStillSumToOne) {
  const auto a = axisWeights(0.25, 3.5);  // voxels -3 .. 3, strictly within 3.5 of 0.25
  EXPECT_EQ(a.first, -3);
  EXPECT_EQ(a.count, 7);
  double sum = 0;
  for (int k = 0; k < a.count; ++k)
    sum += a.weight[static_cast<std::size_t>(k)];
  EXPECT_NEAR(sum, 1, 1e-15);
  const auto widest = axisWeights(0.5, 8);
  EXPECT_EQ(widest.count, 16);
}

TEST(VdbKernel, ASplatHoldsTheParticlesMassInKgPerCubicMetre) {
  const VolumeSettings volume{.voxelSize = 0.05, .kernelRadius = 2.7};
  double mass = 0;
  int voxels = 0;
  splatParticle({0.013, -1.2, 3.3}, 0.25, volume, [&](long, long, long, double density) {
    mass += density * 0.05 * 0.05 * 0.05;
    ++voxels;
  });
  EXPECT_NEAR(mass, 0.25, 1e-14);
  EXPECT_LE(voxels, 6 * 6 * 6);
}

TEST(VdbKernel, AParticleTooFarOutToIndexIsRefused) {
  const VolumeSettings volume{.voxelSize = 1e-9, .kernelRadius = 2};
  EXPECT_THROW(splatParticle({5, 0, 0}, 1, volume, [](long, long, long, double) {}),
               std::out_of_range);
}

// ---- The files ----

class VdbExport : public phase::testing::ScratchTest {
 protected:
  /// Each row of states.csv: its time and how many particles (6 numbers each) it holds.
  std::vector<std::pair<double, std::size_t>> statesRows(const fs::path& csv) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);  // header
    std::vector<std::pair<double, std::size_t>> rows;
    while (std::getline(in, line)) {
      std::stringstream fields(line);
      std::string field;
      std::getline(fields, field, ',');
      const double t = std::stod(field);
      std::size_t numbers = 0;
      while (std::getline(fields, field, ','))
        numbers += field.empty() ? 0 : 1;
      rows.emplace_back(t, numbers / 6);
    }
    return rows;
  }

  void writeScene(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
};

#ifdef PHASE_HAVE_OPENVDB

struct ReadBack {
  openvdb::FloatGrid::Ptr grid;
  openvdb::MetaMap::Ptr meta;
  double voxelSize = 0;
  double mass = 0;                 // sum of density * voxel volume, kg
  std::array<double, 3> centre{};  // the density's centre of mass, m
  openvdb::Index64 activeVoxels = 0;
};

ReadBack readBack(const fs::path& path) {
  openvdb::initialize();
  openvdb::io::File file(path.string());
  file.open();
  ReadBack r;
  r.meta = file.getMetadata();
  r.grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("density"));
  file.close();
  EXPECT_TRUE(r.grid) << path << ": no FloatGrid 'density'";
  if (!r.grid) return r;
  r.voxelSize = r.grid->voxelSize()[0];
  const double cell = r.voxelSize * r.voxelSize * r.voxelSize;
  std::array<double, 3> moment{};
  for (auto v = r.grid->cbeginValueOn(); v; ++v) {
    const double m = static_cast<double>(*v) * cell;
    const openvdb::Vec3d x = r.grid->indexToWorld(v.getCoord());
    r.mass += m;
    for (int d = 0; d < 3; ++d)
      moment[static_cast<std::size_t>(d)] += m * x[d];
  }
  for (int d = 0; d < 3; ++d)
    r.centre[static_cast<std::size_t>(d)] = moment[static_cast<std::size_t>(d)] / r.mass;
  r.activeVoxels = r.grid->activeVoxelCount();
  return r;
}

TEST_F(VdbExport, AGridBlenderAndHoudiniReadAsAFogVolumeInMetres) {
  // Index coordinates 2.5, 5 and 7.5, exact in binary.
  const std::vector<Point> positions = {{0.625, 1.25, 1.875}};
  const std::vector<double> masses = {0.002};
  const fs::path file = dir_ / "one.vdb";
  phase::cli::writeVdb(
      file, {.time = 1.25, .index = 7, .positions = positions, .masses = masses, .ages = {}},
      {.voxelSize = 0.25, .kernelRadius = 2});
  const ReadBack r = readBack(file);
  ASSERT_TRUE(r.grid);
  EXPECT_EQ(r.grid->getName(), "density");
  EXPECT_EQ(r.grid->getGridClass(), openvdb::GRID_FOG_VOLUME);
  EXPECT_TRUE(r.grid->transform().isLinear());
  EXPECT_DOUBLE_EQ(r.voxelSize, 0.25);
  EXPECT_TRUE(r.grid->hasUniformVoxels());
  EXPECT_EQ(r.grid->metaValue<std::string>("units"), "kg/m^3");
  EXPECT_DOUBLE_EQ(r.meta->metaValue<double>("time"), 1.25);
  EXPECT_EQ(r.meta->metaValue<std::int64_t>("frame"), 7);
  EXPECT_EQ(r.meta->metaValue<std::int64_t>("particles"), 1);
  EXPECT_DOUBLE_EQ(r.meta->metaValue<double>("mass"), 0.002);
  // The voxels strictly within 2 of each coordinate: 1 .. 4, 4 .. 6 (3 and 7 lie exactly 2
  // voxels away, where the kernel is 0) and 6 .. 9.
  EXPECT_EQ(r.activeVoxels, 4u * 3u * 4u);
  EXPECT_EQ(r.grid->evalActiveVoxelBoundingBox(),
            openvdb::CoordBBox(openvdb::Coord(1, 4, 6), openvdb::Coord(4, 6, 9)));
  EXPECT_NEAR(r.mass, 0.002, 0.002 * 1e-6);
}

TEST_F(VdbExport, AgesGiveAMassWeightedAgeGridOnTheDensitysVoxels) {
  // Two particles at one place (1 kg aged 1 s, 3 kg aged 3 s), a third 1 m away aged 10 s.
  const std::vector<Point> positions = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  const std::vector<double> masses = {1, 3, 2};
  const std::vector<double> ages = {1, 3, 10};
  const fs::path file = dir_ / "aged.vdb";
  phase::cli::writeVdb(
      file, {.time = 4, .index = 0, .positions = positions, .masses = masses, .ages = ages},
      {.voxelSize = 0.1, .kernelRadius = 2});
  openvdb::io::File in(file.string());
  in.open();
  auto age = openvdb::gridPtrCast<openvdb::FloatGrid>(in.readGrid("age"));
  auto density = openvdb::gridPtrCast<openvdb::FloatGrid>(in.readGrid("density"));
  in.close();
  ASSERT_TRUE(age && density);
  EXPECT_EQ(age->metaValue<std::string>("units"), "s");
  EXPECT_DOUBLE_EQ(age->voxelSize()[0], 0.1);
  EXPECT_EQ(age->activeVoxelCount(), density->activeVoxelCount());
  EXPECT_EQ(age->activeVoxelCount(), 2u * 27u);  // 3 voxels a side round each place
  auto a = age->getConstAccessor();
  EXPECT_NEAR(a.getValue(openvdb::Coord(0, 0, 0)), 2.5, 1e-6);  // (1 * 1 + 3 * 3) / 4
  EXPECT_NEAR(a.getValue(openvdb::Coord(1, -1, 1)), 2.5, 1e-6);
  EXPECT_NEAR(a.getValue(openvdb::Coord(10, 0, 0)), 10, 1e-6);
  EXPECT_NEAR(a.getValue(openvdb::Coord(9, 1, 0)), 10, 1e-6);

  // No ages, no age grid.
  phase::cli::writeVdb(
      file, {.time = 4, .index = 0, .positions = positions, .masses = masses, .ages = {}},
      {.voxelSize = 0.1, .kernelRadius = 2});
  openvdb::io::File again(file.string());
  again.open();
  EXPECT_TRUE(again.hasGrid("density"));
  EXPECT_FALSE(again.hasGrid("age"));
  again.close();
}

/// The density a particle of `mass` at index coordinates `u` gives voxel `c` by the closed form
/// of the kernel: a product of B-splines of scale radius / 2, each axis divided by its sum.
double closedForm(const Point& u, const std::array<long, 3>& c, double radius, double mass,
                  double voxel) {
  double density = mass / (voxel * voxel * voxel);
  for (std::size_t d = 0; d < 3; ++d) {
    double sum = 0;
    for (long i = static_cast<long>(std::floor(u[d])) - 20; i <= std::ceil(u[d]) + 20; ++i)
      sum += cubicBSpline((static_cast<double>(i) - u[d]) / (radius / 2));
    density *= cubicBSpline((static_cast<double>(c[d]) - u[d]) / (radius / 2)) / sum;
  }
  return density;
}

TEST_F(VdbExport, ASingleParticlesSplatIsTheKernelsClosedForm) {
  const Point x = {0.013, -0.021, 0.034};
  const std::vector<Point> positions = {x};
  const std::vector<double> masses = {0.5};
  for (double radius : {2.0, 3.0}) {
    const fs::path file = dir_ / "single.vdb";
    phase::cli::writeVdb(
        file, {.time = 0, .index = 0, .positions = positions, .masses = masses, .ages = {}},
        {.voxelSize = 0.01, .kernelRadius = radius});
    const ReadBack r = readBack(file);
    ASSERT_TRUE(r.grid);
    const Point u = {x[0] / 0.01, x[1] / 0.01, x[2] / 0.01};  // 1.3, -2.1, 3.4
    auto at = r.grid->getConstAccessor();
    for (const std::array<long, 3>& c : std::vector<std::array<long, 3>>{
             {1, -2, 3}, {2, -2, 4}, {0, -3, 5}, {-1, -1, 2}, {3, 0, 4}}) {
      const double expected = closedForm(u, c, radius, 0.5, 0.01);
      const float got = at.getValue(
          openvdb::Coord(static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2])));
      EXPECT_NEAR(got, expected, 1e-6 * expected + 1e-9)
          << "radius " << radius << ", voxel " << c[0] << " " << c[1] << " " << c[2];
    }
    // At radius 2, by hand: B(0.3) B(0.1) B(0.4) * 0.5 / 1e-6 kg/m^3 at the nearest voxel.
    if (radius == 2.0) {
      const double byHand = (2.0 / 3 - 0.09 + 0.0135) * (2.0 / 3 - 0.01 + 0.0005) *
                            (2.0 / 3 - 0.16 + 0.032) * 0.5 / 1e-6;
      EXPECT_NEAR(at.getValue(openvdb::Coord(1, -2, 3)), byHand, 1e-6 * byHand);
      EXPECT_GT(at.getValue(openvdb::Coord(3, -2, 3)), 0.0f);  // 1.7 voxels away: B(1.7) > 0
      EXPECT_FALSE(at.isValueOn(openvdb::Coord(4, -2, 3)));    // 2.7 voxels away: none
    }
  }
}

TEST_F(VdbExport, TotalMassAndCentreOfMassAreTheParticles) {
  std::mt19937 rng(7);
  std::normal_distribution<double> spread(0, 0.3);
  std::uniform_real_distribution<double> weight(1e-4, 3e-3);
  std::vector<Point> positions(5000);
  std::vector<double> masses(positions.size());
  double total = 0;
  Point moment{};
  for (std::size_t p = 0; p < positions.size(); ++p) {
    positions[p] = {spread(rng) + 1, 2 * spread(rng), spread(rng) - 0.5};
    masses[p] = weight(rng);
    total += masses[p];
    for (std::size_t d = 0; d < 3; ++d)
      moment[d] += masses[p] * positions[p][d];
  }
  // Exact first moments at even radii; at others off by a small fraction of a voxel.
  for (const auto& [radius, voxelsOff] :
       std::vector<std::pair<double, double>>{{2.0, 1e-4}, {4.0, 1e-4}, {1.0, 0.05}, {3.5, 0.05}}) {
    const double voxel = 0.03;
    const fs::path file = dir_ / "cloud.vdb";
    phase::cli::writeVdb(
        file, {.time = 0, .index = 0, .positions = positions, .masses = masses, .ages = {}},
        {.voxelSize = voxel, .kernelRadius = radius});
    const ReadBack r = readBack(file);
    ASSERT_TRUE(r.grid);
    EXPECT_NEAR(r.mass, total, 1e-5 * total) << "radius " << radius;
    for (std::size_t d = 0; d < 3; ++d)
      EXPECT_NEAR(r.centre[d], moment[d] / total, voxelsOff * voxel) << "radius " << radius;
  }
}

TEST_F(VdbExport, SmokeSceneEndToEnd) {
  const fs::path out = dir_ / "smoke";
  const Outcome o = phase("run " + std::string(PHASE_SOURCE_DIR) +
                          "/scenes/smoke.toml --duration 1 --fps 10 --format vdb --voxel-size "
                          "0.03 --out " +
                          out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("wrote " + (out / "vdb").string()), std::string::npos) << o.out;
  const auto rows = statesRows(out / "states.csv");
  ASSERT_EQ(rows.size(), 11u);  // t = 0, 0.1, ..., 1
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(out / "vdb"))
    files += entry.path().extension() == ".vdb" ? 1 : 0;
  EXPECT_EQ(files, rows.size());
  for (std::size_t f = 0; f < rows.size(); ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "smoke_%05zu.vdb", f);
    const ReadBack r = readBack(out / "vdb" / name);
    ASSERT_TRUE(r.grid) << name;
    EXPECT_DOUBLE_EQ(r.voxelSize, 0.03);
    EXPECT_NEAR(r.meta->metaValue<double>("time"), rows[f].first, 1e-9) << name;
    EXPECT_EQ(r.meta->metaValue<std::int64_t>("particles"),
              static_cast<std::int64_t>(rows[f].second));
    const double mass = 0.001 * static_cast<double>(rows[f].second);  // the emitter's mass
    EXPECT_NEAR(r.mass, mass, 1e-5 * mass) << name;
    if (f > 0) {
      EXPECT_GT(r.activeVoxels, 0u);
    }
  }
  EXPECT_GT(rows.back().second, 150u);                   // 200 per second for 1 s, none expired yet
  for (const auto& entry : fs::directory_iterator(out))  // no staging folder left
    EXPECT_FALSE(entry.path().filename().string().starts_with(".")) << entry.path();
}

TEST_F(VdbExport, TheSceneSetsTheVoxelAndTheFlagOverridesIt) {
  writeScene("chain.toml",
             "[simulation]\nduration = 0.2\nfps = 10\n\n[output]\nformats = [\"vdb\"]\n"
             "voxel_size = 0.1\nkernel_radius = 3\n\n[[string]]\nparticles = 5\nmass = 0.2\n");
  const fs::path scene = dir_ / "chain.toml";
  Outcome o = phase("run " + scene.string() + " --out " + (dir_ / "a").string());
  ASSERT_EQ(o.code, 0) << o.err;
  ReadBack r = readBack(dir_ / "a" / "vdb" / "chain_00002.vdb");
  ASSERT_TRUE(r.grid);
  EXPECT_DOUBLE_EQ(r.voxelSize, 0.1);
  EXPECT_EQ(r.meta->metaValue<std::string>("kernel"), "cubic B-spline, radius 3 voxels");
  EXPECT_NEAR(r.mass, 1.0, 1e-5);  // 5 particles of 0.2 kg, the pinned one included

  o = phase("run " + scene.string() + " --voxel-size 0.025 --out " + (dir_ / "b").string());
  ASSERT_EQ(o.code, 0) << o.err;
  r = readBack(dir_ / "b" / "vdb" / "chain_00000.vdb");
  ASSERT_TRUE(r.grid);
  EXPECT_DOUBLE_EQ(r.voxelSize, 0.025);
  EXPECT_NEAR(r.mass, 1.0, 1e-5);
}

TEST_F(VdbExport, ClothIsSplattedLikeAnyParticles) {
  const fs::path out = dir_ / "cloth";
  const Outcome o = phase("run " + std::string(PHASE_SOURCE_DIR) +
                          "/scenes/cloth-on-sphere.toml --duration 0.1 --fps 10 --format vdb "
                          "--out " +
                          out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const ReadBack r = readBack(out / "vdb" / "cloth-on-sphere_00001.vdb");
  ASSERT_TRUE(r.grid);
  const double particles = static_cast<double>(r.meta->metaValue<std::int64_t>("particles"));
  EXPECT_EQ(particles, 400);
  EXPECT_NEAR(r.mass, r.meta->metaValue<double>("mass"), 1e-5 * r.mass);
  EXPECT_GT(r.activeVoxels, 400u);
}

TEST_F(VdbExport, AParticleBeyondTheGridsReachFailsTheRunAndLeavesNoFrames) {
  const fs::path out = dir_ / "far";
  const Outcome o = phase("run string --format vdb --voxel-size 1e-10 --out " + out.string());
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("--format vdb, frame 0 (t = 0 s): a particle at (0.2222222222222222, "),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find(" m is more than 2^30 voxels of 1e-10 m from the origin"), std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(out / "vdb"));
  EXPECT_FALSE(fs::exists(out / "states.csv"));
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out));  // no staging folder left
}

TEST_F(VdbExport, APlainOdeHasNoParticlesToSplat) {
  const fs::path out = dir_ / "circle";
  const Outcome o = phase("run circle --format vdb --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--format vdb splats particles with masses"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out));
}

#else  // built without OpenVDB

TEST_F(VdbExport, WithoutOpenVdbTheFormatIsRefusedAndNothingWritten) {
  EXPECT_FALSE(phase::cli::vdbAvailable());
  const fs::path out = dir_ / "result";
  const Outcome o = phase("run string --format vdb --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("this phase was built without OpenVDB; install libopenvdb-dev and "
                       "rebuild"),
            std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(out));
}

#endif

TEST_F(VdbExport, ABadVoxelSizeOnTheCommandLineIsNamedAndNothingWritten) {
  const fs::path out = dir_ / "result";
  for (const std::string bad : {"0", "-0.1", "nan", "inf"}) {
    const Outcome o =
        phase("run string --format vdb --voxel-size " + bad + " --out " + out.string());
    EXPECT_EQ(o.code, 2) << bad;
    EXPECT_NE(o.err.find("--voxel-size must be a positive finite length in metres, got"),
              std::string::npos)
        << bad << ": " << o.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
}

TEST_F(VdbExport, ABadVoxelOrKernelInASceneFileIsLocated) {
  struct Case {
    std::string line, message;
  };
  for (const Case& c : std::vector<Case>{
           {"voxel_size = 0", ":3:14: [output] voxel_size: expected a number > 0, got 0"},
           {"voxel_size = -0.5", ":3:14: [output] voxel_size: expected a number > 0, got -0.5"},
           {"voxel_size = nan", ":3:14: [output] voxel_size: expected a number > 0, got nan"},
           {"kernel_radius = 0.5",
            ":3:17: [output] kernel_radius: expected voxels between 1 and 8, got 0.5"},
           {"kernel_radius = 9",
            ":3:17: [output] kernel_radius: expected voxels between 1 and 8, got 9"}}) {
    writeScene("bad.toml", "[output]\nformats = [\"vdb\"]\n" + c.line + "\n\n[[string]]\n");
    const fs::path out = dir_ / "result";
    const Outcome o = phase("run " + (dir_ / "bad.toml").string() + " --out " + out.string());
    EXPECT_EQ(o.code, 2) << c.line;
    EXPECT_NE(o.err.find("bad.toml" + c.message), std::string::npos) << c.line << ": " << o.err;
    EXPECT_FALSE(fs::exists(out)) << c.line;
  }
}

}  // namespace
