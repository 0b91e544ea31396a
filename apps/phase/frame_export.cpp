#include "frame_export.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "errors.hpp"
#include "export_obj.hpp"
#include "export_vdb.hpp"
#include "export_vtk.hpp"

namespace phase::cli {
namespace fs = std::filesystem;
namespace {

/// A text file per frame, `PREFIX_00012.EXT`, and optionally an index of them at the end,
/// `PREFIX.INDEX_EXT`.
class TextFrames final : public FrameWriter {
 public:
  using FrameText = std::string (*)(const FrameData&, double);
  using IndexText = std::string (*)(const std::vector<std::string>&, const std::vector<double>&);
  TextFrames(std::string prefix, std::string extension, FrameText text, IndexText index = nullptr,
             std::string indexExtension = "")
      : prefix_(std::move(prefix)),
        extension_(std::move(extension)),
        indexExtension_(std::move(indexExtension)),
        text_(text),
        index_(index) {}

  std::string frame(const FrameData& frame, double t, std::size_t index,
                    const fs::path& folder) override {
    const std::string file = fmt::format("{}_{:05d}.{}", prefix_, index, extension_);
    writeTextFile(folder / file, text_(frame, t));
    return file;
  }
  void finish(const fs::path& folder, const std::vector<std::string>& files,
              const std::vector<double>& times) override {
    if (index_ != nullptr) {
      writeTextFile(folder / (prefix_ + "." + indexExtension_), index_(files, times));
    }
  }

 private:
  std::string prefix_, extension_, indexExtension_;
  FrameText text_;
  IndexText index_;
};

std::string vtpFrame(const FrameData& frame, double) {
  return vtpText(frame);
}

/// An OpenVDB file per frame (export_vdb.hpp), splatted with the run's volume settings.
class VdbFrames final : public FrameWriter {
 public:
  VdbFrames(std::string prefix, const VolumeSettings& volume)
      : prefix_(std::move(prefix)), volume_(volume) {}

  std::string frame(const FrameData& frame, double t, std::size_t index,
                    const fs::path& folder) override {
    const std::string file = fmt::format("{}_{:05d}.vdb", prefix_, index);
    writeVdb(folder / file,
             {.time = t,
              .index = index,
              .positions = frame.positions,
              .masses = frame.masses,
              .ages = frame.ages},
             volume_);
    return file;
  }

 private:
  std::string prefix_;
  VolumeSettings volume_;
};

}  // namespace

void writeTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw RunFailure("cannot write " + path.string());
}

const std::vector<ExportFormat>& exportFormats() {
  // A new format is a row here: its writer gets every frame's FrameData.
  static const std::vector<ExportFormat> formats = {
      {"vtk", "ParaView: a .vtp per frame and a .pvd collection",
       [](const ExportContext& c) -> std::unique_ptr<FrameWriter> {
         return std::make_unique<TextFrames>(c.prefix, "vtp", vtpFrame, pvdText, "pvd");
       }},
      {"obj", "Blender, Houdini: an .obj per frame, an object per cloth",
       [](const ExportContext& c) -> std::unique_ptr<FrameWriter> {
         return std::make_unique<TextFrames>(c.prefix, "obj", objText);
       }},
      {"vdb", "Blender, Houdini: an OpenVDB density volume per frame",
       [](const ExportContext& c) -> std::unique_ptr<FrameWriter> {
         return std::make_unique<VdbFrames>(c.prefix, c.volume);
       },
       requireVdb},
  };
  return formats;
}

void addExportOptions(CLI::App& run, std::vector<std::string>& formats) {
  // csv and npz hold the whole run in one file each, written by the frame sink.
  std::vector<std::string> names = {"csv", "npz"};
  std::string help =
      "also write frames as npz (NumPy DIR/frames.npz: times, energies, states (frames x "
      "dimension; flat, with offsets, when the dimension changes)),";
  for (const ExportFormat& f : exportFormats()) {
    names.push_back(f.name);
    help += fmt::format(" {} ({}),", f.name, f.description);
  }
  help += " into DIR/FORMAT; csv is always written";
  run.add_option("--format", formats, help)->delimiter(',')->check(CLI::IsMember(names));
}

FrameExport::FrameExport(const std::vector<std::string>& formats, const PhysicalSystem& system,
                         fs::path folder, std::string name, VolumeSettings volume)
    : system_(system), folder_(std::move(folder)), name_(std::move(name)), volume_(volume) {
  for (const auto& format : formats) {
    if (format == "csv" || format == "npz") continue;  // npz: export_npz.hpp
    const auto& table = exportFormats();
    const auto row = std::find_if(table.begin(), table.end(),
                                  [&](const ExportFormat& f) { return f.name == format; });
    if (row == table.end()) throw UsageError("--format: unknown '" + format + "'");
    if (row->check != nullptr) row->check(system_);
    bool seen = false;
    for (const auto& s : sequences_)
      seen = seen || s.format == format;
    if (!seen) {
      sequences_.push_back({format,
                            row->make({name_, volume_}),
                            folder_ / fmt::format(".{}.partial-{}", format, ::getpid()),
                            {}});
    }
  }
}

FrameExport::~FrameExport() {
  std::error_code ignored;
  for (const auto& s : sequences_)
    fs::remove_all(s.staging, ignored);
}

void FrameExport::frame(double t, std::span<const double> X) {
  if (sequences_.empty()) return;
  const FrameData data = frameData(system_, t, X);
  for (auto& s : sequences_) {
    if (s.files.empty()) {
      fs::remove_all(s.staging);
      fs::create_directories(s.staging);
    }
    s.files.push_back(s.writer->frame(data, t, times_.size(), s.staging));
  }
  times_.push_back(t);
}

void FrameExport::commit() {
  for (auto& s : sequences_) {
    s.writer->finish(s.staging, s.files, times_);
    const fs::path target = folder_ / s.format;
    std::error_code error;
    fs::remove_all(target, error);  // the sequence of an earlier run
    fs::rename(s.staging, target, error);
    if (error)
      throw RunFailure("cannot move frames into " + target.string() + ": " + error.message());
    written_.push_back(target);
  }
}

}  // namespace phase::cli
