// The motion model stepped on the device (SimPath::Compute, `--sim gpu`): shaders/sim.comp runs
// stepSim's algorithm with one invocation per plant and writes the segment matrices that
// skin.vert reads in the same submission. The state of every plant's segments lives in a
// device-local buffer; per frame the CPU writes only each plant's model-frame wind per step
// (from plantWind) into the frame slot's mapped buffer. docs/architecture.md, "The compute pass".
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/gpu/resources.h"
#include "engine/stage/stage.h"

namespace frond::gpu {

struct SimSlot {
    std::vector<glm::vec4> winds;  // what prepareSimFrame hands out, plant p's step k at p * steps + k
    Buffer stepInputs;             // mapped: SimStep[] (shaders/shared.h) from the winds, at record
    Buffer forces;                 // mapped: the frame's ForceRecords (a stage with forces)
    VkDescriptorSet descriptors = VK_NULL_HANDLE;
    uint32_t steps = 0;            // what the next record dispatches
    bool prepared = false;         // prepareSimFrame ran since the last record
};

struct SimPass {
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkDescriptorPool descriptorPool = VK_NULL_HANDLE;
    VkCommandPool commandPool = VK_NULL_HANDLE;  // uploads and readbacks
    Buffer state, plants, constants, variants;   // device-local
    Buffer rainHits;                             // device-local: SimRainHit[], per plant FROND_SIM_RAIN_HITS
                                                 // (one entry without rain)
    Buffer readback;                             // host copy of state, plants then rain hits
    std::vector<SimSlot> slots;                  // one per frame in flight
    std::vector<uint32_t> constantBase;          // per variant: its first segment constants
    uint32_t plantCount = 0, segmentCount = 0;
    uint32_t maxSteps = 0;                       // steps one frame can take (the winds' capacity)
    float dt = 0.0f, alpha = 0.0f;
    float responseTime = 0.1f;     // SimDef::windResponseTime: the parts of a split step follow by it
    bool colliders = false;                      // the stage has colliders: sweeps to dispatch
    // Flutter's clock (engine/sim flutterWave): the time of the next step when uploadSimState
    // ran, the steps dispatched since, and each plant's SimState::flutterOffset.
    double flutterClock = 0.0;
    int64_t flutterSteps = 0;
    bool flutters = false;
    std::vector<float> flutterOffset;
    // The wind field (StageMotion::field and its law) when uploadSimState ran, and the stage's
    // step count then: its scrolls are taken at stepStartTime(fieldSteps + flutterSteps + k).
    WindFieldDef field;
    WindFieldLaw fieldLaw;
    int64_t fieldSteps = 0;
};

// Steps per frame the pass is sized for when the caller has no better figure: 2 s at the
// default dt. Each slot holds 80 bytes per plant and step (the host winds and the SimSteps):
// plants * 18.75 KiB at that many.
inline constexpr uint32_t kDefaultSimMaxSteps = 240;

// Whether the context's queue can run the pass, or why not (one line).
Status checkSimPass(const Context& ctx);

// Creates the pipeline and buffers for the stage's running motion model (stage.motion.active,
// startMotion done) and uploads its state. `outputs` are the buffers of segment matrices the
// pass writes, one per frame in flight (Renderer's FrameSlot::segments; each must hold every
// plant's segments and have STORAGE_BUFFER usage). The pass keeps no pointer to the stage.
SimPass createSimPass(const Context& ctx, const Stage& stage, std::span<const Buffer> outputs,
                      uint32_t maxSteps = kDefaultSimMaxSteps);
void destroySimPass(const Context& ctx, SimPass& pass);

// Replaces the device state by the stage's (stage.motion.sims, heldWind included), for a
// stage whose motion restarted or that was stepped on the CPU. Waits for the device.
void uploadSimState(const Context& ctx, SimPass& pass, const Stage& stage);

// The winds of slot `slot`'s next dispatch: `steps` (at most pass.maxSteps) per plant, to be
// written by the caller (plant p's step k at p * steps + k; w unused) before the slot is
// recorded, which copies them into the slot's SimSteps. Clears the SimSteps' record ranges.
// The slot must be acquired (its fence waited). No allocation.
std::span<glm::vec4> prepareSimFrame(SimPass& pass, uint32_t slot, uint32_t steps);

// The slot's SimSteps of the prepared frame (as prepareSimFrame's winds) and its force records
// (FROND_SIM_FORCE_RECORDS for a stage with forces, else one), for writePlantForces (stage.h)
// after prepareSimFrame.
std::span<SimStep> simSteps(SimPass& pass, uint32_t slot);
std::span<ForceRecord> simForceRecords(SimPass& pass, uint32_t slot);

// Records the slot's dispatch when prepareSimFrame ran for it (else nothing) and the barrier
// that makes its matrices visible to skin.vert and its state to a later copy; outside any
// rendering, before the draws. Returns whether it recorded.
bool recordSimPass(VkCommandBuffer cmd, SimPass& pass, uint32_t slot);

// Records the slot's prepared dispatch in a command buffer of its own, submits it and waits:
// stepping without rendering (frond trace --sim gpu). Not for the frame loop.
void runSimPass(const Context& ctx, SimPass& pass, uint32_t slot);

// Copies the device state back into stage.motion.sims (deflection, shown, modes, timers,
// forces, local, chainRotation, worldFrame, heldWind; time from the stage's clock) and the
// forces' penetrations, drops landed and drops pushing, for
// trace, export, a switch to the CPU path, and tests. Waits for the device: not for the
// frame loop.
void readSimState(const Context& ctx, SimPass& pass, Stage& stage);

}  // namespace frond::gpu
