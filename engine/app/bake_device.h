// frond export --bake --sim gpu: bakeMotion (engine/app/bake.h) with the steps taken by the
// compute pass on the device (engine/gpu/sim_pass.h) and the pose read back once per frame.
#pragma once

#include "engine/app/bake.h"
#include "engine/gpu/context.h"

namespace frond::app {

// As bakeMotion, stepping on `ctx`'s device: the same frames at the same whole numbers of fixed
// steps. The stage's motion model must be running and at t = 0; its clock is advanced to
// `seconds` and stage.motion.sims holds the device state of the last frame. A wind that is not
// finite is the Error, as a step bakeMotion's stepSim refuses.
Result<BakedClip> bakeMotionOnDevice(const gpu::Context& ctx, Stage& stage, double seconds, double fps);

}  // namespace frond::app
