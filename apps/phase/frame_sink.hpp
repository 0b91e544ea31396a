#pragma once
// Where `phase render` puts its frames: an MP4 (H.264) or animated GIF encoded by an ffmpeg
// process, or a folder of PNG files. Each appears under its final name only when complete.
#include <filesystem>
#include <memory>

#include "framebuffer.hpp"

namespace phase::cli {

enum class FrameSinkKind { mp4, gif, pngFolder };

/// The kind `out` asks for: .mp4, .gif, or (no extension) a folder of PNG frames. Throws
/// UsageError for another extension, an odd size for MP4 (H.264 with 4:2:0 chroma needs even
/// sides), or a missing ffmpeg.
FrameSinkKind frameSinkKind(const std::filesystem::path& out, int width, int height);

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void add(const render::Image& frame) = 0;
  /// Finishes the file or folder and moves it into place; throws RunFailure on failure.
  virtual void commit() = 0;
};

/// Opens a sink of `kind` writing to a temporary name beside `out`.
std::unique_ptr<FrameSink> makeFrameSink(FrameSinkKind kind, const std::filesystem::path& out,
                                         int width, int height, double fps);

}  // namespace phase::cli
