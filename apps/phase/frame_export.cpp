#include "frame_export.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include <fstream>

#include "errors.hpp"
#include "export_obj.hpp"
#include "export_vtk.hpp"
#include "frame_data.hpp"

namespace phase::cli {
namespace fs = std::filesystem;
namespace {

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw RunFailure("cannot write " + path.string());
}

}  // namespace

void addExportOptions(CLI::App& run, std::vector<std::string>& formats) {
  run.add_option("--format", formats,
                 "also write frames as vtk (ParaView .vtp + .pvd), obj (OBJ sequence) or npz "
                 "(NumPy DIR/frames.npz: times, energies, states (frames x dimension; flat, with "
                 "offsets, when the dimension changes)); csv is always written")
      ->delimiter(',')
      ->check(CLI::IsMember({"csv", "vtk", "obj", "npz"}));
}

FrameExport::FrameExport(const std::vector<std::string>& formats, const PhysicalSystem& system,
                         fs::path folder, std::string name)
    : system_(system), folder_(std::move(folder)), name_(std::move(name)) {
  for (const auto& format : formats) {
    if (format == "csv" || format == "npz") continue;  // npz: export_npz.hpp
    if (format != "vtk" && format != "obj") throw UsageError("--format: unknown '" + format + "'");
    bool seen = false;
    for (const auto& s : sequences_)
      seen = seen || s.format == format;
    if (!seen) {
      sequences_.push_back(
          {format, folder_ / fmt::format(".{}.partial-{}", format, ::getpid()), {}});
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
    const std::string file =
        fmt::format("{}_{:05d}.{}", name_, times_.size(), s.format == "vtk" ? "vtp" : "obj");
    writeFile(s.staging / file, s.format == "vtk" ? vtpText(data) : objText(data, t));
    s.files.push_back(file);
  }
  times_.push_back(t);
}

void FrameExport::commit() {
  for (auto& s : sequences_) {
    if (s.format == "vtk") writeFile(s.staging / (name_ + ".pvd"), pvdText(s.files, times_));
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
