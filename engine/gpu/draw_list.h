// What a frame draws (issue 11): which plants, at which level of detail. Each plant has a
// sphere that holds every pose it can take (poseReach); a plant whose sphere lies wholly outside
// the frustum is culled, and each plant is drawn at the coarsest level of its mesh whose
// deviation projects to at most DrawOptions::lodPixels pixels, with hysteresis
// (engine/camera/view_choice.h). On the GPU path shaders/cull.comp makes the choice: one
// invocation per plant appends its segment base to its mesh and level's instance list and counts
// it into that level's indirect draw commands, so what the CPU records per frame is one
// dispatch and a few draws per mesh level, whatever the field's size. The CPU and static paths
// (one draw per plant already) choose on the CPU, as does the GPU path when gpuLists is off
// (direct draws: the reference the indirect path is tested against).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/camera/view_choice.h"
#include "engine/gpu/resources.h"

namespace frond::gpu {

struct Renderer;
struct FrameSlot;
struct PushConstants;
enum class Skinning;

inline constexpr int kLodAuto = -1;  // DrawOptions::lod: chosen per plant
inline constexpr int kShadowsAuto = -1;  // DrawOptions::shadows: on when the stage has a ground
// The impostor (engine/gpu/impostor.h) is each mesh's level after its coarsest: the lists hold
// kDrawLevels per mesh, the last the impostor's.
inline constexpr int kImpostorLevel = kViewLevels;
inline constexpr int kDrawLevels = kViewLevels + 1;
// The default DrawOptions::impostorPixels: a plant turns into its impostor once the depth its
// cards flatten projects to at most 2 pixels (the fade starts at 3, FROND_IMPOSTOR_BAND).
inline constexpr float kDefaultImpostorPixels = 2.0f;

struct DrawOptions {
    int lod = kLodAuto;          // kLodAuto, or 0..3: every plant at that level (0: the mesh as made)
    bool cull = true;            // skip plants whose every-pose sphere is outside the frustum
    float lodPixels = kDefaultLodPixels;  // the screen-space error a level may make, pixels
    bool gpuLists = true;        // GPU path: cull.comp and indirect draws; false: chosen on the CPU
    int shadows = kShadowsAuto;  // the sun's shadow map (engine/gpu/shadow.h): 0 off, 1 on, or
                                 // kShadowsAuto; read once, by createRenderer
    bool impostors = false;      // bake impostors at creation (read once) and, with lod auto on
                                 // the GPU path, draw far plants as them
    float impostorPixels = kDefaultImpostorPixels;  // the screen-space error an impostor may make
};

struct DrawStats {
    uint32_t plants = 0;     // drawn (not culled); one fading between mesh and impostor twice
    uint32_t impostors = 0;  // of those, drawn as impostors (engine/gpu/impostor.h)
    uint64_t triangles = 0;  // drawn, all plants and levels
    uint32_t casters = 0;          // the shadow pass's (engine/gpu/shadow.h), 0 without shadows
    uint32_t casterImpostors = 0;  // of those, cast by their impostors
    // The same by level (the mesh's 0 to 3, then kImpostorLevel): the view's plants and
    // triangles, and the shadow pass's casters by the level they cast.
    std::array<uint32_t, kDrawLevels> levelPlants{}, levelCasters{};
    std::array<uint64_t, kDrawLevels> levelTriangles{};
};

// One pass's lists: the view's, or the shadow pass's casters (engine/gpu/shadow.h).
struct DrawListBuffers {
    Buffer commands;      // mapped: VkDrawIndexedIndirectCommand per mesh, level (kDrawLevels) and section
    Buffer instances;     // device-local: the instance lists cull.comp writes
    Buffer cpuInstances;  // mapped: the lists the CPU writes (GPU path with gpuLists off)
};

// Per frame in flight.
struct DrawListSlot {
    DrawListBuffers view, shadow;
    VkDescriptorSet descriptors = VK_NULL_HANDLE;
    bool listedOnGpu = false;  // its last frame's lists came from cull.comp (stats: commands)
    DrawStats cpuStats;        // else what the CPU chose
};

struct DrawLists {
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkDescriptorPool descriptorPool = VK_NULL_HANDLE;
    Buffer plants, meshes, levels;  // device-local: CullPlant[], CullMesh[], per plant its level
    std::vector<VkDrawIndexedIndirectCommand> commandTemplate;  // instanceCount 0
    std::vector<uint32_t> firstCommand;    // per mesh * kDrawLevels + level
    std::vector<uint32_t> firstInstance;   // likewise: where its instance list starts
    std::vector<std::array<float, kViewLevels>> meshError;  // per mesh, model metres
    std::vector<float> impostorError;      // per mesh, model metres (engine/gpu/impostor.h)
    std::vector<uint32_t> cpuLevel;        // per instance: the CPU choice's hysteresis state
    std::vector<uint32_t> cpuDrawn;        // per instance: its level this frame, kNoLevel culled
    std::vector<uint32_t> cpuFade;         // per instance: its fade this frame (0: mesh alone)
    std::vector<uint32_t> cpuCount;        // per mesh * kDrawLevels + level: instances listed
    std::vector<uint32_t> shadowDrawn, shadowCount;  // the same for the shadow pass's casters
};

// Which lists a pass draws.
enum class DrawPass { View, Shadow };

// After the renderer's geometry and slots exist; allocates.
void createDrawLists(const Context& ctx, Renderer& renderer);
void destroyDrawLists(const Context& ctx, Renderer& renderer);

// Chooses the frame's plants and levels for a target `height` pixels tall: records cull.comp's
// dispatch and its barriers into `cmd` (GPU path, gpuLists), else chooses on the CPU; with
// shadows, also the casters, and then records the shadow pass (engine/gpu/shadow.h). Outside
// any rendering, before recordDraws. No allocation.
void prepareDraws(VkCommandBuffer cmd, Renderer& renderer, FrameSlot& slot, Skinning skinning,
                  const PushConstants& constants, uint32_t height);

// What the slot's last finished frame drew (after acquireSlot waited for it).
DrawStats drawStats(const Renderer& renderer, const FrameSlot& slot);

}  // namespace frond::gpu
