// frond render: offscreen frames of the animated plant to PNG files.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <unistd.h>

#include "command.h"
#include "engine/gpu/renderer.h"
#include "engine/io/image.h"
#include "engine/stage/geometry.h"

namespace frond::cli {

namespace {

struct RenderArgs {
    std::string scene, model, size, out = "out", skinning = "gpu", pose, sheet;
    int frames = 0, segments = 0, plants = 0;
    float fps = 0.0f;
    int64_t seed = -1;
    DeviceFlags device;
    WindFlags wind;
};

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Builds the scene from the file (if any) and the flags; returns an empty string or the error.
std::string resolveScene(const RenderArgs& a, Scene& scene, gpu::Skinning& skinning) {
    if (!a.scene.empty()) {
        Result<Scene> loaded = loadScene(a.scene);
        if (!loaded) return loaded.error();
        scene = *loaded;
    }
    if (!a.model.empty()) scene.model.file = a.model;
    if (a.frames != 0) scene.render.frames = a.frames;
    if (a.fps != 0.0f) scene.render.fps = a.fps;
    if (a.segments != 0) scene.segments = a.segments;
    if (a.plants != 0) scene.field.plants = a.plants;
    if (a.seed >= 0) scene.plant.seed = uint32_t(a.seed);
    if (!a.size.empty()) {
        std::string error = parseSize(a.size, kMaxImageSide, scene.render.width, scene.render.height);
        if (!error.empty()) return error;
    }
    if (std::string error = applyWindFlags(a.wind, scene.wind); !error.empty()) return error;
    if (a.pose == "sim") scene.pose.kind = PoseKind::Sim;
    else if (a.pose == "rest") scene.pose.kind = PoseKind::Rest;
    else if (a.pose == "bend") scene.pose.kind = PoseKind::Bend;
    else if (a.pose == "sway") scene.pose.kind = PoseKind::Sway;
    skinning = a.skinning == "cpu" ? gpu::Skinning::Cpu
             : a.skinning == "static" ? gpu::Skinning::Static : gpu::Skinning::Gpu;
    return {};
}

std::string framePath(const std::string& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", frame);
    return (std::filesystem::path(dir) / name).string();
}

ImageRgba readbackImage(const gpu::FrameSlot& slot) {
    const std::span<const uint8_t> pixels = gpu::readbackPixels(slot);
    return {slot.resolve.extent.width, slot.resolve.extent.height, {pixels.begin(), pixels.end()}};
}

int run(const RenderArgs& a) {
    const std::string cmd = "render";
    Scene scene = defaultScene();
    gpu::Skinning skinning = gpu::Skinning::Gpu;
    if (std::string error = resolveScene(a, scene, skinning); !error.empty())
        return fail(cmd, error, kExitUsage);

    // Bad input (a model, the motion) is found before anything is written.
    Result<Stage> built = buildStage(scene);
    if (!built) return fail(cmd, built.error(), kExitUsage);
    Stage& stage = *built;
    if (scene.pose.kind == PoseKind::Sim) {
        Result<bool> started = startMotion(stage, scene);
        if (!started) return fail(cmd, started.error(), kExitUsage);
    }

    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (ec) return fail(cmd, a.out + ": cannot create output directory (" + ec.message() + ")", kExitFailure);

    Result<gpu::Context> created = gpu::createContext(contextOptions(a.device));
    if (!created) return fail(cmd, created.error(), kExitFailure);
    gpu::Context& ctx = *created;
    gpu::RendererOptions options;
    options.size = {uint32_t(scene.render.width), uint32_t(scene.render.height)};
    options.cpuPath = skinning == gpu::Skinning::Cpu;
    gpu::Renderer renderer = gpu::createRenderer(ctx, options, stageGeometry(stage));
    if (skinning == gpu::Skinning::Static) gpu::placeStatic(ctx, renderer, stage.matrices);
    ThreadPool pool;
    const gpu::PushConstants constants = gpu::makePushConstants(stageViewProjection(stage, scene));

    std::vector<ImageRgba> sheetFrames;
    const int frames = scene.render.frames;
    const int sheetEvery = std::max(1, frames / 12);
    int written = 0;
    std::string writeError;
    auto collect = [&](gpu::FrameSlot& slot, int frame) {
        ImageRgba image = readbackImage(slot);
        if (!a.sheet.empty() && frame % sheetEvery == 0 && sheetFrames.size() < 12)
            sheetFrames.push_back(image);
        Result<bool> ok = writePng(framePath(a.out, frame), image);
        if (!ok && writeError.empty()) writeError = ok.error();
        if (ok) ++written;
    };

    const auto start = Clock::now();
    const uint32_t inFlight = uint32_t(renderer.slots.size());
    const bool interactive = isatty(fileno(stderr)) != 0 && frames >= 20;
    for (int frame = 0; frame < frames + int(inFlight); ++frame) {
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, uint32_t(frame));
        if (frame >= int(inFlight)) collect(slot, frame - int(inFlight));
        // Progress for a person watching a long render; nothing when stderr is not a terminal.
        if (interactive && frame > 0 && frame % std::max(1, frames / 20) == 0 && frame < frames)
            std::fprintf(stderr, "\rfrond render: frame %d of %d", frame, frames);
        if (frame >= frames) continue;
        // Frame 0 shows the rest shape; each later frame advances the simulation by 1/fps of
        // animation time in fixed steps.
        if (scene.pose.kind == PoseKind::Sim) {
            if (frame > 0) advanceStage(stage, 1.0 / double(scene.render.fps), 1 << 20, &pool);
        } else {
            poseStage(stage, scene.pose, double(frame) / double(scene.render.fps));
        }
        if (skinning == gpu::Skinning::Cpu) gpu::skinOnCpu(renderer, slot, stage.matrices, &pool);
        else gpu::writeSegments(renderer, slot, stage.matrices);
        gpu::submitFrame(ctx, renderer, slot, skinning, constants);
    }
    const double totalMs = msSince(start);
    if (interactive) std::fprintf(stderr, "\r\033[K");
    std::string deviceName = ctx.properties.deviceName;
    gpu::destroyRenderer(ctx, renderer);

    int code = kExitOk;
    if (!writeError.empty()) code = fail(cmd, writeError, kExitFailure);
    if (code == kExitOk && !a.sheet.empty()) {
        Result<bool> ok = writePng(a.sheet, contactSheet(sheetFrames, 4, 2));
        if (!ok) code = fail(cmd, ok.error(), kExitFailure);
    }
    if (code == kExitOk)
        std::printf("frond render: %d frames %dx%d on %s, %s skinning, %.2f ms/frame mean "
                    "(PNG encoding included) -> %s\n",
                    written, scene.render.width, scene.render.height, deviceName.c_str(),
                    gpu::skinningName(skinning), totalMs / frames,
                    framePath(a.out, 0).c_str());
    code = finishWithValidation(cmd, ctx, code);
    gpu::destroyContext(ctx);
    return code;
}

}  // namespace

Command addRenderCommand(CLI::App& root) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* app = root.add_subcommand("render", "Render frames of the animated plant offscreen to PNG");
    app->add_option("--scene", args->scene, "Scene file (JSON; docs/scene-format.md)")
        ->option_text("FILE");
    addModelFlag(*app, args->model);
    app->add_option("--frames", args->frames, "Number of frames (default 48)")
        ->check(CLI::Range(1, kMaxFrames))->option_text("N");
    app->add_option("--fps", args->fps, "Frames per second of animation time (default 24)")
        ->check(finiteNumber() & CLI::Range(0.1f, 1000.0f))->option_text("F");
    app->add_option("--size", args->size, "Image size WxH in pixels (default 1280x720)")
        ->option_text("WxH");
    app->add_option("--out", args->out, "Directory for frame_00000.png and up")
        ->capture_default_str()->option_text("DIR");
    app->add_option("--skinning", args->skinning,
                    "gpu: segment matrices skin in the vertex shader; cpu: the CPU skins every "
                    "vertex (baseline); static: the unskinned rest mesh")
        ->check(CLI::IsMember({"gpu", "cpu", "static"}))->capture_default_str();
    app->add_option("--segments", args->segments, "Segments per stem or leaf (default 20)")
        ->check(CLI::Range(1, kMaxSegments))->option_text("N");
    app->add_option("--plants", args->plants, "Plants in the field (default 1)")
        ->check(CLI::Range(1, kMaxPlants))->option_text("N");
    app->add_option("--seed", args->seed, "Seed of the generated plant (default 1)")
        ->check(CLI::Range(int64_t(0), int64_t(2147483647)))->option_text("S");
    app->add_option("--pose", args->pose,
                    "sim: the motion model (default); rest, bend, sway: deterministic test poses "
                    "that need no simulation")
        ->check(CLI::IsMember({"sim", "rest", "bend", "sway"}));
    app->add_option("--sheet", args->sheet, "Also write up to 12 frames as one contact sheet PNG")
        ->option_text("FILE.png");
    addWindFlags(*app, args->wind);
    addDeviceFlags(*app, args->device);
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
