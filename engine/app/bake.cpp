#include "engine/app/bake.h"

#include <cmath>
#include <cstdio>

#include "engine/base/interrupt.h"

namespace frond::app {

size_t bakedFrameCount(double seconds, double fps) { return size_t(std::floor(seconds * fps + 1e-9)) + 1; }

Status checkClipSize(double seconds, double fps, size_t joints) {
    const double keys = double(bakedFrameCount(seconds, fps)) * double(joints);
    if (keys <= kMaxBakedKeys) return {};
    char buffer[200];
    std::snprintf(buffer, sizeof buffer,
                  "--bake %g at --fps %g is %zu frames x %zu joints = %.3g keyframes; at most %.0f",
                  seconds, fps, bakedFrameCount(seconds, fps), joints, keys, kMaxBakedKeys);
    return Error{buffer};
}

Result<BakedClip> bakeMotion(Stage& stage, double seconds, double fps) {
    BakedClip clip;
    clip.fps = float(fps);
    clip.frames = bakedFrameCount(seconds, fps);
    syncPlantStates(stage);
    const SimState& sim = stage.motion.sims[0];
    clip.segments = sim.local.size();
    clip.local.reserve(clip.frames * clip.segments);
    const double dt = double(stage.motion.def.dt);
    for (size_t k = 0; k < clip.frames; ++k) {
        if (interruptSignal() != 0) {
            clip.frames = k;  // what was baked: the caller sees the interrupt and writes nothing
            break;
        }
        const double t = double(k) / fps;
        while (stage.motion.time + 0.5 * dt <= t)
            if (Status ok = stepStage(stage); !ok) return Error{ok.error()};
        syncPlantStates(stage);
        clip.local.insert(clip.local.end(), sim.local.begin(), sim.local.end());
    }
    return clip;
}

}  // namespace frond::app
