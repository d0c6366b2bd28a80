// frond export: the plant as a skinned glTF 2.0 file (engine/model/export.h), optionally with
// one animation clip baked from the motion model (engine/app/bake.h). No Vulkan, except for
// --bake with --sim gpu: the compute pass steps (engine/app/bake_device.h).
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>

#include "command.h"
#include "engine/app/bake.h"
#include "engine/app/bake_device.h"
#include "engine/base/file.h"
#include "engine/base/interrupt.h"
#include "engine/model/export.h"

namespace frond::cli {

namespace {

const std::string kCmd = "export";

// An hour of simulated time; the clip's size is bounded separately by kMaxBakedKeys.
constexpr double kMaxBakeSeconds = 3600.0;

struct ExportArgs {
    app::SceneFlags flags;
    std::string out;
    double bake = 0.0;  // 0: no animation
};

Status resolveExport(const ExportArgs& a, Scene& scene) {
    scene.field.plants = 1;  // one plant at the origin: its model space is the file's
    const double fps = double(scene.render.fps);
    if (a.bake > 0.0 && a.bake * fps < 1.0) {
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "--bake %g at --fps %g is less than one frame", a.bake, fps);
        return Error{buffer};
    }
    return {};
}

// --sim gpu: the clip baked on the device; exit code in `code` (1 no device or a refused
// step, 2 a device that cannot run the pass, 3 a validation message).
Result<BakedClip> bakeOnDevice(const ExportArgs& a, Stage& stage, double fps, int& code) {
    Result<gpu::Context> created = gpu::createContext(contextOptions(a.flags));
    code = kExitFailure;
    if (!created) return Error{"--sim gpu: " + created.error()};
    const Status runs = gpu::checkSimPass(*created);
    Result<BakedClip> baked = Error{"--sim gpu: " + runs.error() + "; use --sim cpu"};
    if (runs) baked = app::bakeMotionOnDevice(*created, stage, a.bake, fps);
    else code = kExitUsage;
    if (baked && gpu::validationMessages(*created) > 0) {
        code = kExitValidation;
        baked = Error{"the Vulkan validation layer reported messages (printed above)"};
    }
    gpu::destroyContext(*created);
    return baked;
}

// One line for a run stopped by SIGINT or SIGTERM: nothing was written.
int interrupted(const char* during) {
    const int signal = interruptSignal();
    return fail(kCmd, "interrupted (" + interruptName(signal) + ") " + during + "; nothing written",
                interruptExitCode(signal));
}

int run(const ExportArgs& a) {
    installInterruptHandlers();  // the bake stops at the next frame; nothing is put in place
    if (Status s = checkExportPath(a.out); !s) return fail(kCmd, "--out " + s.error(), kExitUsage);
    if (Status s = checkOutputFlag("--out", a.out); !s) return fail(kCmd, s.error(), kExitFailure);
    Result<Scene> scene = app::sceneFromFlags(a.flags);
    if (!scene) return fail(kCmd, scene.error(), kExitUsage);
    if (Status s = resolveExport(a, *scene); !s) return fail(kCmd, s.error(), kExitUsage);
    Result<Stage> built = buildStage(*scene);
    if (!built) return fail(kCmd, built.error(), kExitUsage);
    Stage& stage = *built;
    printModelWarnings(kCmd, scene->model.file, stage);
    const PlantVariant& plant = stage.variants[0];
    const double fps = double(scene->render.fps);
    BakedClip clip;
    if (a.bake > 0.0) {
        if (Status s = app::checkClipSize(a.bake, fps, plant.skeleton.segments.size()); !s)
            return fail(kCmd, s.error(), kExitUsage);
        Status started = startMotion(stage, *scene);
        if (!started) return fail(kCmd, started.error(), kExitUsage);
        int code = kExitFailure;
        Result<BakedClip> baked = scene->sim == SimPath::Compute ? bakeOnDevice(a, stage, fps, code)
                                                                 : app::bakeMotion(stage, a.bake, fps);
        if (!baked) return fail(kCmd, baked.error(), code);
        clip = std::move(*baked);
        if (interruptSignal() != 0) return interrupted(("at frame " + std::to_string(clip.frames) + " of the bake").c_str());
    }
    ExportOptions options;
    options.path = a.out;
    options.clip = a.bake > 0.0 ? &clip : nullptr;
    options.generator = std::string("frond ") + FROND_VERSION;
    // The rigidity the motion runs with, per segment, for FROND_segments (export.h).
    Result<SimState> sim = createSim(plant.skeleton, plant.mesh.parts, scene->motion);
    if (!sim) return fail(kCmd, sim.error(), kExitUsage);
    std::vector<glm::vec3> rigidity;
    for (const glm::vec3& inverse : sim->inverseRigidity) rigidity.push_back(1.0f / inverse);
    const ExportPlant what{&plant.mesh, &plant.skeleton, plant.tags, plant.colors, plant.model.get(), rigidity};
    Status ok = exportGltf(what, options);
    // commitFile refused the rename: nothing in place. A signal after it finds the work done.
    if (!ok && interruptSignal() != 0) return interrupted("while writing");
    if (!ok) return fail(kCmd, "--out " + ok.error() + "; nothing written", kExitFailure);
    std::printf("frond export: %zu vertices, %zu parts, %zu joints", plant.mesh.positions.size(),
                plant.mesh.parts.size(), plant.skeleton.segments.size());
    if (options.clip) std::printf(", %zu frames at %g fps", clip.frames, fps);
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
        "at rest (translation only), so the baked clip animates rotations alone, one keyframe per\n"
        "frame of --fps. .gltf embeds the buffer as base64; .glb is binary. The plant stands alone\n"
        "at the origin, model space +Y up, metres. Exit codes: 0 written, 1 the file could not be\n"
        "written, 2 bad input, 130 or 143 stopped by SIGINT or SIGTERM (nothing written).");
    app::addSceneFlags(*app, args->flags,
                       app::kSceneFlag | app::kModelFlag | app::kFpsFlag | app::kSegmentsFlag |
                           app::kSeedFlag | app::kWindFlags | app::kForceFlags | app::kSimFlag | app::kDeviceFlags);
    app->add_option("--out", args->out, "Write here; the extension (.gltf or .glb) picks the format (required)")
        ->required()->option_text("FILE");
    app->add_option("--bake", args->bake,
                    "Bake this many seconds of the motion model into one animation clip (0 < S <= 3600; "
                    "at most 4000000 keyframes). Default: no animation")
        ->check(app::finiteNumber() & CLI::Range(1e-6, kMaxBakeSeconds))->option_text("SECONDS");
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
