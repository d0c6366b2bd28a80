// frond trace --sim gpu: the rows of traceScene (engine/app/trace_files.h) with every step
// taken by the compute pass on the device (engine/gpu/sim_pass.h) and the state read back
// after each one. The same plant, wind and clock as traceScene: the scene's plant alone at the
// origin, step k blowing with the wind at stepStartTime(k, dt).
#pragma once

#include <string>

#include "engine/app/trace_files.h"
#include "engine/gpu/context.h"

namespace frond::app {

// As traceScene, stepping on `ctx`'s device; an Error names the model file, the motion field
// or the probe. One submission and one readback per step: for traces, not for frames.
Result<SceneTrace> traceSceneOnDevice(const gpu::Context& ctx, const Scene& scene, double seconds,
                                      const std::string& probe = {});

}  // namespace frond::app
