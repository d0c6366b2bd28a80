#include "tests/support/image_diff.h"

#include <algorithm>
#include <cstdlib>

namespace frond::test {

ImageDiff compareImages(const ImageRgba& a, const ImageRgba& b, int tolerance) {
    ImageDiff d;
    const size_t n = size_t(a.width) * a.height;
    size_t differing = 0;
    for (size_t p = 0; p < n; ++p) {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int(a.pixels[4 * p + c]) - int(b.pixels[4 * p + c])));
        d.maxDifference = std::max(d.maxDifference, worst);
        if (worst > tolerance) ++differing;
    }
    d.differingFraction = n ? double(differing) / double(n) : 0.0;
    return d;
}

ImageRgba diffImage(const ImageRgba& a, const ImageRgba& b, int gain) {
    ImageRgba d{a.width, a.height, std::vector<uint8_t>(a.pixels.size())};
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const int diff = std::abs(int(a.pixels[i]) - int(b.pixels[i])) * gain;
        d.pixels[i] = (i % 4 == 3) ? 255 : uint8_t(std::min(diff, 255));
    }
    return d;
}

double coverage(const ImageRgba& image, const uint8_t background[3], int tolerance) {
    const size_t n = size_t(image.width) * image.height;
    size_t covered = 0;
    for (size_t p = 0; p < n; ++p) {
        for (int c = 0; c < 3; ++c) {
            if (std::abs(int(image.pixels[4 * p + c]) - int(background[c])) > tolerance) {
                ++covered;
                break;
            }
        }
    }
    return n ? double(covered) / double(n) : 0.0;
}

}  // namespace frond::test
