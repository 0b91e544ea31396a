// `--format vdb` in a phase built without OpenVDB (PHASE_WITH_OPENVDB=OFF, or AUTO and
// libopenvdb-dev not found): refused before anything is written.
#include "errors.hpp"
#include "export_vdb.hpp"

namespace phase::cli {
namespace {

[[noreturn]] void refuse() {
  throw UsageError(
      "--format vdb: this phase was built without OpenVDB; install libopenvdb-dev and rebuild");
}

}  // namespace

bool vdbAvailable() {
  return false;
}

void requireVdb(const PhysicalSystem&) {
  refuse();
}

void writeVdb(const std::filesystem::path&, const VdbFrame&, const VolumeSettings&) {
  refuse();
}

}  // namespace phase::cli
