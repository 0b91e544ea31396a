#include "frame_sink.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include "atomic_file.hpp"
#include "errors.hpp"
#include "image_file.hpp"
#include "subprocess.hpp"

namespace phase::cli {
namespace fs = std::filesystem;
namespace {

/// A hidden temporary name beside `out`, keeping its extension.
fs::path partialName(const fs::path& out) {
  return out.parent_path() /
         fmt::format(".{}.partial-{}{}", out.stem().string(), ::getpid(), out.extension().string());
}

/// Raw RGB frames piped into ffmpeg, which encodes them to the temporary file.
class FfmpegSink final : public FrameSink {
 public:
  FfmpegSink(FrameSinkKind kind, const fs::path& out, int width, int height, double fps)
      : out_(out), partial_(partialName(out)), log_(partial_.string() + ".log") {
    std::vector<std::string> args = {"ffmpeg",
                                     "-hide_banner",
                                     "-loglevel",
                                     "error",
                                     "-y",
                                     "-f",
                                     "rawvideo",
                                     "-pix_fmt",
                                     "rgb24",
                                     "-s",
                                     fmt::format("{}x{}", width, height),
                                     "-r",
                                     fmt::format("{}", fps),
                                     "-i",
                                     "-"};
    if (kind == FrameSinkKind::mp4) {
      args.insert(args.end(), {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt",
                               "yuv420p", "-movflags", "+faststart", "-f", "mp4"});
    } else {
      // One pass with a palette made for this clip keeps the GIF's colours clean.
      args.insert(args.end(), {"-filter_complex",
                               "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse",
                               "-loop", "0", "-f", "gif"});
    }
    args.push_back(partial_.string());
    process_ = std::make_unique<Subprocess>(args, log_, true);
  }

  ~FfmpegSink() override {
    process_.reset();  // kills ffmpeg if the frames never all came
    std::error_code ignored;
    fs::remove(partial_, ignored);
    fs::remove(log_, ignored);
  }

  void add(const render::Image& frame) override {
    if (!process_->write(frame.rgb.data(), frame.rgb.size())) failed_ = true;
  }

  void commit() override {
    const int status = process_->wait();
    if (failed_ || status != 0) {
      const std::string why = lastLine(log_);
      throw RunFailure(
          fmt::format("ffmpeg failed (exit status {}){}", status, why.empty() ? "" : ": " + why));
    }
    std::error_code error;
    fs::rename(partial_, out_, error);
    if (error)
      throw RunFailure("cannot move the video to " + out_.string() + ": " + error.message());
  }

 private:
  fs::path out_, partial_, log_;
  std::unique_ptr<Subprocess> process_;
  bool failed_ = false;
};

/// PNG frames written into a hidden folder, then moved into the output folder together.
class PngFolderSink final : public FrameSink {
 public:
  explicit PngFolderSink(const fs::path& out) : out_(out), partial_(partialName(out)) {
    fs::remove_all(partial_);
    fs::create_directories(partial_);
  }
  ~PngFolderSink() override {
    std::error_code ignored;
    fs::remove_all(partial_, ignored);
  }

  void add(const render::Image& frame) override {
    const fs::path file = partial_ / fmt::format("frame_{:05d}.png", count_++);
    if (!render::writePng(frame, file)) throw RunFailure("cannot write " + file.string());
  }

  void commit() override {
    std::error_code error;
    fs::create_directories(out_, error);
    if (error) throw RunFailure("cannot create " + out_.string() + ": " + error.message());
    // Frames of an earlier, longer render would otherwise linger after ours.
    for (const auto& entry : fs::directory_iterator(out_)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with("frame_") && entry.path().extension() == ".png") fs::remove(entry);
    }
    for (const auto& entry : fs::directory_iterator(partial_))
      fs::rename(entry.path(), out_ / entry.path().filename());
  }

 private:
  fs::path out_, partial_;
  int count_ = 0;
};

}  // namespace

FrameSinkKind frameSinkKind(const fs::path& out, int width, int height) {
  const std::string ext = out.extension().string();
  FrameSinkKind kind;
  if (ext == ".mp4") {
    kind = FrameSinkKind::mp4;
  } else if (ext == ".gif") {
    kind = FrameSinkKind::gif;
  } else if (ext.empty()) {
    return FrameSinkKind::pngFolder;
  } else {
    throw UsageError("--out " + out.string() + ": unknown output type '" + ext +
                     "'; use FILE.mp4, FILE.gif, or a folder (no extension) for PNG frames");
  }
  if (kind == FrameSinkKind::mp4 && (width % 2 != 0 || height % 2 != 0)) {
    throw UsageError(
        fmt::format("an MP4 needs an even width and height, got {}x{}", width, height));
  }
  if (!onPath("ffmpeg")) {
    throw UsageError("writing " + ext + " needs ffmpeg, which is not on PATH (install it, or " +
                     "render PNG frames to a folder)");
  }
  return kind;
}

std::unique_ptr<FrameSink> makeFrameSink(FrameSinkKind kind, const fs::path& out, int width,
                                         int height, double fps) {
  // What a killed render left beside the target (its partial video, log or PNG folder).
  removeLeftovers(out.parent_path().empty() ? fs::path(".") : out.parent_path());
  if (kind == FrameSinkKind::pngFolder) return std::make_unique<PngFolderSink>(out);
  return std::make_unique<FfmpegSink>(kind, out, width, height, fps);
}

}  // namespace phase::cli
