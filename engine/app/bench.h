// frond bench's measurement: one path (GPU skinning, CPU skinning, static) over one field,
// rendered offscreen without readback after a warm-up, through the same frame player that
// render and view drive, reduced to medians per frame.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/app/player.h"
#include "engine/model/model.h"

namespace frond::app {

struct PathFigures {
    double fps = 0, frameMs = 0, simMs = 0, skinMs = 0, gpuMs = -1;  // medians; gpuMs < 0: none
    std::string error;  // why the motion model stopped during the run; empty if it did not
    std::vector<std::string> warnings;  // the renderer's material warnings (textures drawn white)
};

// `frames` timed frames after `warmup` untimed ones, each 1/60 s of animation apart. `model`
// (read once by the caller) is every plant's when set, else the plants are generated. The
// scene's motion must have been validated (startMotion) by the caller.
PathFigures measurePath(const gpu::Context& ctx, const Scene& scene, gpu::Skinning skinning,
                        int frames, int warmup, ThreadPool& pool,
                        const std::shared_ptr<const ModelMesh>& model);

}  // namespace frond::app
