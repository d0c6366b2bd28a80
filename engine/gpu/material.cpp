#include "engine/gpu/material.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <string>

namespace frond::gpu {

namespace {

constexpr VkFormat kTextureFormat = VK_FORMAT_R8G8B8A8_SRGB;  // the sampler decodes to linear

// A layout change of mip levels [level, level + levels) of a colour texture.
void levelBarrier(VkCommandBuffer cmd, VkImage image, uint32_t level, uint32_t levels,
                  VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 srcStage,
                  VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
    imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, from, to, srcStage, srcAccess, dstStage,
                 dstAccess, level, levels);
}

// Mipmaps need linear blits of the format; without them a texture has one level.
bool canBlitMips(const Context& ctx) {
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice, kTextureFormat, &props);
    const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                      VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    return (props.optimalTilingFeatures & need) == need;
}

Image createTextureImage(const Context& ctx, uint32_t width, uint32_t height, uint32_t levels) {
    Image img;
    img.format = kTextureFormat;
    img.extent = {width, height};
    VkImageCreateInfo info = {VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = kTextureFormat;
    info.extent = {width, height, 1};
    info.mipLevels = levels;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                 VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VK_CHECK(vkCreateImage(ctx.device, &info, nullptr, &img.image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device, img.image, &req);
    VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = findMemoryType(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
    VK_CHECK(vkAllocateMemory(ctx.device, &alloc, nullptr, &img.memory));
    VK_CHECK(vkBindImageMemory(ctx.device, img.image, img.memory, 0));
    VkImageViewCreateInfo view = {VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = img.image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = kTextureFormat;
    view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels, 0, 1};
    VK_CHECK(vkCreateImageView(ctx.device, &view, nullptr, &img.view));
    return img;
}

// Level 0 from the staging buffer, each further level blitted from the one above; every level
// ends in SHADER_READ_ONLY_OPTIMAL.
void recordTextureUpload(VkCommandBuffer cmd, const Image& img, VkBuffer staging, uint32_t levels) {
    const VkPipelineStageFlags2 copy = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
    const VkPipelineStageFlags2 shader = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    levelBarrier(cmd, img.image, 0, levels, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, copy,
                 VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region = {};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {img.extent.width, img.extent.height, 1};
    vkCmdCopyBufferToImage(cmd, staging, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    int32_t w = int32_t(img.extent.width), h = int32_t(img.extent.height);
    for (uint32_t level = 1; level < levels; ++level) {
        levelBarrier(cmd, img.image, level - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, copy, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                     copy, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkImageBlit blit = {};
        blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level - 1, 0, 1};
        blit.srcOffsets[1] = {w, h, 1};
        w = std::max(w / 2, 1), h = std::max(h / 2, 1);
        blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
        blit.dstOffsets[1] = {w, h, 1};
        vkCmdBlitImage(cmd, img.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, img.image,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
        levelBarrier(cmd, img.image, level - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, copy, VK_ACCESS_2_TRANSFER_READ_BIT,
                     shader, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    }
    levelBarrier(cmd, img.image, levels - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, copy, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                 shader, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

Image uploadTexture(const Context& ctx, VkCommandPool pool, const TextureData& t, bool mips) {
    const uint32_t levels = mips ? uint32_t(std::bit_width(std::max(t.width, t.height))) : 1u;
    Image img = createTextureImage(ctx, t.width, t.height, levels);
    const VkDeviceSize bytes = VkDeviceSize(t.width) * t.height * 4;
    Buffer staging = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
    std::memcpy(staging.mapped, t.rgba.data(), bytes);

    submitOnce(ctx, pool, [&](VkCommandBuffer cmd) { recordTextureUpload(cmd, img, staging.buffer, levels); });
    destroyBuffer(ctx, staging);
    return img;
}

void createSampler(const Context& ctx, Materials& m) {
    VkSamplerCreateInfo info = {VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = VK_FILTER_LINEAR;
    info.minFilter = VK_FILTER_LINEAR;
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    info.addressModeU = VK_SAMPLER_ADDRESS_MODE_REPEAT;  // glTF's default wrap
    info.addressModeV = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    info.maxLod = VK_LOD_CLAMP_NONE;
    VK_CHECK(vkCreateSampler(ctx.device, &info, nullptr, &m.sampler));
}

void writeMaterialSets(const Context& ctx, Materials& m) {
    const uint32_t count = uint32_t(m.materials.size());
    VkDescriptorPoolSize size = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, count};
    VkDescriptorPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = count;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &size;
    VK_CHECK(vkCreateDescriptorPool(ctx.device, &poolInfo, nullptr, &m.pool));
    std::vector<VkDescriptorSetLayout> layouts(count, m.layout);
    m.sets.resize(count);
    VkDescriptorSetAllocateInfo alloc = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = m.pool;
    alloc.descriptorSetCount = count;
    alloc.pSetLayouts = layouts.data();
    VK_CHECK(vkAllocateDescriptorSets(ctx.device, &alloc, m.sets.data()));
    for (uint32_t i = 0; i < count; ++i) {
        const int t = m.materials[i].texture;
        const VkDescriptorImageInfo image = {m.sampler, m.textures[size_t(t + 1)].view,
                                             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkWriteDescriptorSet write = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        write.dstSet = m.sets[i];
        write.dstBinding = FROND_BINDING_BASE_COLOR;
        write.descriptorCount = 1;
        write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        write.pImageInfo = &image;
        vkUpdateDescriptorSets(ctx.device, 1, &write, 0, nullptr);
    }
}

}  // namespace

void createMaterialLayout(const Context& ctx, Materials& m) {
    VkDescriptorSetLayoutBinding binding = {};
    binding.binding = FROND_BINDING_BASE_COLOR;
    binding.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    binding.descriptorCount = 1;
    binding.stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
    VkDescriptorSetLayoutCreateInfo info = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = 1;
    info.pBindings = &binding;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &info, nullptr, &m.layout));
}

void createMaterials(const Context& ctx, VkCommandPool pool, std::span<const TextureData> textures,
                     std::span<const MaterialData> materials, Materials& m) {
    createSampler(ctx, m);
    const bool mips = canBlitMips(ctx);
    const uint8_t white[4] = {255, 255, 255, 255};
    m.textures.push_back(uploadTexture(ctx, pool, {1, 1, white}, false));
    const uint32_t maxSide = ctx.properties.limits.maxImageDimension2D;
    std::vector<bool> usable;
    for (size_t i = 0; i < textures.size(); ++i) {
        const TextureData& t = textures[i];
        const bool fits = t.width > 0 && t.height > 0 && t.width <= maxSide && t.height <= maxSide;
        const bool sized = t.rgba.size() == size_t(t.width) * t.height * 4;
        usable.push_back(fits && sized);
        m.textures.push_back(fits && sized ? uploadTexture(ctx, pool, t, mips) : Image{});
        char line[200];
        if (!fits)
            std::snprintf(line, sizeof line,
                          "texture %zu: %ux%u is not within this device's 1..%u pixels a side, drawn "
                          "untextured (white)",
                          i, t.width, t.height, maxSide);
        else if (!sized)
            std::snprintf(line, sizeof line,
                          "texture %zu: %zu bytes of data for %ux%u RGBA8, drawn untextured (white)", i,
                          t.rgba.size(), t.width, t.height);
        if (!fits || !sized) m.warnings.push_back(line);
    }
    m.materials.assign(materials.begin(), materials.end());
    if (m.materials.empty()) m.materials.push_back(MaterialData{});
    for (size_t i = 0; i < m.materials.size(); ++i) {
        MaterialData& material = m.materials[i];
        if (material.texture >= 0 && size_t(material.texture) >= usable.size())
            m.warnings.push_back("material " + std::to_string(i) + ": texture " +
                                 std::to_string(material.texture) + " is not below the " +
                                 std::to_string(usable.size()) + " textures, drawn untextured (white)");
        if (material.texture < 0 || size_t(material.texture) >= usable.size() ||
            !usable[size_t(material.texture)])
            material.texture = -1;
    }
    writeMaterialSets(ctx, m);
}

void destroyMaterials(const Context& ctx, Materials& m) {
    for (Image& t : m.textures) destroyImage(ctx, t);
    if (m.sampler) vkDestroySampler(ctx.device, m.sampler, nullptr);
    if (m.pool) vkDestroyDescriptorPool(ctx.device, m.pool, nullptr);
    if (m.layout) vkDestroyDescriptorSetLayout(ctx.device, m.layout, nullptr);
    m = Materials{};
}

void bindMaterial(VkCommandBuffer cmd, VkPipelineLayout layout, const Materials& m, uint32_t index) {
    const MaterialData& material = m.materials[index];
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, FROND_SET_MATERIAL, 1,
                            &m.sets[index], 0, nullptr);
    MaterialConstants constants;
    constants.alphaCutoff = material.alphaCutoff;
    constants.unlit = material.unlit ? float(FROND_MATERIAL_UNLIT) : 0.0f;
    vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                       kMaterialConstantsOffset, sizeof(MaterialConstants), &constants);
    vkCmdSetCullMode(cmd, material.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
}

}  // namespace frond::gpu
