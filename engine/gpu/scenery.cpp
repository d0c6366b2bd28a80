#include "engine/gpu/scenery.h"

namespace frond::gpu {

std::span<SceneryVertex> sceneryTarget(FrameSlot& slot) {
    return {static_cast<SceneryVertex*>(slot.scenery.mapped), kSceneryVertices};
}

void setSceneryCounts(FrameSlot& slot, SceneryCounts counts) {
    slot.sceneryTriangles = counts.triangleVertices;
    slot.sceneryLines = counts.lineVertices;
}

void recordScenery(VkCommandBuffer cmd, const Renderer& r, const FrameSlot& slot, const PushConstants& constants) {
    if (slot.sceneryTriangles + slot.sceneryLines == 0) return;
    const VkDeviceSize zero = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &slot.scenery.buffer, &zero);
    vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
    if (slot.sceneryTriangles > 0) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.sceneryTriangles);
        vkCmdPushConstants(cmd, r.pipelineLayout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(PushConstants), &constants);
        vkCmdDraw(cmd, slot.sceneryTriangles, 1, 0, 0);
    }
    if (slot.sceneryLines > 0) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.sceneryLines);
        vkCmdPushConstants(cmd, r.pipelineLayout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(PushConstants), &constants);
        vkCmdDraw(cmd, slot.sceneryLines, 1, slot.sceneryTriangles, 0);
    }
}

void createScenery(const Context& ctx, Renderer& r) {
    for (FrameSlot& slot : r.slots)
        slot.scenery = createBuffer(ctx, VkDeviceSize(kSceneryVertices) * sizeof(SceneryVertex),
                                    VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, MemoryUse::Upload);
}

void destroyScenery(const Context& ctx, Renderer& r) {
    for (FrameSlot& slot : r.slots) destroyBuffer(ctx, slot.scenery);
}

}  // namespace frond::gpu
