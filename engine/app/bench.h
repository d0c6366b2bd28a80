// frond bench's measurement: one path (GPU skinning, CPU skinning, static) over one field,
// rendered offscreen without readback after a warm-up, through the same frame player that
// render and view drive, reduced to medians per frame; repeated, and the repeats reduced to
// their minimum, median and maximum.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "engine/app/player.h"
#include "engine/gpu/draw_list.h"
#include "engine/model/model.h"

namespace frond::app {

// Medians per frame of one measurement. appCpuMs is the CPU's own work on a frame on the
// thread that drives it (simulation, skinning or upload, recording, submission), apart from
// the device's time (gpuMs, timestamps; < 0: the device has none), which the passes' device
// times (gpu::GpuTimes, each a median of its own) divide: the compute pass, culling, the
// sun's shadow map and the view (plants, ground and sky).
// simNsPerSegmentStep is simMs over the segments times the steps the frame took (frames
// without a step left out; < 0 when no frame stepped), stepsPerFrame the steps' median.
struct PathFigures {
    double fps = 0, frameMs = 0, simMs = 0, skinMs = 0, appCpuMs = 0, gpuMs = -1;
    double gpuSimMs = -1, cullMs = -1, shadowMs = -1, viewMs = -1;
    double simNsPerSegmentStep = -1, stepsPerFrame = 0;
    uint32_t samples = 0;  // MSAA samples per pixel the renderer used
    int lod = -1;          // render.lod (-1 auto)
    bool cull = true;
    bool shadows = false;  // the renderer drew the sun's shadow map (render.shadows, --shadows)
    bool impostors = false;       // the renderer baked impostors (render.impostors, --impostors)
    uint32_t impostorsDrawn = 0;  // plants drawn as impostors in the last frame
    uint32_t plantsDrawn = 0;     // in the last frame (the camera does not move)
    uint64_t trianglesDrawn = 0;  // likewise, every plant's level of detail counted
    uint32_t castersDrawn = 0;    // likewise, the shadow pass's (0 without shadows)
    uint32_t castersAsCards = 0;  // of those, cast by their impostors
    // Likewise by level (0 to 3, then the impostor: gpu::DrawStats's).
    std::array<uint32_t, gpu::kDrawLevels> levelPlants{}, levelCasters{};
    std::array<uint64_t, gpu::kDrawLevels> levelTriangles{};
    std::string error;  // why the motion model stopped during the run; empty if it did not
    std::vector<std::string> warnings;  // the renderer's material warnings (textures drawn white)
};

// One figure over the repeats.
struct Spread {
    double min = 0, median = 0, max = 0;
};

// Each figure of PathFigures over the repeats; gpuMs's spread is negative when no repeat had
// timestamps.
struct PathSpread {
    Spread fps, frameMs, simMs, skinMs, appCpuMs, gpuMs, simNsPerSegmentStep, stepsPerFrame;
    Spread gpuSimMs, cullMs, shadowMs, viewMs;
    uint32_t samples = 0;
    int lod = -1;
    bool cull = true;
    bool shadows = false;
    bool impostors = false;
    uint32_t impostorsDrawn = 0;  // the first repeat's
    uint32_t plantsDrawn = 0;     // the first repeat's
    uint64_t trianglesDrawn = 0;
    uint32_t castersDrawn = 0, castersAsCards = 0;  // the first repeat's
    std::array<uint32_t, gpu::kDrawLevels> levelPlants{}, levelCasters{};  // the first repeat's
    std::array<uint64_t, gpu::kDrawLevels> levelTriangles{};
    int repeats = 0;
    std::string error;                  // the last repeat's stopped motion, if any
    std::vector<std::string> warnings;  // the first repeat's material warnings
};

// `frames` timed frames after `warmup` untimed ones, each 1/60 s of animation apart. `model`
// (read once by the caller) is every plant's when set, else the plants are generated. The
// scene's motion must have been validated (startMotion) by the caller.
PathFigures measurePath(const gpu::Context& ctx, const Scene& scene, gpu::Skinning skinning,
                        int frames, int warmup, ThreadPool& pool,
                        const StageModel& model);

// measurePath `repeats` times (each with its own renderer and warm-up), reduced to spreads.
PathSpread measurePathRepeated(const gpu::Context& ctx, const Scene& scene, gpu::Skinning skinning,
                               int frames, int warmup, int repeats, ThreadPool& pool,
                               const StageModel& model);

// The motion model alone, as the GPU path's frame loop runs it (fixed steps, then the matrices
// of every plant), without drawing: `frames` frames of 1/60 s after `warmup`, repeated. fps and
// frameMs are of that work alone. On the CPU paths skinMs, appCpuMs and gpuMs are not measured
// (-1). On SimPath::Compute (--sim gpu) the compute pass runs alone on `ctx`'s device, one
// submission a frame, waited for: simMs is that submission's wall time (the device's steps and
// matrices, with the submit and the wait), appCpuMs the CPU's share (the winds), gpuMs -1.
PathSpread measureSimRepeated(const gpu::Context& ctx, const Scene& scene, int frames, int warmup, int repeats,
                              ThreadPool& pool, const StageModel& model);

// Minimum, median (of an even count, the upper middle one) and maximum; zeros when empty.
Spread spreadOf(std::vector<double> values);

}  // namespace frond::app
