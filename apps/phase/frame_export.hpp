#pragma once
// `phase run --format vtk|obj|vdb`: each output frame also written for other tools, into
// DIR/vtk (a .vtp per frame and a .pvd collection), DIR/obj (an .obj per frame) or DIR/vdb (an
// OpenVDB volume per frame). Frames go to
// a hidden staging folder first; only a finished run moves it into place, so a run that fails
// leaves no partial sequence. The formats are the rows of one table (frame_export.cpp).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "frame_data.hpp"
#include "phase/particles/physical_system.hpp"
#include "phase/scene/scene.hpp"

namespace phase::cli {

/// Writes one format's files into its staging folder: a file per frame, and whatever closes
/// the sequence (ParaView's .pvd) at the end. A format that keeps the whole run in one file
/// may collect in frame() and write in finish().
class FrameWriter {
 public:
  virtual ~FrameWriter() = default;
  /// Writes frame number `index` (time t) into `folder` and returns the file's name.
  virtual std::string frame(const FrameData& frame, double t, std::size_t index,
                            const std::filesystem::path& folder) = 0;
  /// Called once after the last frame, with every file frame() returned and the frames' times.
  virtual void finish(const std::filesystem::path& folder, const std::vector<std::string>& files,
                      const std::vector<double>& times) {
    (void)folder, (void)files, (void)times;
  }
};

/// What a format's writer is made from.
struct ExportContext {
  std::string prefix;     ///< starts each file's name (the system's name)
  VolumeSettings volume;  ///< voxel size and kernel, for volume formats
};

/// A --format value other than csv: its name (also the folder under DIR) and what it writes.
struct ExportFormat {
  std::string name;
  std::string description;  ///< for --help
  std::unique_ptr<FrameWriter> (*make)(const ExportContext& context);
  /// Throws UsageError when the format cannot be written for the system (or is not built in).
  void (*check)(const PhysicalSystem& system) = nullptr;
};

/// The formats --format accepts besides csv.
const std::vector<ExportFormat>& exportFormats();

/// Adds --format to `run`: csv (always written) or one of exportFormats(); repeatable or
/// comma-separated.
void addExportOptions(CLI::App& run, std::vector<std::string>& formats);

class FrameExport {
 public:
  /// Nothing is written until the first frame. `name` prefixes the files (the system's name).
  /// Throws UsageError for a format that is not csv or in exportFormats().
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
    std::string format;
    std::unique_ptr<FrameWriter> writer;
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

/// Writes `text` to `path`; throws RunFailure when it cannot (for FrameWriters).
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace phase::cli
