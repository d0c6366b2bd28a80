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
    const VkDeviceSize zero = 0;
    if (!r.geometry.groundIndices.empty()) {  // the ground, static: the same buffers every frame
        vkCmdBindVertexBuffers(cmd, 0, 1, &r.groundVertices.buffer, &zero);
        vkCmdBindIndexBuffer(cmd, r.groundIndices.buffer, 0, VK_INDEX_TYPE_UINT32);
        vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
        // shaders/ground.frag reads the frame's shadow map through set 0, which recordDraws bound.
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.ground);
        vkCmdPushConstants(cmd, r.pipelineLayout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(PushConstants), &constants);
        vkCmdDrawIndexed(cmd, uint32_t(r.geometry.groundIndices.size()), 1, 0, 0, 0);
    }
    if (!r.geometry.groundIndices.empty()) {  // the sky behind the landscape, last: only where nothing was drawn
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.sky);
        vkCmdPushConstants(cmd, r.pipelineLayout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(PushConstants), &constants);
        vkCmdDraw(cmd, 3, 1, 0, 0);
    }
    if (slot.sceneryTriangles + slot.sceneryLines == 0) return;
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
    const Geometry& g = r.geometry;
    if (!g.groundIndices.empty()) {
        auto upload = [&](const void* data, VkDeviceSize bytes, VkBufferUsageFlags usage) {
            Buffer b = createBuffer(ctx, bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Device);
            uploadBuffer(ctx, r.pool, b, data, bytes);
            return b;
        };
        r.groundVertices = upload(g.groundVertices.data(), g.groundVertices.size() * sizeof(SceneryVertex),
                                  VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
        r.groundIndices = upload(g.groundIndices.data(), g.groundIndices.size() * sizeof(uint32_t),
                                 VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    }
    for (FrameSlot& slot : r.slots)
        slot.scenery = createBuffer(ctx, VkDeviceSize(kSceneryVertices) * sizeof(SceneryVertex),
                                    VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, MemoryUse::Upload);
}

void destroyScenery(const Context& ctx, Renderer& r) {
    destroyBuffer(ctx, r.groundVertices);
    destroyBuffer(ctx, r.groundIndices);
    for (FrameSlot& slot : r.slots) destroyBuffer(ctx, slot.scenery);
}

}  // namespace frond::gpu
