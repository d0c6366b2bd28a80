#include "engine/gpu/shadow.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace frond::gpu {

static_assert(sizeof(ShadowConstants) == 80 && offsetof(ShadowConstants, params) == 64,
              "ShadowConstants must keep its layout (shaders/shared.h; std140 and std430 agree on it)");

namespace {

constexpr VkFormat kShadowFormat = VK_FORMAT_D32_SFLOAT;

// The sun no lower than this over the horizon for the casters' sweep: a lower sun's shadows
// run out past any field, and its sweep would keep every plant.
constexpr float kLowestSunSine = 0.05f;

}  // namespace

bool shadowsWanted(const DrawOptions& draw, const Geometry& g) {
    if (g.instances.empty()) return false;
    return draw.shadows == kShadowsAuto ? !g.groundIndices.empty() : draw.shadows != 0;
}

glm::vec4 shadowBounds(const Geometry& g) {
    if (g.instances.empty()) return glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const Instance& inst : g.instances) {
        lo = glm::min(lo, glm::vec3(inst.sphere) - inst.sphere.w);
        hi = glm::max(hi, glm::vec3(inst.sphere) + inst.sphere.w);
    }
    const glm::vec3 centre = 0.5f * (lo + hi);
    float radius = 1e-3f;
    for (const Instance& inst : g.instances)
        radius = std::max(radius, glm::length(glm::vec3(inst.sphere) - centre) + inst.sphere.w);
    return glm::vec4(centre, radius);
}

glm::mat4 lightViewProjection(const glm::vec4& bounds, glm::vec3 sunDirection) {
    const glm::vec3 sun = glm::normalize(sunDirection), c(bounds);
    const float radius = bounds.w;
    const glm::vec3 up = std::abs(sun.y) < 0.99f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(0.0f, 0.0f, 1.0f);
    const glm::vec3 u = glm::normalize(glm::cross(up, sun)), v = glm::cross(sun, u);
    // Rows: x = (p - c).u / R, y = (p - c).v / R, z = (R - (p - c).sun) / 2R, w = 1.
    glm::mat4 m(0.0f);
    for (int k = 0; k < 3; ++k) {
        m[k][0] = u[k] / radius;
        m[k][1] = v[k] / radius;
        m[k][2] = -sun[k] / (2.0f * radius);
    }
    m[3][0] = -glm::dot(c, u) / radius;
    m[3][1] = -glm::dot(c, v) / radius;
    m[3][2] = (radius + glm::dot(c, sun)) / (2.0f * radius);
    m[3][3] = 1.0f;
    return m;
}

glm::vec4 shadowSweep(const Renderer& r, glm::vec3 sunDirection) {
    const glm::vec3 sun = glm::normalize(sunDirection);
    return glm::vec4(-sun / std::max(sun.y, kLowestSunSine), r.groundRelief);
}

void createShadows(const Context& ctx, Renderer& r) {
    const Geometry& g = r.geometry;
    r.shadowBounds = shadowBounds(g);
    if (!g.groundVertices.empty()) {
        float lo = INFINITY, hi = -INFINITY;
        for (const SceneryVertex& v : g.groundVertices) {
            lo = std::min(lo, v.position.y);
            hi = std::max(hi, v.position.y);
        }
        r.groundRelief = hi - lo;
    }
    // Hardware 2x2 comparison filtering where the depth format allows it (shadow.glsl's four
    // taps then cover 3x3 texels), else each tap compares one texel.
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice, kShadowFormat, &props);
    const bool linear = props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    VkSamplerCreateInfo sampler = {VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sampler.magFilter = sampler.minFilter = linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    sampler.compareEnable = VK_TRUE;
    sampler.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;  // lit where the receiver is not behind the map
    sampler.maxLod = 0.0f;
    VK_CHECK(vkCreateSampler(ctx.device, &sampler, nullptr, &r.shadowSampler));

    const uint32_t side = r.shadows ? kShadowMapSize : 1;
    for (FrameSlot& slot : r.slots) {
        slot.shadowMap = createImage(ctx, {side, side}, kShadowFormat,
                                     VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                         VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                     VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
        slot.shadowConstants = createBuffer(ctx, sizeof(ShadowConstants), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                            MemoryUse::Upload);
        const ShadowConstants off = {glm::mat4(1.0f), glm::vec4(0.0f)};
        std::memcpy(slot.shadowConstants.mapped, &off, sizeof(off));
        const VkDescriptorImageInfo image = {r.shadowSampler, slot.shadowMap.view,
                                             VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL};
        const VkDescriptorBufferInfo constants = {slot.shadowConstants.buffer, 0, sizeof(ShadowConstants)};
        VkWriteDescriptorSet writes[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
        writes[0].dstSet = writes[1].dstSet = slot.descriptors;
        writes[0].dstBinding = FROND_BINDING_SHADOW_MAP;
        writes[0].descriptorCount = 1;
        writes[0].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        writes[0].pImageInfo = &image;
        writes[1].dstBinding = FROND_BINDING_SHADOW;
        writes[1].descriptorCount = 1;
        writes[1].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        writes[1].pBufferInfo = &constants;
        vkUpdateDescriptorSets(ctx.device, 2, writes, 0, nullptr);
    }
    // Every map starts cleared and readable, so that a frame without the pass (no shadows) reads
    // a valid image in the layout its descriptor names.
    submitOnce(ctx, r.pool, [&](VkCommandBuffer cmd) {
        for (FrameSlot& slot : r.slots) {
            imageBarrier(cmd, slot.shadowMap.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                         VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
            const VkClearDepthStencilValue far = {1.0f, 0};
            const VkImageSubresourceRange range = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
            vkCmdClearDepthStencilImage(cmd, slot.shadowMap.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &far, 1,
                                        &range);
            imageBarrier(cmd, slot.shadowMap.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                         VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                         VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
        }
    });
}

void destroyShadows(const Context& ctx, Renderer& r) {
    for (FrameSlot& slot : r.slots) {
        destroyImage(ctx, slot.shadowMap);
        destroyBuffer(ctx, slot.shadowConstants);
    }
    if (r.shadowSampler) vkDestroySampler(ctx.device, r.shadowSampler, nullptr);
    r.shadowSampler = VK_NULL_HANDLE;
}

void recordShadowPass(VkCommandBuffer cmd, const Renderer& r, FrameSlot& slot, Skinning skinning,
                      const PushConstants& constants) {
    if (!r.shadows) return;  // the slot keeps the "off" constants createShadows wrote
    PushConstants light = constants;
    light.viewProj = lightViewProjection(r.shadowBounds, glm::vec3(constants.sunDir));
    const float texel = 2.0f * r.shadowBounds.w / float(kShadowMapSize);
    const ShadowConstants shadow = {light.viewProj,
                                    glm::vec4(1.0f, 1.0f / float(kShadowMapSize), kShadowReceiverTexels * texel, 0.0f)};
    // The slot's previous frame is finished (acquireSlot): its constants may be written here.
    std::memcpy(slot.shadowConstants.mapped, &shadow, sizeof(shadow));

    // The previous frame of this slot read the map in its fragment shaders: the transition to
    // depth writes waits for those reads (write after read); the old contents are dropped.
    const VkPipelineStageFlags2 depthStage =
        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    imageBarrier(cmd, slot.shadowMap.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, 0, depthStage,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    VkRenderingAttachmentInfo depth = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = slot.shadowMap.view;
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil = {1.0f, 0};
    const VkExtent2D extent = {kShadowMapSize, kShadowMapSize};
    VkRenderingInfo rendering = {VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, extent};
    rendering.layerCount = 1;
    rendering.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &rendering);
    setFullViewport(cmd, extent);
    recordDraws(cmd, r, slot, skinning, light, DrawPass::Shadow);
    vkCmdEndRendering(cmd);
    imageBarrier(cmd, slot.shadowMap.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                 VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL, depthStage,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                 VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

}  // namespace frond::gpu
