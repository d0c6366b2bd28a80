#include "command.h"

#include "engine/sim/wind.h"

#include <cmath>
#include <cstdio>

namespace frond::cli {

int fail(const std::string& command, const std::string& message, int code) {
    std::fprintf(stderr, "frond %s: %s\n", command.c_str(), message.c_str());
    return code;
}

void addDeviceFlags(CLI::App& app, DeviceFlags& flags) {
    app.add_option("--device", flags.device,
                   "Use the Vulkan device whose name contains NAME (default: $FROND_DEVICE, else "
                   "a discrete or integrated GPU if present, else any, lavapipe included)")
        ->option_text("NAME");
    app.add_flag("--validate", flags.validate,
                 "Enable VK_LAYER_KHRONOS_validation (also FROND_VALIDATION=1); any warning or "
                 "error makes the command exit 3");
}

gpu::ContextOptions contextOptions(const DeviceFlags& flags) {
    gpu::ContextOptions o;
    o.validation = flags.validate;
    o.deviceName = flags.device;
    return o;
}

CLI::Validator finiteNumber() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            try {
                size_t end = 0;
                const double v = std::stod(text, &end);
                if (end == text.size() && std::isfinite(v)) return {};
            } catch (const std::exception&) {
            }
            return "expected a finite number, got " + text;
        },
        "FINITE");
}

std::string parseVec3(const std::string& flag, const std::string& text, float out[3]) {
    const std::string bad = flag + " " + text + ": expected X,Y,Z of three finite numbers (for example 0.8,0,0)";
    size_t at = 0;
    for (int i = 0; i < 3; ++i) {
        const size_t comma = text.find(',', at);
        if ((i < 2) != (comma != std::string::npos)) return bad;
        const std::string part = text.substr(at, i < 2 ? comma - at : std::string::npos);
        try {
            size_t end = 0;
            const double v = std::stod(part, &end);
            if (end != part.size() || !std::isfinite(v) || std::abs(v) > 100.0) return bad;
            out[i] = float(v);
        } catch (const std::exception&) {
            return bad;
        }
        at = comma + 1;
    }
    return {};
}

void addWindFlags(CLI::App& app, WindFlags& flags) {
    app.add_option("--wind", flags.wind,
                   "Wind vector in world space, +Y up (paper 5.1; the paper's Figure 11 uses "
                   "x from 0.5 to 1.2). Default 0,0,0")
        ->option_text("X,Y,Z");
    app.add_flag("--random-wind", flags.randomWind,
                 "Randomise the wind: a seeded random walk of small bounded steps around --wind "
                 "(paper 5.1.1)");
    app.add_option("--cut-at", flags.cutAt,
                   "Cut the wind to zero at this time, like a window closing (paper 4.1): "
                   "restoration and oscillation follow")
        ->check(finiteNumber() & CLI::Range(0.0, 1e6))->option_text("SECONDS");
    app.add_option("--wind-seed", flags.windSeed, "Seed of the randomised wind (default 1)")
        ->check(CLI::Range(int64_t(0), int64_t(2147483647)))->option_text("S");
}

std::string applyWindFlags(const WindFlags& flags, WindDef& wind) {
    if (!flags.wind.empty()) {
        float v[3];
        if (std::string error = parseVec3("--wind", flags.wind, v); !error.empty()) return error;
        wind.vector = glm::vec3(v[0], v[1], v[2]);
    }
    if (flags.randomWind) wind.randomised = true;
    if (flags.cutAt >= 0.0) wind.cutAt = flags.cutAt;
    if (flags.windSeed >= 0) wind.seed = uint64_t(flags.windSeed);
    return {};
}

std::string parseSize(const std::string& text, int maxSide, int& width, int& height) {
    const size_t x = text.find('x');
    auto bad = [&] {
        return "--size " + text + ": expected WxH with 1 <= W, H <= " + std::to_string(maxSide) +
               " (for example 1280x720)";
    };
    if (x == std::string::npos || x == 0 || x + 1 >= text.size()) return bad();
    try {
        size_t endW = 0, endH = 0;
        const long w = std::stol(text.substr(0, x), &endW);
        const long h = std::stol(text.substr(x + 1), &endH);
        if (endW != x || endH != text.size() - x - 1) return bad();
        if (w < 1 || h < 1 || w > maxSide || h > maxSide) return bad();
        width = int(w);
        height = int(h);
    } catch (const std::exception&) {
        return bad();
    }
    return {};
}

int finishWithValidation(const std::string& command, const gpu::Context& ctx, int code) {
    const int messages = gpu::validationMessages(ctx);
    if (messages > 0)
        return fail(command, std::to_string(messages) + " Vulkan validation message(s); see above",
                    kExitValidation);
    return code;
}

}  // namespace frond::cli
