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
Status writePng(const std::string& path, const ImageRgba& image);
Result<ImageRgba> readPng(const std::string& path);

// A greyscale map (a ground's heightmap): values 0 (black) to 65535 (white), rows top to bottom.
struct ImageGrey16 {
    uint32_t width = 0, height = 0;
    std::vector<uint16_t> values;  // width * height
};

// Maps larger than this a side are refused before they are decoded (a 4096 x 4096 16-bit map
// is 32 MiB; a ground samples 161 x 161 of it).
inline constexpr uint32_t kMaxMapSide = 4096;
inline constexpr uint64_t kMaxMapBytes = 64ull << 20;

// An 8- or 16-bit PNG as a greyscale map (8-bit values scaled to 16 bits; a colour PNG is read
// by stb's luma), read as a user's input file (engine/base/input_file.h: a regular file, at most
// kMaxMapBytes); `what` names it in errors, which read "PATH: WHAT: REASON".
Result<ImageGrey16> readGreyPng(const std::string& path, const std::string& what);

// Tiles images (all of one size) into a grid `columns` wide, scaling each down by `shrink`.
ImageRgba contactSheet(const std::vector<ImageRgba>& frames, int columns, int shrink);

}  // namespace frond
