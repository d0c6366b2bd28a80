#include "command.h"

#include <cstdio>

#include "engine/base/file.h"
#include "engine/model/model.h"

namespace frond::cli {

int fail(const std::string& command, const std::string& message, int code) {
    std::fprintf(stderr, "frond %s: %s\n", command.c_str(), message.c_str());
    return code;
}

Status checkOutputFlag(const char* flag, const std::string& path) {
    if (path.empty()) return {};
    Status writable = checkOutputPath(path);
    if (!writable) return Error{std::string(flag) + " " + writable.error()};
    return {};
}

FieldCheck deviceFieldCheck(const app::SceneFlags& flags, std::optional<gpu::Context>& early) {
    return [&flags, &early](uint64_t plants, uint64_t segments) {
        // Matrices within the smallest maxStorageBufferRange Vulkan allows (2^27 bytes) fit every
        // device's range, and createRenderer checks their memory soon enough: no early device.
        if (segments * sizeof(SegmentMatrix) <= (uint64_t(1) << 27)) return;
        if (!early) {
            Result<gpu::Context> made = gpu::createContext(contextOptions(flags));
            if (!made) return;  // the command's own createContext says why
            early = std::move(*made);
        }
        gpu::requireFieldOnDevice(*early, plants, segments, gpu::RendererOptions{}.framesInFlight);
    };
}

FieldCheck deviceFieldCheck(const gpu::Context& ctx) {
    return [&ctx](uint64_t plants, uint64_t segments) {
        gpu::requireFieldOnDevice(ctx, plants, segments, gpu::RendererOptions{}.framesInFlight);
    };
}

gpu::ContextOptions contextOptions(const app::SceneFlags& flags) {
    gpu::ContextOptions o;
    o.validation = flags.validate;
    o.deviceName = flags.device;
    return o;
}

gpu::Skinning skinningOf(const app::SceneFlags& flags) {
    if (flags.skinning == "cpu") return gpu::Skinning::Cpu;
    if (flags.skinning == "static") return gpu::Skinning::Static;
    return gpu::Skinning::Gpu;
}

void printModelWarnings(const std::string& command, const std::string& file, const Stage& stage) {
    if (stage.variants.empty() || !stage.variants[0].model) return;
    for (const std::string& w : stage.variants[0].model->warnings)
        std::fprintf(stderr, "frond %s: %s: warning: %s\n", command.c_str(), file.c_str(), w.c_str());
}

void printMaterialWarnings(const std::string& command, const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings) std::fprintf(stderr, "frond %s: warning: %s\n", command.c_str(), w.c_str());
}

int finishWithValidation(const std::string& command, const gpu::Context& ctx, int code) {
    const int messages = gpu::validationMessages(ctx);
    if (messages > 0)
        return fail(command, std::to_string(messages) + " Vulkan validation message(s); see above",
                    kExitValidation);
    return code;
}

}  // namespace frond::cli
