#include "engine/app/bake_device.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/base/interrupt.h"
#include "engine/gpu/sim_pass.h"

namespace frond::app {

namespace {

// `steps` fixed steps of every plant in dispatches of at most pass.maxSteps, the winds from
// plantWind as the CPU path samples them. False, with the stage's error set, on a wind that
// is not finite.
bool stepOnDevice(const gpu::Context& ctx, gpu::SimPass& pass, Stage& stage, int64_t steps) {
    while (steps > 0) {
        const uint32_t n = uint32_t(std::min<int64_t>(steps, pass.maxSteps));
        const std::span<glm::vec4> winds = gpu::prepareSimFrame(pass, 0, n);
        if (!writePlantWinds(stage, int(n), winds)) {
            gpu::prepareSimFrame(pass, 0, 0);
            return false;
        }
        writePlantForces(stage, int(n), gpu::simSteps(pass, 0), gpu::simForceRecords(pass, 0));
        gpu::runSimPass(ctx, pass, 0);
        advanceClock(stage, int(n));
        steps -= n;
    }
    return true;
}

}  // namespace

Result<BakedClip> bakeMotionOnDevice(const gpu::Context& ctx, Stage& stage, double seconds, double fps) {
    BakedClip clip;
    clip.fps = float(fps);
    clip.frames = bakedFrameCount(seconds, fps);
    const SimState& sim = stage.motion.sims[0];
    clip.segments = sim.local.size();
    clip.local.reserve(clip.frames * clip.segments);
    gpu::Buffer matrices = gpu::createBuffer(ctx, std::max<size_t>(stage.matrices.size(), 1) * sizeof(SegmentMatrix),
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::Device);
    gpu::SimPass pass = gpu::createSimPass(ctx, stage, {&matrices, 1});
    const double dt = double(stage.motion.def.dt);
    bool ok = true;
    for (size_t k = 0; k < clip.frames && ok; ++k) {
        if (interruptSignal() != 0) {
            clip.frames = k;  // as bakeMotion
            break;
        }
        // bakeMotion's rule: step while the next step ends nearer to t than this one.
        const double t = double(k) / fps;
        int64_t steps = 0;
        while (stepStartTime(stage.motion.steps + steps, stage.motion.def.dt) + 0.5 * dt <= t) ++steps;
        ok = stepOnDevice(ctx, pass, stage, steps);
        if (ok) {
            gpu::readSimState(ctx, pass, stage);
            clip.local.insert(clip.local.end(), sim.local.begin(), sim.local.end());
        }
    }
    gpu::destroySimPass(ctx, pass);
    gpu::destroyBuffer(ctx, matrices);
    if (!ok) return Error{stage.motion.error};
    return clip;
}

}  // namespace frond::app
