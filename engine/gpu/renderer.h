// Draws skinned plant geometry offscreen: colour + depth (multisampled where the device allows),
// resolved and read back to host memory. One draw for all geometry; per-vertex data is static
// and uploaded once; per frame the CPU writes only segment matrices (GPU path) or skinned
// vertices (CPU path) into memory owned by that frame in flight.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "engine/skin/skin.h"
#include "shaders/shared.h"

namespace frond::gpu {

enum class Skinning {
    Gpu,     // shaders/skin.vert applies segment matrices per vertex
    Cpu,     // engine/skin skins every vertex on the CPU; shaders/static.vert draws them
    Static,  // the rest mesh, unskinned: the floor the other two are measured against
};

const char* skinningName(Skinning skinning);

// Everything that is drawn, in rest pose. segments[v] is a global index into the frame's
// segment matrices; colors are packed RGBA8 (linear). Copied to the GPU at creation.
struct Geometry {
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;
    std::span<const uint32_t> segments;
    std::span<const uint32_t> colors;
    std::span<const uint32_t> indices;
    uint32_t segmentCount = 0;
};

struct RendererOptions {
    VkExtent2D size{1280, 720};
    Skinning skinning = Skinning::Gpu;
    uint32_t framesInFlight = 2;
    uint32_t samples = 4;  // clamped to what the device supports for colour and depth
    glm::vec3 clearColor{0.62f, 0.74f, 0.86f};
};

struct FrameSlot {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    bool pending = false;       // submitted and not yet waited for
    Buffer segments;            // SegmentMatrix[segmentCount], mapped
    Buffer skinned;             // CPU path: vec3 positions then vec3 normals, mapped
    VkDescriptorSet descriptors = VK_NULL_HANDLE;
    Image color, depth, resolve;  // resolve is the single-sampled image read back
    Buffer readback;            // RGBA8 rows, tightly packed
};

struct Renderer {
    RendererOptions options;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    uint32_t vertexCount = 0, indexCount = 0, segmentCount = 0;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkDescriptorPool descriptorPool = VK_NULL_HANDLE;
    VkPipelineLayout pipelineLayout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    Buffer restPositions, restNormals, attributes, indices;
    VkQueryPool timestamps = VK_NULL_HANDLE;  // two per slot; null if the queue has none
    std::vector<FrameSlot> slots;
};

Renderer createRenderer(const Context& ctx, const RendererOptions& options, const Geometry& geometry);
void destroyRenderer(const Context& ctx, Renderer& renderer);

// Waits until slot `index` is free (its previous frame finished) and returns it. Its readback
// buffer then holds that previous frame's pixels, and its mapped buffers may be written.
FrameSlot& acquireSlot(const Context& ctx, Renderer& renderer, uint32_t index);

// The CPU side of a frame, written into the slot: segment matrices for the GPU path, or the
// skinned vertices computed from them for the CPU path (spread over `threads` threads).
void writeSegments(Renderer& renderer, FrameSlot& slot, std::span<const SegmentMatrix> matrices);
void skinOnCpu(Renderer& renderer, FrameSlot& slot, const Geometry& geometry,
               std::span<const SegmentMatrix> matrices);

// Records and submits the frame in `slot`: draw, resolve, copy to the readback buffer.
void submitFrame(const Context& ctx, Renderer& renderer, FrameSlot& slot,
                 const PushConstants& constants);

// GPU milliseconds of the slot's last finished frame (timestamp queries); negative when the
// device has no timestamps.
double gpuMilliseconds(const Context& ctx, const Renderer& renderer, uint32_t index);

// The one sun and the sky/ground ambient of every frond image.
struct Lighting {
    glm::vec3 sunDirection{0.4f, 0.8f, 0.45f};  // toward the sun; normalised on use
    glm::vec3 sunColor{1.0f, 0.95f, 0.85f};
    glm::vec3 skyAmbient{0.38f, 0.42f, 0.5f};
    float groundAmbient = 0.45f;                // fraction of sky ambient from below
};

PushConstants makePushConstants(const glm::mat4& viewProj, const Lighting& lighting = {});

// The slot's last finished frame: RGBA8 rows, top to bottom, tightly packed.
std::span<const uint8_t> readbackPixels(const FrameSlot& slot);

// Waits for every slot.
void finishFrames(const Context& ctx, Renderer& renderer);

}  // namespace frond::gpu
