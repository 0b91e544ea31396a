#pragma once
// `phase run --format vtk|obj`: each output frame also written for other tools, into
// DIR/vtk (a .vtp per frame and a .pvd collection) or DIR/obj (an .obj per frame). Frames go to
// a hidden staging folder first; only a finished run moves it into place, so a run that fails
// leaves no partial sequence.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "phase/particles/physical_system.hpp"
#include "phase/scene/scene.hpp"

namespace phase::cli {

/// Adds --format to `run`: csv (always written), vtk, obj; repeatable or comma-separated.
void addExportOptions(CLI::App& run, std::vector<std::string>& formats);

class FrameExport {
 public:
  /// Nothing is written until the first frame. `name` prefixes the files (the system's name).
  FrameExport(const std::vector<std::string>& formats, const PhysicalSystem& system,
              std::filesystem::path folder, std::string name, VolumeSettings volume = {});
  ~FrameExport();
  FrameExport(const FrameExport&) = delete;
  FrameExport& operator=(const FrameExport&) = delete;

  void frame(double t, std::span<const double> X);
  /// Moves the finished sequences into place (replacing earlier ones); throws RunFailure.
  void commit();
  /// The folders commit() filled, for the summary.
  const std::vector<std::filesystem::path>& written() const { return written_; }

 private:
  struct Sequence {
    std::string format;  // "vtk" or "obj"
    std::filesystem::path staging;
    std::vector<std::string> files;
  };
  const PhysicalSystem& system_;
  std::filesystem::path folder_;
  std::string name_;
  VolumeSettings volume_;  // for vdb
  std::vector<Sequence> sequences_;
  std::vector<double> times_;
  std::vector<std::filesystem::path> written_;
};

}  // namespace phase::cli
