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

/// The splat, summed in double precision (a voxel may gather thousands of particles) and only
/// then rounded to the float grid that volume tools read. The sums are kept in a hash map, not
/// a second (double) grid: a grid's upper nodes are large and each frame would allocate them.
openvdb::FloatGrid::Ptr densityGrid(const VdbFrame& frame, const VolumeSettings& volume) {
  std::unordered_map<openvdb::Coord, double> sum;  // OpenVDB gives Coord a std::hash
  for (std::size_t p = 0; p < frame.positions.size(); ++p) {
    splatParticle(
        frame.positions[p], frame.masses[p], volume,
        [&sum](long i, long j, long k, double density) {
          sum[openvdb::Coord(static_cast<openvdb::Int32>(i), static_cast<openvdb::Int32>(j),
                             static_cast<openvdb::Int32>(k))] += density;
        });
  }
  auto grid = openvdb::FloatGrid::create(0.0f);
  auto out = grid->getAccessor();
  for (const auto& [coord, density] : sum)
    out.setValue(coord, static_cast<float>(density));
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(volume.voxelSize));
  grid->setCreator("phase");
  grid->insertMeta("units", openvdb::StringMetadata("kg/m^3"));
  return grid;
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
  if (frame.masses.size() != frame.positions.size()) {
    throw std::invalid_argument("writeVdb: as many masses as positions expected");
  }
  initializeOpenVdb();
  openvdb::FloatGrid::Ptr grid;
  try {
    grid = densityGrid(frame, volume);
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
      file.write(openvdb::GridCPtrVec{grid}, meta);
      file.close();
    } catch (const openvdb::Exception& e) {
      throw RunFailure("cannot write " + path.string() + ": " + e.what());
    }
  });
}

}  // namespace phase::cli
