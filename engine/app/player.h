// The frame player that every command that draws drives (render, bench, view): it advances the
// pose by a frame's worth of animation time, writes what the GPU reads of it into the frame's
// slot (the segment matrices on the GPU path, every vertex skinned on the CPU path, nothing on
// the static path), then records and submits the frame offscreen or into a swapchain image
// through engine/gpu. No allocation per frame.
#pragma once

#include <functional>
#include <span>

#include "engine/base/thread_pool.h"
#include "engine/gpu/renderer.h"
#include "engine/gpu/window.h"
#include "engine/scene/scene.h"
#include "engine/stage/stage.h"

namespace frond::app {

// Where each frame's pose comes from, and which path draws it.
struct Player {
    Stage stage;
    PoseDef pose;            // the test pose, when the motion model is not running
    gpu::Skinning skinning = gpu::Skinning::Gpu;
    double time = 0.0;       // s of animation shown so far (what a test pose is evaluated at)
    int maxSteps = 1 << 20;  // fixed steps per frame at most; a stall past them drops the rest
    bool windArrows = false; // draw the wind's arrows with the scenery (engine/stage/scenery.h)
};

// The stage of `scene` (its model file's, or generated plants) with its motion model started
// when scene.pose.kind is Sim. An Error names the model file or the motion field and value.
// `check` refuses a field before it is built (FieldCheck, engine/stage/stage.h).
Result<Player> createPlayer(const Scene& scene, gpu::Skinning skinning, const FieldCheck& check = {});

// A renderer for the player's stage and path: with the CPU path's buffers when it skins on the
// CPU (or `options.cpuPath` asks for them), the static path's world vertices placed at rest,
// and the compute pass (engine/gpu/sim_pass.h) when the motion model runs on SimPath::Compute
// with GPU skinning.
// Culling and level of detail as scene.render says (render.lod, lod_pixels, cull).
gpu::DrawOptions drawOptions(const RenderDef& render);

gpu::Renderer createPlayerRenderer(const gpu::Context& ctx, const Player& player,
                                   gpu::RendererOptions options);

// The viewer's live switches of the motion model's path and the skinning path. Leaving
// SimPath::Compute reads the device state back into stage.motion.sims and recomputes the
// matrices; entering it sends the stage's state to the device (attaching the compute pass on
// first use). Compute needs GPU skinning: CPU or static skinning with it moves the motion
// model to SimPath::Batched. Waits for the device; between frames, not in the frame loop.
void setPlayerPaths(const gpu::Context& ctx, Player& player, gpu::Renderer& renderer, SimPath sim,
                    gpu::Skinning skinning);
// After the player's motion model (re)started (startMotion) on SimPath::Compute: its new
// state to the device. Nothing on another path or before the renderer has slots.
void syncSimPass(const gpu::Context& ctx, const Player& player, gpu::Renderer& renderer);

// Destroys `renderer` so that a new one can be made with what a renderer fixes when it is
// created (its shadows), the motion carried over: it waits for the frames in flight and reads a
// compute pass's state back into the stage, which createPlayerRenderer uploads to the new one.
void releasePlayerRenderer(const gpu::Context& ctx, Player& player, gpu::Renderer& renderer);

// CPU time of one frame's work on the CPU, ms.
struct FrameWork {
    double simMs = 0.0;   // the motion model's steps and the segment matrices
    double skinMs = 0.0;  // CPU skinning or the matrices' upload
    int steps = 0;        // fixed steps taken
};

// Advances by `seconds` of animation (0: the pose stays) and writes the slot's frame data
// for the player's path. The slot must be acquired. Plants split across `pool` when given. A
// step the motion model refuses stops the motion; player.stage.motion.error then says why.
FrameWork advanceFrame(Player& player, gpu::Renderer& renderer, gpu::FrameSlot& slot,
                       double seconds, ThreadPool* pool);

// What playOffscreen measured of frame f.
struct FrameRecord {
    double startMs = 0.0;  // since the first frame's start
    FrameWork work;
    double cpuMs = 0.0;    // this thread's work on the frame: advanceFrame, recording, submission
    gpu::GpuTimes gpu;     // device time (timestamps), whole and by pass; negative when none
};

// Renders `frames` frames offscreen, frame 0 at the current pose and each later one
// `frameSeconds` of animation further, frame f seen with constants[f] (the last of them once f
// is past the end: one for a still camera, one a frame for a camera path). `finished(f, slot)`, when set, runs once frame f's GPU
// work is done (in frame order; the slot's readback then holds its pixels). `records`, when
// not empty (frames entries), receives each frame's figures. Stops before the next frame once
// an interrupt was asked for (engine/base/interrupt.h), the frames begun still finished; returns
// the number of frames played.
int playOffscreen(const gpu::Context& ctx, Player& player, gpu::Renderer& renderer,
                  std::span<const gpu::PushConstants> constants, int frames, double frameSeconds,
                  ThreadPool* pool, std::span<FrameRecord> records,
                  const std::function<void(int, gpu::FrameSlot&)>& finished);

// One frame into a window's swapchain.
struct SwapchainFrame {
    bool drawn = false;            // false: no image (the swapchain must be re-created first)
    bool swapchainStale = false;   // re-create the swapchain before the next frame
    FrameWork work;
    double gpuMs = -1.0;           // the slot's previous frame, when it had timestamps
    gpu::DrawStats drawStats;      // what the slot's previous frame drew
};
// Frame `frame` (slot frame % slots): waits for its slot, acquires an image, advances by
// `seconds`, submits with the overlay (when set) and a copy of the image into `copy` (when set),
// and presents. `copy` holds the pixels once the slot is acquired again.
SwapchainFrame playSwapchainFrame(const gpu::Context& ctx, Player& player, gpu::Renderer& renderer,
                                  const gpu::Swapchain& swapchain, uint64_t frame, double seconds,
                                  const gpu::PushConstants& constants, const gpu::Overlay* overlay,
                                  const gpu::Buffer* copy, ThreadPool* pool);

// The CPU path: every instance of the renderer's geometry skinned by `matrices` into `target`
// (engine/skin's skinVertices), instances split across `pool` when given.
void skinOnCpu(const gpu::Renderer& renderer, gpu::CpuSkinTarget target,
               std::span<const SegmentMatrix> matrices, ThreadPool* pool);

}  // namespace frond::app
