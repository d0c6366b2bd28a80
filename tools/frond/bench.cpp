// frond bench: the same animated field rendered offscreen with each skinning path, timed
// (engine/app/bench.h measures; this file parses, prints and writes the report).
#include <algorithm>
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_grow.h"
#include "command.h"
#include "engine/app/bench.h"
#include "engine/base/file.h"

namespace frond::cli {

namespace {

const std::string kCmd = "bench";
const char* const kFigures =
    "fps: min, median and max over the repeats of each repeat's median frame; the other columns are medians of the "
    "repeats' medians per frame: sim = motion model + segment matrices (gpu path with --sim gpu: the winds, the step is "
    "in gpu), ns/seg-st = sim over segments x steps taken, skin = CPU skinning or matrix upload, app cpu = this "
    "thread's CPU work on a frame (sim, skin, recording, submission), gpu = device time (timestamps), drawn and "
    "triangles = plants and triangles the last frame drew (after culling and level of detail)";

struct BenchArgs {
    app::SceneFlags flags;
    std::string plants = "1,10,100,1000", json, paths = "gpu,cpu,static";
    int frames = 120, warmup = 20, threads = 0, repeats = 3;
};

struct RunResult {
    int plants = 0;
    size_t vertices = 0, segments = 0;
    app::PathSpread gpu, cpu, stat, motion;
    bool hasGpu = false, hasCpu = false, hasStatic = false, hasMotion = false;
};

nlohmann::json spreadJson(const app::Spread& s) {
    return s.median >= 0 ? nlohmann::json::array({s.min, s.median, s.max}) : nlohmann::json(nullptr);
}

// Medians of the repeats under the figures' own names; "spread" holds [min, median, max].
nlohmann::json pathJson(const app::PathSpread& p) {
    const std::pair<const char*, const app::Spread*> figures[] = {
        {"fps", &p.fps}, {"frame_ms", &p.frameMs}, {"sim_ms", &p.simMs}, {"skin_ms", &p.skinMs},
        {"app_cpu_ms", &p.appCpuMs}, {"gpu_ms", &p.gpuMs}, {"sim_ns_per_segment_step", &p.simNsPerSegmentStep},
        {"steps_per_frame", &p.stepsPerFrame}, {"gpu_sim_ms", &p.gpuSimMs}, {"cull_ms", &p.cullMs},
        {"shadow_ms", &p.shadowMs}, {"view_ms", &p.viewMs}};
    nlohmann::json j = {{"samples", p.samples}, {"lod", lodName(p.lod)}, {"cull", p.cull}, {"shadows", p.shadows},
                        {"impostors", p.impostors}, {"impostors_drawn", p.impostorsDrawn}, {"plants_drawn", p.plantsDrawn},
                        {"triangles_drawn", p.trianglesDrawn}, {"casters_drawn", p.castersDrawn}, {"repeats", p.repeats},
                        {"casters_as_cards", p.castersAsCards}, {"spread", nlohmann::json::object()},
                        {"levels", {{"plants", p.levelPlants}, {"triangles", p.levelTriangles}, {"casters", p.levelCasters}}}};
    for (const auto& [name, spread] : figures) {
        j[name] = spread->median >= 0 ? nlohmann::json(spread->median) : nlohmann::json(nullptr);
        j["spread"][name] = spreadJson(*spread);
    }
    return j;
}

void printRow(const char* path, const app::PathSpread& p) {
    char gpuMs[16] = "n/a";
    if (p.gpuMs.median >= 0) std::snprintf(gpuMs, sizeof(gpuMs), "%.2f", p.gpuMs.median);
    std::printf("  %-7s %7u %8.1f %8.1f %8.1f %9.2f %8.3f %9.2f %8.3f %8.2f %8s %6u %10llu\n", path, p.samples,
                p.fps.min, p.fps.median, p.fps.max, p.frameMs.median, p.simMs.median, p.simNsPerSegmentStep.median,
                p.skinMs.median, p.appCpuMs.median, gpuMs, p.plantsDrawn, (unsigned long long)p.trianglesDrawn);
    std::fflush(stdout);
}

nlohmann::json reportJson(const gpu::Context& ctx, const Scene& scene, const BenchArgs& a,
                          unsigned threads, const std::vector<RunResult>& runs) {
    nlohmann::json doc = {{"device", ctx.properties.deviceName}, {"device_type", gpu::deviceTypeName(ctx.properties.deviceType)},
                          {"size", {scene.render.width, scene.render.height}}, {"commit", kCommit},
                          {"frames", a.frames}, {"warmup", a.warmup}, {"repeats", a.repeats}, {"cpu_threads", threads},
                          {"sim", simPathName(scene.sim)}, {"simd_target", batchTargetName()},
                          {"runs", nlohmann::json::array()}};
    for (const RunResult& r : runs) {
        nlohmann::json j = {{"plants", r.plants}, {"vertices", r.vertices}, {"segments", r.segments}};
        if (r.hasGpu) j["gpu"] = pathJson(r.gpu);
        if (r.hasCpu) j["cpu"] = pathJson(r.cpu);
        if (r.hasStatic) j["static"] = pathJson(r.stat);
        if (r.hasMotion) j["motion"] = pathJson(r.motion);
        j["gpu_over_cpu"] = r.hasGpu && r.hasCpu && r.cpu.fps.median > 0
                                ? nlohmann::json(r.gpu.fps.median / r.cpu.fps.median) : nlohmann::json(nullptr);
        doc["runs"].push_back(j);
    }
    return doc;
}

RunResult measureRun(const gpu::Context& ctx, Scene& scene, int plants, const BenchArgs& a,
                     ThreadPool& pool, const StageModel& model) {
    scene.field.plants = plants;
    RunResult run{.plants = plants};
    {
        const FieldCheck check = a.paths == "motion" ? FieldCheck() : deviceFieldCheck(ctx);  // before it is built
        const Stage stage = model ? createModelStage(scene, model, check) : createStage(scene, check);
        run.vertices = stageVertexCount(stage);
        run.segments = stage.matrices.size();
    }
    std::printf("plants %d: %zu vertices, %zu segments\n  ", plants, run.vertices, run.segments);
    std::printf("%-7s %7s %8s %8s %8s %9s %8s %9s %8s %8s %8s %6s %10s\n", "path", "samples", "fps min", "median",
                "max", "frame ms", "sim ms", "ns/seg-st", "skin ms", "app cpu", "gpu ms", "drawn", "triangles");
    std::fflush(stdout);
    auto measure = [&](const char* name, gpu::Skinning skinning, app::PathSpread& out, bool& has) {
        if (a.paths.find(name) == std::string::npos) return;
        out = app::measurePathRepeated(ctx, scene, skinning, a.frames, a.warmup, a.repeats, pool, model);
        if (!out.error.empty()) std::fprintf(stderr, "frond bench: %s: %s\n", name, out.error.c_str());
        if (!run.hasGpu && !run.hasCpu && !run.hasStatic) printMaterialWarnings(kCmd, out.warnings);
        has = true;
        printRow(name, out);
    };
    measure("gpu", gpu::Skinning::Gpu, run.gpu, run.hasGpu);
    measure("cpu", gpu::Skinning::Cpu, run.cpu, run.hasCpu);
    measure("static", gpu::Skinning::Static, run.stat, run.hasStatic);
    if (a.paths.find("motion") != std::string::npos) {
        run.motion = app::measureSimRepeated(ctx, scene, a.frames, a.warmup, a.repeats, pool, model);
        run.hasMotion = true;
        printRow("motion", run.motion);
    }
    if (run.hasGpu && run.hasCpu && run.cpu.fps.median > 0)
        std::printf("  gpu/cpu fps (medians): %.2f\n", run.gpu.fps.median / run.cpu.fps.median);
    return run;
}

int runBench(const BenchArgs& a) {
    Result<Scene> scene = app::sceneFromFlags(a.flags);
    if (!scene) return fail(kCmd, scene.error(), kExitUsage);
    const Result<std::vector<int>> parsed = app::parsePlantCounts(a.plants);
    if (!parsed) return fail(kCmd, parsed.error(), kExitUsage);
    const std::vector<int>& counts = *parsed;
    if (Status s = checkOutputFlag("--json", a.json); !s) return fail(kCmd, s.error(), kExitFailure);
    if (Status s = checkBenchPaths(a.paths); !s) return fail(kCmd, s.error(), kExitUsage);
    if (a.paths == "grow") return runGrowBench(*scene, counts, a.repeats, a.json);
    StageModel model;
    if (!scene->model.file.empty() || !scene->field.species.empty()) {  // read once, errors as exit 2
        scene->field.plants = *std::max_element(counts.begin(), counts.end());  // a grammar grows this many variants
        Result<StageModel> loaded = loadStageModel(*scene);
        if (!loaded) return fail(kCmd, loaded.error(), kExitUsage);
        model = *loaded;
    }
    {
        Stage probe = model ? createModelStage(*scene, model) : createStage(*scene);
        if (Status ok = startMotion(probe, *scene); !ok) return fail(kCmd, ok.error(), kExitUsage);
        printModelWarnings(kCmd, scene->model.file, probe);
    }
    Result<gpu::Context> created = gpu::createContext(contextOptions(a.flags));
    if (!created) return fail(kCmd, created.error(), kExitFailure);
    gpu::Context& ctx = *created;
    ThreadPool pool(a.threads > 0 ? unsigned(a.threads) : 0u);
    std::printf("frond bench: %s, %dx%d, %d frames after %d warm-up, %d repeats, --sim %s (%s), simulation "
                "and CPU skinning on %u threads, --lod %s, --cull %s, commit %s\n", ctx.properties.deviceName,
                scene->render.width, scene->render.height, a.frames, a.warmup, a.repeats, simPathName(scene->sim),
                batchTargetName(), pool.size(), lodName(scene->render.lod), scene->render.cull ? "on" : "off", kCommit);
    std::printf("  %s\n", kFigures);
    std::vector<RunResult> runs;
    for (int n : counts) runs.push_back(measureRun(ctx, *scene, n, a, pool, model));
    Status ok = a.json.empty() ? Status()
                               : writeFileAtomically(a.json, reportJson(ctx, *scene, a, pool.size(), runs).dump(2) + "\n");
    int code = ok ? kExitOk : fail(kCmd, "--json " + ok.error() + "; nothing written", kExitFailure);
    code = finishWithValidation(kCmd, ctx, code);
    gpu::destroyContext(ctx);
    return code;
}

}  // namespace

Command addBenchCommand(CLI::App& root) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* app = root.add_subcommand(
        "bench", "Time the animated field with GPU skinning, CPU skinning and no skinning");
    app->add_option("--plants", args->plants, "Comma-separated plant counts, one field of each")
        ->capture_default_str()->option_text("N,N,...");
    app->add_option("--frames", args->frames, "Timed frames per plant count and path")
        ->capture_default_str()->check(CLI::Range(1, kMaxFrames))->option_text("N");
    app->add_option("--warmup", args->warmup, "Untimed frames first")
        ->capture_default_str()->check(CLI::Range(0, kMaxFrames))->option_text("N");
    app::addSceneFlags(*app, args->flags,
                       app::kSceneFlag | app::kModelFlag | app::kSizeFlag | app::kSegmentsFlag |
                           app::kSeedFlag | app::kWindFlags | app::kSimFlag | app::kDeviceFlags | app::kSamplesFlag | app::kDrawFlags);
    app->add_option("--paths", args->paths, "Which paths to time, of gpu, cpu, static (default: these three), motion "
                                           "(the motion model alone, no drawing: its ns per segment-step) and grow (alone, "
                                           "with --model FILE.lsys: derive, mesh and cut one plant, build the field; no device)")
        ->option_text("P,P,...");
    app->add_option("--threads", args->threads, "Threads for simulation and CPU skinning (default: all cores)")
        ->check(CLI::Range(1, 1024))->option_text("N");
    app->add_option("--repeats", args->repeats,
                    "Measurements of each path and plant count, each with its own warm-up, reduced to min, median and max")
        ->capture_default_str()->check(CLI::Range(1, 100))->option_text("N");
    app->add_option("--json", args->json, "Also write the figures as JSON: per run and path the medians over the repeats (fps, "
                    "frame_ms, sim_ms, skin_ms, app_cpu_ms, gpu_ms, sim_ns_per_segment_step, steps_per_frame; gpu_ms by pass: "
                    "gpu_sim_ms, cull_ms, shadow_ms, view_ms), samples, lod, cull, shadows, impostors, impostors_drawn, "
                    "plants_drawn, triangles_drawn, casters_drawn (the shadow pass's), casters_as_cards, levels (plants, "
                    "triangles and casters by level: 0 to 3, then the cards; last frame), repeats, spread: [min, median, max]")
        ->option_text("FILE");
    return {app, [args] { return runBench(*args); }};
}

}  // namespace frond::cli
