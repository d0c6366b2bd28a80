#include "engine/gpu/sim_pass.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "engine/gpu/compute.h"
#include "engine/sim/step.h"
#include "shaders/shared.h"
#include "shaders/sim.comp.h"

namespace frond::gpu {

namespace {

// The compute structs are shaders/shared.h's; tools/gpu-layout checks them against glslang's
// layout at build time, and these pin what this file and forces.h rely on.
static_assert(sizeof(SimSegmentConstants) == 192 && offsetof(SimSegmentConstants, relativeFrame) == 16 &&
                  offsetof(SimSegmentConstants, restGravity) == 112 && offsetof(SimSegmentConstants, radius) == 128,
              "SimSegmentConstants must keep its std430 layout (shaders/shared.h)");
static_assert(sizeof(SimVariant) == 160 && offsetof(SimVariant, growth) == 32 && offsetof(SimVariant, totalTime) == 128,
              "SimVariant must keep its std430 layout (shaders/shared.h)");
static_assert(sizeof(SimPlant) == 160 && offsetof(SimPlant, placement) == 16 && offsetof(SimPlant, heldWind) == 80 &&
                  offsetof(SimPlant, rainForce) == 96 && offsetof(SimPlant, windPlace) == 144,
              "SimPlant must keep its std430 layout (shaders/shared.h)");
static_assert(sizeof(SimStep) == 112 && offsetof(SimStep, firstRecord) == 16 && offsetof(SimStep, fieldScroll) == 48 &&
                  offsetof(SimStep, secondFlutterWave) == 64 && offsetof(SimStep, split) == 80 &&
                  offsetof(SimStep, secondAlpha) == 100,
              "SimStep: std430 (shaders/shared.h)");
static_assert(sizeof(SimSegmentState) == 208 && offsetof(SimSegmentState, mode) == 64 &&
                  offsetof(SimSegmentState, local) == 80 && offsetof(SimSegmentState, externalForce) == 144 &&
                  offsetof(SimSegmentState, heldExternal) == 160 && offsetof(SimSegmentState, turned) == 172 &&
                  offsetof(SimSegmentState, startShown) == 192,
              "SimSegmentState must keep its std430 layout (shaders/shared.h)");
static_assert(sizeof(SimConstants) == 64 && offsetof(SimConstants, fieldAxis) == 32);
// writePlantForces writes forces.h's ForceRecords into the buffer the shader reads as
// SimForceRecords: info[0] the segment, info[1] the kind, info[2] a sphere's margin's bits,
// info[3] the parts of a split step a chain or riders record acts in.
static_assert(sizeof(ForceRecord) == sizeof(SimForceRecord) && offsetof(ForceRecord, force) == offsetof(SimForceRecord, force) &&
                  offsetof(ForceRecord, info) == offsetof(SimForceRecord, segment) &&
                  offsetof(ForceRecord, info) + sizeof(uint32_t) == offsetof(SimForceRecord, kind) &&
                  offsetof(ForceRecord, info) + 2 * sizeof(uint32_t) == offsetof(SimForceRecord, contactMargin) &&
                  offsetof(ForceRecord, info) + 3 * sizeof(uint32_t) == offsetof(SimForceRecord, parts) &&
                  offsetof(ForceRecord, start) == offsetof(SimForceRecord, start),
              "ForceRecord (engine/sim/forces.h) must match SimForceRecord in shaders/shared.h");
static_assert(uint32_t(ForceKind::Chain) == FROND_FORCE_CHAIN && uint32_t(ForceKind::LeafChain) == FROND_FORCE_LEAF_CHAIN &&
                  uint32_t(ForceKind::Riders) == FROND_FORCE_RIDERS && uint32_t(ForceKind::Sphere) == FROND_FORCE_SPHERE &&
                  uint32_t(ForceKind::Drop) == FROND_FORCE_DROP && uint32_t(ForceKind::Pulse) == FROND_FORCE_PULSE,
              "ForceKind (engine/sim/forces.h) must match FROND_FORCE_* in shaders/shared.h");
static_assert(kFirstPart == FROND_FIRST_PART && kSecondPart == FROND_SECOND_PART,
              "the parts of a split step (engine/sim/forces.h) must match shaders/shared.h's");
static_assert(kContactYield == FROND_CONTACT_YIELD && kSweepSpacing == FROND_SWEEP_SPACING &&
                  kMaxSweepSteps == FROND_MAX_SWEEP_STEPS && kMaxRainHits == FROND_SIM_RAIN_HITS,
              "the contact's constants (engine/sim/forces.h) must match shaders/shared.h's");
static_assert(sizeof(SimRainHit) == 8);
static_assert(uint32_t(AxisMode::None) == FROND_AXIS_FOLLOWING && uint32_t(AxisMode::Restoration) == FROND_AXIS_RESTORATION &&
                  uint32_t(AxisMode::Oscillation) == FROND_AXIS_OSCILLATION,
              "AxisMode (engine/sim/sim.h) must match FROND_AXIS_* in shaders/shared.h");

glm::vec4 toVec4(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }
glm::quat toQuat(const glm::vec4& v) { return glm::quat(v.w, v.x, v.y, v.z); }

constexpr uint32_t kBindings = FROND_SIM_BINDINGS;
constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
constexpr VkBufferUsageFlags kTransfer = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

// Every variant's segment constants and timing, from the state createSim made for its first
// plant (the plants of a variant share them).
void uploadConstants(const Context& ctx, SimPass& pass, const Stage& stage, std::vector<uint32_t>& constantBase) {
    std::vector<SimSegmentConstants> constants;
    std::vector<SimVariant> variants(stage.variants.size());
    constantBase.assign(stage.variants.size(), UINT32_MAX);
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        const uint32_t v = stage.plants[i].variant;
        if (constantBase[v] != UINT32_MAX) continue;
        constantBase[v] = uint32_t(constants.size());
        const SimState& st = stage.motion.sims[i];
        const Skeleton& skeleton = stage.variants[v].skeleton;
        for (size_t s = 0; s < st.parent.size(); ++s) {
            const Segment& seg = skeleton.segments[s];
            SimSegmentConstants c = {};
            c.parent = st.parent[s];
            c.isLeaf = st.isLeaf[s];
            c.segmentLength = st.length[s];
            c.extent = stage.motion.forces.active ? stage.motion.forces.plants[i].extent[s] : 0.0f;
            c.relativeFrame = toVec4(st.relativeFrame[s]);
            c.relativeOffset = glm::vec4(st.relativeOffset[s], 0.0f);
            c.inverseRigidity = glm::vec4(st.inverseRigidity[s], 0.0f);
            c.restDeflection = glm::vec4(st.restDeflection[s], 0.0f);
            c.frame = toVec4(seg.frame);
            c.origin = glm::vec4(seg.origin, 0.0f);
            c.restGravity = glm::vec4(st.restGravity[s], 0.0f);
            c.windGain = st.windGain[s];
            c.flutterPhase = st.flutterPhase[s];
            c.partRoot = int32_t(s);
            c.firstChild = c.nextSibling = -1;
            if (stage.motion.forces.active) {
                const PlantForces& pf = stage.motion.forces.plants[i];
                c.radius = pf.radius[s];
                c.compliance = pf.compliance[s];
                c.partRoot = pf.partRoot[s];
            }
            constants.push_back(c);
        }
        // Each segment's children in index order, as forces.cpp's childLists walks them.
        std::vector<int32_t> last(st.parent.size(), -1);
        for (size_t s = 1; s < st.parent.size(); ++s) {
            const auto p = size_t(st.parent[s]);
            SimSegmentConstants* base = constants.data() + constantBase[v];
            if (last[p] < 0) base[p].firstChild = int32_t(s);
            else base[size_t(last[p])].nextSibling = int32_t(s);
            last[p] = int32_t(s);
        }
        SimVariant& out = variants[v];
        out.segmentFraction = st.segmentFraction;
        out.gravity = st.gravity;
        out.restorationThreshold = st.restorationThreshold;
        out.restorationStart = st.restorationStart;
        out.restorationWindDrop = st.restorationWindDrop;
        out.flutter = st.flutter;
        for (int k = 0; k < 2; ++k) {
            out.growth[k] = glm::vec4(st.timing[k].growth, 0.0f);
            out.restoreTime[k] = glm::vec4(st.timing[k].restoreTime, 0.0f);
            out.speed[k] = glm::vec4(st.timing[k].speed, 0.0f);
            out.totalTime[k] = glm::vec4(st.timing[k].totalTime, 0.0f);
        }
    }
    constants.resize(std::max<size_t>(constants.size(), 1));
    pass.constants = createBuffer(ctx, constants.size() * sizeof(SimSegmentConstants), kStorage | kTransfer,
                                  MemoryUse::Device);
    uploadBuffer(ctx, pass.commandPool, pass.constants, constants.data(), pass.constants.size);
    pass.variants = createBuffer(ctx, variants.size() * sizeof(SimVariant), kStorage | kTransfer, MemoryUse::Device);
    uploadBuffer(ctx, pass.commandPool, pass.variants, variants.data(), pass.variants.size);
}

// Where each plant's segments and its variant's constants are, and its placement.
std::vector<SimPlant> plantRecords(const Stage& stage, const std::vector<uint32_t>& constantBase) {
    std::vector<SimPlant> plants(std::max<size_t>(stage.plants.size(), 1), SimPlant{});
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        const PlantInstance& p = stage.plants[i];
        plants[i].firstSegment = p.segmentBase;
        plants[i].segmentCount = uint32_t(stage.variants[p.variant].skeleton.segments.size());
        plants[i].firstConstant = constantBase[p.variant];
        plants[i].variant = p.variant;
        plants[i].placement = p.placement;
        if (i < stage.motion.place.size()) plants[i].windPlace = glm::vec4(stage.motion.place[i], 0.0f, 0.0f);
        if (!stage.motion.forces.active) continue;
        const PlantForces& pf = stage.motion.forces.plants[i];
        plants[i].rainForce = glm::vec4(rainForce(stage.motion.forces, i), 0.0f);
        plants[i].maxRadius = pf.maxRadius;
        plants[i].minRadius = pf.minRadius;
    }
    return plants;
}

bool hasRain(const Stage& stage) { return stage.motion.forces.active && stage.motion.forces.def.rain.rate > 0.0f; }

// The slot's SimSteps' winds from those the caller wrote (writePlantForces wrote their record
// ranges). No allocation.
void writeSteps(const SimPass& pass, SimSlot& slot) {
    auto* out = static_cast<SimStep*>(slot.stepInputs.mapped);
    const size_t n = size_t(pass.plantCount) * slot.steps;
    for (size_t i = 0; i < n; ++i) out[i].wind = glm::vec4(glm::vec3(slot.winds[i]), 0.0f);
    // The wind field's scrolls on the stage's own clock (stepStartTime of its step count), in
    // double as plantWind takes them, the same for every plant.
    for (uint32_t k = 0; pass.field.present && k < slot.steps; ++k) {
        const glm::vec2 scroll = windFieldScroll(pass.field, stepStartTime(pass.fieldSteps + pass.flutterSteps + k, pass.dt));
        for (uint32_t p = 0; p < pass.plantCount; ++p)
            out[size_t(p) * slot.steps + k].fieldScroll = glm::vec4(scroll, 0.0f, 0.0f);
    }
    // The parts of a step split at an event (writePlantForces wrote `split`), in the CPU's float
    // arithmetic (stepInParts) and with its followFactor.
    for (size_t i = 0; i < n; ++i) {
        SimStep& st = out[i];
        st.firstDt = st.split > 0.0f ? st.split * pass.dt : pass.dt;
        st.secondDt = st.split > 0.0f ? pass.dt - st.firstDt : 0.0f;
        st.firstAlpha = st.split > 0.0f ? followFactor(st.firstDt, pass.responseTime) : pass.alpha;
        st.secondAlpha = st.split > 0.0f ? followFactor(st.secondDt, pass.responseTime) : 0.0f;
    }
    if (!pass.flutters) return;
    // Flutter's phase per plant and step (and at a split, from the clock the first part left), in
    // double on the CPU as stepSim takes it.
    for (uint32_t p = 0; p < pass.plantCount; ++p) {
        for (uint32_t k = 0; k < slot.steps; ++k) {
            SimStep& st = out[size_t(p) * slot.steps + k];
            const double t = pass.flutterClock + double(pass.flutterSteps + k) * double(pass.dt);
            st.flutterWave = flutterWave(t, pass.flutterOffset[p]);
            if (st.split > 0.0f) st.secondFlutterWave = flutterWave(t + double(st.firstDt), pass.flutterOffset[p]);
        }
    }
}

void writeSlotDescriptors(const Context& ctx, SimPass& pass, SimSlot& slot, const Buffer& output) {
    static_assert(FROND_SIM_BINDING_SEGMENTS == 0 && FROND_SIM_BINDING_STEPS == 1 && FROND_SIM_BINDING_STATE == 2 &&
                  FROND_SIM_BINDING_PLANTS == 3 && FROND_SIM_BINDING_CONSTANTS == 4 &&
                  FROND_SIM_BINDING_VARIANTS == 5 && FROND_SIM_BINDING_FORCES == 6 && FROND_SIM_BINDING_RAIN == 7);
    const VkBuffer buffers[kBindings] = {output.buffer,          slot.stepInputs.buffer,     pass.state.buffer,
                                         pass.plants.buffer,     pass.constants.buffer, pass.variants.buffer,
                                         slot.forces.buffer,     pass.rainHits.buffer};
    slot.descriptors = allocateStorageSet(ctx, pass.descriptorPool, pass.setLayout, buffers);
}

}  // namespace

Status checkSimPass(const Context& ctx) {
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &count, families.data());
    if (ctx.queueFamily >= count || !(families[ctx.queueFamily].queueFlags & VK_QUEUE_COMPUTE_BIT))
        return Error{std::string(ctx.properties.deviceName) + "'s graphics queue cannot run compute shaders"};
    return {};
}

SimPass createSimPass(const Context& ctx, const Stage& stage, std::span<const Buffer> outputs, uint32_t maxSteps) {
    SimPass pass;
    pass.plantCount = uint32_t(stage.plants.size());
    pass.segmentCount = uint32_t(stage.matrices.size());
    pass.maxSteps = std::max(maxSteps, 1u);
    pass.dt = stage.motion.def.dt;
    pass.colliders = stage.motion.forces.active && !stage.motion.forces.def.colliders.empty();
    // As stepSim computes it, on the CPU, so that both paths follow with the same alpha.
    pass.responseTime = stage.motion.def.windResponseTime;
    pass.alpha = followFactor(pass.dt, pass.responseTime);

    VkCommandPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &pass.commandPool));
    createStorageComputePipeline(ctx, sim_comp, sizeof(sim_comp), kBindings, sizeof(SimConstants), pass.setLayout,
                                 pass.layout, pass.pipeline);

    const VkDeviceSize stateBytes = VkDeviceSize(std::max(pass.segmentCount, 1u)) * sizeof(SimSegmentState);
    const VkDeviceSize plantBytes = VkDeviceSize(std::max(pass.plantCount, 1u)) * sizeof(SimPlant);
    const VkDeviceSize rainBytes =
        (hasRain(stage) ? VkDeviceSize(std::max(pass.plantCount, 1u)) * FROND_SIM_RAIN_HITS : 1) * sizeof(SimRainHit);
    const VkDeviceSize stepCount = VkDeviceSize(std::max(pass.plantCount, 1u)) * pass.maxSteps;
    const VkDeviceSize windBytes = stepCount * (sizeof(SimStep) + sizeof(glm::vec4));
    // The state, the plants and their readback, and each slot's winds, before any is allocated
    // (the constants are per segment of the few variants, not of the field).
    requireStorageRange(ctx, stateBytes,
                        "the compute pass over " + std::to_string(pass.plantCount) +
                            " plants (--sim gpu): the states of their " + std::to_string(pass.segmentCount) +
                            " segments");
    requireDeviceMemory(ctx, 2 * (stateBytes + plantBytes + rainBytes) + outputs.size() * windBytes,
                        "the compute pass over " + std::to_string(pass.plantCount) + " plants (" +
                            std::to_string(pass.segmentCount) + " segments, --sim gpu)");
    uploadConstants(ctx, pass, stage, pass.constantBase);
    pass.state = createBuffer(ctx, stateBytes, kStorage | kTransfer, MemoryUse::Device);
    pass.plants = createBuffer(ctx, plantBytes, kStorage | kTransfer, MemoryUse::Device);
    pass.rainHits = createBuffer(ctx, rainBytes, kStorage | kTransfer, MemoryUse::Device);
    pass.readback = createBuffer(ctx, stateBytes + plantBytes + rainBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 MemoryUse::Readback);
    const uint32_t slots = uint32_t(outputs.size());
    pass.descriptorPool = createStoragePool(ctx, slots, kBindings);
    pass.slots.resize(slots);
    for (uint32_t i = 0; i < slots; ++i) {
        pass.slots[i].stepInputs = createBuffer(ctx, stepCount * sizeof(SimStep), kStorage, MemoryUse::Upload);
        pass.slots[i].winds.assign(size_t(stepCount), glm::vec4(0.0f));
        // Only a stage with forces writes records; the others bind one unread record.
        const VkDeviceSize records = stage.motion.forces.active ? FROND_SIM_FORCE_RECORDS : 1;
        pass.slots[i].forces = createBuffer(ctx, records * sizeof(ForceRecord), kStorage, MemoryUse::Upload);
        writeSlotDescriptors(ctx, pass, pass.slots[i], outputs[i]);
    }
    uploadSimState(ctx, pass, stage);
    return pass;
}

void destroySimPass(const Context& ctx, SimPass& pass) {
    if (!pass.pipeline) return;
    VK_CHECK(vkDeviceWaitIdle(ctx.device));
    for (SimSlot& slot : pass.slots) {
        destroyBuffer(ctx, slot.stepInputs);
        destroyBuffer(ctx, slot.forces);
    }
    for (Buffer* b : {&pass.state, &pass.plants, &pass.constants, &pass.variants, &pass.rainHits, &pass.readback})
        destroyBuffer(ctx, *b);
    vkDestroyDescriptorPool(ctx.device, pass.descriptorPool, nullptr);
    destroyStorageComputePipeline(ctx, pass.setLayout, pass.layout, pass.pipeline);
    vkDestroyCommandPool(ctx.device, pass.commandPool, nullptr);
    pass = SimPass{};
}

void uploadSimState(const Context& ctx, SimPass& pass, const Stage& stage) {
    VK_CHECK(vkDeviceWaitIdle(ctx.device));
    std::vector<SimSegmentState> state(std::max(pass.segmentCount, 1u), SimSegmentState{});
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        const SimState& st = stage.motion.sims[i];
        SimSegmentState* out = state.data() + stage.plants[i].segmentBase;
        for (size_t s = 0; s < st.parent.size(); ++s) {
            out[s].deflection = glm::vec4(st.deflection[s], 0.0f);
            out[s].shown = glm::vec4(st.shown[s], 0.0f);
            out[s].timer = glm::vec4(st.timer[s], 0.0f);
            out[s].force = glm::vec4(st.force[s], 0.0f);
            for (int a = 0; a < 3; ++a) out[s].mode[a] = uint32_t(st.mode[s][size_t(a)]);
            out[s].local = toVec4(st.local[s]);
            out[s].worldFrame = toVec4(st.worldFrame[s]);
            out[s].startShown = out[s].shown;
            if (!st.forced) continue;
            out[s].externalForce = glm::vec4(st.external[s], 0.0f);
            out[s].heldExternal = st.heldExternal[s];
            out[s].ride = st.ride[s];
            out[s].contact = st.contact[s];
        }
    }
    uploadBuffer(ctx, pass.commandPool, pass.state, state.data(), pass.state.size);
    std::vector<SimPlant> plants = plantRecords(stage, pass.constantBase);
    std::vector<SimRainHit> hits(size_t(pass.rainHits.size / sizeof(SimRainHit)), SimRainHit{});
    const double dt = double(stage.motion.def.dt), now = stage.motion.time;
    pass.flutterClock = now;  // the next step's start
    pass.flutterSteps = 0;
    pass.fieldSteps = stage.motion.steps;
    pass.field = stage.motion.field;
    pass.fieldLaw = stage.motion.fieldLaw;
    pass.flutters = !stage.motion.sims.empty() && stage.motion.sims[0].flutter != 0.0f;
    pass.flutterOffset.assign(std::max<size_t>(stage.plants.size(), 1), 0.0f);
    for (size_t i = 0; i < stage.plants.size(); ++i) pass.flutterOffset[i] = stage.motion.sims[i].flutterOffset;
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        plants[i].heldWind = stage.motion.sims[i].heldWind;
        plants[i].forced = stage.motion.sims[i].forced ? 1u : 0u;
        if (!stage.motion.forces.active) continue;
        const PlantForces& pf = stage.motion.forces.plants[i];
        // The CPU's last resolve ended the last step: the next sweep starts from its pose.
        plants[i].swept = std::fabs(pf.beforeTime - now) <= 1e-9 * std::max(1.0, now) ? 1u : 0u;
        plants[i].deepest = pf.maxPenetrationAfter / pf.scale;
        plants[i].deepestBefore = pf.maxPenetration / pf.scale;
        plants[i].rainHits = uint32_t(pf.rainHits);
        if (!hasRain(stage)) continue;
        // A drop's age at the last step taken (it landed in the step starting at until - pulse).
        plants[i].hitCount = uint32_t(std::min<size_t>(pf.hits.size(), FROND_SIM_RAIN_HITS));
        for (uint32_t h = 0; h < plants[i].hitCount; ++h) {
            const double landed = pf.hits[h].until - double(kRainPulse);
            const double age = std::round((now - dt - landed) / dt);
            hits[i * FROND_SIM_RAIN_HITS + h] = {pf.hits[h].segment, uint32_t(std::max(0.0, age))};
        }
    }
    uploadBuffer(ctx, pass.commandPool, pass.plants, plants.data(), pass.plants.size);
    uploadBuffer(ctx, pass.commandPool, pass.rainHits, hits.data(), pass.rainHits.size);
}

std::span<SimStep> simSteps(SimPass& pass, uint32_t slotIndex) {
    SimSlot& slot = pass.slots[slotIndex % pass.slots.size()];
    return {static_cast<SimStep*>(slot.stepInputs.mapped), size_t(pass.plantCount) * slot.steps};
}

std::span<ForceRecord> simForceRecords(SimPass& pass, uint32_t slotIndex) {
    SimSlot& slot = pass.slots[slotIndex % pass.slots.size()];
    return {static_cast<ForceRecord*>(slot.forces.mapped), size_t(slot.forces.size / sizeof(ForceRecord))};
}

std::span<glm::vec4> prepareSimFrame(SimPass& pass, uint32_t slotIndex, uint32_t steps) {
    SimSlot& slot = pass.slots[slotIndex % pass.slots.size()];
    slot.steps = std::min(steps, pass.maxSteps);
    slot.prepared = true;
    std::fill_n(static_cast<SimStep*>(slot.stepInputs.mapped), size_t(pass.plantCount) * slot.steps, SimStep{});
    return {slot.winds.data(), size_t(pass.plantCount) * slot.steps};
}

bool recordSimPass(VkCommandBuffer cmd, SimPass& pass, uint32_t slotIndex) {
    if (!pass.pipeline) return false;
    SimSlot& slot = pass.slots[slotIndex % pass.slots.size()];
    if (!slot.prepared) return false;
    slot.prepared = false;
    writeSteps(pass, slot);
    pass.flutterSteps += slot.steps;
    // Before: the previous dispatch's writes of the state (and of this slot's matrices, two
    // frames ago) and the copies of the state must be done and visible; the vertex shader's
    // reads of this slot's matrices by its previous frame must be done (write after read).
    VkMemoryBarrier2 before = {VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    before.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                          VK_PIPELINE_STAGE_2_COPY_BIT;
    before.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT;
    before.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    before.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    VkDependencyInfo dep = {VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &before;
    vkCmdPipelineBarrier2(cmd, &dep);

    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pass.pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pass.layout, 0, 1, &slot.descriptors, 0, nullptr);
    const uint32_t groups = (pass.plantCount + FROND_SIM_GROUP_SIZE - 1) / FROND_SIM_GROUP_SIZE;
    // One dispatch per step (shaders/sim.comp says why), each reading what the one before wrote.
    VkMemoryBarrier2 between = {VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    between.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    between.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    between.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    between.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    // A stage with colliders takes FROND_SWEEP_DISPATCHES more a step, for the sweeps of many
    // sub-steps (shaders/sim.comp, sweepRun); the plants whose sweep has ended return at once.
    const uint32_t chunks = pass.colliders ? FROND_SWEEP_DISPATCHES : 0u;
    for (uint32_t k = 0; k <= slot.steps; ++k) {
        for (uint32_t chunk = 0; chunk <= (k < slot.steps ? chunks : 0u); ++chunk) {
            if (k > 0 || chunk > 0) {
                dep.pMemoryBarriers = &between;
                vkCmdPipelineBarrier2(cmd, &dep);
            }
            SimConstants constants = {slot.steps, k,        pass.plantCount, k == slot.steps ? 1u : 0u,
                                      pass.dt,    pass.alpha, chunk};
            // A zero axis tells the shader there is no field (its z, cells per metre, is never 0).
            constants.fieldSeed = pass.field.present ? pass.fieldLaw.seed : 0u;
            constants.fieldAxis = pass.field.present ? pass.fieldLaw.axis : glm::vec4(0.0f);
            constants.fieldGusts = pass.field.present ? pass.fieldLaw.gusts : glm::vec4(0.0f);
            vkCmdPushConstants(cmd, pass.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(constants), &constants);
            vkCmdDispatch(cmd, groups, 1, 1);
        }
    }

    // After: skin.vert reads the matrices in this submission; a readback copies the state.
    VkMemoryBarrier2 after = {VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    after.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    after.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    after.dstStageMask = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT;
    after.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT;
    dep.pMemoryBarriers = &after;
    vkCmdPipelineBarrier2(cmd, &dep);
    slot.steps = 0;
    return true;
}

void runSimPass(const Context& ctx, SimPass& pass, uint32_t slot) {
    submitOnce(ctx, pass.commandPool, [&](VkCommandBuffer cmd) { recordSimPass(cmd, pass, slot); });
}

namespace {

void copyStateToHost(const Context& ctx, SimPass& pass) {
    VK_CHECK(vkDeviceWaitIdle(ctx.device));
    submitOnce(ctx, pass.commandPool, [&](VkCommandBuffer cmd) {
        // The frames' dispatches wrote the state; the fence waits do not order them with this
        // copy for the device.
        VkMemoryBarrier2 barrier = {VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        barrier.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT;
        barrier.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT;
        barrier.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        barrier.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
        VkDependencyInfo dep = {VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.memoryBarrierCount = 1;
        dep.pMemoryBarriers = &barrier;
        vkCmdPipelineBarrier2(cmd, &dep);
        const VkBufferCopy state = {0, 0, pass.state.size};
        vkCmdCopyBuffer(cmd, pass.state.buffer, pass.readback.buffer, 1, &state);
        const VkBufferCopy plants = {0, pass.state.size, pass.plants.size};
        vkCmdCopyBuffer(cmd, pass.plants.buffer, pass.readback.buffer, 1, &plants);
        const VkBufferCopy rain = {0, pass.state.size + pass.plants.size, pass.rainHits.size};
        vkCmdCopyBuffer(cmd, pass.rainHits.buffer, pass.readback.buffer, 1, &rain);
        barrier.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        barrier.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        barrier.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        barrier.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        vkCmdPipelineBarrier2(cmd, &dep);
    });
}

}  // namespace

void readSimState(const Context& ctx, SimPass& pass, Stage& stage) {
    copyStateToHost(ctx, pass);
    const auto* state = static_cast<const SimSegmentState*>(pass.readback.mapped);
    const auto* plants = reinterpret_cast<const SimPlant*>(static_cast<const char*>(pass.readback.mapped) +
                                                           pass.state.size);
    const auto* hits = reinterpret_cast<const SimRainHit*>(static_cast<const char*>(pass.readback.mapped) +
                                                           pass.state.size + pass.plants.size);
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        SimState& st = stage.motion.sims[i];
        const SimSegmentState* in = state + stage.plants[i].segmentBase;
        for (size_t s = 0; s < st.parent.size(); ++s) {
            st.deflection[s] = glm::vec3(in[s].deflection);
            st.shown[s] = glm::vec3(in[s].shown);
            st.timer[s] = glm::vec3(in[s].timer);
            st.force[s] = glm::vec3(in[s].force);
            for (int a = 0; a < 3; ++a) st.mode[s][size_t(a)] = AxisMode(in[s].mode[a]);
            st.local[s] = toQuat(in[s].local);
            st.chainRotation[s] = st.relativeFrame[s] * st.local[s];
            st.worldFrame[s] = toQuat(in[s].worldFrame);
            if (!st.forced) continue;
            st.heldExternal[s] = in[s].heldExternal;
            st.contact[s] = uint8_t(in[s].contact);
        }
        st.heldWind = plants[i].heldWind;
        st.time = stage.motion.time;
        if (stage.motion.forces.active) {
            PlantForces& pf = stage.motion.forces.plants[i];
            pf.maxPenetration = plants[i].deepestBefore * pf.scale;
            pf.maxPenetrationAfter = plants[i].deepest * pf.scale;
            pf.rainHits = int64_t(plants[i].rainHits);
            std::copy(st.shown.begin(), st.shown.end(), pf.beforeShown.begin());
            pf.beforeTime = plants[i].swept != 0u ? stage.motion.time : -1.0;
            if (!hasRain(stage)) continue;
            // Back to forces.cpp's drops (capacity kMaxRainHits, reserved): each pushes until
            // kRainPulse after the start of the step it landed in.
            pf.hits.clear();
            const double dt = double(stage.motion.def.dt);
            for (uint32_t h = 0; h < plants[i].hitCount; ++h) {
                const SimRainHit& hit = hits[i * FROND_SIM_RAIN_HITS + h];
                const double landed = stage.motion.time - dt * double(1 + hit.age);
                pf.hits.push_back({hit.segment, landed + double(kRainPulse)});
            }
        }
    }
}

}  // namespace frond::gpu
