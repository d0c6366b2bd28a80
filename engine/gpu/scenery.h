// Draws the scenery (engine/stage/scenery.h: colliders and rain streaks) after the plants in
// the same rendering, depth-tested against them: one triangle-list and one line-list pipeline
// over a mapped vertex buffer per frame in flight, which the caller fills before the frame.
#pragma once

#include <cstdint>
#include <span>

#include "engine/gpu/renderer.h"
#include "engine/stage/scenery.h"

namespace frond::gpu {

// The slot's scenery vertices to write (kSceneryVertices), and then how many of them to draw.
std::span<SceneryVertex> sceneryTarget(FrameSlot& slot);
void setSceneryCounts(FrameSlot& slot, SceneryCounts counts);

// Inside the slot's rendering, after recordDraws: nothing when the counts are zero.
void recordScenery(VkCommandBuffer cmd, const Renderer& r, const FrameSlot& slot, const PushConstants& constants);

// For createRenderer and destroyRenderer: the pipelines (on the renderer's layout) and the
// slots' buffers.
void createScenery(const Context& ctx, Renderer& r);
void destroyScenery(const Context& ctx, Renderer& r);

}  // namespace frond::gpu
