// RGBA8 images on disk (PNG through stb) and contact sheets of frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/result.h"

namespace frond {

struct ImageRgba {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> pixels;  // width * height * 4, rows top to bottom
};

// Writes to `path` + ".tmp" then renames, so a failed or interrupted write leaves no file that
// looks complete.
Result<bool> writePng(const std::string& path, const ImageRgba& image);
Result<ImageRgba> readPng(const std::string& path);

// Tiles images (all of one size) into a grid `columns` wide, scaling each down by `shrink`.
ImageRgba contactSheet(const std::vector<ImageRgba>& frames, int columns, int shrink);

}  // namespace frond
