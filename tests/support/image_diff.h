// Image comparisons the rendering tests make (golden images, GPU against CPU skinning).
#pragma once

#include "engine/image/image.h"

namespace frond::test {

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

}  // namespace frond::test
