#pragma once
// PNG files of rendered images (stb_image_write and stb_image from Debian's libstb-dev).
#include <filesystem>

#include "framebuffer.hpp"

namespace phase::render {

/// Writes `image` as a PNG at `path`; returns false when the file cannot be written.
bool writePng(const Image& image, const std::filesystem::path& path);

/// Reads a PNG as RGB; throws std::runtime_error when it cannot.
Image readPng(const std::filesystem::path& path);

}  // namespace phase::render
