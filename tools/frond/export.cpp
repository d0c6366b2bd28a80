// frond export: the plant as a skinned glTF 2.0 file (engine/model/export.h), optionally with
// one animation clip baked from the motion model. No Vulkan.
#include <cmath>
#include <cstdio>
#include <memory>

#include "command.h"
#include "engine/model/export.h"
#include "engine/stage/stage.h"

namespace frond::cli {

namespace {

// An hour of simulated time; the clip's size is bounded separately by kMaxBakedKeys.
constexpr double kMaxBakeSeconds = 3600.0;

struct ExportArgs {
    std::string scene, model, out;
    double bake = 0.0;  // 0: no animation
    double fps = 30.0;
    int segments = 0;
    WindFlags wind;
};

std::string resolveScene(const ExportArgs& a, Scene& scene) {
    if (std::optional<Error> e = checkExportPath(a.out)) return "--out " + e->message;
    if (!a.scene.empty()) {
        Result<Scene> loaded = loadScene(a.scene);
        if (!loaded) return loaded.error();
        scene = *loaded;
    }
    if (!a.model.empty()) scene.model.file = a.model;
    scene.field.plants = 1;  // one plant at the origin: its model space is the file's
    if (a.segments != 0) scene.segments = a.segments;
    if (std::string error = applyWindFlags(a.wind, scene.wind); !error.empty()) return error;
    if (a.bake > 0.0 && a.bake * a.fps < 1.0) {
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "--bake %g at --fps %g is less than one frame", a.bake, a.fps);
        return buffer;
    }
    return {};
}

size_t frameCount(double seconds, double fps) { return size_t(std::floor(seconds * fps + 1e-9)) + 1; }

std::string checkClipSize(const ExportArgs& a, size_t joints) {
    const double keys = double(frameCount(a.bake, a.fps)) * double(joints);
    if (keys <= kMaxBakedKeys) return {};
    char buffer[200];
    std::snprintf(buffer, sizeof buffer, "--bake %g at --fps %g is %zu frames x %zu joints = %.3g keyframes; at most %.0f",
                  a.bake, a.fps, frameCount(a.bake, a.fps), joints, keys, kMaxBakedKeys);
    return buffer;
}

// Frame k is the pose at t = k / fps: the simulation after the whole number of fixed steps
// nearest to t (so at fps dividing 1 / dt, exactly t).
BakedClip bakeStage(Stage& stage, double seconds, double fps) {
    BakedClip clip;
    clip.fps = float(fps);
    clip.frames = frameCount(seconds, fps);
    const SimState& sim = stage.motion.sims[0];
    clip.segments = sim.local.size();
    clip.local.reserve(clip.frames * clip.segments);
    const double dt = double(stage.motion.def.dt);
    for (size_t k = 0; k < clip.frames; ++k) {
        const double t = double(k) / fps;
        while (stage.motion.time + 0.5 * dt <= t) stepStage(stage);
        clip.local.insert(clip.local.end(), sim.local.begin(), sim.local.end());
    }
    return clip;
}

int run(const ExportArgs& a) {
    const std::string cmd = "export";
    Scene scene = defaultScene();
    if (std::string error = resolveScene(a, scene); !error.empty()) return fail(cmd, error, kExitUsage);
    Result<Stage> built = buildStage(scene);
    if (!built) return fail(cmd, built.error(), kExitUsage);
    Stage& stage = *built;
    const PlantVariant& plant = stage.variants[0];
    BakedClip clip;
    if (a.bake > 0.0) {
        if (std::string error = checkClipSize(a, plant.skeleton.segments.size()); !error.empty())
            return fail(cmd, error, kExitUsage);
        Result<bool> started = startMotion(stage, scene);
        if (!started) return fail(cmd, started.error(), kExitUsage);
        clip = bakeStage(stage, a.bake, a.fps);
    }
    ExportOptions options;
    options.path = a.out;
    options.clip = a.bake > 0.0 ? &clip : nullptr;
    options.generator = std::string("frond ") + FROND_VERSION;
    const ExportPlant what{&plant.mesh, &plant.skeleton, plant.tags, plant.colors, plant.model.get()};
    if (Result<bool> ok = exportGltf(what, options); !ok) return fail(cmd, ok.error(), kExitFailure);
    std::printf("frond export: %zu vertices, %zu parts, %zu joints", plant.mesh.positions.size(),
                plant.mesh.parts.size(), plant.skeleton.segments.size());
    if (options.clip) std::printf(", %zu frames at %g fps", clip.frames, a.fps);
    std::printf(" -> %s\n", a.out.c_str());
    return kExitOk;
}

}  // namespace

Command addExportCommand(CLI::App& root) {
    auto args = std::make_shared<ExportArgs>();
    CLI::App* app = root.add_subcommand("export", "Write the plant as a skinned glTF 2.0 file, optionally animated");
    app->footer(
        "The file has one joint per segment (node s for segment s; node 0, the anchor, is the\n"
        "root), joints parented as stems and leaves hang, one primitive per part with JOINTS_0 /\n"
        "WEIGHTS_0 from the segment tags, and inverse bind matrices. Joint frames are axis-aligned\n"
        "at rest (translation only), so the baked clip animates rotations alone. .gltf embeds the\n"
        "buffer as base64; .glb is binary. The plant stands alone at the origin, model space +Y up,\n"
        "metres. Exit codes: 0 written, 1 the file could not be written, 2 bad input.");
    app->add_option("--scene", args->scene, "Scene file (JSON; docs/scene-format.md): its plant, motion and wind")
        ->option_text("FILE");
    addModelFlag(*app, args->model);
    app->add_option("--out", args->out, "Write here; the extension (.gltf or .glb) picks the format (required)")
        ->required()->option_text("FILE");
    app->add_option("--bake", args->bake,
                    "Bake this many seconds of the motion model into one animation clip (0 < S <= 3600; "
                    "at most 4000000 keyframes). Default: no animation")
        ->check(finiteNumber() & CLI::Range(1e-6, kMaxBakeSeconds))->option_text("SECONDS");
    app->add_option("--fps", args->fps, "Keyframes per second of the baked clip (default 30)")
        ->check(finiteNumber() & CLI::Range(0.1, 1000.0))->option_text("F");
    app->add_option("--segments", args->segments, "Segments per stem or leaf (default 20)")
        ->check(CLI::Range(1, kMaxSegments))->option_text("N");
    addWindFlags(*app, args->wind);
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
