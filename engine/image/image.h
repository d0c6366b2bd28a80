// RGBA8 images on disk (PNG through stb) and contact sheets of frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/file.h"
#include "engine/base/result.h"

namespace frond {

struct ImageRgba {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> pixels;  // width * height * 4, rows top to bottom
};

// The image as PNG file bytes (stb, in memory).
Result<std::string> encodePng(const ImageRgba& image);
// Encodes and writes the PNG to a temporary beside `path`, not yet in place (engine/base/file.h:
// a link or a target that is not a regular file is refused; every write checked).
Result<PendingFile> writePngTemporary(const std::string& path, const ImageRgba& image);
// writePngTemporary, then into place: whole or not at all (writeFileAtomically's rules).
Result<bool> writePng(const std::string& path, const ImageRgba& image);
Result<ImageRgba> readPng(const std::string& path);

// Tiles images (all of one size) into a grid `columns` wide, scaling each down by `shrink`.
ImageRgba contactSheet(const std::vector<ImageRgba>& frames, int columns, int shrink);

}  // namespace frond
