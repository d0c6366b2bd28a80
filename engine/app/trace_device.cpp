#include "engine/app/trace_device.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/base/interrupt.h"
#include "engine/gpu/sim_pass.h"
#include "engine/stage/stage.h"

namespace frond::app {

namespace {

// traceSim's step count: a dt rounded to float adds no step (engine/sim/trace.cpp).
Result<int64_t> traceSteps(double seconds, float dt) {
    if (!(std::isfinite(seconds) && seconds >= 0.0 && seconds <= 1e6)) {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, "trace.seconds: must be in 0..1e6, got %g", seconds);
        return Error{buffer};
    }
    return static_cast<int64_t>(std::ceil(seconds / double(dt) * (1.0 - 1e-7) - 1e-9));
}

}  // namespace

Result<SceneTrace> traceSceneOnDevice(const gpu::Context& ctx, const Scene& scene, double seconds,
                                      const std::string& probe) {
    Scene one = scene;  // the plant alone: no field, so no gust front and an identity placement
    one.field.plants = 1;
    one.field.variants = 1;
    one.sim = SimPath::Compute;
    Result<Stage> built = buildStage(one);
    if (!built) return Error{built.error()};
    Stage& stage = *built;
    if (Status started = startMotion(stage, one); !started) return Error{started.error()};
    Result<int64_t> steps = traceSteps(seconds, one.motion.dt);
    if (!steps) return Error{steps.error()};
    SceneTrace out;
    if (!probe.empty()) {
        Result<int> segment = resolveProbe(stage.variants[0].skeleton, stage.variants[0].mesh.parts, probe);
        if (!segment) return Error{segment.error()};
        out.probe = *segment;
    }
    gpu::Buffer matrices = gpu::createBuffer(ctx, std::max<size_t>(stage.matrices.size(), 1) * sizeof(SegmentMatrix),
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::Device);
    gpu::SimPass pass = gpu::createSimPass(ctx, stage, {&matrices, 1}, 1);
    const SimState& sim = stage.motion.sims[0];
    out.rows.reserve(size_t(*steps) + 1);
    out.rows.push_back(traceRow(sim, plantWind(stage, 0, 0), out.probe));
    for (int64_t k = 0; k < *steps && interruptSignal() == 0; ++k) {
        const glm::vec3 wind = plantWind(stage, 0, k);  // finite: the wind definition was validated
        const std::span<glm::vec4> winds = gpu::prepareSimFrame(pass, 0, 1);
        winds[0] = glm::vec4(wind, 0.0f);
        writePlantForces(stage, 1, gpu::simSteps(pass, 0), gpu::simForceRecords(pass, 0));
        gpu::runSimPass(ctx, pass, 0);
        advanceClock(stage, 1);
        gpu::readSimState(ctx, pass, stage);
        TraceRow row = traceRow(sim, wind, out.probe);
        traceForces(row, stage.motion.forces, stepStartTime(k, one.motion.dt), one.motion.dt);
        out.rows.push_back(row);
    }
    gpu::destroySimPass(ctx, pass);
    gpu::destroyBuffer(ctx, matrices);
    return out;
}

}  // namespace frond::app
