// Baking the motion model into an animation clip (frond export --bake): the pose of the
// stage's first plant sampled at a fixed rate.
#pragma once

#include <string>

#include "engine/model/export.h"
#include "engine/stage/stage.h"

namespace frond::app {

// Frames of a clip of `seconds` at `fps`: one at t = 0 and one every 1 / fps up to `seconds`.
size_t bakedFrameCount(double seconds, double fps);

// Why a clip of `seconds` at `fps` over `joints` joints is too large (more than kMaxBakedKeys
// keyframes), if it is.
Status checkClipSize(double seconds, double fps, size_t joints);

// Frame k is the pose at t = k / fps: the simulation after the whole number of fixed steps
// nearest to t (so at an fps that divides 1 / dt, exactly t). The stage's motion model must
// be running and at t = 0; it is advanced to `seconds`. A step the motion model refuses is
// the Error. Once an interrupt was asked for (engine/base/interrupt.h) it stops: the clip holds
// the frames baked, fewer than asked.
Result<BakedClip> bakeMotion(Stage& stage, double seconds, double fps);

}  // namespace frond::app
