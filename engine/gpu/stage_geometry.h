// The stage as the renderer draws it: one MeshData per plant variant, one Instance per plant,
// and the materials: one default (opaque, double-sided, lit, white) for generated plants, and a
// model's own materials and base colour textures for a plant from a glTF file. The spans point
// into the stage, which must outlive the renderer. engine/gpu reads the stage's plain arrays;
// the stage knows nothing of the GPU.
#pragma once

#include "engine/gpu/renderer.h"
#include "engine/stage/stage.h"

namespace frond::gpu {

Geometry stageGeometry(const Stage& stage);

}  // namespace frond::gpu
