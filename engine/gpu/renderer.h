// Draws fields of skinned plants. Per-vertex data is static and uploaded once; per frame the
// CPU writes only segment matrices (GPU path) or skinned vertices (CPU path) into memory owned
// by that frame in flight.
//
// Plants share meshes: a field of N plants uses a few mesh variants, each plant an instance of
// one with its own run of segment matrices (its placement lives in its anchor's matrix). The
// GPU path draws each variant's instances at each level of detail with one indirect instanced
// draw, from the lists a compute pass wrote (engine/gpu/draw_list.h); skin.vert reads matrix
// segmentBase + tag. The CPU and static paths draw world-space vertices, one draw per plant
// that is not culled, at its level.
// Each mesh is drawn in sections, one per run of triangles sharing a material (engine/gpu/
// material.h): a generated plant is one section; a glTF model one per material it uses.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "engine/gpu/context.h"
#include "engine/gpu/draw_list.h"
#include "engine/gpu/material.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/sim_pass.h"
#include "engine/skin/skin.h"
#include "engine/stage/scenery.h"
#include "shaders/shared.h"

namespace frond::gpu {

enum class Skinning {
    Gpu,     // shaders/skin.vert applies segment matrices per vertex
    Cpu,     // engine/skin skins every vertex on the CPU; shaders/static.vert draws them
    Static,  // the rest meshes, placed once at load and never skinned: the benchmark's floor
};

const char* skinningName(Skinning skinning);

// A run of a mesh's indices drawn with one material.
struct MeshSection {
    uint32_t firstIndex = 0, indexCount = 0;  // into MeshData::indices
    uint32_t material = 0;                    // into Geometry::materials
};

// A simplified level of a mesh (engine/plant/lod.h): other indices over the same vertices.
struct MeshLevel {
    std::vector<uint32_t> indices;
    std::vector<MeshSection> sections;  // into `indices`, as MeshData::sections
    float error = 0.0f;                 // its largest deviation from the mesh, model metres
};

// A segment of the stem the impostor's cards are tagged to (engine/gpu/impostor.h).
struct StemJoint {
    uint32_t segment = 0;  // within the plant
    float height = 0.0f;   // its rest origin's height, model metres
};

// One mesh in rest pose. tags[v] indexes the segments of one plant; colours are packed RGBA8
// (linear, alpha included). Spans must stay valid for the renderer's lifetime (the CPU path
// reads them).
struct MeshData {
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;
    std::span<const uint32_t> tags;
    std::span<const uint32_t> colors;
    std::span<const uint32_t> indices;
    std::span<const glm::vec2> uvs;     // per vertex, or empty: all (0, 0)
    std::vector<MeshSection> sections;  // in index order; empty: all indices, material 0
    std::vector<MeshLevel> levels;      // levels 1 to 3 of detail; empty: level 0 at every level
    std::vector<StemJoint> stem;        // the anchor up its tallest chain, rising; empty: the
                                        // impostor is tagged to segment 0 and does not sway
};

// A mesh's impostor (engine/gpu/impostor.h): its own few vertices, after every mesh's.
struct ImpostorMesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<uint32_t> tags, indices;
    float error = 0.0f;  // the depth its cards flatten, model metres
};

struct Instance {
    uint32_t mesh = 0;         // index into Geometry::meshes
    uint32_t segmentBase = 0;  // first of this plant's matrices in the frame's segment array
    glm::vec4 sphere{0.0f, 0.0f, 0.0f, 1e30f};  // world centre and radius holding every pose
    float scale = 1.0f;        // its placement's scale (model metres to world)
};

struct Geometry {
    std::vector<MeshData> meshes;
    std::vector<Instance> instances;  // grouped by mesh (instances of a mesh contiguous)
    uint32_t segmentCount = 0;        // matrices per frame, all plants
    std::vector<TextureData> textures;   // read only by createRenderer
    std::vector<MaterialData> materials; // empty: one opaque, double-sided, lit, white material
    std::vector<SceneryVertex> groundVertices;  // the stage's ground, lit (stageGeometry); empty: none
    std::span<const uint32_t> groundIndices;    // its triangles
    // With DrawOptions::impostors, createRenderer bakes these (engine/gpu/impostor.h): one per
    // mesh, drawn with material impostorMaterial, whose texture is the atlas held here.
    std::vector<ImpostorMesh> impostors;
    std::vector<uint8_t> impostorAtlas;
    uint32_t impostorMaterial = 0;
};

struct RendererOptions {
    VkExtent2D size{1280, 720};
    uint32_t framesInFlight = 2;
    uint32_t samples = 0;  // 1, 2, 4, 8, clamped to what the device supports for colour and
                           // depth; 0: defaultSamples(ctx)
    VkFormat colorFormat = VK_FORMAT_R8G8B8A8_UNORM;  // the shader writes gamma-encoded values
    bool offscreen = true; // render into an image per slot (false: the caller brings targets)
    bool readback = true;  // offscreen: copy each frame to a host buffer (readbackPixels)
    bool cpuPath = true;   // allocate the per-slot buffers the CPU path skins into
    glm::vec3 clearColor{0.62f, 0.74f, 0.86f};
    float clearAlpha = 1.0f;  // 0: the impostors' bake, whose background must be transparent
    DrawOptions draw;      // culling and level of detail; may change between frames
};

struct FrameSlot {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    bool pending = false;       // submitted and not yet waited for
    bool submitted = false;     // has been submitted at least once (its timestamps are written)
    Buffer segments;            // SegmentMatrix[segmentCount], mapped
    Buffer skinned;             // CPU path: every instance's world positions then normals
    VkDescriptorSet descriptors = VK_NULL_HANDLE;
    Image color, depth;         // multisampled (or, at one sample, color is unused)
    Image resolve;              // offscreen: the single-sampled image read back
    Buffer readback;            // offscreen: RGBA8 rows, tightly packed
    DrawListSlot lists;         // what the frame draws (engine/gpu/draw_list.h)
    Buffer scenery;             // mapped: the frame's scenery vertices (engine/gpu/scenery.h)
    uint32_t sceneryTriangles = 0, sceneryLines = 0;  // vertices of each to draw
    Image shadowMap;            // the sun's depth (engine/gpu/shadow.h); 1x1 without shadows
    Buffer shadowConstants;     // mapped: ShadowConstants, read by the frame's fragment shaders
};

// A level of detail of a mesh as uploaded: its sections in Renderer::sections.
struct LevelRange {
    uint32_t firstSection = 0, sectionCount = 0;
    uint32_t triangles = 0;
    int32_t vertexOffset = 0;  // into the rest buffers: the mesh's, or its impostor's vertices
};

struct MeshRange {
    uint32_t firstIndex = 0, indexCount = 0;  // level 0
    int32_t vertexOffset = 0;  // into the rest buffers
    uint32_t vertexCount = 0;
    uint32_t firstInstance = 0, instanceCount = 0;
    LevelRange levels[kDrawLevels];  // [0] the mesh as made; a mesh without levels repeats it;
                                     // [kImpostorLevel] the impostor (no sections without one)
};

struct Renderer {
    RendererOptions options;
    Geometry geometry;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    std::vector<MeshRange> ranges;        // per mesh
    std::vector<MeshSection> sections;    // every mesh's, firstIndex into the index buffer
    std::vector<uint32_t> instanceVertex; // per instance: first vertex in world-space buffers
    uint32_t vertexCount = 0;             // rest vertices, all meshes
    uint32_t worldVertexCount = 0;        // vertices of all instances
    VkCommandPool pool = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkDescriptorPool descriptorPool = VK_NULL_HANDLE;
    VkPipelineLayout pipelineLayout = VK_NULL_HANDLE;
    VkPipeline skinPipeline = VK_NULL_HANDLE, staticPipeline = VK_NULL_HANDLE;
    VkPipeline sceneryTriangles = VK_NULL_HANDLE, sceneryLines = VK_NULL_HANDLE;  // scenery.h
    VkPipeline sky = VK_NULL_HANDLE;  // shaders/sky.vert: behind a stage with a ground
    VkPipeline ground = VK_NULL_HANDLE;  // the ground receiving shadows (shaders/ground.frag)
    VkPipeline shadowSkin = VK_NULL_HANDLE, shadowStatic = VK_NULL_HANDLE;  // depth only, the sun's view
    bool shadows = false;             // shadowsWanted at creation (engine/gpu/shadow.h)
    bool impostors = false;           // baked at creation (engine/gpu/impostor.h)
    double impostorBakeMs = 0.0;      // what the bake took, wall clock
    glm::vec4 shadowBounds{0.0f};     // the sphere the shadow map covers (centre, radius)
    float groundRelief = 0.0f;        // the ground's highest point above its lowest, m
    VkSampler shadowSampler = VK_NULL_HANDLE;
    Buffer restPositions, restNormals, attributes, indices, instanceBases, uvs;
    Buffer groundVertices, groundIndices;  // engine/gpu/scenery.h draws them; empty without a ground
    Materials materials;
    Buffer placedVertices;  // static path: world positions then normals, built on first use
    VkQueryPool timestamps = VK_NULL_HANDLE;  // two per slot; null if the queue has none
    std::vector<FrameSlot> slots;
    SimPass sim;  // the compute pass (--sim gpu), when attachSimPass made one; else empty
    DrawLists lists;
};

// MSAA samples per pixel when nothing asks for a count: 4 on a GPU; 1 on a CPU device
// (lavapipe), which rasterises coverage per sample on the CPU (see kSoftwareSamples).
uint32_t defaultSamples(const Context& ctx);

// Refuses (OutOfMemory, one line) a field of `plants` plants and `segments` segments whose segment
// matrices the device could not hold: in one storage buffer (maxStorageBufferRange), and one
// copy per frame in flight in device memory. For a caller to run before the field is built
// (FieldCheck, engine/stage/stage.h); createRenderer runs it too, then checks all it allocates.
void requireFieldOnDevice(const Context& ctx, uint64_t plants, uint64_t segments, uint32_t framesInFlight);

// Refuses (OutOfMemory) a renderer whose buffers and images would not fit the device, before
// any is allocated.
Renderer createRenderer(const Context& ctx, const RendererOptions& options, Geometry geometry);
void destroyRenderer(const Context& ctx, Renderer& renderer);

// Re-creates the per-slot images for a new size (the viewer's resize). Waits for the GPU.
void resizeRenderer(const Context& ctx, Renderer& renderer, VkExtent2D size);

// Waits until slot `index` is free (its previous frame finished) and returns it. Its readback
// buffer then holds that previous frame's pixels, and its mapped buffers may be written.
FrameSlot& acquireSlot(const Context& ctx, Renderer& renderer, uint32_t index);

// The GPU path's side of a frame: the segment matrices into the slot's mapped buffer. Their
// count must be the renderer's (Geometry::segmentCount); anything else is refused with both
// counts, the slot unchanged.
[[nodiscard]] Status writeSegments(Renderer& renderer, FrameSlot& slot, std::span<const SegmentMatrix> matrices);
// The slot's mapped buffer itself (Geometry::segmentCount matrices; host-coherent), for a
// caller that computes the matrices straight into it (advanceStage's target).
std::span<SegmentMatrix> segmentTarget(Renderer& renderer, FrameSlot& slot);

// The CPU path's side of a frame: where the caller writes every instance's skinned vertices
// (world space; instance i's vertices start at Renderer::instanceVertex[i], in the order of
// Geometry::instances), mapped memory of the slot. engine/gpu skins nothing itself.
struct CpuSkinTarget {
    std::span<glm::vec3> positions, normals;  // worldVertexCount each
};
// An Error for a renderer created without the CPU path's buffers (RendererOptions::cpuPath).
Result<CpuSkinTarget> cpuSkinTarget(Renderer& renderer, FrameSlot& slot);

// The static path's world-space vertices (positions then normals, laid out as CpuSkinTarget),
// uploaded once at load.
void placeStatic(const Context& ctx, Renderer& renderer, std::span<const glm::vec3> world);

// Records the draws of the field with the given path as prepareDraws (engine/gpu/draw_list.h)
// chose them for this frame, inside a rendering the caller began, with viewport and scissor set.
// DrawPass::Shadow: the casters, depth only (engine/gpu/shadow.h's pass).
void recordDraws(VkCommandBuffer cmd, const Renderer& renderer, const FrameSlot& slot,
                 Skinning skinning, const PushConstants& constants, DrawPass pass = DrawPass::View);

// Offscreen: begins the slot's command buffer, draws, resolves, copies to the readback buffer
// (if options.readback), and submits.
void submitFrame(const Context& ctx, Renderer& renderer, FrameSlot& slot, Skinning skinning,
                 const PushConstants& constants);

// The rendering attachments of a slot, for callers that record their own frame (the viewer):
// clears colour and depth; resolves into `target` when multisampled, else draws into it.
void beginSlotRendering(VkCommandBuffer cmd, const Renderer& renderer, const FrameSlot& slot,
                        VkImageView target, VkExtent2D extent);
// The dynamic viewport and scissor over the whole of `extent`.
void setFullViewport(VkCommandBuffer cmd, VkExtent2D extent);

// The timestamps a frame writes, in the order its passes run: each pass's device time is the
// interval from the stamp before it to its own. Every frame writes every stamp (offscreen and
// swapchain alike), so a slot's results are all available once its fence has signalled. None
// lies inside a rendering instance: lavapipe bins a rendering's draws and rasterises them at
// its end, so a stamp between two draws times their binning, not their pixels.
enum class Stamp : uint32_t {
    Start,     // beginFrameCommands
    Simmed,    // after the compute pass (--sim gpu), if any
    Culled,    // after cull.comp or the CPU's choice, before the shadow pass (prepareDraws)
    Shadowed,  // after the shadow pass, if any
    End,       // after the view (plants, ground, sky, arrows), the overlay and any copy
    Count
};

// Device milliseconds of the slot's last finished frame (timestamp queries): the whole frame
// and each pass between two stamps; all negative when the device has no timestamps or the slot
// was never submitted.
struct GpuTimes {
    double total = -1, sim = -1, cull = -1, shadow = -1, view = -1;
};
GpuTimes gpuTimes(const Context& ctx, const Renderer& renderer, uint32_t index);
inline double gpuMilliseconds(const Context& ctx, const Renderer& renderer, uint32_t index) {
    return gpuTimes(ctx, renderer, index).total;
}
// Resets and begins the slot's command buffer (one-time submit), writes the frame's first
// timestamp and records the compute pass's dispatch when one was prepared for the slot (its
// matrices then reach the draws through recordSimPass's barrier); returns the command buffer.
// The frame ends with writeTimestamp(..., Stamp::End).
VkCommandBuffer beginFrameCommands(Renderer& renderer, FrameSlot& slot);

// Creates the compute pass for the stage's running motion model, writing into the slots'
// segment buffers (engine/gpu/sim_pass.h); destroyRenderer destroys it.
void attachSimPass(const Context& ctx, Renderer& renderer, const Stage& stage,
                   uint32_t maxSteps = kDefaultSimMaxSteps);
// Writes `stamp` of the slot's frame (Stamp::Start first resets the slot's queries).
void writeTimestamp(VkCommandBuffer cmd, const Renderer& renderer, const FrameSlot& slot, Stamp stamp);

// The one sun and the sky/ground ambient of every frond image.
struct Lighting {
    glm::vec3 sunDirection{0.4f, 0.8f, 0.45f};  // toward the sun; normalised on use
    glm::vec3 sunColor{1.0f, 0.95f, 0.85f};
    glm::vec3 skyAmbient{0.38f, 0.42f, 0.5f};
    float groundAmbient = 0.45f;                // fraction of sky ambient from below
    // Distance fog toward the sky's horizon (shaders/sky.glsl), eye distance in metres: none
    // before fogStart, most of the haze by fogEnd. fogEnd 0: no fog (a stage without a ground).
    float fogStart = 0.0f, fogEnd = 0.0f;
};

// The lighting of a stage seen from `cameraDistance` metres from its centre: with a ground, the
// fog starts at the field's far side and thickens over a ground's size beyond; without, no fog.
Lighting stageLighting(const Stage& stage, float cameraDistance);

PushConstants makePushConstants(const glm::mat4& viewProj, const Lighting& lighting = {});

// The slot's last finished frame: RGBA8 rows, top to bottom, tightly packed.
std::span<const uint8_t> readbackPixels(const FrameSlot& slot);

// Waits for every slot.
void finishFrames(const Context& ctx, Renderer& renderer);

}  // namespace frond::gpu
