// The batched path's storage (batch.h): the lanes' layout, loading and storing plants, and the
// calls into the step's kernels (engine/sim/step.cpp), which hold every law of the model.
#include "engine/sim/batch.h"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace frond {

using namespace sim_layout;

namespace {

float* stateAt(SimBatch& b, size_t segment, size_t field) {
    return b.state.data() + (segment * kStateFloats + field) * b.width;
}
const float* stateAt(const SimBatch& b, size_t segment, size_t field) {
    return b.state.data() + (segment * kStateFloats + field) * b.width;
}
float* forceAt(SimBatch& b, size_t segment, size_t field) {
    return b.forces.data() + (segment * kForceFloats + field) * b.width;
}
const float* forceAt(const SimBatch& b, size_t segment, size_t field) {
    return b.forces.data() + (segment * kForceFloats + field) * b.width;
}

void putQuat(float* c, const glm::quat& q) {
    c[0] = q.w;
    c[1] = q.x;
    c[2] = q.y;
    c[3] = q.z;
}

// A one-lane batch made kBatchLanes wide: the new lanes hold lane 0's state (a valid one to
// step, as createBatch fills its lanes with the prototype's), no forces and the identity
// placement, so that a plant loaded into one of them is exactly what loadLane copied.
void widen(SimBatch& b) {
    assert(b.width == 1);
    auto spread = [&](std::vector<float>& rows, bool copy) {
        std::vector<float> wide(rows.size() * kBatchLanes, 0.0f);
        for (size_t r = 0; r < rows.size(); ++r)
            std::fill_n(wide.begin() + std::ptrdiff_t(r * kBatchLanes), copy ? kBatchLanes : 1, rows[r]);
        rows = std::move(wide);
    };
    spread(b.state, true);
    spread(b.scratch, true);
    spread(b.placement, false);
    spread(b.forces, false);
    std::fill(b.heldWind + 1, b.heldWind + kBatchLanes, b.heldWind[0]);
    std::fill(b.time + 1, b.time + kBatchLanes, b.time[0]);
    std::fill(b.flutterOffset + 1, b.flutterOffset + kBatchLanes, b.flutterOffset[0]);
    b.width = kBatchLanes;
    for (uint32_t l = 1; l < kBatchLanes; ++l) setLanePlacement(b, l, glm::mat4(1.0f));
}

void fitLane(SimBatch& b, uint32_t lane) {
    assert(lane < kBatchLanes);
    if (lane >= b.width) widen(b);
}

}  // namespace

BatchVariant createBatchVariant(const SimState& proto, const Skeleton* skeleton) {
    BatchVariant v;
    v.segments = proto.parent.size();
    assert(!skeleton || skeleton->segments.size() == v.segments);
    v.parent = proto.parent;
    v.parent[0] = 0;
    v.isLeaf = proto.isLeaf;
    v.constants.assign(v.segments * kVariantFloats, 0.0f);
    // The rest frames F_s and origins o_s; the anchor's are the identity and zero, as createSim
    // takes them. Without the skeleton: F_s = F_parent C_s, o_s = o_parent + F_parent offset_s.
    std::vector<glm::quat> frame(v.segments, glm::quat(1, 0, 0, 0));
    std::vector<glm::vec3> origin(v.segments, glm::vec3(0.0f));
    for (size_t s = 1; s < v.segments; ++s) {
        const size_t p = size_t(proto.parent[s]);
        if (skeleton) {
            frame[s] = skeleton->segments[s].frame;
            origin[s] = skeleton->segments[s].origin;
        } else {
            frame[s] = glm::normalize(frame[p] * proto.relativeFrame[s]);
            origin[s] = origin[p] + frame[p] * proto.relativeOffset[s];
        }
    }
    for (size_t s = 0; s < v.segments; ++s) {
        float* c = v.constants.data() + s * kVariantFloats;
        putQuat(c + kRelativeFrame, proto.relativeFrame[s]);
        putQuat(c + kFrameConjugate, glm::conjugate(frame[s]));
        for (int i = 0; i < 3; ++i) {
            c[kInverseRigidity + size_t(i)] = proto.inverseRigidity[s][i];
            c[kRest + size_t(i)] = proto.restDeflection[s][i];
            c[kRelativeOffset + size_t(i)] = proto.relativeOffset[s][i];
            c[kOrigin + size_t(i)] = origin[s][i];
            c[kRestGravity + size_t(i)] = proto.restGravity[s][i];
        }
        c[kWindGain] = proto.windGain[s];
        for (int i = 0; i < 4; ++i) c[kFlutterPhase + size_t(i)] = proto.flutterPhase[s][i];
    }
    v.law = stepConstants(proto);
    v.windResponseTime = proto.windResponseTime;
    return v;
}

SimBatch createBatch(std::shared_ptr<const BatchVariant> variant, const SimState& prototype, uint32_t lanes) {
    assert(lanes >= 1 && lanes <= kBatchLanes);
    SimBatch b;
    b.variant = std::move(variant);
    b.lanes = lanes;
    b.width = lanes == 1 ? 1 : kBatchLanes;
    b.state.assign(b.variant->segments * kStateFloats * b.width, 0.0f);
    b.scratch.assign(b.variant->segments * kScratchFloats * b.width, 0.0f);
    b.placement.assign(12 * b.width, 0.0f);
    for (uint32_t l = 0; l < b.width; ++l) {
        loadLane(b, l, prototype);
        setLanePlacement(b, l, glm::mat4(1.0f));
    }
    return b;
}

void setLanePlacement(SimBatch& b, uint32_t lane, const glm::mat4& placement) {
    fitLane(b, lane);
    for (size_t i = 0; i < 3; ++i)
        for (size_t k = 0; k < 4; ++k) b.placement[(i * 4 + k) * b.width + lane] = placement[int(k)][int(i)];
}

void loadLane(SimBatch& b, uint32_t lane, const SimState& st) {
    fitLane(b, lane);
    for (size_t s = 0; s < b.variant->segments; ++s) {
        for (int i = 0; i < 3; ++i) {
            const size_t a = size_t(i);
            stateAt(b, s, kDeflection + a)[lane] = st.deflection[s][i];
            stateAt(b, s, kShown + a)[lane] = st.shown[s][i];
            stateAt(b, s, kTimer + a)[lane] = st.timer[s][i];
            stateAt(b, s, kForce + a)[lane] = st.force[s][i];
            stateAt(b, s, kMode + a)[lane] = float(int(st.mode[s][a]));
        }
        const glm::quat& w = st.worldFrame[s];
        stateAt(b, s, kFrame)[lane] = w.w;
        stateAt(b, s, kFrame + 1)[lane] = w.x;
        stateAt(b, s, kFrame + 2)[lane] = w.y;
        stateAt(b, s, kFrame + 3)[lane] = w.z;
        // The tracker the next step reads, as the forward pass would have left it (step.cpp).
        const glm::quat t = s == 0 ? w : kernel::tracker(st.worldFrame[size_t(st.parent[s])], st.relativeFrame[s]);
        float* tracker = b.scratch.data() + (s * kScratchFloats + kTracker) * b.width + lane;
        tracker[0] = t.w;
        tracker[b.width] = t.x;
        tracker[2 * b.width] = t.y;
        tracker[3 * b.width] = t.z;
    }
    b.heldWind[lane] = st.heldWind;
    b.time[lane] = st.time;
    b.flutterOffset[lane] = st.flutterOffset;
    if (!st.forced) return;
    loadLaneForces(b, lane, st);
    for (size_t s = 0; s < b.variant->segments; ++s) {
        forceAt(b, s, kContact)[lane] = float(st.contact[s]);
        forceAt(b, s, kHeldExternal)[lane] = st.heldExternal[s];
    }
}

void loadLaneForces(SimBatch& b, uint32_t lane, const SimState& st) {
    fitLane(b, lane);
    if (b.forces.empty()) b.forces.assign(b.variant->segments * kForceFloats * b.width, 0.0f);
    for (size_t s = 0; s < b.variant->segments; ++s) {
        for (size_t i = 0; i < 3; ++i) forceAt(b, s, kExternal + i)[lane] = st.external[s][int(i)];
        forceAt(b, s, kRide)[lane] = float(st.ride[s]);
    }
}

void storeLane(const SimBatch& b, uint32_t lane, SimState& st) {
    for (size_t s = 0; s < b.variant->segments; ++s) {
        for (int i = 0; i < 3; ++i) {
            const size_t a = size_t(i);
            st.deflection[s][i] = stateAt(b, s, kDeflection + a)[lane];
            st.shown[s][i] = stateAt(b, s, kShown + a)[lane];
            st.timer[s][i] = stateAt(b, s, kTimer + a)[lane];
            st.force[s][i] = stateAt(b, s, kForce + a)[lane];
            st.mode[s][a] = AxisMode(int(stateAt(b, s, kMode + a)[lane]));
        }
        st.worldFrame[s] = glm::quat(stateAt(b, s, kFrame)[lane], stateAt(b, s, kFrame + 1)[lane],
                                     stateAt(b, s, kFrame + 2)[lane], stateAt(b, s, kFrame + 3)[lane]);
    }
    // What stepSim would have left in its outputs, from the shown deflection.
    kernel::localRotations(st);
    st.heldWind = b.heldWind[lane];
    st.time = b.time[lane];
    if (!st.forced || b.forces.empty()) return;
    for (size_t s = 0; s < b.variant->segments; ++s) {
        st.contact[s] = uint8_t(forceAt(b, s, kContact)[lane] > 0.0f);
        st.heldExternal[s] = forceAt(b, s, kHeldExternal)[lane];
    }
}

int stepBatch(SimBatch& b, std::span<const glm::vec3> winds, float dt) {
    assert(winds.size() >= b.lanes);
    if (!(std::isfinite(dt) && dt > 0.0f && dt <= kMaxDt)) return 0;
    for (uint32_t l = 0; l < b.lanes; ++l) {
        const glm::vec3 w = winds[l];
        if (!(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z))) return int(l);
    }
    alignas(64) float wind[3 * kBatchLanes] = {};
    alignas(64) float wave[4 * kBatchLanes] = {};
    const bool flutters = b.variant->law.flutter != 0.0f;
    for (uint32_t l = 0; l < b.lanes; ++l) {
        for (int i = 0; i < 3; ++i) wind[size_t(i) * b.width + l] = winds[l][i];
        if (!flutters) continue;
        const glm::vec4 w = flutterWave(b.time[l], b.flutterOffset[l]);
        for (int i = 0; i < 4; ++i) wave[size_t(i) * b.width + l] = w[i];
    }
    for (uint32_t l = 0; l < b.lanes; ++l) b.time[l] += double(dt);
    const StepArgs args{b.variant.get(), b.state.data(), b.scratch.data(), wind, wave, b.heldWind,
                        b.forces.empty() ? nullptr : b.forces.data(), b.lanes, b.width,
                        followFactor(dt, b.variant->windResponseTime), dt};
    kernel::stepLanes(args);
    return -1;
}

void batchMatrices(SimBatch& b, std::span<float* const> out) {
    assert(out.size() >= b.lanes);
    const MatrixArgs args{b.variant.get(), b.state.data(), b.scratch.data(), b.placement.data(), out.data(),
                          b.lanes, b.width};
    kernel::matrixLanes(args);
}

ModeCounts countBatchModes(const SimBatch& b) {
    ModeCounts counts;
    for (size_t s = 0; s < b.variant->segments; ++s) {
        for (size_t a = 0; a < 3; ++a) {
            const float* mode = stateAt(b, s, kMode + a);
            for (uint32_t l = 0; l < b.lanes; ++l) {
                counts.restoring += mode[l] == 1.0f ? 1 : 0;
                counts.oscillating += mode[l] == 2.0f ? 1 : 0;
            }
        }
    }
    return counts;
}

PlantStepper::PlantStepper(SimState& state, SimPath path) : state_(&state), path_(path) {
    if (path_ != SimPath::Batched) return;
    batch_ = createBatch(std::make_shared<const BatchVariant>(createBatchVariant(state)), state, 1);
}

bool PlantStepper::step(glm::vec3 wind, float dt) {
    if (path_ != SimPath::Batched) return stepSim(*state_, wind, dt);
    if (state_->forced) loadLaneForces(batch_, 0, *state_);
    batch_.time[0] = state_->time;  // the state's clock, which a trace may have set
    if (stepBatch(batch_, std::span<const glm::vec3>(&wind, 1), dt) >= 0) return false;
    storeLane(batch_, 0, *state_);  // its time advanced by the step, as stepSim's
    return true;
}

void PlantStepper::reload() {
    if (path_ == SimPath::Batched) loadLane(batch_, 0, *state_);
}

const char* batchTargetName() { return kernel::targetName(); }

namespace {
std::string lowerName(int64_t target) {
    std::string name = kernel::targetName(target);
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return name;
}
}  // namespace

std::vector<std::string> simdTargetNames() {
    std::vector<std::string> names;
    for (int64_t target : kernel::availableTargets()) names.push_back(lowerName(target));
    return names;
}

Status chooseSimdTarget(const std::string& name) {
    if (name == "best") {
        kernel::restrictTargets(0);
        return {};
    }
    std::string choices = "best";
    for (int64_t target : kernel::availableTargets()) {
        if (lowerName(target) == name) {
            kernel::restrictTargets(target);
            return {};
        }
        choices += ", " + lowerName(target);
    }
    return Error{"--simd: this CPU and build run " + choices + "; got " + name};
}

}  // namespace frond
