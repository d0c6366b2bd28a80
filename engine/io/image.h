// RGBA8 images on disk (PNG through stb) and the comparisons the golden-image tests make.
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

struct ImageDiff {
    double differingFraction = 0.0;  // pixels whose largest channel difference > tolerance
    int maxDifference = 0;           // largest channel difference anywhere
};

// Images must be the same size.
ImageDiff compareImages(const ImageRgba& a, const ImageRgba& b, int tolerance);
// |a - b| per channel scaled by `gain`, alpha opaque: a picture of where images differ.
ImageRgba diffImage(const ImageRgba& a, const ImageRgba& b, int gain = 8);

// Fraction of pixels whose colour differs from `background` by more than `tolerance`.
double coverage(const ImageRgba& image, const uint8_t background[3], int tolerance);

// Tiles images (all of one size) into a grid `columns` wide, scaling each down by `shrink`.
ImageRgba contactSheet(const std::vector<ImageRgba>& frames, int columns, int shrink);

}  // namespace frond
