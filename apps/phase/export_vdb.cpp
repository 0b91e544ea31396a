// The OpenVDB writer of `--format vdb`; built only when CMake found OpenVDB
// (export_vdb_absent.cpp otherwise).
#include "export_vdb.hpp"

#include <fmt/format.h>
#include <openvdb/openvdb.h>
#include <tbb/task_arena.h>

#include <mutex>
#include <numeric>
#include <unordered_map>

#include "errors.hpp"
#include "export_vdb_splat.hpp"
#include "phase/particles/particle_system.hpp"

namespace phase::cli {
namespace {

void initializeOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

/// A voxel's sums: density (kg/m^3) and density times age, for the mass-weighted mean age.
struct VoxelSums {
  double density = 0;
  double densityAge = 0;
};

/// The splat, summed in double precision (a voxel may gather thousands of particles) and only
/// then rounded to the float grids that volume tools read. The sums are kept in a hash map,
/// not a (double) grid: a grid's upper nodes are large and each frame would allocate them.
std::unordered_map<openvdb::Coord, VoxelSums> splat(const VdbFrame& frame,
                                                    const VolumeSettings& volume) {
  std::unordered_map<openvdb::Coord, VoxelSums> sums;  // OpenVDB gives Coord a std::hash
  for (std::size_t p = 0; p < frame.positions.size(); ++p) {
    const double age = frame.ages.empty() ? 0 : frame.ages[p];
    splatParticle(
        frame.positions[p], frame.masses[p], volume,
        [&sums, age](long i, long j, long k, double density) {
          VoxelSums& v =
              sums[openvdb::Coord(static_cast<openvdb::Int32>(i), static_cast<openvdb::Int32>(j),
                                  static_cast<openvdb::Int32>(k))];
          v.density += density;
          v.densityAge += density * age;
        });
  }
  return sums;
}

openvdb::FloatGrid::Ptr makeGrid(const std::string& name, const char* units,
                                 const VolumeSettings& volume) {
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName(name);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(volume.voxelSize));
  grid->setCreator("phase");
  grid->insertMeta("units", openvdb::StringMetadata(units));
  return grid;
}

/// `density`, a fog volume, and with ages `age`, the mass-weighted mean age of what each
/// voxel holds (s), on the same voxels: a shader can fade or colour the smoke by it.
openvdb::GridCPtrVec grids(const VdbFrame& frame, const VolumeSettings& volume) {
  const auto sums = splat(frame, volume);
  auto density = makeGrid("density", "kg/m^3", volume);
  density->setGridClass(openvdb::GRID_FOG_VOLUME);
  auto d = density->getAccessor();
  for (const auto& [coord, v] : sums)
    d.setValue(coord, static_cast<float>(v.density));
  if (frame.ages.empty()) return {density};
  auto age = makeGrid("age", "s", volume);
  auto a = age->getAccessor();
  for (const auto& [coord, v] : sums)
    a.setValue(coord, static_cast<float>(v.densityAge / v.density));
  return {density, age};
}

}  // namespace

bool vdbAvailable() {
  return true;
}

void requireVdb(const PhysicalSystem& system) {
  if (dynamic_cast<const ParticleSystem*>(&system) == nullptr) {
    throw UsageError(
        "--format vdb splats particles with masses into a density volume; this system has "
        "none (it is a plain ODE: use a particle system or a scene file)");
  }
}

void writeVdb(const std::filesystem::path& path, const VdbFrame& frame,
              const VolumeSettings& volume) {
  if (frame.masses.size() != frame.positions.size() ||
      (!frame.ages.empty() && frame.ages.size() != frame.positions.size())) {
    throw std::invalid_argument("writeVdb: as many masses (and ages, if any) as positions");
  }
  initializeOpenVdb();
  openvdb::GridCPtrVec written;
  try {
    written = grids(frame, volume);
  } catch (const std::out_of_range& e) {
    throw RunFailure(
        fmt::format("--format vdb, frame {} (t = {} s): {}", frame.index, frame.time, e.what()));
  }
  openvdb::MetaMap meta;
  meta.insertMeta("time", openvdb::DoubleMetadata(frame.time));
  meta.insertMeta("frame", openvdb::Int64Metadata(static_cast<std::int64_t>(frame.index)));
  meta.insertMeta("particles",
                  openvdb::Int64Metadata(static_cast<std::int64_t>(frame.positions.size())));
  meta.insertMeta("mass", openvdb::DoubleMetadata(
                              std::accumulate(frame.masses.begin(), frame.masses.end(), 0.0)));
  meta.insertMeta("voxel_size", openvdb::DoubleMetadata(volume.voxelSize));
  meta.insertMeta("kernel", openvdb::StringMetadata(fmt::format("cubic B-spline, radius {} voxels",
                                                                volume.kernelRadius)));
  // One thread: OpenVDB's writer runs its statistics (bounding box, voxel count) in TBB
  // tasks, whose start and spinning cost far more than a few thousand voxels take.
  tbb::task_arena serial(1);
  serial.execute([&] {
    try {
      openvdb::io::File file(path.string());
      file.write(written, meta);
      file.close();
    } catch (const openvdb::Exception& e) {
      throw RunFailure("cannot write " + path.string() + ": " + e.what());
    }
  });
}

}  // namespace phase::cli
