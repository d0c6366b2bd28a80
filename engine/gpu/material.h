// Materials on the GPU: base colour textures (sRGB, mipmapped) and one descriptor set per
// material (set FROND_SET_MATERIAL), all made once at load. Per frame a draw list binds a set
// and pushes a MaterialConstants only where the material changes; nothing is allocated.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "shaders/shared.h"

namespace frond::gpu {

// A base colour image: sRGB-encoded RGBA8 rows, top to bottom (glTF's uv (0, 0) is the first
// pixel). The span must stay valid until createMaterials returns.
struct TextureData {
    uint32_t width = 0, height = 0;
    std::span<const uint8_t> rgba;  // width * height * 4
};

// How one material draws. The base colour factor is not here: it is in the vertex colours.
struct MaterialData {
    int texture = -1;          // index into the textures given to createMaterials; -1: white
    float alphaCutoff = 0.0f;  // alpha mask: fragments whose alpha is below are discarded
    bool doubleSided = true;   // false: back faces are culled (glTF's default)
    bool unlit = false;        // KHR_materials_unlit: see shaders/plant.frag
};

struct Materials {
    VkDescriptorSetLayout layout = VK_NULL_HANDLE;  // created by createMaterialLayout
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkSampler sampler = VK_NULL_HANDLE;
    std::vector<Image> textures;             // [0] 1x1 white, then the given textures in order
    std::vector<MaterialData> materials;     // as given, or one default material if none
    std::vector<VkDescriptorSet> sets;       // per material
    std::vector<std::string> warnings;       // one line per texture that draws white instead,
                                             // naming it and why; for the caller to show
};

// The layout of set FROND_SET_MATERIAL; owned by `materials` and destroyed with it.
void createMaterialLayout(const Context& ctx, Materials& materials);

// Uploads the textures (waits for the copies) and writes one descriptor set per material.
// A texture index out of range, or a texture larger than the device allows or whose data is not
// width * height * 4 bytes, draws white, and out.warnings says which and why.
void createMaterials(const Context& ctx, VkCommandPool pool, std::span<const TextureData> textures,
                     std::span<const MaterialData> materials, Materials& out);
void destroyMaterials(const Context& ctx, Materials& materials);

// Binds material `index`'s set, pushes its constants and sets its cull mode.
void bindMaterial(VkCommandBuffer cmd, VkPipelineLayout layout, const Materials& materials,
                  uint32_t index);

}  // namespace frond::gpu
