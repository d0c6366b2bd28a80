#include "engine/app/bench.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "engine/gpu/sim_pass.h"

namespace frond::app {

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

PathFigures measurePath(const gpu::Context& ctx, const Scene& scene, gpu::Skinning skinning,
                        int frames, int warmup, ThreadPool& pool,
                        const StageModel& model) {
    // The compute pass writes what GPU skinning reads; the CPU path under --sim gpu steps on
    // the CPU's default (batched) path, as the viewer's G key does.
    Scene own = scene;
    if (own.sim == SimPath::Compute && skinning != gpu::Skinning::Gpu) own.sim = SimPath::Batched;
    Player player;
    player.stage = model ? createModelStage(own, model) : createStage(own);
    player.skinning = skinning;
    (void)startMotion(player.stage, own);  // validated by the caller
    gpu::RendererOptions options;
    options.size = {uint32_t(scene.render.width), uint32_t(scene.render.height)};
    options.samples = uint32_t(scene.render.samples);
    options.draw = drawOptions(scene.render);
    options.readback = false;
    gpu::Renderer renderer = createPlayerRenderer(ctx, player, options);
    const std::vector<std::string> warnings = renderer.materials.warnings;
    const gpu::PushConstants constants = gpu::makePushConstants(
        stageViewProjection(player.stage, scene), gpu::stageLighting(player.stage, stageCamera(player.stage, scene).distance));

    // Sized before the loop, so that the timed loop of the GPU path allocates nothing.
    const int total = warmup + frames;
    std::vector<FrameRecord> records(static_cast<size_t>(total));
    playOffscreen(ctx, player, renderer, std::span<const gpu::PushConstants>(&constants, 1), total, 1.0 / 60.0, &pool, records, {});
    const bool timestamps = renderer.timestamps != VK_NULL_HANDLE;
    const std::string error = player.stage.motion.error;
    const VkSampleCountFlagBits samples = renderer.samples;
    const bool computePass = renderer.sim.pipeline != VK_NULL_HANDLE;
    const bool shadows = renderer.shadows, impostors = renderer.impostors;
    gpu::finishFrames(ctx, renderer);
    const gpu::DrawStats drawn = gpu::drawStats(renderer, renderer.slots[size_t(total - 1) % renderer.slots.size()]);
    gpu::destroyRenderer(ctx, renderer);

    // Drop the warm-up. A frame's interval is from its start to the next frame's start.
    const double segments = double(player.stage.matrices.size());
    std::vector<double> frameMs, simMs, skinMs, cpuMs, gpuMs, nsPerSegmentStep, steps;
    std::vector<double> passMs[4];  // GpuTimes' sim, cull, shadow, view
    for (int f = warmup; f < total; ++f) {
        const FrameRecord& r = records[size_t(f)];
        if (f + 1 < total) frameMs.push_back(records[size_t(f) + 1].startMs - r.startMs);
        simMs.push_back(r.work.simMs);
        skinMs.push_back(r.work.skinMs);
        cpuMs.push_back(r.cpuMs);
        gpuMs.push_back(r.gpu.total);
        const double passes[4] = {r.gpu.sim, r.gpu.cull, r.gpu.shadow, r.gpu.view};
        for (size_t k = 0; k < 4; ++k) passMs[k].push_back(passes[k]);
        steps.push_back(double(r.work.steps));
        if (r.work.steps > 0) nsPerSegmentStep.push_back(r.work.simMs * 1e6 / (segments * double(r.work.steps)));
    }
    PathFigures p;
    p.frameMs = median(frameMs.empty() ? std::vector<double>{records.back().startMs} : frameMs);
    p.fps = p.frameMs > 0 ? 1000.0 / p.frameMs : 0.0;
    p.simMs = median(simMs);
    p.skinMs = median(skinMs);
    p.appCpuMs = median(cpuMs);
    p.gpuMs = timestamps ? median(gpuMs) : -1.0;
    double* const passFigures[4] = {&p.gpuSimMs, &p.cullMs, &p.shadowMs, &p.viewMs};
    for (size_t k = 0; k < 4; ++k) *passFigures[k] = timestamps ? median(passMs[k]) : -1.0;
    // On the compute path the step runs on the device (inside gpu_ms); sim_ms is only the
    // CPU's share (the winds), so no per-segment-step figure is made of it.
    const bool onDevice = player.stage.motion.path == SimPath::Compute && computePass;
    p.simNsPerSegmentStep = nsPerSegmentStep.empty() || onDevice ? -1.0 : median(nsPerSegmentStep);
    p.stepsPerFrame = median(steps);
    p.error = error;
    p.warnings = warnings;
    p.samples = uint32_t(samples);
    p.lod = scene.render.lod;
    p.cull = scene.render.cull;
    p.shadows = shadows;
    p.impostors = impostors;
    p.impostorsDrawn = drawn.impostors;
    p.plantsDrawn = drawn.plants;
    p.trianglesDrawn = drawn.triangles;
    p.castersDrawn = drawn.casters;
    p.castersAsCards = drawn.casterImpostors;
    p.levelPlants = drawn.levelPlants;
    p.levelCasters = drawn.levelCasters;
    p.levelTriangles = drawn.levelTriangles;
    return p;
}

Spread spreadOf(std::vector<double> values) {
    if (values.empty()) return {};
    std::sort(values.begin(), values.end());
    return {values.front(), values[values.size() / 2], values.back()};
}

namespace {

// The compute pass alone (measureSimRepeated on SimPath::Compute): each frame the winds of its
// fixed steps, then one submission of the pass, waited for.
PathFigures measureSimOnDevice(const gpu::Context& ctx, Stage& stage, int frames, int warmup) {
    const double segments = double(stage.matrices.size());
    gpu::Buffer matrices = gpu::createBuffer(ctx, std::max<size_t>(stage.matrices.size(), 1) * sizeof(SegmentMatrix),
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::Device);
    gpu::SimPass pass = gpu::createSimPass(ctx, stage, {&matrices, 1}, 16);
    std::vector<double> simMs, windMs, nsPerSegmentStep, steps;
    for (int f = 0; f < warmup + frames && stage.motion.active; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        const int taken = takeFixedSteps(stage, 1.0 / 60.0, 16);
        const std::span<glm::vec4> winds = gpu::prepareSimFrame(pass, 0, uint32_t(taken));
        if (!writePlantWinds(stage, taken, winds)) break;  // motion.error says why
        writePlantForces(stage, taken, gpu::simSteps(pass, 0), gpu::simForceRecords(pass, 0));
        advanceClock(stage, taken);
        const auto t1 = std::chrono::steady_clock::now();
        gpu::runSimPass(ctx, pass, 0);
        const auto t2 = std::chrono::steady_clock::now();
        if (f < warmup) continue;
        const double ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
        simMs.push_back(ms);
        windMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        steps.push_back(double(taken));
        if (taken > 0) nsPerSegmentStep.push_back(ms * 1e6 / (segments * double(taken)));
    }
    gpu::destroySimPass(ctx, pass);
    gpu::destroyBuffer(ctx, matrices);
    PathFigures p;
    p.simMs = median(simMs);
    p.appCpuMs = median(windMs);
    p.frameMs = p.simMs + p.appCpuMs;
    p.fps = p.frameMs > 0 ? 1000.0 / p.frameMs : 0.0;
    p.skinMs = p.gpuMs = -1.0;
    p.simNsPerSegmentStep = nsPerSegmentStep.empty() ? -1.0 : median(nsPerSegmentStep);
    p.stepsPerFrame = median(steps);
    p.error = stage.motion.error;
    return p;
}

PathFigures measureSim(const gpu::Context& ctx, const Scene& scene, int frames, int warmup, ThreadPool& pool,
                       const StageModel& model) {
    Stage stage = model ? createModelStage(scene, model) : createStage(scene);
    (void)startMotion(stage, scene);  // validated by the caller
    if (scene.sim == SimPath::Compute) return measureSimOnDevice(ctx, stage, frames, warmup);
    const double segments = double(stage.matrices.size());
    std::vector<double> simMs, nsPerSegmentStep, steps;
    for (int f = 0; f < warmup + frames; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        const Result<int> taken = advanceStage(stage, 1.0 / 60.0, 16, &pool);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (f < warmup || !taken) continue;
        simMs.push_back(ms);
        steps.push_back(double(*taken));
        if (*taken > 0) nsPerSegmentStep.push_back(ms * 1e6 / (segments * double(*taken)));
    }
    PathFigures p;
    p.simMs = p.frameMs = median(simMs);
    p.fps = p.frameMs > 0 ? 1000.0 / p.frameMs : 0.0;
    p.skinMs = p.appCpuMs = p.gpuMs = -1.0;
    p.simNsPerSegmentStep = nsPerSegmentStep.empty() ? -1.0 : median(nsPerSegmentStep);
    p.stepsPerFrame = median(steps);
    p.error = stage.motion.error;
    return p;
}

PathSpread spreadOfRuns(const std::vector<PathFigures>& runs, int repeats) {
    auto spread = [&](double PathFigures::*figure) {
        std::vector<double> values;
        for (const PathFigures& r : runs)
            if (r.*figure >= 0) values.push_back(r.*figure);
        return values.empty() ? Spread{-1, -1, -1} : spreadOf(values);
    };
    PathSpread s;
    s.fps = spread(&PathFigures::fps);
    s.frameMs = spread(&PathFigures::frameMs);
    s.simMs = spread(&PathFigures::simMs);
    s.skinMs = spread(&PathFigures::skinMs);
    s.appCpuMs = spread(&PathFigures::appCpuMs);
    s.gpuMs = spread(&PathFigures::gpuMs);
    s.gpuSimMs = spread(&PathFigures::gpuSimMs);
    s.cullMs = spread(&PathFigures::cullMs);
    s.shadowMs = spread(&PathFigures::shadowMs);
    s.viewMs = spread(&PathFigures::viewMs);
    s.simNsPerSegmentStep = spread(&PathFigures::simNsPerSegmentStep);
    s.stepsPerFrame = spread(&PathFigures::stepsPerFrame);
    if (!runs.empty()) {
        s.samples = runs.front().samples;
        s.lod = runs.front().lod;
        s.cull = runs.front().cull;
        s.shadows = runs.front().shadows;
        s.impostors = runs.front().impostors;
        s.impostorsDrawn = runs.front().impostorsDrawn;
        s.plantsDrawn = runs.front().plantsDrawn;
        s.trianglesDrawn = runs.front().trianglesDrawn;
        s.castersDrawn = runs.front().castersDrawn;
        s.castersAsCards = runs.front().castersAsCards;
        s.levelPlants = runs.front().levelPlants;
        s.levelCasters = runs.front().levelCasters;
        s.levelTriangles = runs.front().levelTriangles;
    }
    s.repeats = repeats;
    for (const PathFigures& r : runs)
        if (!r.error.empty()) s.error = r.error;
    if (!runs.empty()) s.warnings = runs.front().warnings;
    return s;
}

}  // namespace

PathSpread measureSimRepeated(const gpu::Context& ctx, const Scene& scene, int frames, int warmup, int repeats,
                              ThreadPool& pool, const StageModel& model) {
    std::vector<PathFigures> runs;
    for (int i = 0; i < repeats; ++i) runs.push_back(measureSim(ctx, scene, frames, warmup, pool, model));
    return spreadOfRuns(runs, repeats);
}

PathSpread measurePathRepeated(const gpu::Context& ctx, const Scene& scene, gpu::Skinning skinning,
                               int frames, int warmup, int repeats, ThreadPool& pool,
                               const StageModel& model) {
    std::vector<PathFigures> runs;
    for (int i = 0; i < repeats; ++i) runs.push_back(measurePath(ctx, scene, skinning, frames, warmup, pool, model));
    return spreadOfRuns(runs, repeats);
}

}  // namespace frond::app
