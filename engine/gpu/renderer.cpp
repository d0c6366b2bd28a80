#include "engine/gpu/renderer.h"

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "engine/gpu/impostor.h"
#include "engine/gpu/scenery.h"
#include "engine/gpu/shadow.h"
#include "shaders/ground.frag.h"
#include "shaders/scenery.frag.h"
#include "shaders/scenery.vert.h"
#include "shaders/sky.frag.h"
#include "shaders/sky.vert.h"
#include "shaders/plant.frag.h"
#include "shaders/shadow.frag.h"
#include "shaders/skin.vert.h"
#include "shaders/skin_depth.vert.h"
#include "shaders/static.vert.h"
#include "shaders/static_depth.vert.h"

namespace frond::gpu {

// PushConstants and MaterialConstants are shaders/shared.h's, SegmentMatrix engine/skin's;
// tools/gpu-layout checks all three against glslang's layout at build time.
static_assert(sizeof(SegmentMatrix) == 48 && offsetof(SegmentMatrix, rows) == 0,
              "SegmentMatrix (engine/skin/skin.h) must match shaders/shared.h");
static_assert(sizeof(PushConstants) == 112 && offsetof(PushConstants, sunDir) == 64 &&
                  offsetof(PushConstants, ambient) == 96,
              "PushConstants must keep its layout (shaders/shared.h)");
static_assert(kMaterialConstantsOffset == 112 && sizeof(MaterialConstants) == 8 &&
                  offsetof(MaterialConstants, alphaCutoff) == 0 && offsetof(MaterialConstants, unlit) == 4,
              "MaterialConstants must follow PushConstants in shaders/shared.h's push block");

namespace {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

VkShaderModule createShader(const Context& ctx, const uint32_t* code, size_t bytes) {
    VkShaderModuleCreateInfo info = {VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = bytes;
    info.pCode = code;
    VkShaderModule module;
    VK_CHECK(vkCreateShaderModule(ctx.device, &info, nullptr, &module));
    return module;
}

VkSampleCountFlagBits pickSamples(const Context& ctx, uint32_t wanted) {
    const VkSampleCountFlags supported = ctx.properties.limits.framebufferColorSampleCounts &
                                         ctx.properties.limits.framebufferDepthSampleCounts;
    for (uint32_t s = wanted; s > 1; s /= 2)
        if (supported & s) return VkSampleCountFlagBits(s);
    return VK_SAMPLE_COUNT_1_BIT;
}

// lavapipe evaluates coverage per sample in its rasteriser's inner loop, so 4x MSAA costs it
// about 4x: `frond bench --plants 1,10 --frames 10 --warmup 3 --size 1280x720 --paths gpu
// --repeats 3 --samples S`, median fps (min..max) on the project's shared 2-core machine:
//   S = 1: 41.7 (41.7..49.4) one plant, 8.7 (8.6..9.0) ten plants
//   S = 4:  8.9 (6.8..9.3) one plant,  2.3 (2.0..2.4) ten plants
// (lavapipe offers 1 and 4 samples only; 2 runs as 1). One sample keeps a CPU device near
// interactive rates; edges alias, and --samples 4 brings the smooth edges back.
constexpr uint32_t kSoftwareSamples = 1;

}  // namespace

uint32_t defaultSamples(const Context& ctx) {
    return ctx.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? kSoftwareSamples : 4;
}

namespace {

// Set 0: the frame's segments and shadow map (engine/gpu/shadow.h); set 1: the material
// (engine/gpu/material.h).
void createLayouts(const Context& ctx, Renderer& r) {
    const VkDescriptorSetLayoutBinding bindings[3] = {
        {FROND_BINDING_SEGMENTS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr},
        {FROND_BINDING_SHADOW_MAP, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
        {FROND_BINDING_SHADOW, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo setInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    setInfo.bindingCount = 3;
    setInfo.pBindings = bindings;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &setInfo, nullptr, &r.setLayout));

    createMaterialLayout(ctx, r.materials);

    VkPushConstantRange range = {VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                                 sizeof(PushConstants) + sizeof(MaterialConstants)};
    const VkDescriptorSetLayout sets[2] = {r.setLayout, r.materials.layout};
    static_assert(FROND_SET_FRAME == 0 && FROND_SET_MATERIAL == 1);
    VkPipelineLayoutCreateInfo layoutInfo = {VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.setLayoutCount = 2;
    layoutInfo.pSetLayouts = sets;
    layoutInfo.pushConstantRangeCount = 1;
    layoutInfo.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(ctx.device, &layoutInfo, nullptr, &r.pipelineLayout));
}

// Vertex input: binding 0 positions, 1 normals (rest, or CPU-skinned), 2 {segment, colour},
// 3 the instance's segment base, 4 uvs. The static shader reads neither segment attribute, so
// its pipeline declares neither (nor binding 3).
VkPipelineVertexInputStateCreateInfo vertexInputState(bool gpuSkin) {
    static const VkVertexInputBindingDescription kSkinBindings[5] = {
        {0, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX},
        {1, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX},
        {2, 2 * sizeof(uint32_t), VK_VERTEX_INPUT_RATE_VERTEX},
        {FROND_VERTEX_BINDING_UV, sizeof(glm::vec2), VK_VERTEX_INPUT_RATE_VERTEX},
        {3, sizeof(uint32_t), VK_VERTEX_INPUT_RATE_INSTANCE}};
    static const VkVertexInputAttributeDescription kSkinAttributes[6] = {
        {FROND_ATTR_POSITION, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
        {FROND_ATTR_NORMAL, 1, VK_FORMAT_R32G32B32_SFLOAT, 0},
        {FROND_ATTR_COLOR, 2, VK_FORMAT_R8G8B8A8_UNORM, 4},
        {FROND_ATTR_UV, FROND_VERTEX_BINDING_UV, VK_FORMAT_R32G32_SFLOAT, 0},
        {FROND_ATTR_SEGMENT, 2, VK_FORMAT_R32_UINT, 0},
        {FROND_ATTR_SEGMENT_BASE, 3, VK_FORMAT_R32_UINT, 0}};
    VkPipelineVertexInputStateCreateInfo info = {VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    info.vertexBindingDescriptionCount = gpuSkin ? 5 : 4;
    info.pVertexBindingDescriptions = kSkinBindings;
    info.vertexAttributeDescriptionCount = gpuSkin ? 6 : 4;
    info.pVertexAttributeDescriptions = kSkinAttributes;
    return info;
}

// The scenery's vertices (engine/stage/scenery.h): a position and a packed colour.
VkPipelineVertexInputStateCreateInfo sceneryInputState() {
    static const VkVertexInputBindingDescription kBinding = {0, sizeof(SceneryVertex), VK_VERTEX_INPUT_RATE_VERTEX};
    static const VkVertexInputAttributeDescription kAttributes[2] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(SceneryVertex, position)},
        {1, 0, VK_FORMAT_R8G8B8A8_UNORM, offsetof(SceneryVertex, color)}};
    VkPipelineVertexInputStateCreateInfo info = {VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    info.vertexBindingDescriptionCount = 1;
    info.pVertexBindingDescriptions = &kBinding;
    info.vertexAttributeDescriptionCount = 2;
    info.pVertexAttributeDescriptions = kAttributes;
    return info;
}

struct ShaderCode {
    const uint32_t* code;
    size_t bytes;
};

// Behind: drawn only where nothing else was (the sky): depth less-or-equal, no depth write.
// Depth: the shadow pass (engine/gpu/shadow.h): no colour, one sample, a slope-scaled depth bias.
enum class PipelineKind { Opaque, Behind, Depth };

// The shadow map's depth bias: a texel's depth plus twice the surface's slope in it, so that a
// surface at a grazing angle to the sun does not shadow itself where its depth rounds below
// the texel's (acne). Both in depth units (the slope per texel is the rasteriser's).
constexpr float kShadowBiasConstant = 4.0f, kShadowBiasSlope = 2.0f;

// The plants' pipelines (skin or static vertex shader) and the scenery's (triangles or lines):
// one layout, the same depth test and dynamic state.
VkPipeline createPipeline(const Context& ctx, const Renderer& r, ShaderCode vertCode, ShaderCode fragCode,
                          const VkPipelineVertexInputStateCreateInfo& vertexInput, VkPrimitiveTopology topology,
                          PipelineKind kind = PipelineKind::Opaque) {
    const bool behind = kind == PipelineKind::Behind, depthOnly = kind == PipelineKind::Depth;
    VkShaderModule vert = createShader(ctx, vertCode.code, vertCode.bytes);
    VkShaderModule frag = createShader(ctx, fragCode.code, fragCode.bytes);

    VkPipelineShaderStageCreateInfo stages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vert;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = frag;
    stages[1].pName = "main";


    VkPipelineInputAssemblyStateCreateInfo assembly = {
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = topology;
    VkPipelineViewportStateCreateInfo viewport = {VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster = {
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;  // dynamic: none for double-sided materials, else back
    // glTF's front faces wind counter-clockwise; the projection's y flip (camera.h) keeps them so
    // in Vulkan's framebuffer coordinates.
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;
    if (depthOnly) {
        raster.depthBiasEnable = VK_TRUE;
        raster.depthBiasConstantFactor = kShadowBiasConstant;
        raster.depthBiasSlopeFactor = kShadowBiasSlope;
    }
    VkPipelineMultisampleStateCreateInfo multisample = {
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = depthOnly ? VK_SAMPLE_COUNT_1_BIT : r.samples;
    VkPipelineDepthStencilStateCreateInfo depth = {
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = VK_TRUE;
    depth.depthWriteEnable = behind ? VK_FALSE : VK_TRUE;
    depth.depthCompareOp = behind ? VK_COMPARE_OP_LESS_OR_EQUAL : VK_COMPARE_OP_LESS;
    VkPipelineColorBlendAttachmentState blendAttachment = {};
    blendAttachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                     VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    VkPipelineColorBlendStateCreateInfo blend = {VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = depthOnly ? 0 : 1;
    blend.pAttachments = &blendAttachment;
    // Cull mode is core dynamic state in Vulkan 1.3: one pipeline serves every material.
    const VkDynamicState dynamicStates[3] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                             VK_DYNAMIC_STATE_CULL_MODE};
    VkPipelineDynamicStateCreateInfo dynamic = {VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 3;
    dynamic.pDynamicStates = dynamicStates;

    VkPipelineRenderingCreateInfo rendering = {VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = depthOnly ? 0 : 1;
    rendering.pColorAttachmentFormats = &r.options.colorFormat;
    rendering.depthAttachmentFormat = kDepthFormat;

    VkGraphicsPipelineCreateInfo info = {VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertexInput;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = r.pipelineLayout;
    VkPipeline pipeline;
    VK_CHECK(vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
    vkDestroyShaderModule(ctx.device, vert, nullptr);
    vkDestroyShaderModule(ctx.device, frag, nullptr);
    return pipeline;
}

Buffer createStaticBuffer(const Context& ctx, VkCommandPool pool, const void* data,
                          VkDeviceSize size, VkBufferUsageFlags usage) {
    Buffer b = createBuffer(ctx, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Device);
    uploadBuffer(ctx, pool, b, data, size);
    return b;
}

// A run of `count` indices starting at `firstIndex` in the index buffer, drawn in `sections`
// (relative to the run, clamped to it) or, without sections, as one of material 0.
void addSections(Renderer& r, const std::vector<MeshSection>& sections, uint32_t firstIndex, uint32_t count,
                 uint32_t& firstSection, uint32_t& sectionCount) {
    firstSection = uint32_t(r.sections.size());
    const uint32_t materials = uint32_t(r.materials.materials.size());
    if (sections.empty()) r.sections.push_back({firstIndex, count, 0});
    for (const MeshSection& s : sections) {
        const uint32_t first = std::min(s.firstIndex, count);
        const uint32_t n = std::min(s.indexCount, count - first);
        if (n > 0) r.sections.push_back({firstIndex + first, n, s.material < materials ? s.material : 0});
    }
    sectionCount = uint32_t(r.sections.size()) - firstSection;
}

// Concatenates every mesh into one set of rest buffers; records each mesh's ranges and each
// instance's place in the world-space (CPU and static path) vertex buffers.
void uploadGeometry(const Context& ctx, Renderer& r) {
    const Geometry& g = r.geometry;
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<uint32_t> packed, indices, bases;
    r.ranges.assign(g.meshes.size(), MeshRange{});
    r.sections.clear();
    for (size_t m = 0; m < g.meshes.size(); ++m) {
        const MeshData& mesh = g.meshes[m];
        MeshRange& range = r.ranges[m];
        range.firstIndex = uint32_t(indices.size());
        range.indexCount = uint32_t(mesh.indices.size());
        range.vertexOffset = int32_t(positions.size());
        range.vertexCount = uint32_t(mesh.positions.size());
        positions.insert(positions.end(), mesh.positions.begin(), mesh.positions.end());
        normals.insert(normals.end(), mesh.normals.begin(), mesh.normals.end());
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            packed.push_back(mesh.tags[v]);
            packed.push_back(mesh.colors[v]);
        }
        uvs.insert(uvs.end(), mesh.uvs.begin(), mesh.uvs.begin() + std::min(mesh.uvs.size(), mesh.positions.size()));
        uvs.resize(positions.size(), glm::vec2(0.0f));
        indices.insert(indices.end(), mesh.indices.begin(), mesh.indices.end());
        LevelRange& made = range.levels[0];
        addSections(r, mesh.sections, range.firstIndex, range.indexCount, made.firstSection, made.sectionCount);
        made.triangles = range.indexCount / 3;
        made.vertexOffset = range.vertexOffset;
        for (size_t l = 1; l < size_t(kViewLevels); ++l) {
            LevelRange& level = range.levels[l];
            if (l > mesh.levels.size()) {
                level = range.levels[l - 1];
                continue;
            }
            const MeshLevel& source = mesh.levels[l - 1];
            const uint32_t first = uint32_t(indices.size()), count = uint32_t(source.indices.size());
            indices.insert(indices.end(), source.indices.begin(), source.indices.end());
            addSections(r, source.sections, first, count, level.firstSection, level.sectionCount);
            level.triangles = count / 3;
            level.vertexOffset = range.vertexOffset;
        }
    }
    // The impostors' vertices after every mesh's: the CPU and static paths' world-space runs
    // (MeshRange::vertexCount) leave them out. White, so the atlas gives the colour.
    for (size_t m = 0; m < g.impostors.size() && m < g.meshes.size(); ++m) {
        const ImpostorMesh& im = g.impostors[m];
        LevelRange& level = r.ranges[m].levels[kImpostorLevel];
        level.vertexOffset = int32_t(positions.size());
        positions.insert(positions.end(), im.positions.begin(), im.positions.end());
        normals.insert(normals.end(), im.normals.begin(), im.normals.end());
        uvs.insert(uvs.end(), im.uvs.begin(), im.uvs.end());
        for (uint32_t tag : im.tags) packed.insert(packed.end(), {tag, 0xffffffffu});
        const uint32_t first = uint32_t(indices.size()), count = uint32_t(im.indices.size());
        indices.insert(indices.end(), im.indices.begin(), im.indices.end());
        addSections(r, {{0, count, g.impostorMaterial}}, first, count, level.firstSection, level.sectionCount);
        level.triangles = count / 3;
    }
    r.instanceVertex.clear();
    uint32_t world = 0;
    for (uint32_t i = 0; i < g.instances.size(); ++i) {
        const Instance& inst = g.instances[i];
        MeshRange& range = r.ranges[inst.mesh];
        if (range.instanceCount == 0) range.firstInstance = i;
        ++range.instanceCount;
        bases.push_back(inst.segmentBase);
        r.instanceVertex.push_back(world);
        world += range.vertexCount;
    }
    r.vertexCount = uint32_t(positions.size());
    r.worldVertexCount = world;

    const VkDeviceSize vec3Bytes = positions.size() * sizeof(glm::vec3);
    const VkBufferUsageFlags vb = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
    r.restPositions = createStaticBuffer(ctx, r.pool, positions.data(), vec3Bytes, vb);
    r.restNormals = createStaticBuffer(ctx, r.pool, normals.data(), vec3Bytes, vb);
    r.attributes = createStaticBuffer(ctx, r.pool, packed.data(), packed.size() * sizeof(uint32_t), vb);
    r.indices = createStaticBuffer(ctx, r.pool, indices.data(), indices.size() * sizeof(uint32_t),
                                   VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    r.instanceBases = createStaticBuffer(ctx, r.pool, bases.data(), bases.size() * sizeof(uint32_t), vb);
    r.uvs = createStaticBuffer(ctx, r.pool, uvs.data(), uvs.size() * sizeof(glm::vec2), vb);
}

void createSlot(const Context& ctx, Renderer& r, FrameSlot& slot) {
    VkCommandBufferAllocateInfo alloc = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = r.pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &slot.cmd));
    VkFenceCreateInfo fenceInfo = {VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &slot.fence));

    slot.segments = createBuffer(ctx, VkDeviceSize(std::max(r.geometry.segmentCount, 1u)) * sizeof(SegmentMatrix),
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload);
    if (r.options.cpuPath)
        slot.skinned = createBuffer(ctx, 2 * VkDeviceSize(r.worldVertexCount) * sizeof(glm::vec3),
                                    VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, MemoryUse::Upload);

    VkDescriptorSetAllocateInfo setAlloc = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    setAlloc.descriptorPool = r.descriptorPool;
    setAlloc.descriptorSetCount = 1;
    setAlloc.pSetLayouts = &r.setLayout;
    VK_CHECK(vkAllocateDescriptorSets(ctx.device, &setAlloc, &slot.descriptors));
    VkDescriptorBufferInfo bufferInfo = {slot.segments.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet write = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = slot.descriptors;
    write.dstBinding = FROND_BINDING_SEGMENTS;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    write.pBufferInfo = &bufferInfo;
    vkUpdateDescriptorSets(ctx.device, 1, &write, 0, nullptr);
}

void createSlotImages(const Context& ctx, Renderer& r, FrameSlot& slot) {
    const VkExtent2D size = r.options.size;
    const VkFormat format = r.options.colorFormat;
    if (r.options.offscreen)
        slot.resolve = createImage(ctx, size, format,
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                   VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
    if (r.options.offscreen && r.options.readback) {
        slot.readback = createBuffer(ctx, VkDeviceSize(size.width) * size.height * 4,
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback);
    }
    if (r.samples != VK_SAMPLE_COUNT_1_BIT)
        slot.color = createImage(ctx, size, format,
                                 VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                                     VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
                                 r.samples, VK_IMAGE_ASPECT_COLOR_BIT);
    slot.depth = createImage(ctx, size, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                             r.samples, VK_IMAGE_ASPECT_DEPTH_BIT);
}

void destroySlotImages(const Context& ctx, FrameSlot& slot) {
    destroyImage(ctx, slot.color);
    destroyImage(ctx, slot.depth);
    destroyImage(ctx, slot.resolve);
    destroyBuffer(ctx, slot.readback);
}

void destroySlot(const Context& ctx, FrameSlot& slot) {
    vkDestroyFence(ctx.device, slot.fence, nullptr);
    destroyBuffer(ctx, slot.segments);
    destroyBuffer(ctx, slot.skinned);
    destroySlotImages(ctx, slot);
}

// Refuses (OutOfMemory) a renderer whose buffers and images would not fit in the device's
// memory, before any is allocated: per frame in flight the segment matrices, the CPU path's
// skinned vertices, the draw lists (two lists of 4 levels per plant, for the view and for the
// shadow pass) and the images (colour and depth at r.samples, the resolved image and its
// readback, the shadow map); once, the rest mesh (positions,
// normals, tags and colours, uvs: 40 bytes a vertex) and its indices.
void requireRendererMemory(const Context& ctx, const Renderer& r) {
    const Geometry& g = r.geometry;
    uint64_t worldVertices = 0, vertices = 0, indices = 0;
    for (const Instance& inst : g.instances) worldVertices += g.meshes[inst.mesh].positions.size();
    for (const MeshData& m : g.meshes) {
        vertices += m.positions.size();
        indices += m.indices.size();
        for (const MeshLevel& level : m.levels) indices += level.indices.size();
    }
    const uint64_t pixels = uint64_t(r.options.size.width) * r.options.size.height;
    const uint64_t samples = uint64_t(r.samples);
    uint64_t slot = uint64_t(g.segmentCount) * sizeof(SegmentMatrix) + g.instances.size() * 4 * kDrawLevels * 4 +
                    pixels * 4 * samples * (samples > 1 ? 2 : 1);
    if (r.shadows) slot += uint64_t(kShadowMapSize) * kShadowMapSize * 4;
    if (r.options.cpuPath) slot += worldVertices * 2 * sizeof(glm::vec3);
    if (r.options.offscreen) slot += pixels * 4 * (r.options.readback ? 2 : 1);
    const uint64_t total = slot * r.options.framesInFlight + vertices * 40 + indices * 4;
    std::string what = "drawing " + std::to_string(g.instances.size()) + " plants (" +
                       std::to_string(g.segmentCount) + " segments";
    if (r.options.cpuPath) what += ", " + std::to_string(worldVertices) + " vertices skinned on the CPU";
    what += ") at " + std::to_string(r.options.size.width) + "x" + std::to_string(r.options.size.height) + ", " +
            std::to_string(samples) + " sample(s), " + std::to_string(r.options.framesInFlight) + " frames in flight";
    requireFieldOnDevice(ctx, g.instances.size(), g.segmentCount, r.options.framesInFlight);
    requireDeviceMemory(ctx, total, what);
}

}  // namespace

void requireFieldOnDevice(const Context& ctx, uint64_t plants, uint64_t segments, uint32_t framesInFlight) {
    const std::string what = "drawing " + std::to_string(plants) + " plants: the matrices of their " +
                             std::to_string(segments) + " segments";
    requireStorageRange(ctx, segments * sizeof(SegmentMatrix), what);
    requireDeviceMemory(ctx, segments * sizeof(SegmentMatrix) * framesInFlight,
                        what + " (one copy per frame in flight, " + std::to_string(framesInFlight) + ")");
}

const char* skinningName(Skinning skinning) {
    switch (skinning) {
    case Skinning::Gpu: return "gpu";
    case Skinning::Cpu: return "cpu";
    case Skinning::Static: return "static";
    }
    return "?";
}

Renderer createRenderer(const Context& ctx, const RendererOptions& options, Geometry geometry) {
    Renderer r;
    r.options = options;
    r.geometry = std::move(geometry);
    r.samples = pickSamples(ctx, options.samples == 0 ? defaultSamples(ctx) : options.samples);
    r.shadows = shadowsWanted(options.draw, r.geometry);
    r.impostors = impostorsWanted(options.draw, r.geometry);
    requireRendererMemory(ctx, r);
    Status baked;  // a renderer of its own, before the materials; its error is a warning below
    if (r.impostors) baked = bakeImpostors(ctx, r);
    r.impostors = r.impostors && baked;

    VkCommandPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &r.pool));

    const VkDescriptorPoolSize poolSizes[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, options.framesInFlight},
                                               {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, options.framesInFlight},
                                               {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, options.framesInFlight}};
    VkDescriptorPoolCreateInfo dpInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpInfo.maxSets = options.framesInFlight;
    dpInfo.poolSizeCount = 3;
    dpInfo.pPoolSizes = poolSizes;
    VK_CHECK(vkCreateDescriptorPool(ctx.device, &dpInfo, nullptr, &r.descriptorPool));

    createLayouts(ctx, r);
    const ShaderCode plant{plant_frag, sizeof(plant_frag)};
    r.skinPipeline = createPipeline(ctx, r, {skin_vert, sizeof(skin_vert)}, plant, vertexInputState(true),
                                    VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST);
    r.staticPipeline = createPipeline(ctx, r, {static_vert, sizeof(static_vert)}, plant, vertexInputState(false),
                                      VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST);
    const ShaderCode sceneryVert{scenery_vert, sizeof(scenery_vert)}, sceneryFrag{scenery_frag, sizeof(scenery_frag)};
    r.sceneryTriangles = createPipeline(ctx, r, sceneryVert, sceneryFrag, sceneryInputState(),
                                        VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST);
    r.sceneryLines = createPipeline(ctx, r, sceneryVert, sceneryFrag, sceneryInputState(),
                                    VK_PRIMITIVE_TOPOLOGY_LINE_LIST);
    const VkPipelineVertexInputStateCreateInfo noVertices = {VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    r.sky = createPipeline(ctx, r, {sky_vert, sizeof(sky_vert)}, {sky_frag, sizeof(sky_frag)}, noVertices,
                           VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, PipelineKind::Behind);
    r.ground = createPipeline(ctx, r, sceneryVert, {ground_frag, sizeof(ground_frag)}, sceneryInputState(),
                              VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST);
    const ShaderCode shadowFrag{shadow_frag, sizeof(shadow_frag)};
    r.shadowSkin = createPipeline(ctx, r, {skin_depth_vert, sizeof(skin_depth_vert)}, shadowFrag,
                                  vertexInputState(true), VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, PipelineKind::Depth);
    r.shadowStatic = createPipeline(ctx, r, {static_depth_vert, sizeof(static_depth_vert)}, shadowFrag,
                                    vertexInputState(false), VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, PipelineKind::Depth);
    createMaterials(ctx, r.pool, r.geometry.textures, r.geometry.materials, r.materials);
    if (!baked) r.materials.warnings.push_back(baked.error() + "; drawn without impostors");
    r.geometry.textures.clear();  // their pixels belong to the caller and are on the GPU now
    uploadGeometry(ctx, r);

    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, families.data());
    if (families[ctx.queueFamily].timestampValidBits > 0) {
        VkQueryPoolCreateInfo q = {VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        q.queryType = VK_QUERY_TYPE_TIMESTAMP;
        q.queryCount = uint32_t(Stamp::Count) * options.framesInFlight;
        VK_CHECK(vkCreateQueryPool(ctx.device, &q, nullptr, &r.timestamps));
    }

    r.slots.resize(options.framesInFlight);
    for (FrameSlot& slot : r.slots) {
        createSlot(ctx, r, slot);
        createSlotImages(ctx, r, slot);
    }
    createDrawLists(ctx, r);
    createScenery(ctx, r);
    createShadows(ctx, r);
    return r;
}

void destroyRenderer(const Context& ctx, Renderer& r) {
    finishFrames(ctx, r);
    destroySimPass(ctx, r.sim);
    destroyDrawLists(ctx, r);
    destroyScenery(ctx, r);
    destroyShadows(ctx, r);
    for (FrameSlot& slot : r.slots) destroySlot(ctx, slot);
    if (r.timestamps) vkDestroyQueryPool(ctx.device, r.timestamps, nullptr);
    for (Buffer* b : {&r.restPositions, &r.restNormals, &r.attributes, &r.indices,
                      &r.instanceBases, &r.uvs, &r.placedVertices})
        destroyBuffer(ctx, *b);
    destroyMaterials(ctx, r.materials);
    vkDestroyPipeline(ctx.device, r.skinPipeline, nullptr);
    vkDestroyPipeline(ctx.device, r.staticPipeline, nullptr);
    vkDestroyPipeline(ctx.device, r.sceneryTriangles, nullptr);
    vkDestroyPipeline(ctx.device, r.sceneryLines, nullptr);
    vkDestroyPipeline(ctx.device, r.sky, nullptr);
    for (VkPipeline p : {r.ground, r.shadowSkin, r.shadowStatic}) vkDestroyPipeline(ctx.device, p, nullptr);
    vkDestroyPipelineLayout(ctx.device, r.pipelineLayout, nullptr);
    vkDestroyDescriptorSetLayout(ctx.device, r.setLayout, nullptr);
    vkDestroyDescriptorPool(ctx.device, r.descriptorPool, nullptr);
    vkDestroyCommandPool(ctx.device, r.pool, nullptr);
    r = Renderer{};
}

void resizeRenderer(const Context& ctx, Renderer& r, VkExtent2D size) {
    finishFrames(ctx, r);
    r.options.size = size;
    for (FrameSlot& slot : r.slots) {
        destroySlotImages(ctx, slot);
        createSlotImages(ctx, r, slot);
    }
}

FrameSlot& acquireSlot(const Context& ctx, Renderer& r, uint32_t index) {
    FrameSlot& slot = r.slots[index % r.slots.size()];
    if (slot.pending) {
        VK_CHECK(vkWaitForFences(ctx.device, 1, &slot.fence, VK_TRUE, UINT64_MAX));
        VK_CHECK(vkResetFences(ctx.device, 1, &slot.fence));
        slot.pending = false;
    }
    return slot;
}

Status writeSegments(Renderer& r, FrameSlot& slot, std::span<const SegmentMatrix> matrices) {
    // A stage re-cut or re-laid without a new renderer would draw with stale tags: refuse with
    // the two counts rather than draw a wrong field or write past the buffer.
    if (matrices.size() != r.geometry.segmentCount)
        return Error{"writeSegments: " + std::to_string(matrices.size()) + " segment matrices for a renderer built for " +
                     std::to_string(r.geometry.segmentCount) + "; re-create the renderer after changing the stage"};
    std::memcpy(slot.segments.mapped, matrices.data(), matrices.size() * sizeof(SegmentMatrix));
    return {};
}

std::span<SegmentMatrix> segmentTarget(Renderer& r, FrameSlot& slot) {
    return {static_cast<SegmentMatrix*>(slot.segments.mapped), r.geometry.segmentCount};
}

Result<CpuSkinTarget> cpuSkinTarget(Renderer& r, FrameSlot& slot) {
    if (!r.options.cpuPath)
        return Error{"cpuSkinTarget: the renderer was created without the CPU path's buffers (RendererOptions::cpuPath)"};
    auto* positions = static_cast<glm::vec3*>(slot.skinned.mapped);
    return CpuSkinTarget{{positions, r.worldVertexCount}, {positions + r.worldVertexCount, r.worldVertexCount}};
}

void placeStatic(const Context& ctx, Renderer& r, std::span<const glm::vec3> world) {
    destroyBuffer(ctx, r.placedVertices);
    const VkDeviceSize bytes = world.size_bytes();
    r.placedVertices = createStaticBuffer(ctx, r.pool, world.data(), bytes,
                                          VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
}

void recordDraws(VkCommandBuffer cmd, const Renderer& r, const FrameSlot& slot, Skinning skinning,
                 const PushConstants& constants, DrawPass pass) {
    const bool gpu = skinning == Skinning::Gpu, shadow = pass == DrawPass::Shadow;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS,
                      shadow ? (gpu ? r.shadowSkin : r.shadowStatic) : gpu ? r.skinPipeline : r.staticPipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.pipelineLayout, 0, 1,
                            &slot.descriptors, 0, nullptr);
    vkCmdPushConstants(cmd, r.pipelineLayout,
                       VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(PushConstants), &constants);
    vkCmdBindIndexBuffer(cmd, r.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    uint32_t bound = UINT32_MAX;  // the material bound last: rebound only where it changes
    auto bind = [&](uint32_t material) {
        if (material != bound) bindMaterial(cmd, r.pipelineLayout, r.materials, bound = material);
    };
    const DrawLists& lists = r.lists;
    const DrawListBuffers& passLists = shadow ? slot.lists.shadow : slot.lists.view;
    const std::vector<uint32_t>& cpuCount = shadow ? lists.shadowCount : lists.cpuCount;
    const std::vector<uint32_t>& cpuDrawn = shadow ? lists.shadowDrawn : lists.cpuDrawn;
    if (gpu) {
        // Binding 3, the per-instance segment bases, is bound at each mesh level's list.
        const VkBuffer buffers[4] = {r.restPositions.buffer, r.restNormals.buffer, r.attributes.buffer,
                                     r.uvs.buffer};
        const VkDeviceSize offsets[4] = {0, 0, 0, 0};
        static_assert(FROND_VERTEX_BINDING_UV == 4);
        vkCmdBindVertexBuffers(cmd, 0, 3, buffers, offsets);
        vkCmdBindVertexBuffers(cmd, FROND_VERTEX_BINDING_UV, 1, &buffers[3], &offsets[3]);
        const Buffer& list = slot.lists.listedOnGpu ? passLists.instances : passLists.cpuInstances;
        for (size_t m = 0; m < r.ranges.size(); ++m) {
            const MeshRange& range = r.ranges[m];
            for (size_t l = 0; l < size_t(kDrawLevels); ++l) {
                const size_t key = m * kDrawLevels + l;
                const uint32_t count = slot.lists.listedOnGpu ? 1 : cpuCount[key];
                if (range.instanceCount == 0 || count == 0) continue;
                const VkDeviceSize at = VkDeviceSize(lists.firstInstance[key]) * sizeof(uint32_t);
                vkCmdBindVertexBuffers(cmd, 3, 1, &list.buffer, &at);
                const LevelRange& level = range.levels[l];
                for (uint32_t k = 0; k < level.sectionCount; ++k) {
                    const MeshSection& s = r.sections[level.firstSection + k];
                    bind(s.material);
                    if (slot.lists.listedOnGpu)
                        vkCmdDrawIndexedIndirect(cmd, passLists.commands.buffer,
                                                 VkDeviceSize(lists.firstCommand[key] + k) *
                                                     sizeof(VkDrawIndexedIndirectCommand),
                                                 1, sizeof(VkDrawIndexedIndirectCommand));
                    else
                        vkCmdDrawIndexed(cmd, s.indexCount, count, s.firstIndex, level.vertexOffset, 0);
                }
            }
        }
        return;
    }
    // World-space vertices: each instance has its own run, so its positions and normals are
    // bound at its offset while its colours and uvs come from its mesh's runs.
    const Buffer& world = skinning == Skinning::Cpu ? slot.skinned : r.placedVertices;
    const VkDeviceSize normalsAt = VkDeviceSize(r.worldVertexCount) * sizeof(glm::vec3);
    for (size_t i = 0; i < r.geometry.instances.size(); ++i) {
        if (cpuDrawn[i] == kNoLevel) continue;
        const MeshRange& m = r.ranges[r.geometry.instances[i].mesh];
        const VkDeviceSize at = VkDeviceSize(r.instanceVertex[i]) * sizeof(glm::vec3);
        const VkBuffer buffers[3] = {world.buffer, world.buffer, r.attributes.buffer};
        const VkDeviceSize offsets[3] = {at, normalsAt + at,
                                         VkDeviceSize(m.vertexOffset) * 2 * sizeof(uint32_t)};
        vkCmdBindVertexBuffers(cmd, 0, 3, buffers, offsets);
        const VkDeviceSize uvOffset = VkDeviceSize(m.vertexOffset) * sizeof(glm::vec2);
        vkCmdBindVertexBuffers(cmd, FROND_VERTEX_BINDING_UV, 1, &r.uvs.buffer, &uvOffset);
        const LevelRange& level = m.levels[cpuDrawn[i]];
        for (uint32_t k = 0; k < level.sectionCount; ++k) {
            const MeshSection& s = r.sections[level.firstSection + k];
            bind(s.material);
            vkCmdDrawIndexed(cmd, s.indexCount, 1, s.firstIndex, 0, 0);
        }
    }
}

void beginSlotRendering(VkCommandBuffer cmd, const Renderer& r, const FrameSlot& slot,
                        VkImageView target, VkExtent2D extent) {
    const bool msaa = r.samples != VK_SAMPLE_COUNT_1_BIT;
    VkRenderingAttachmentInfo color = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = msaa ? slot.color.view : target;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    const glm::vec3 c = r.options.clearColor;
    color.clearValue.color = {{c.r, c.g, c.b, r.options.clearAlpha}};
    if (msaa) {
        color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        color.resolveImageView = target;
        color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    VkRenderingAttachmentInfo depth = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = slot.depth.view;
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    depth.clearValue.depthStencil = {1.0f, 0};

    const VkPipelineStageFlags2 colorStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    const VkPipelineStageFlags2 depthStage =
        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    // The slot's images were written by its previous frame: the layout transitions (writes) wait
    // for those writes and make them available (write-after-write), not only for their stages.
    if (msaa)
        imageBarrier(cmd, slot.color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, colorStage,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, colorStage,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    imageBarrier(cmd, slot.depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, depthStage,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, depthStage,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);

    VkRenderingInfo rendering = {VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, extent};
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachments = &color;
    rendering.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &rendering);
    setFullViewport(cmd, extent);
}

void setFullViewport(VkCommandBuffer cmd, VkExtent2D extent) {
    const VkViewport viewport = {0, 0, float(extent.width), float(extent.height), 0, 1};
    const VkRect2D scissor = {{0, 0}, extent};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

void writeTimestamp(VkCommandBuffer cmd, const Renderer& r, const FrameSlot& slot, Stamp stamp) {
    if (!r.timestamps) return;
    const uint32_t first = uint32_t(Stamp::Count) * uint32_t(&slot - r.slots.data());
    if (stamp == Stamp::Start) {
        vkCmdResetQueryPool(cmd, r.timestamps, first, uint32_t(Stamp::Count));
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, r.timestamps, first);
    } else {  // once all the work recorded before it has finished
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, r.timestamps, first + uint32_t(stamp));
    }
}

VkCommandBuffer beginFrameCommands(Renderer& r, FrameSlot& slot) {
    VkCommandBuffer cmd = slot.cmd;
    VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    writeTimestamp(cmd, r, slot, Stamp::Start);
    recordSimPass(cmd, r.sim, uint32_t(&slot - r.slots.data()));
    writeTimestamp(cmd, r, slot, Stamp::Simmed);
    return cmd;
}

void attachSimPass(const Context& ctx, Renderer& r, const Stage& stage, uint32_t maxSteps) {
    destroySimPass(ctx, r.sim);
    std::vector<Buffer> outputs;
    for (const FrameSlot& slot : r.slots) outputs.push_back(slot.segments);
    r.sim = createSimPass(ctx, stage, outputs, maxSteps);
}

void submitFrame(const Context& ctx, Renderer& r, FrameSlot& slot, Skinning skinning,
                 const PushConstants& constants) {
    VkCommandBuffer cmd = beginFrameCommands(r, slot);

    const VkPipelineStageFlags2 colorStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    // The previous frame of this slot last read the image by a copy (readback) or, without
    // readback, wrote it by the resolve at the colour attachment stage: wait for either.
    imageBarrier(cmd, slot.resolve.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT | colorStage,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, colorStage, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    const VkExtent2D size = r.options.size;
    prepareDraws(cmd, r, slot, skinning, constants, size.height);
    beginSlotRendering(cmd, r, slot, slot.resolve.view, size);
    recordDraws(cmd, r, slot, skinning, constants);
    recordScenery(cmd, r, slot, constants);
    vkCmdEndRendering(cmd);

    if (r.options.readback) {
        imageBarrier(cmd, slot.resolve.image, VK_IMAGE_ASPECT_COLOR_BIT,
                     VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     colorStage, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region = {};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {size.width, size.height, 1};
        vkCmdCopyImageToBuffer(cmd, slot.resolve.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               slot.readback.buffer, 1, &region);
        // Make the copy visible to the host once the fence signals.
        VkMemoryBarrier2 hostBarrier = {VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        hostBarrier.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        hostBarrier.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        hostBarrier.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        hostBarrier.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        VkDependencyInfo dep = {VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.memoryBarrierCount = 1;
        dep.pMemoryBarriers = &hostBarrier;
        vkCmdPipelineBarrier2(cmd, &dep);
    }
    writeTimestamp(cmd, r, slot, Stamp::End);
    VK_CHECK(vkEndCommandBuffer(cmd));

    VkCommandBufferSubmitInfo cmdInfo = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmdInfo.commandBuffer = cmd;
    VkSubmitInfo2 submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmdInfo;
    VK_CHECK(vkQueueSubmit2(ctx.queue, 1, &submit, slot.fence));
    slot.pending = true;
    slot.submitted = true;
}

GpuTimes gpuTimes(const Context& ctx, const Renderer& r, uint32_t index) {
    if (!r.timestamps || !r.slots[index % r.slots.size()].submitted) return {};
    constexpr uint32_t kCount = uint32_t(Stamp::Count);
    uint64_t ticks[kCount] = {};
    if (vkGetQueryPoolResults(ctx.device, r.timestamps, kCount * (index % uint32_t(r.slots.size())), kCount,
                              sizeof(ticks), ticks, sizeof(uint64_t), VK_QUERY_RESULT_64_BIT) != VK_SUCCESS)
        return {};
    auto ms = [&](Stamp from, Stamp to) {
        return double(ticks[uint32_t(to)] - ticks[uint32_t(from)]) * ctx.properties.limits.timestampPeriod * 1e-6;
    };
    return {ms(Stamp::Start, Stamp::End),        ms(Stamp::Start, Stamp::Simmed),  ms(Stamp::Simmed, Stamp::Culled),
            ms(Stamp::Culled, Stamp::Shadowed),  ms(Stamp::Shadowed, Stamp::End)};
}

PushConstants makePushConstants(const glm::mat4& viewProj, const Lighting& l) {
    return {viewProj, glm::vec4(glm::normalize(l.sunDirection), l.fogStart), glm::vec4(l.sunColor, l.fogEnd),
            glm::vec4(l.skyAmbient, l.groundAmbient)};
}

std::span<const uint8_t> readbackPixels(const FrameSlot& slot) {
    return {static_cast<const uint8_t*>(slot.readback.mapped),
            size_t(slot.resolve.extent.width) * slot.resolve.extent.height * 4};
}

void finishFrames(const Context& ctx, Renderer& r) {
    for (uint32_t i = 0; i < r.slots.size(); ++i) acquireSlot(ctx, r, i);
}

}  // namespace frond::gpu
