#pragma once
// PNG files of rendered images (stb_image_write and stb_image from Debian's libstb-dev).
#include <filesystem>
#include <string>

#include "framebuffer.hpp"

namespace phase::render {

/// Writes `image` as a PNG at `path`; returns false when the file cannot be written.
bool writePng(const Image& image, const std::filesystem::path& path);

/// `image` as the bytes of a PNG file; empty when it cannot be encoded.
std::string encodePng(const Image& image);

/// Reads a PNG as RGB; throws std::runtime_error when it cannot.
Image readPng(const std::filesystem::path& path);

}  // namespace phase::render
