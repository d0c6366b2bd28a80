#include "engine/app/player.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/base/interrupt.h"
#include "engine/base/memory.h"
#include "engine/gpu/scenery.h"
#include "engine/gpu/stage_geometry.h"

namespace frond::app {

namespace {

using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

bool usesComputePass(const Player& p) {
    return p.stage.motion.active && p.stage.motion.path == SimPath::Compute && p.skinning == gpu::Skinning::Gpu;
}

// The winds of one frame's steps take 16 bytes per plant per step in each slot: at most
// kDefaultSimMaxSteps steps, fewer for large fields so that a slot's winds stay within 16 MiB.
uint32_t computeMaxSteps(const Stage& stage) {
    const size_t perStep = std::max<size_t>(stage.plants.size(), 1) * sizeof(glm::vec4);
    return uint32_t(std::clamp<size_t>((size_t(16) << 20) / perStep, 16, gpu::kDefaultSimMaxSteps));
}

// The compute path's side of a frame: the fixed steps that `seconds` allows (at most what the
// slot's winds hold; past that the rest is dropped, as a stall past maxSteps is), each plant's
// model-frame wind per step into the slot, then the clock. A wind that is not finite stops
// the motion as a refused stepSim does, before any of the frame's steps.
int prepareComputeFrame(Player& p, gpu::Renderer& renderer, gpu::FrameSlot& slot, double seconds) {
    Stage& stage = p.stage;
    const uint32_t slotIndex = uint32_t(&slot - renderer.slots.data());
    const int cap = std::min(p.maxSteps, int(renderer.sim.maxSteps));
    const int steps = seconds > 0.0 ? takeFixedSteps(stage, seconds, cap) : 0;
    const std::span<glm::vec4> winds = gpu::prepareSimFrame(renderer.sim, slotIndex, uint32_t(steps));
    // The field's law follows the wind's direction, which the viewer may have turned since the
    // pass last read the stage (setStageWind): the device samples it as plantWind does.
    renderer.sim.fieldLaw = stage.motion.fieldLaw;
    if (!writePlantWinds(stage, steps, winds)) {
        gpu::prepareSimFrame(renderer.sim, slotIndex, 0);
        return 0;
    }
    writePlantForces(stage, steps, gpu::simSteps(renderer.sim, slotIndex), gpu::simForceRecords(renderer.sim, slotIndex));
    advanceClock(stage, steps);
    return steps;
}

}  // namespace

Result<Player> createPlayer(const Scene& scene, gpu::Skinning skinning, const FieldCheck& check) {
    Result<Stage> stage = buildStage(scene, check);
    if (!stage) return Error{stage.error()};
    Player player;
    player.stage = std::move(*stage);
    player.pose = scene.pose;
    player.skinning = skinning;
    player.windArrows = scene.render.windArrows;
    if (scene.pose.kind == PoseKind::Sim && scene.sim == SimPath::Compute && skinning != gpu::Skinning::Gpu)
        return Error{std::string("--sim gpu: the compute pass writes the matrices that GPU skinning reads; "
                                 "use --skinning gpu (got ") + gpu::skinningName(skinning) + "), or --sim cpu"};
    if (scene.pose.kind == PoseKind::Sim) {
        if (Status started = startMotion(player.stage, scene); !started) return Error{started.error()};
    } else {
        poseStage(player.stage, player.pose, 0.0);
    }
    return player;
}

gpu::DrawOptions drawOptions(const RenderDef& render) {
    gpu::DrawOptions d;
    d.lod = render.lod;
    d.lodPixels = render.lodPixels;
    d.cull = render.cull;
    d.shadows = render.shadows;
    d.impostors = render.impostors;
    d.impostorPixels = render.impostorPixels;
    return d;
}

gpu::Renderer createPlayerRenderer(const gpu::Context& ctx, const Player& player,
                                   gpu::RendererOptions options) {
    options.cpuPath = options.cpuPath || player.skinning == gpu::Skinning::Cpu;
    gpu::Renderer renderer = gpu::createRenderer(ctx, options, gpu::stageGeometry(player.stage));
    if (player.skinning == gpu::Skinning::Static) {
        // Placed once at load, from the pose the player starts in.
        requireMemory(2 * uint64_t(renderer.worldVertexCount) * sizeof(glm::vec3),
                      "placing " + std::to_string(renderer.worldVertexCount) + " vertices (--skinning static)");
        std::vector<glm::vec3> world(2 * size_t(renderer.worldVertexCount));
        const std::span<glm::vec3> all(world);
        skinOnCpu(renderer, {all.first(renderer.worldVertexCount), all.subspan(renderer.worldVertexCount)},
                  player.stage.matrices, nullptr);
        gpu::placeStatic(ctx, renderer, world);
    }
    syncSimPass(ctx, player, renderer);
    return renderer;
}

void syncSimPass(const gpu::Context& ctx, const Player& p, gpu::Renderer& renderer) {
    if (!usesComputePass(p) || renderer.slots.empty()) return;
    // A device whose queue cannot run the pass steps on the CPU instead (advanceFrame without a
    // pass), and says so.
    if (Status runs = gpu::checkSimPass(ctx); !runs) {
        std::fprintf(stderr, "frond: --sim gpu: %s; stepping on the CPU (plant by plant, as --sim scalar) instead\n",
                     runs.error().c_str());
        return;
    }
    const gpu::SimPass& pass = renderer.sim;
    if (pass.pipeline && pass.plantCount == p.stage.plants.size() && pass.segmentCount == p.stage.matrices.size())
        gpu::uploadSimState(ctx, renderer.sim, p.stage);
    else
        gpu::attachSimPass(ctx, renderer, p.stage, computeMaxSteps(p.stage));
}

void releasePlayerRenderer(const gpu::Context& ctx, Player& p, gpu::Renderer& renderer) {
    gpu::finishFrames(ctx, renderer);
    if (usesComputePass(p) && renderer.sim.pipeline) gpu::readSimState(ctx, renderer.sim, p.stage);
    gpu::destroyRenderer(ctx, renderer);
}

void setPlayerPaths(const gpu::Context& ctx, Player& p, gpu::Renderer& renderer, SimPath sim,
                    gpu::Skinning skinning) {
    if (sim == SimPath::Compute && skinning != gpu::Skinning::Gpu) sim = SimPath::Batched;
    const bool wasCompute = usesComputePass(p) && renderer.sim.pipeline;
    if (wasCompute && sim != SimPath::Compute) {
        gpu::finishFrames(ctx, renderer);
        gpu::readSimState(ctx, renderer.sim, p.stage);
    }
    p.skinning = skinning;
    setStagePath(p.stage, sim);  // the states into (or out of) the batches
    if (wasCompute && sim != SimPath::Compute) updateMatrices(p.stage);
    if (sim == SimPath::Compute && !wasCompute) syncSimPass(ctx, p, renderer);
}

FrameWork advanceFrame(Player& p, gpu::Renderer& renderer, gpu::FrameSlot& slot, double seconds,
                       ThreadPool* pool) {
    FrameWork work;
    if (p.skinning == gpu::Skinning::Static) return work;  // drawn as placed at load
    const Clock::time_point t0 = Clock::now();
    p.time += seconds;
    // The spheres and rain streaks at the time the frame shows (nothing without them).
    auto scenery = [&] { gpu::setSceneryCounts(slot, buildScenery(p.stage, gpu::sceneryTarget(slot), p.windArrows)); };
    if (usesComputePass(p) && renderer.sim.pipeline) {
        // The compute pass steps and writes the slot's matrices in the frame's submission.
        work.steps = prepareComputeFrame(p, renderer, slot, seconds);
        if (p.stage.motion.active) {
            scenery();
            work.simMs = msBetween(t0, Clock::now());
            return work;
        }
    }
    const bool gpuSkinning = p.skinning == gpu::Skinning::Gpu;
    bool written = false;  // the matrices already in the slot's buffer
    if (p.stage.motion.active) {
        // One pass: the stage steps each batch and writes its matrices straight into the slot's
        // mapped buffer on the GPU path (into Stage::matrices for CPU skinning), every frame,
        // since each slot has its own buffer. A refused step stops the motion; its error stays
        // in stage.motion.error for the caller.
        std::span<SegmentMatrix> target = gpuSkinning ? gpu::segmentTarget(renderer, slot) : std::span<SegmentMatrix>();
        if (target.size() != p.stage.matrices.size()) target = {};  // writeSegments says why
        const Result<int> steps = advanceStage(p.stage, seconds, p.maxSteps, pool, target);
        work.steps = steps ? *steps : 0;
        written = gpuSkinning && steps;
    } else if (seconds > 0.0) {
        poseStage(p.stage, p.pose, p.time);
    }
    const Clock::time_point t1 = Clock::now();
    // A renderer that does not fit the stage (built before it was re-cut, or without the CPU
    // path's buffers) stops the motion with the reason, as a refused step does.
    Status drawn;
    if (p.skinning == gpu::Skinning::Cpu) {
        Result<gpu::CpuSkinTarget> target = gpu::cpuSkinTarget(renderer, slot);
        if (target) skinOnCpu(renderer, *target, p.stage.matrices, pool);
        else drawn = Error{target.error()};
    } else if (!written) {
        drawn = gpu::writeSegments(renderer, slot, p.stage.matrices);
    }
    if (!drawn) {
        p.stage.motion.active = false;
        p.stage.motion.error = drawn.error();
    }
    scenery();
    work.simMs = msBetween(t0, t1);
    work.skinMs = msBetween(t1, Clock::now());
    return work;
}

int playOffscreen(const gpu::Context& ctx, Player& player, gpu::Renderer& renderer,
                  std::span<const gpu::PushConstants> constants, int frames, double frameSeconds,
                  ThreadPool* pool, std::span<FrameRecord> records,
                  const std::function<void(int, gpu::FrameSlot&)>& finished) {
    const int inFlight = int(renderer.slots.size());
    auto done = [&](int f, gpu::FrameSlot& slot) {
        if (!records.empty()) records[size_t(f)].gpu = gpu::gpuTimes(ctx, renderer, uint32_t(f));
        if (finished) finished(f, slot);
    };
    const Clock::time_point start = Clock::now();
    int played = 0;
    for (; played < frames && interruptSignal() == 0; ++played) {
        const int f = played;
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, uint32_t(f));
        if (f >= inFlight) done(f - inFlight, slot);
        const Clock::time_point t0 = Clock::now();
        const FrameWork work = advanceFrame(player, renderer, slot, f == 0 ? 0.0 : frameSeconds, pool);
        gpu::submitFrame(ctx, renderer, slot, player.skinning, constants[std::min(size_t(f), constants.size() - 1)]);
        if (!records.empty()) {
            records[size_t(f)].startMs = msBetween(start, t0);
            records[size_t(f)].work = work;
            records[size_t(f)].cpuMs = msBetween(t0, Clock::now());
        }
    }
    for (int f = std::max(0, played - inFlight); f < played; ++f)
        done(f, gpu::acquireSlot(ctx, renderer, uint32_t(f)));
    return played;
}

SwapchainFrame playSwapchainFrame(const gpu::Context& ctx, Player& player, gpu::Renderer& renderer,
                                  const gpu::Swapchain& swapchain, uint64_t frame, double seconds,
                                  const gpu::PushConstants& constants, const gpu::Overlay* overlay,
                                  const gpu::Buffer* copy, ThreadPool* pool) {
    SwapchainFrame out;
    const uint32_t slotIndex = uint32_t(frame % renderer.slots.size());
    gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, slotIndex);
    out.gpuMs = gpu::gpuMilliseconds(ctx, renderer, slotIndex);
    out.drawStats = gpu::drawStats(renderer, slot);
    uint32_t image = 0;
    const gpu::SwapchainStatus acquired = gpu::acquireSwapchainImage(ctx, swapchain, slotIndex, image);
    if (acquired == gpu::SwapchainStatus::OutOfDate) {
        out.swapchainStale = true;
        return out;
    }
    out.work = advanceFrame(player, renderer, slot, seconds, pool);
    gpu::submitSwapchainFrame(ctx, renderer, slot, slotIndex, swapchain, image, player.skinning,
                              constants, overlay, copy);
    const gpu::SwapchainStatus presented = gpu::presentSwapchainImage(ctx, swapchain, image);
    out.drawn = true;
    out.swapchainStale = acquired == gpu::SwapchainStatus::Suboptimal || presented != gpu::SwapchainStatus::Ok;
    return out;
}

}  // namespace frond::app
