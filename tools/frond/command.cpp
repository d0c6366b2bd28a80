#include "command.h"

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
