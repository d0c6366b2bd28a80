#include "engine/gpu/draw_list.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include <glm/gtc/matrix_access.hpp>

#include "engine/gpu/compute.h"
#include "engine/gpu/impostor.h"
#include "engine/gpu/renderer.h"
#include "engine/gpu/shadow.h"
#include "shaders/cull.comp.h"

namespace frond::gpu {

namespace {

// The structs are shaders/shared.h's; tools/gpu-layout checks them against glslang's layout at
// build time, and these pin what this file relies on.
static_assert(sizeof(CullPlant) == 32 && offsetof(CullPlant, mesh) == 16 && offsetof(CullPlant, scale) == 24,
              "CullPlant must keep its std430 layout (shaders/shared.h)");
static_assert(sizeof(CullMesh) == 96 && offsetof(CullMesh, firstInstance) == 48 && offsetof(CullMesh, impostor) == 64,
              "CullMesh must keep its std430 layout (shaders/shared.h)");
static_assert(sizeof(CullConstants) == 112 && offsetof(CullConstants, plants) == 80 &&
              offsetof(CullConstants, impostorPixels) == 92 && offsetof(CullConstants, sweep) == 96);
static_assert(kLodHysteresis == FROND_LOD_HYSTERESIS,
              "engine/camera/view_choice.h's choice must use cull.comp's hysteresis");
static_assert(FROND_LOD_LEVELS == kViewLevels && FROND_LOD_NONE == kNoLevel);
static_assert(sizeof(VkDrawIndexedIndirectCommand) == 5 * sizeof(uint32_t), "cull.comp counts in fives");

constexpr uint32_t kBindings = FROND_CULL_BINDINGS;
constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

void writeDescriptors(const Context& ctx, const DrawLists& d, DrawListSlot& slot) {
    static_assert(FROND_CULL_BINDING_PLANTS == 0 && FROND_CULL_BINDING_MESHES == 1 &&
                  FROND_CULL_BINDING_COMMANDS == 2 && FROND_CULL_BINDING_INSTANCES == 3 &&
                  FROND_CULL_BINDING_LEVELS == 4 && FROND_CULL_BINDING_SHADOW_COMMANDS == 5 &&
                  FROND_CULL_BINDING_SHADOW_INSTANCES == 6);
    const VkBuffer buffers[kBindings] = {d.plants.buffer,        d.meshes.buffer,
                                         slot.view.commands.buffer, slot.view.instances.buffer,
                                         d.levels.buffer,        slot.shadow.commands.buffer,
                                         slot.shadow.instances.buffer};
    slot.descriptors = allocateStorageSet(ctx, d.descriptorPool, d.setLayout, buffers);
}

// One list region per mesh and level (the impostor's included), as long as the mesh has
// instances; one command per section of each level.
void layOutLists(Renderer& r, std::vector<CullMesh>& meshes) {
    DrawLists& d = r.lists;
    const size_t n = r.ranges.size();
    d.firstCommand.assign(n * kDrawLevels, 0);
    d.firstInstance.assign(n * kDrawLevels, 0);
    d.cpuCount.assign(n * kDrawLevels, 0);
    d.shadowCount.assign(n * kDrawLevels, 0);
    d.meshError.assign(n, {});
    d.impostorError.assign(n, 0.0f);
    d.commandTemplate.clear();
    meshes.assign(std::max<size_t>(n, 1), CullMesh{});
    for (size_t m = 0; m < n; ++m) {
        const MeshRange& range = r.ranges[m];
        const MeshData& mesh = r.geometry.meshes[m];
        for (size_t l = 0; l < size_t(kDrawLevels); ++l) {
            const size_t key = m * kDrawLevels + l;
            d.firstCommand[key] = uint32_t(d.commandTemplate.size());
            d.firstInstance[key] = kDrawLevels * range.firstInstance + uint32_t(l) * range.instanceCount;
            const LevelRange& level = range.levels[l];
            for (uint32_t k = 0; k < level.sectionCount; ++k) {
                const MeshSection& s = r.sections[level.firstSection + k];
                d.commandTemplate.push_back({s.indexCount, 0, s.firstIndex, level.vertexOffset, 0});
            }
            if (l == size_t(kImpostorLevel)) {
                d.impostorError[m] = m < r.geometry.impostors.size() ? r.geometry.impostors[m].error : 0.0f;
                meshes[m].impostor = {d.firstCommand[key], level.sectionCount, d.firstInstance[key], 0};
                meshes[m].impostorError = glm::vec4(d.impostorError[m], 0.0f, 0.0f, 0.0f);
                continue;
            }
            const float error = l == 0 ? 0.0f : mesh.levels.empty() ? 0.0f
                                : mesh.levels[std::min(l, mesh.levels.size()) - 1].error;
            d.meshError[m][l] = error;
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
    d.cpuFade.assign(plants, 0);
    d.shadowDrawn.assign(plants, kNoLevel);
    std::vector<CullPlant> records(std::max<size_t>(plants, 1), CullPlant{});
    for (size_t i = 0; i < plants; ++i) {
        const Instance& inst = r.geometry.instances[i];
        records[i] = {inst.sphere, inst.mesh, inst.segmentBase, inst.scale, 0};
    }
    const VkBufferUsageFlags upload = kStorage | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    d.plants = createBuffer(ctx, records.size() * sizeof(CullPlant), upload, MemoryUse::Device);
    uploadBuffer(ctx, r.pool, d.plants, records.data(), d.plants.size);
    d.meshes = createBuffer(ctx, meshes.size() * sizeof(CullMesh), upload, MemoryUse::Device);
    uploadBuffer(ctx, r.pool, d.meshes, meshes.data(), d.meshes.size);
    const std::vector<uint32_t> none(std::max<size_t>(plants, 1), kNoLevel);
    d.levels = createBuffer(ctx, none.size() * sizeof(uint32_t), upload, MemoryUse::Device);
    uploadBuffer(ctx, r.pool, d.levels, none.data(), d.levels.size);

    createStorageComputePipeline(ctx, cull_comp, sizeof(cull_comp), kBindings, sizeof(CullConstants), d.setLayout,
                                 d.layout, d.pipeline);
    d.descriptorPool = createStoragePool(ctx, uint32_t(r.slots.size()), kBindings);
    const VkDeviceSize commandBytes =
        std::max<size_t>(d.commandTemplate.size(), 1) * sizeof(VkDrawIndexedIndirectCommand);
    const VkDeviceSize listBytes = std::max<size_t>(plants, 1) * kDrawLevels * sizeof(uint32_t);
    for (FrameSlot& frame : r.slots) {
        DrawListSlot& slot = frame.lists;
        for (DrawListBuffers* pass : {&slot.view, &slot.shadow}) {
            pass->commands = createBuffer(ctx, commandBytes, kStorage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                                          MemoryUse::Upload);
            pass->instances = createBuffer(ctx, listBytes, kStorage | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                                           MemoryUse::Device);
            pass->cpuInstances = createBuffer(ctx, listBytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, MemoryUse::Upload);
        }
        writeDescriptors(ctx, d, slot);
    }
}

void destroyDrawLists(const Context& ctx, Renderer& r) {
    DrawLists& d = r.lists;
    for (FrameSlot& frame : r.slots)
        for (DrawListBuffers* pass : {&frame.lists.view, &frame.lists.shadow})
            for (Buffer* b : {&pass->commands, &pass->instances, &pass->cpuInstances}) destroyBuffer(ctx, *b);
    for (Buffer* b : {&d.plants, &d.meshes, &d.levels}) destroyBuffer(ctx, *b);
    if (d.descriptorPool) vkDestroyDescriptorPool(ctx.device, d.descriptorPool, nullptr);
    destroyStorageComputePipeline(ctx, d.setLayout, d.layout, d.pipeline);
    d = DrawLists{};
}

namespace {

// The shadow casters' sweep in the CPU's choice: cull.comp's sweptVisible, the sphere at c moved
// along d outside the frustum only if both ends are beyond one plane by its radius.
bool sweptInFrustum(const glm::mat4& m, glm::vec3 c, float radius, glm::vec3 d) {
    const glm::vec4 r0 = glm::row(m, 0), r1 = glm::row(m, 1), r2 = glm::row(m, 2), r3 = glm::row(m, 3);
    const glm::vec4 planes[6] = {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2};
    for (const glm::vec4& p : planes) {
        const float near = std::max(glm::dot(glm::vec3(p), c), glm::dot(glm::vec3(p), c + d)) + p.w;
        if (near < -radius * glm::length(glm::vec3(p))) return false;
    }
    return true;
}

// CullConstants::impostorPixels: 0 where no impostor is drawn (none baked, or a forced level).
float impostorPixels(const Renderer& r) {
    return r.impostors && r.options.draw.lod == kLodAuto ? r.options.draw.impostorPixels : 0.0f;
}

// An instance list's entry (shaders/shared.h FROND_FADE_SHIFT): the segment base, the fade above.
uint32_t listEntry(uint32_t segmentBase, uint32_t fade, bool impostor) {
    return segmentBase | ((impostor ? FROND_FADE_IMPOSTOR | fade : fade) << FROND_FADE_SHIFT);
}

void recordCull(VkCommandBuffer cmd, Renderer& r, FrameSlot& frame, const PushConstants& push, uint32_t height) {
    DrawLists& d = r.lists;
    DrawListSlot& slot = frame.lists;
    const glm::mat4& viewProj = push.viewProj;
    // The slot's previous frame is finished (acquireSlot): its commands may be written here.
    const size_t commandBytes = d.commandTemplate.size() * sizeof(VkDrawIndexedIndirectCommand);
    std::memcpy(slot.view.commands.mapped, d.commandTemplate.data(), commandBytes);
    if (r.shadows) std::memcpy(slot.shadow.commands.mapped, d.commandTemplate.data(), commandBytes);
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
        viewProj, float(height), r.options.draw.lodPixels,
        r.options.draw.lod == kLodAuto ? -1 : std::clamp(r.options.draw.lod, 0, kViewLevels - 1),
        r.options.draw.cull ? 1u : 0u, plants, r.shadows ? 1u : 0u, kShadowLevelShift, impostorPixels(r),
        shadowSweep(r, glm::vec3(push.sunDir))};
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

// DrawStats's totals from its counts by level, which both choices fill.
void sumLevels(DrawStats& s) {
    s.plants = 0, s.triangles = 0, s.casters = 0;
    for (size_t l = 0; l < size_t(kDrawLevels); ++l)
        s.plants += s.levelPlants[l], s.triangles += s.levelTriangles[l], s.casters += s.levelCasters[l];
    s.impostors = s.levelPlants[kImpostorLevel];
    s.casterImpostors = s.levelCasters[kImpostorLevel];
}

// The same choice on the CPU (engine/camera/view_choice.h); on the GPU path also the lists.
void chooseOnCpu(Renderer& r, FrameSlot& frame, Skinning skinning, const PushConstants& push, uint32_t height) {
    DrawLists& d = r.lists;
    DrawListSlot& slot = frame.lists;
    const glm::mat4& viewProj = push.viewProj;
    const bool lists = skinning == Skinning::Gpu;
    auto* out = static_cast<uint32_t*>(slot.view.cpuInstances.mapped);
    auto* shadowOut = static_cast<uint32_t*>(slot.shadow.cpuInstances.mapped);
    const glm::vec4 sweep = shadowSweep(r, glm::vec3(push.sunDir));
    const float threshold = impostorPixels(r);
    std::fill(d.cpuCount.begin(), d.cpuCount.end(), 0u);
    std::fill(d.shadowCount.begin(), d.shadowCount.end(), 0u);
    slot.cpuStats = {};
    for (size_t i = 0; i < r.geometry.instances.size(); ++i) {
        const Instance& inst = r.geometry.instances[i];
        const glm::vec3 centre(inst.sphere);
        uint32_t level, fade = 0;  // fade toward the impostor, as cull.comp's
        const bool hasImpostor =
            lists && threshold > 0.0f && r.ranges[inst.mesh].levels[kImpostorLevel].sectionCount > 0;
        if (r.options.draw.lod == kLodAuto) {
            const float perMetre = pixelsPerMetre(viewProj, float(height), centre, inst.sphere.w) * inst.scale;
            level = d.cpuLevel[i] = chooseLevel(d.meshError[inst.mesh], perMetre, d.cpuLevel[i], r.options.draw.lodPixels);
            if (hasImpostor) fade = impostorFade(d.impostorError[inst.mesh], perMetre, threshold);
        } else {
            level = uint32_t(std::clamp(r.options.draw.lod, 0, kViewLevels - 1));
        }
        if (r.shadows) {  // as cull.comp: the sphere swept as far as its shadow may fall
            const glm::vec3 drop = glm::vec3(sweep) * (2.0f * inst.sphere.w + sweep.w);
            const bool casts = !r.options.draw.cull || sweptInFrustum(viewProj, centre, inst.sphere.w, drop);
            // The caster, undithered: the impostor past half the fade or from the card level on.
            const bool impostor = 2 * fade > FROND_FADE_STEPS || (hasImpostor && level >= FROND_SHADOW_CARD_LEVEL);
            const uint32_t coarser = impostor ? uint32_t(kImpostorLevel)
                                              : std::min(level + kShadowLevelShift, uint32_t(kViewLevels - 1));
            d.shadowDrawn[i] = casts ? coarser : kNoLevel;
            if (casts) ++slot.cpuStats.levelCasters[coarser];
            if (casts && lists) {
                const size_t key = size_t(inst.mesh) * kDrawLevels + coarser;
                shadowOut[d.firstInstance[key] + d.shadowCount[key]++] =
                    listEntry(inst.segmentBase, impostor ? FROND_FADE_STEPS : 0, impostor);
            }
        }
        const bool visible = !r.options.draw.cull || sphereInFrustum(viewProj, centre, inst.sphere.w);
        d.cpuDrawn[i] = visible ? level : kNoLevel;
        d.cpuFade[i] = fade;
        if (!visible) continue;
        // Counted as drawStats counts the GPU's lists: a plant in the fade band in both.
        const size_t key = size_t(inst.mesh) * kDrawLevels;
        if (fade > 0) {
            ++slot.cpuStats.levelPlants[kImpostorLevel];
            slot.cpuStats.levelTriangles[kImpostorLevel] += r.ranges[inst.mesh].levels[kImpostorLevel].triangles;
            out[d.firstInstance[key + kImpostorLevel] + d.cpuCount[key + kImpostorLevel]++] =
                listEntry(inst.segmentBase, fade, true);
        }
        if (fade == FROND_FADE_STEPS) continue;
        ++slot.cpuStats.levelPlants[level];
        slot.cpuStats.levelTriangles[level] += r.ranges[inst.mesh].levels[level].triangles;
        if (lists) out[d.firstInstance[key + level] + d.cpuCount[key + level]++] = listEntry(inst.segmentBase, fade, false);
    }
    sumLevels(slot.cpuStats);
    slot.listedOnGpu = false;
}

}  // namespace

void prepareDraws(VkCommandBuffer cmd, Renderer& r, FrameSlot& slot, Skinning skinning,
                  const PushConstants& constants, uint32_t height) {
    if (skinning == Skinning::Gpu && r.options.draw.gpuLists)
        recordCull(cmd, r, slot, constants, height);
    else
        chooseOnCpu(r, slot, skinning, constants, height);
    writeTimestamp(cmd, r, slot, Stamp::Culled);
    recordShadowPass(cmd, r, slot, skinning, constants);
    writeTimestamp(cmd, r, slot, Stamp::Shadowed);
}

DrawStats drawStats(const Renderer& r, const FrameSlot& frame) {
    const DrawListSlot& slot = frame.lists;
    if (!slot.listedOnGpu) return slot.cpuStats;
    const DrawLists& d = r.lists;
    const auto* commands = static_cast<const VkDrawIndexedIndirectCommand*>(slot.view.commands.mapped);
    const auto* shadowCommands = static_cast<const VkDrawIndexedIndirectCommand*>(slot.shadow.commands.mapped);
    DrawStats stats;
    for (size_t m = 0; m < r.ranges.size(); ++m)
        for (size_t l = 0; l < size_t(kDrawLevels); ++l) {
            const size_t key = m * kDrawLevels + l;
            const LevelRange& level = r.ranges[m].levels[l];
            if (level.sectionCount == 0) continue;
            stats.levelPlants[l] += commands[d.firstCommand[key]].instanceCount;
            for (uint32_t k = 0; k < level.sectionCount; ++k)
                stats.levelTriangles[l] += uint64_t(commands[d.firstCommand[key] + k].instanceCount) *
                                           (commands[d.firstCommand[key] + k].indexCount / 3);
            if (r.shadows) stats.levelCasters[l] += shadowCommands[d.firstCommand[key]].instanceCount;
        }
    sumLevels(stats);
    return stats;
}

}  // namespace frond::gpu
