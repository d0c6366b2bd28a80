#include "engine/image/image.h"

#include "engine/base/input_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <stb_image.h>
#include <stb_image_write.h>

namespace frond {

namespace {

void appendBytes(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
}

}  // namespace

Result<std::string> encodePng(const ImageRgba& image) {
    std::string bytes;
    const int ok = stbi_write_png_to_func(appendBytes, &bytes, int(image.width), int(image.height), 4,
                                          image.pixels.data(), int(image.width * 4));
    if (!ok) return Error{"cannot encode a PNG of " + std::to_string(image.width) + "x" + std::to_string(image.height)};
    return bytes;
}

Result<PendingFile> writePngTemporary(const std::string& path, const ImageRgba& image) {
    Result<std::string> bytes = encodePng(image);
    if (!bytes) return Error{path + ": " + bytes.error()};
    return writeTemporaryFile(path, *bytes);
}

Status writePng(const std::string& path, const ImageRgba& image) {
    Result<PendingFile> file = writePngTemporary(path, image);
    if (!file) return Error{file.error()};
    return commitFile(*file);
}

Result<ImageRgba> readPng(const std::string& path) {
    int w = 0, h = 0, channels = 0;
    stbi_uc* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
    if (!data) return Error{path + ": cannot read PNG (" + stbi_failure_reason() + ")"};
    ImageRgba image;
    image.width = uint32_t(w);
    image.height = uint32_t(h);
    image.pixels.assign(data, data + size_t(w) * size_t(h) * 4);
    stbi_image_free(data);
    return image;
}

Result<ImageGrey16> readGreyPng(const std::string& path, const std::string& what) {
    Result<std::string> bytes = readInputFile(path, kMaxMapBytes, what.c_str());
    if (!bytes) return Error{bytes.error()};
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes->data());
    const int length = int(bytes->size());
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(data, length, &w, &h, &channels))
        return Error{path + ": " + what + ": not a PNG image (" + stbi_failure_reason() + ")"};
    if (w < 2 || h < 2 || uint32_t(w) > kMaxMapSide || uint32_t(h) > kMaxMapSide)
        return Error{path + ": " + what + ": " + std::to_string(w) + " x " + std::to_string(h) +
                     " pixels; a map must be 2 to " + std::to_string(kMaxMapSide) + " pixels a side"};
    stbi_us* pixels = stbi_load_16_from_memory(data, length, &w, &h, &channels, 1);
    if (!pixels) return Error{path + ": " + what + ": cannot decode PNG (" + stbi_failure_reason() + ")"};
    ImageGrey16 map;
    map.width = uint32_t(w);
    map.height = uint32_t(h);
    map.values.assign(pixels, pixels + size_t(w) * size_t(h));
    stbi_image_free(pixels);
    return map;
}

ImageRgba contactSheet(const std::vector<ImageRgba>& frames, int columns, int shrink) {
    if (frames.empty()) return {};
    const uint32_t fw = frames[0].width / uint32_t(shrink), fh = frames[0].height / uint32_t(shrink);
    const uint32_t cols = uint32_t(std::min<size_t>(size_t(columns), frames.size()));
    const uint32_t rows = uint32_t((frames.size() + cols - 1) / cols);
    ImageRgba sheet{cols * fw, rows * fh, std::vector<uint8_t>(size_t(cols) * fw * rows * fh * 4, 255)};
    for (size_t f = 0; f < frames.size(); ++f) {
        const uint32_t ox = uint32_t(f % cols) * fw, oy = uint32_t(f / cols) * fh;
        for (uint32_t y = 0; y < fh; ++y) {
            for (uint32_t x = 0; x < fw; ++x) {
                // Box filter over the shrink x shrink source block.
                uint32_t sum[4] = {};
                for (int sy = 0; sy < shrink; ++sy)
                    for (int sx = 0; sx < shrink; ++sx) {
                        const size_t src = (size_t(y * uint32_t(shrink) + uint32_t(sy)) * frames[f].width +
                                            x * uint32_t(shrink) + uint32_t(sx)) * 4;
                        for (int c = 0; c < 4; ++c) sum[c] += frames[f].pixels[src + size_t(c)];
                    }
                const size_t dst = (size_t(oy + y) * sheet.width + ox + x) * 4;
                for (int c = 0; c < 4; ++c)
                    sheet.pixels[dst + size_t(c)] = uint8_t(sum[c] / uint32_t(shrink * shrink));
            }
        }
    }
    return sheet;
}

}  // namespace frond
