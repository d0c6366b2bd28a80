// frond render: offscreen frames of the animated plant to PNG files.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "command.h"
#include "engine/app/player.h"
#include "engine/base/file.h"
#include "engine/base/interrupt.h"
#include "engine/image/image.h"
#include "engine/image/png_writer.h"

namespace frond::cli {

namespace {

const std::string kCmd = "render";

struct RenderArgs {
    app::SceneFlags flags;
    std::string out = "out", sheet;
};

std::string framePath(const std::string& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", frame);
    return (std::filesystem::path(dir) / name).string();
}

// What the frames leave behind: PNG files, encoded and written on the PngWriter's thread (in
// frame order) while this one records and submits the next frames; up to 12 frames kept for
// the contact sheet.
struct FrameFiles {
    std::string dir;
    bool sheet = false;
    int frames = 0;
    bool progress = false;  // a line on stderr for a person watching a long render
    std::vector<ImageRgba> sheetFrames;
    PngWriter writer;

    void add(int frame, const gpu::FrameSlot& slot) {
        const std::span<const uint8_t> pixels = gpu::readbackPixels(slot);
        const VkExtent2D size = slot.resolve.extent;
        if (sheet && frame % std::max(1, frames / 12) == 0 && sheetFrames.size() < 12)
            sheetFrames.push_back({size.width, size.height, {pixels.begin(), pixels.end()}});
        (void)writer.push(framePath(dir, frame), size.width, size.height, pixels);  // finish() reports
        if (progress && frame % std::max(1, frames / 20) == 0)
            std::fprintf(stderr, "\rfrond render: frame %d of %d", frame + 1, frames);
    }
};

// Why the frames or the sheet cannot be written where asked (a link, a device, a directory in
// a frame's place), before any work, as the line naming the flag.
Status checkOutputs(const RenderArgs& a, int frames) {
    if (Status s = checkOutputFlag("--sheet", a.sheet); !s) return s;
    std::error_code ec;
    if (std::filesystem::exists(a.out, ec) && !std::filesystem::is_directory(a.out, ec))
        return Error{"--out " + a.out + ": is not a directory"};
    for (int f = 0; f < frames; ++f)
        if (Status s = checkOutputPath(framePath(a.out, f)); !s) return Error{"--out " + s.error()};
    return {};
}

// Removes the --out directory this run created (and the parents it created) if it is empty when
// the run ends: after a failure, an interrupt or an exception (OutOfMemory); frames in place
// keep it.
struct CreatedDirectory {
    std::string dir, created;
    ~CreatedDirectory() { removeCreatedDirectories(dir, created); }
};

// Puts the frames and the sheet in place together, or none of them: after a failure or an
// interrupt no frame of this run is left, nor the --out directory if this run created it. The
// exit code; the failure's one line printed.
int commitOutputs(const RenderArgs& a, FrameFiles& files, const Stage& stage, int played) {
    const Result<int> written = files.writer.finish();
    PendingFiles pending = files.writer.takeFiles();
    const std::string of = " of " + std::to_string(files.frames);
    std::string error;
    if (!written) error = "failed at frame " + std::to_string(files.writer.written()) + of + ": --out " + written.error();
    else if (!stage.motion.error.empty()) error = stage.motion.error;
    if (error.empty() && interruptSignal() == 0 && files.sheet) {
        Result<PendingFile> sheet = writePngTemporary(a.sheet, contactSheet(files.sheetFrames, 4, 2));
        if (sheet) pending.add(std::move(*sheet));
        else error = "--sheet " + sheet.error();
    }
    if (error.empty() && interruptSignal() == 0) {
        Status ok = pending.commit();
        if (ok) return kExitOk;  // in place: a signal from here on finds the work done
        error = (ok.error().rfind(a.sheet + ":", 0) == 0 && files.sheet ? "--sheet " : "--out ") + ok.error();
    }
    pending.discard();
    if (const int signal = interruptSignal(); signal != 0)
        return fail(kCmd, "interrupted (" + interruptName(signal) + ") at frame " + std::to_string(played) + of +
                              "; nothing written", interruptExitCode(signal));
    return fail(kCmd, error + "; nothing written", kExitFailure);
}

// What each frame is seen with: the scene's camera framing the field, or with camera.path the
// camera on the path at the frame's time (frame f at f / fps), its fog measured from there.
std::vector<gpu::PushConstants> frameConstants(const Scene& scene, const Stage& stage, int frames) {
    const float aspect = float(scene.render.width) / float(scene.render.height);
    if (scene.camera.path.empty())
        return {gpu::makePushConstants(stageViewProjection(stage, scene), gpu::stageLighting(stage, stageCamera(stage, scene).distance))};
    const float farPlane = std::max(100.0f, groundReach(stage, stage.ground.size));  // a camera within a ground size of the centre
    std::vector<gpu::PushConstants> out;
    for (int f = 0; f < frames; ++f) {
        const Camera camera = cameraOnPath(scene.camera.path, double(f) / double(scene.render.fps),
                                           glm::radians(scene.camera.fovDegrees), farPlane);
        out.push_back(gpu::makePushConstants(viewProjection(camera, aspect), gpu::stageLighting(stage, camera.distance)));
    }
    return out;
}

int run(const RenderArgs& a) {
    installInterruptHandlers();  // stops at the next frame; commitOutputs then writes nothing
    Result<Scene> scene = app::sceneFromFlags(a.flags);
    if (!scene) return fail(kCmd, scene.error(), kExitUsage);
    // Bad input (a model, the motion) is found before anything is written.
    std::optional<gpu::Context> early;  // made before a large field is built, to check it fits
    Result<app::Player> player = app::createPlayer(*scene, skinningOf(a.flags), deviceFieldCheck(a.flags, early));
    const int frames = scene->render.frames;
    const Status ready = player ? checkOutputs(a, frames) : Status(Error{player.error()});
    if (!ready) {
        if (early) gpu::destroyContext(*early);
        return fail(kCmd, ready.error(), player ? kExitFailure : kExitUsage);
    }
    printModelWarnings(kCmd, scene->model.file, player->stage);
    Result<gpu::Context> created = early ? Result<gpu::Context>(std::move(*early)) : gpu::createContext(contextOptions(a.flags));
    if (!created) return fail(kCmd, created.error(), kExitFailure);
    gpu::Context& ctx = *created;

    gpu::RendererOptions options;
    options.size = {uint32_t(scene->render.width), uint32_t(scene->render.height)};
    options.samples = uint32_t(scene->render.samples);
    options.draw = app::drawOptions(scene->render);
    options.cpuPath = false;  // createPlayerRenderer asks for the CPU path's buffers for --skinning cpu
    gpu::Renderer renderer = app::createPlayerRenderer(ctx, *player, options);
    printMaterialWarnings(kCmd, renderer.materials.warnings);
    ThreadPool pool;
    const std::vector<gpu::PushConstants> constants = frameConstants(*scene, player->stage, frames);
    Result<std::string> outDir = createOutputDirectory(a.out);
    if (!outDir) {
        gpu::destroyRenderer(ctx, renderer);
        gpu::destroyContext(ctx);
        return fail(kCmd, "--out " + outDir.error(), kExitFailure);
    }
    const CreatedDirectory removedIfEmpty{a.out, *outDir};  // declared first: goes after the frames
    FrameFiles files{a.out, !a.sheet.empty(), frames, false, {}, PngWriter(3)};
    files.progress = isatty(fileno(stderr)) != 0 && frames >= 20;
    const auto start = std::chrono::steady_clock::now();
    const int played = app::playOffscreen(ctx, *player, renderer, constants, frames, 1.0 / double(scene->render.fps),
                                          &pool, {}, [&](int f, gpu::FrameSlot& slot) { files.add(f, slot); });
    if (files.progress) std::fprintf(stderr, "\r\033[K");
    const std::string deviceName = ctx.properties.deviceName;
    gpu::destroyRenderer(ctx, renderer);

    int code = commitOutputs(a, files, player->stage, played);
    const double totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (code == kExitOk)
        std::printf("frond render: %d frames %dx%d on %s, %s skinning, %.2f ms/frame mean "
                    "(PNG encoding included) -> %s%s%s\n",
                    frames, scene->render.width, scene->render.height, deviceName.c_str(),
                    gpu::skinningName(player->skinning), totalMs / frames, framePath(a.out, 0).c_str(),
                    files.sheet ? ", sheet " : "", a.sheet.c_str());
    if (code == kExitOk || code == kExitFailure) code = finishWithValidation(kCmd, ctx, code);
    gpu::destroyContext(ctx);
    return code;
}

}  // namespace

Command addRenderCommand(CLI::App& root) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* app = root.add_subcommand("render", "Render frames of the animated plant offscreen to PNG");
    app::addSceneFlags(*app, args->flags,
                       app::kSceneFlag | app::kModelFlag | app::kFramesFlag | app::kFpsFlag |
                           app::kSizeFlag | app::kSegmentsFlag | app::kPlantsFlag | app::kSeedFlag |
                           app::kPoseFlag | app::kSkinningFlag | app::kWindFlags | app::kForceFlags | app::kSimFlag | app::kDeviceFlags |
                           app::kSamplesFlag | app::kDrawFlags);
    app->add_option("--out", args->out, "Directory for frame_00000.png and up")
        ->capture_default_str()->option_text("DIR");
    app->add_option("--sheet", args->sheet, "Also write up to 12 frames as one contact sheet PNG")
        ->option_text("FILE.png");
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
