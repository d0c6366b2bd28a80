#include "engine/gpu/draw_list.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "engine/gpu/renderer.h"
#include "shaders/cull.comp.h"

namespace frond::gpu {

namespace {

// Mirrors of shaders/shared.h.
struct CullPlant {
    glm::vec4 sphere;
    glm::uvec4 info;
};
struct CullMesh {
    glm::vec4 error;
    glm::uvec4 firstCommand, commandCount, firstInstance;
};
struct CullConstants {
    glm::mat4 viewProj;
    glm::vec4 params;
    glm::uvec4 counts;
};
static_assert(sizeof(CullPlant) == 32 && sizeof(CullMesh) == 64 && offsetof(CullMesh, firstInstance) == 48,
              "CullPlant and CullMesh must match shaders/shared.h");
static_assert(sizeof(CullConstants) == 96);
static_assert(FROND_LOD_LEVELS == kViewLevels && FROND_LOD_NONE == kNoLevel);
static_assert(sizeof(VkDrawIndexedIndirectCommand) == 5 * sizeof(uint32_t), "cull.comp counts in fives");

constexpr uint32_t kBindings = 5;
constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

void createPipeline(const Context& ctx, DrawLists& d) {
    VkDescriptorSetLayoutBinding bindings[kBindings] = {};
    for (uint32_t b = 0; b < kBindings; ++b)
        bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo setInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    setInfo.bindingCount = kBindings;
    setInfo.pBindings = bindings;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &setInfo, nullptr, &d.setLayout));
    const VkPushConstantRange range = {VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(CullConstants)};
    VkPipelineLayoutCreateInfo layoutInfo = {VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.setLayoutCount = 1;
    layoutInfo.pSetLayouts = &d.setLayout;
    layoutInfo.pushConstantRangeCount = 1;
    layoutInfo.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(ctx.device, &layoutInfo, nullptr, &d.layout));

    VkShaderModuleCreateInfo moduleInfo = {VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    moduleInfo.codeSize = sizeof(cull_comp);
    moduleInfo.pCode = cull_comp;
    VkShaderModule module;
    VK_CHECK(vkCreateShaderModule(ctx.device, &moduleInfo, nullptr, &module));
    VkComputePipelineCreateInfo info = {VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    info.layout = d.layout;
    VK_CHECK(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &d.pipeline));
    vkDestroyShaderModule(ctx.device, module, nullptr);
}

void writeDescriptors(const Context& ctx, const DrawLists& d, DrawListSlot& slot) {
    const Buffer* buffers[kBindings] = {&d.plants, &d.meshes, &slot.commands, &slot.instances, &d.levels};
    static_assert(FROND_CULL_BINDING_PLANTS == 0 && FROND_CULL_BINDING_MESHES == 1 &&
                  FROND_CULL_BINDING_COMMANDS == 2 && FROND_CULL_BINDING_INSTANCES == 3 &&
                  FROND_CULL_BINDING_LEVELS == 4);
    VkDescriptorBufferInfo infos[kBindings];
    VkWriteDescriptorSet writes[kBindings];
    for (uint32_t b = 0; b < kBindings; ++b) {
        infos[b] = {buffers[b]->buffer, 0, VK_WHOLE_SIZE};
        writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[b].dstSet = slot.descriptors;
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[b].pBufferInfo = &infos[b];
    }
    vkUpdateDescriptorSets(ctx.device, kBindings, writes, 0, nullptr);
}

// One list region per mesh and level, as long as the mesh has instances; one command per
// section of each level.
void layOutLists(Renderer& r, std::vector<CullMesh>& meshes) {
    DrawLists& d = r.lists;
    const size_t n = r.ranges.size();
    d.firstCommand.assign(n * kViewLevels, 0);
    d.firstInstance.assign(n * kViewLevels, 0);
    d.cpuCount.assign(n * kViewLevels, 0);
    d.meshError.assign(n, {});
    d.commandTemplate.clear();
    meshes.assign(std::max<size_t>(n, 1), CullMesh{});
    for (size_t m = 0; m < n; ++m) {
        const MeshRange& range = r.ranges[m];
        const MeshData& mesh = r.geometry.meshes[m];
        for (size_t l = 0; l < size_t(kViewLevels); ++l) {
            const size_t key = m * kViewLevels + l;
            const float error = l == 0 ? 0.0f : mesh.levels.empty() ? 0.0f
                                : mesh.levels[std::min(l, mesh.levels.size()) - 1].error;
            d.meshError[m][l] = error;
            d.firstCommand[key] = uint32_t(d.commandTemplate.size());
            d.firstInstance[key] = kViewLevels * range.firstInstance + uint32_t(l) * range.instanceCount;
            const LevelRange& level = range.levels[l];
            for (uint32_t k = 0; k < level.sectionCount; ++k) {
                const MeshSection& s = r.sections[level.firstSection + k];
                d.commandTemplate.push_back({s.indexCount, 0, s.firstIndex, range.vertexOffset, 0});
            }
            meshes[m].error[int(l)] = error;
            meshes[m].firstCommand[int(l)] = d.firstCommand[key];
            meshes[m].commandCount[int(l)] = level.sectionCount;
            meshes[m].firstInstance[int(l)] = d.firstInstance[key];
        }
    }
}

}  // namespace

void createDrawLists(const Context& ctx, Renderer& r) {
    DrawLists& d = r.lists;
    std::vector<CullMesh> meshes;
    layOutLists(r, meshes);
    const size_t plants = r.geometry.instances.size();
    d.cpuLevel.assign(plants, kNoLevel);
    d.cpuDrawn.assign(plants, 0);
    std::vector<CullPlant> records(std::max<size_t>(plants, 1), CullPlant{});
    for (size_t i = 0; i < plants; ++i) {
        const Instance& inst = r.geometry.instances[i];
        uint32_t scale;
        std::memcpy(&scale, &inst.scale, sizeof(scale));
        records[i] = {inst.sphere, {inst.mesh, inst.segmentBase, scale, 0}};
    }
    const VkBufferUsageFlags upload = kStorage | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    d.plants = createBuffer(ctx, records.size() * sizeof(CullPlant), upload, MemoryUse::Device);
    uploadBuffer(ctx, r.pool, d.plants, records.data(), d.plants.size);
    d.meshes = createBuffer(ctx, meshes.size() * sizeof(CullMesh), upload, MemoryUse::Device);
    uploadBuffer(ctx, r.pool, d.meshes, meshes.data(), d.meshes.size);
    const std::vector<uint32_t> none(std::max<size_t>(plants, 1), kNoLevel);
    d.levels = createBuffer(ctx, none.size() * sizeof(uint32_t), upload, MemoryUse::Device);
    uploadBuffer(ctx, r.pool, d.levels, none.data(), d.levels.size);

    createPipeline(ctx, d);
    const uint32_t slots = uint32_t(r.slots.size());
    VkDescriptorPoolSize poolSize = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindings * slots};
    VkDescriptorPoolCreateInfo dpInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpInfo.maxSets = slots;
    dpInfo.poolSizeCount = 1;
    dpInfo.pPoolSizes = &poolSize;
    VK_CHECK(vkCreateDescriptorPool(ctx.device, &dpInfo, nullptr, &d.descriptorPool));
    const VkDeviceSize commandBytes =
        std::max<size_t>(d.commandTemplate.size(), 1) * sizeof(VkDrawIndexedIndirectCommand);
    const VkDeviceSize listBytes = std::max<size_t>(plants, 1) * kViewLevels * sizeof(uint32_t);
    for (FrameSlot& frame : r.slots) {
        DrawListSlot& slot = frame.lists;
        slot.commands = createBuffer(ctx, commandBytes, kStorage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                                     MemoryUse::Upload);
        slot.instances = createBuffer(ctx, listBytes, kStorage | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, MemoryUse::Device);
        slot.cpuInstances = createBuffer(ctx, listBytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, MemoryUse::Upload);
        VkDescriptorSetAllocateInfo alloc = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        alloc.descriptorPool = d.descriptorPool;
        alloc.descriptorSetCount = 1;
        alloc.pSetLayouts = &d.setLayout;
        VK_CHECK(vkAllocateDescriptorSets(ctx.device, &alloc, &slot.descriptors));
        writeDescriptors(ctx, d, slot);
    }
}

void destroyDrawLists(const Context& ctx, Renderer& r) {
    DrawLists& d = r.lists;
    for (FrameSlot& frame : r.slots)
        for (Buffer* b : {&frame.lists.commands, &frame.lists.instances, &frame.lists.cpuInstances})
            destroyBuffer(ctx, *b);
    for (Buffer* b : {&d.plants, &d.meshes, &d.levels}) destroyBuffer(ctx, *b);
    if (d.descriptorPool) vkDestroyDescriptorPool(ctx.device, d.descriptorPool, nullptr);
    if (d.pipeline) vkDestroyPipeline(ctx.device, d.pipeline, nullptr);
    if (d.layout) vkDestroyPipelineLayout(ctx.device, d.layout, nullptr);
    if (d.setLayout) vkDestroyDescriptorSetLayout(ctx.device, d.setLayout, nullptr);
    d = DrawLists{};
}

namespace {

void recordCull(VkCommandBuffer cmd, Renderer& r, FrameSlot& frame, const glm::mat4& viewProj, uint32_t height) {
    DrawLists& d = r.lists;
    DrawListSlot& slot = frame.lists;
    // The slot's previous frame is finished (acquireSlot): its commands may be written here.
    std::memcpy(slot.commands.mapped, d.commandTemplate.data(),
                d.commandTemplate.size() * sizeof(VkDrawIndexedIndirectCommand));
    // Before: the previous frame's cull (the levels) must be done and visible, and this slot's
    // previous draws done reading its lists (write after read).
    VkMemoryBarrier2 before = {VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    before.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT |
                          VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT;
    before.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    before.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    before.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    VkDependencyInfo dep = {VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &before;
    vkCmdPipelineBarrier2(cmd, &dep);

    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, d.pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, d.layout, 0, 1, &slot.descriptors, 0, nullptr);
    const uint32_t plants = uint32_t(r.geometry.instances.size());
    const CullConstants constants = {
        viewProj,
        {float(height), r.draw.lodPixels, r.draw.lod == kLodAuto ? -1.0f : float(std::clamp(r.draw.lod, 0, kViewLevels - 1)),
         r.draw.cull ? 1.0f : 0.0f},
        {plants, 0, 0, 0}};
    vkCmdPushConstants(cmd, d.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(constants), &constants);
    vkCmdDispatch(cmd, (plants + FROND_CULL_GROUP_SIZE - 1) / FROND_CULL_GROUP_SIZE, 1, 1);

    // After: the draws read the commands and lists; the host reads the counts (drawStats).
    VkMemoryBarrier2 after = {VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    after.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    after.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    after.dstStageMask = VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT |
                         VK_PIPELINE_STAGE_2_HOST_BIT;
    after.dstAccessMask = VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT |
                          VK_ACCESS_2_HOST_READ_BIT;
    dep.pMemoryBarriers = &after;
    vkCmdPipelineBarrier2(cmd, &dep);
    slot.listedOnGpu = true;
}

// The same choice on the CPU (engine/camera/view_choice.h); on the GPU path also the lists.
void chooseOnCpu(Renderer& r, FrameSlot& frame, Skinning skinning, const glm::mat4& viewProj, uint32_t height) {
    DrawLists& d = r.lists;
    DrawListSlot& slot = frame.lists;
    const bool lists = skinning == Skinning::Gpu;
    auto* out = static_cast<uint32_t*>(slot.cpuInstances.mapped);
    std::fill(d.cpuCount.begin(), d.cpuCount.end(), 0u);
    slot.cpuStats = {};
    for (size_t i = 0; i < r.geometry.instances.size(); ++i) {
        const Instance& inst = r.geometry.instances[i];
        const glm::vec3 centre(inst.sphere);
        uint32_t level;
        if (r.draw.lod == kLodAuto) {
            const float perMetre = pixelsPerMetre(viewProj, float(height), centre, inst.sphere.w) * inst.scale;
            level = d.cpuLevel[i] = chooseLevel(d.meshError[inst.mesh], perMetre, d.cpuLevel[i], r.draw.lodPixels);
        } else {
            level = uint32_t(std::clamp(r.draw.lod, 0, kViewLevels - 1));
        }
        const bool visible = !r.draw.cull || sphereInFrustum(viewProj, centre, inst.sphere.w);
        d.cpuDrawn[i] = visible ? level : kNoLevel;
        if (!visible) continue;
        ++slot.cpuStats.plants;
        slot.cpuStats.triangles += r.ranges[inst.mesh].levels[level].triangles;
        if (lists) {
            const size_t key = size_t(inst.mesh) * kViewLevels + level;
            out[d.firstInstance[key] + d.cpuCount[key]++] = inst.segmentBase;
        }
    }
    slot.listedOnGpu = false;
}

}  // namespace

void prepareDraws(VkCommandBuffer cmd, Renderer& r, FrameSlot& slot, Skinning skinning,
                  const PushConstants& constants, uint32_t height) {
    glm::mat4 viewProj;
    std::memcpy(&viewProj[0][0], constants.viewProj, sizeof(constants.viewProj));
    if (skinning == Skinning::Gpu && r.draw.gpuLists)
        recordCull(cmd, r, slot, viewProj, height);
    else
        chooseOnCpu(r, slot, skinning, viewProj, height);
}

DrawStats drawStats(const Renderer& r, const FrameSlot& frame) {
    const DrawListSlot& slot = frame.lists;
    if (!slot.listedOnGpu) return slot.cpuStats;
    const DrawLists& d = r.lists;
    const auto* commands = static_cast<const VkDrawIndexedIndirectCommand*>(slot.commands.mapped);
    DrawStats stats;
    for (size_t m = 0; m < r.ranges.size(); ++m)
        for (size_t l = 0; l < size_t(kViewLevels); ++l) {
            const size_t key = m * kViewLevels + l;
            const LevelRange& level = r.ranges[m].levels[l];
            if (level.sectionCount == 0) continue;
            stats.plants += commands[d.firstCommand[key]].instanceCount;
            for (uint32_t k = 0; k < level.sectionCount; ++k)
                stats.triangles += uint64_t(commands[d.firstCommand[key] + k].instanceCount) *
                                   (commands[d.firstCommand[key] + k].indexCount / 3);
        }
    return stats;
}

}  // namespace frond::gpu
