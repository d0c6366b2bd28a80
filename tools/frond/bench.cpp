// frond bench: the same animated field rendered offscreen with each skinning path, timed.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "command.h"
#include "engine/stage/geometry.h"

namespace frond::cli {

namespace {

struct BenchArgs {
    std::string plants = "1,10,100,1000", size = "1280x720", json, scene, model, paths = "gpu,cpu,static";
    int frames = 120, warmup = 20, threads = 0;
    DeviceFlags device;
    WindFlags wind;
};

using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
}

struct PathResult {
    double fps = 0, frameMs = 0, simMs = 0, skinMs = 0, gpuMs = -1;
};

struct RunResult {
    int plants = 0;
    size_t vertices = 0, segments = 0;
    PathResult gpu, cpu, stat;
    bool hasGpu = false, hasCpu = false, hasStatic = false;
};

// The field of generated plants, or of instances of the model (read once by the caller).
Stage benchStage(const Scene& scene, const std::shared_ptr<const ModelMesh>& model) {
    return model ? createModelStage(scene, model) : createStage(scene);
}

// Per-frame samples are stored in vectors sized before the loop, so the timed loop of the GPU
// path allocates nothing: motion step, one memcpy of matrices, record and submit.
PathResult runPath(const gpu::Context& ctx, const Scene& scene, gpu::Skinning skinning,
                   const BenchArgs& a, ThreadPool& pool, const std::shared_ptr<const ModelMesh>& model) {
    Stage stage = benchStage(scene, model);
    (void)startMotion(stage, scene);  // validated by the caller
    gpu::RendererOptions options;
    options.size = {uint32_t(scene.render.width), uint32_t(scene.render.height)};
    options.readback = false;
    options.cpuPath = skinning == gpu::Skinning::Cpu;
    gpu::Renderer renderer = gpu::createRenderer(ctx, options, stageGeometry(stage));
    if (skinning == gpu::Skinning::Static) gpu::placeStatic(ctx, renderer, stage.matrices);
    const gpu::PushConstants constants = gpu::makePushConstants(stageViewProjection(stage, scene));

    const int total = a.warmup + a.frames;
    const uint32_t inFlight = uint32_t(renderer.slots.size());
    std::vector<double> frameMs(size_t(total), 0.0), simMs(size_t(total), 0.0),
        skinMs(size_t(total), 0.0), gpuMs(size_t(total), -1.0);
    const double dt = 1.0 / 60.0;  // animation time per frame
    Clock::time_point previous = Clock::now();
    for (int f = 0; f < total; ++f) {
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, uint32_t(f));
        if (f >= int(inFlight)) gpuMs[size_t(f) - inFlight] = gpu::gpuMilliseconds(ctx, renderer, uint32_t(f));
        const Clock::time_point t0 = Clock::now();
        if (skinning != gpu::Skinning::Static) advanceStage(stage, dt, 1 << 20, &pool);
        const Clock::time_point t1 = Clock::now();
        if (skinning == gpu::Skinning::Cpu) gpu::skinOnCpu(renderer, slot, stage.matrices, &pool);
        else if (skinning == gpu::Skinning::Gpu) gpu::writeSegments(renderer, slot, stage.matrices);
        const Clock::time_point t2 = Clock::now();
        gpu::submitFrame(ctx, renderer, slot, skinning, constants);
        simMs[size_t(f)] = msBetween(t0, t1);
        skinMs[size_t(f)] = msBetween(t1, t2);
        frameMs[size_t(f)] = msBetween(previous, t0);
        previous = t0;
    }
    gpu::finishFrames(ctx, renderer);
    for (uint32_t i = 0; i < inFlight && int(i) < total; ++i)
        gpuMs[size_t(total) - inFlight + i] = gpu::gpuMilliseconds(ctx, renderer, uint32_t(total) + i);
    const bool timestamps = renderer.timestamps != VK_NULL_HANDLE;
    gpu::destroyRenderer(ctx, renderer);

    // Drop the warm-up. frameMs[f] is the interval from frame f - 1's start to frame f's, so
    // the counted intervals start one later.
    auto counted = [&](const std::vector<double>& v, int from) {
        return std::vector<double>(v.begin() + std::min(from, total - 1), v.end());
    };
    PathResult r;
    r.frameMs = median(counted(frameMs, a.warmup + 1));
    r.fps = r.frameMs > 0 ? 1000.0 / r.frameMs : 0.0;
    r.simMs = median(counted(simMs, a.warmup));
    r.skinMs = median(counted(skinMs, a.warmup));
    r.gpuMs = timestamps ? median(counted(gpuMs, a.warmup)) : -1.0;
    return r;
}

std::vector<int> parsePlantCounts(const std::string& text, std::string& error) {
    std::vector<int> counts;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        try {
            size_t end = 0;
            const long n = std::stol(item, &end);
            if (end != item.size() || n < 1 || n > kMaxPlants) throw std::out_of_range(item);
            counts.push_back(int(n));
        } catch (const std::exception&) {
            error = "--plants " + text + ": expected a comma-separated list of counts in [1, " +
                    std::to_string(kMaxPlants) + "], got '" + item + "'";
            return {};
        }
    }
    if (counts.empty()) error = "--plants: expected at least one plant count";
    return counts;
}

nlohmann::json pathJson(const PathResult& p) {
    nlohmann::json j = {{"fps", p.fps}, {"frame_ms", p.frameMs}, {"sim_ms", p.simMs},
                        {"skin_ms", p.skinMs}};
    j["gpu_ms"] = p.gpuMs >= 0 ? nlohmann::json(p.gpuMs) : nlohmann::json(nullptr);
    return j;
}

void printRow(const char* path, const PathResult& p) {
    char gpuMs[16] = "n/a";
    if (p.gpuMs >= 0) std::snprintf(gpuMs, sizeof(gpuMs), "%.2f", p.gpuMs);
    std::printf("  %-7s %9.1f %10.2f %9.3f %9.3f %9s\n", path, p.fps, p.frameMs, p.simMs, p.skinMs,
                gpuMs);
}

int runBench(const BenchArgs& a) {
    const std::string cmd = "bench";
    Scene scene = defaultScene();
    if (!a.scene.empty()) {
        Result<Scene> loaded = loadScene(a.scene);
        if (!loaded) return fail(cmd, loaded.error(), kExitUsage);
        scene = *loaded;
    }
    if (!a.model.empty()) scene.model.file = a.model;
    std::shared_ptr<const ModelMesh> model;
    if (!scene.model.file.empty()) {
        Result<std::shared_ptr<const ModelMesh>> loaded = loadStageModel(scene);
        if (!loaded) return fail(cmd, loaded.error(), kExitUsage);
        model = *loaded;
    }
    if (std::string e = parseSize(a.size, kMaxImageSide, scene.render.width, scene.render.height); !e.empty())
        return fail(cmd, e, kExitUsage);
    if (std::string e = applyWindFlags(a.wind, scene.wind); !e.empty()) return fail(cmd, e, kExitUsage);
    if (a.wind.wind.empty() && a.scene.empty()) {
        scene.wind.vector = glm::vec3(0.8f, 0.0f, 0.3f);  // a moving field, not a still one
        scene.wind.randomised = true;
    }
    std::string error;
    const std::vector<int> counts = parsePlantCounts(a.plants, error);
    if (!error.empty()) return fail(cmd, error, kExitUsage);
    const bool runGpu = a.paths.find("gpu") != std::string::npos;
    const bool runCpu = a.paths.find("cpu") != std::string::npos;
    const bool runStatic = a.paths.find("static") != std::string::npos;
    {
        Stage probe = benchStage(scene, model);
        Result<bool> ok = startMotion(probe, scene);
        if (!ok) return fail(cmd, ok.error(), kExitUsage);
    }

    Result<gpu::Context> created = gpu::createContext(contextOptions(a.device));
    if (!created) return fail(cmd, created.error(), kExitFailure);
    gpu::Context& ctx = *created;
    ThreadPool pool(a.threads > 0 ? unsigned(a.threads) : 0u);
    const unsigned threads = pool.size();
    std::printf("frond bench: %s, %dx%d, %d frames after %d warm-up, simulation and CPU skinning on %u threads, "
                "commit %s\n", ctx.properties.deviceName, scene.render.width, scene.render.height,
                a.frames, a.warmup, threads, FROND_COMMIT);
    std::printf("  medians per frame; sim = motion model + segment matrices, skin = CPU skinning or "
                "matrix upload, gpu = timestamps\n");

    std::vector<RunResult> runs;
    for (int n : counts) {
        scene.field.plants = n;
        RunResult run;
        run.plants = n;
        {
            const Stage stage = benchStage(scene, model);
            run.vertices = stageVertexCount(stage);
            run.segments = stage.matrices.size();
        }
        std::printf("plants %d: %zu vertices, %zu segments\n", n, run.vertices, run.segments);
        std::printf("  %-7s %9s %10s %9s %9s %9s\n", "path", "fps", "frame ms", "sim ms", "skin ms", "gpu ms");
        std::fflush(stdout);
        if (runGpu) run.gpu = runPath(ctx, scene, gpu::Skinning::Gpu, a, pool, model), run.hasGpu = true, printRow("gpu", run.gpu);
        if (runCpu) run.cpu = runPath(ctx, scene, gpu::Skinning::Cpu, a, pool, model), run.hasCpu = true, printRow("cpu", run.cpu);
        if (runStatic) run.stat = runPath(ctx, scene, gpu::Skinning::Static, a, pool, model), run.hasStatic = true, printRow("static", run.stat);
        if (run.hasGpu && run.hasCpu && run.cpu.fps > 0)
            std::printf("  gpu/cpu fps: %.2f\n", run.gpu.fps / run.cpu.fps);
        std::fflush(stdout);
        runs.push_back(run);
    }

    int code = kExitOk;
    if (!a.json.empty()) {
        nlohmann::json doc = {{"device", ctx.properties.deviceName},
                              {"device_type", gpu::deviceTypeName(ctx.properties.deviceType)},
                              {"size", {scene.render.width, scene.render.height}},
                              {"commit", FROND_COMMIT},
                              {"frames", a.frames},
                              {"warmup", a.warmup},
                              {"cpu_threads", threads},
                              {"runs", nlohmann::json::array()}};
        for (const RunResult& r : runs) {
            nlohmann::json j = {{"plants", r.plants}, {"vertices", r.vertices}, {"segments", r.segments}};
            if (r.hasGpu) j["gpu"] = pathJson(r.gpu);
            if (r.hasCpu) j["cpu"] = pathJson(r.cpu);
            if (r.hasStatic) j["static"] = pathJson(r.stat);
            j["gpu_over_cpu"] = r.hasGpu && r.hasCpu && r.cpu.fps > 0
                                    ? nlohmann::json(r.gpu.fps / r.cpu.fps) : nlohmann::json(nullptr);
            doc["runs"].push_back(j);
        }
        const std::string tmp = a.json + ".tmp";
        std::ofstream out(tmp);
        out << doc.dump(2) << "\n";
        out.close();
        if (!out || std::rename(tmp.c_str(), a.json.c_str()) != 0) {
            std::remove(tmp.c_str());
            code = fail(cmd, a.json + ": cannot write the JSON report", kExitFailure);
        }
    }
    code = finishWithValidation(cmd, ctx, code);
    gpu::destroyContext(ctx);
    return code;
}

}  // namespace

Command addBenchCommand(CLI::App& root) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* app = root.add_subcommand(
        "bench", "Time the animated field with GPU skinning, CPU skinning and no skinning");
    app->add_option("--plants", args->plants, "Comma-separated plant counts")
        ->capture_default_str()->option_text("N,N,...");
    app->add_option("--frames", args->frames, "Timed frames per plant count and path")
        ->capture_default_str()->check(CLI::Range(1, kMaxFrames))->option_text("N");
    app->add_option("--warmup", args->warmup, "Untimed frames first")
        ->capture_default_str()->check(CLI::Range(0, kMaxFrames))->option_text("N");
    app->add_option("--size", args->size, "Image size WxH")->capture_default_str()->option_text("WxH");
    app->add_option("--paths", args->paths, "Which paths to time, of gpu, cpu, static")
        ->capture_default_str();
    app->add_option("--threads", args->threads, "Threads for simulation and CPU skinning (default: all cores)")
        ->check(CLI::Range(1, 1024))->option_text("N");
    app->add_option("--scene", args->scene, "Scene file (JSON; docs/scene-format.md)")->option_text("FILE");
    addModelFlag(*app, args->model);
    app->add_option("--json", args->json, "Also write the figures as JSON")->option_text("FILE");
    addWindFlags(*app, args->wind);
    addDeviceFlags(*app, args->device);
    return {app, [args] { return runBench(*args); }};
}

}  // namespace frond::cli
