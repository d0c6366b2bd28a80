// The motion model's definitions, checks and state: validation, the constants createSim derives
// from a SimDef and a skeleton, and the calls into the step. The laws themselves (Algorithms
// 1-3, restoration, oscillation, the forward pass) are written once, in engine/sim/step-inl.h,
// and shared with the batched path.
#include "engine/sim/sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/sim/step.h"

namespace frond {

namespace {

constexpr float kTwoPi = 6.28318530718f;
constexpr double kTwoPiDouble = 6.283185307179586;

// A 32-bit integer hash (the finaliser of MurmurHash3): flutter's phases and clock offsets.
uint32_t hashBits(uint32_t x) {
    x ^= x >> 16;
    x *= 0x85ebca6bu;
    x ^= x >> 13;
    x *= 0xc2b2ae35u;
    x ^= x >> 16;
    return x;
}

Error fieldError(const char* field, const char* rule, double value) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "%s: must be %s, got %g", field, rule, value);
    return Error{buffer};
}

Status validateRigidity(const RigidityDef& def, const char* prefix) {
    char field[64];
    for (int i = 0; i < 3; ++i) {
        std::snprintf(field, sizeof field, "%s.rigidity.%c", prefix, "xyz"[i]);
        if (!(std::isfinite(def.rigidity[i]) && def.rigidity[i] > 0.0f))
            return fieldError(field, "a finite number > 0", def.rigidity[i]);
    }
    if (def.profile == RigidityProfile::Linear && !(std::isfinite(def.rootRatio) && def.rootRatio > 0.0f)) {
        std::snprintf(field, sizeof field, "%s.rootRatio", prefix);
        return fieldError(field, "a finite number > 0", def.rootRatio);
    }
    return {};
}

bool positiveFinite(float v) { return std::isfinite(v) && v > 0.0f; }

AxisTiming axisTiming(const SimDef& def, const RigidityDef& rigidity) {
    AxisTiming timing;
    timing.growth = def.restorationGrowth * rigidity.rigidity;
    // (growth / 2) t^2 + start t = 1 in its cancellation-free form.
    glm::vec3 start(def.restorationStart);
    timing.restoreTime = 2.0f / (start + glm::sqrt(start * start + 2.0f * timing.growth));
    timing.speed = def.oscillationSpeed / glm::sqrt(rigidity.rigidity);
    timing.totalTime = static_cast<float>(def.oscillationCycles) * kTwoPi * timing.speed;
    return timing;
}

// Restoration lasts at most restoreTime, oscillation then totalTime.
float partSettleTime(const SimDef& def, const RigidityDef& rigidity, int axes) {
    AxisTiming timing = axisTiming(def, rigidity);
    float worst = 0.0f;
    for (int a = 0; a < axes; ++a) worst = std::max(worst, timing.restoreTime[a] + timing.totalTime[a]);
    return worst;
}

void copySkeleton(SimState& st, const Skeleton& skeleton, std::span<const Part> parts, const SimDef& def) {
    size_t n = skeleton.segments.size();
    st.parent.resize(n);
    st.isLeaf.assign(n, 0);
    st.relativeFrame.assign(n, glm::quat(1, 0, 0, 0));
    st.relativeOffset.assign(n, glm::vec3(0.0f));
    st.length.resize(n);
    st.inverseRigidity.assign(n, glm::vec3(1.0f));
    float partLength = static_cast<float>(std::max(skeleton.segmentsPerPart, 1));
    for (size_t s = 0; s < n; ++s) {
        const Segment& seg = skeleton.segments[s];
        st.parent[s] = seg.parent;
        st.length[s] = seg.length;
        if (s == 0) continue;
        // The anchor's frame is the identity and its origin zero, whatever the skeleton says.
        const Segment& up = skeleton.segments[static_cast<size_t>(seg.parent)];
        glm::quat parentFrame = seg.parent == 0 ? glm::quat(1, 0, 0, 0) : up.frame;
        glm::vec3 parentOrigin = seg.parent == 0 ? glm::vec3(0.0f) : up.origin;
        st.relativeFrame[s] = glm::normalize(glm::conjugate(parentFrame) * seg.frame);
        st.relativeOffset[s] = glm::conjugate(parentFrame) * (seg.origin - parentOrigin);
        bool leaf = parts[static_cast<size_t>(seg.part)].kind == PartKind::Leaf;
        st.isLeaf[s] = leaf ? 1 : 0;
        // The rigidity at the segment's origin, u its fraction of the part's length, and half of
        // its effect for the first segment. A segment rotates about its origin and carries its
        // whole length and every child with it, so the chain's segment i points the way a
        // continuous part's tangent points at the middle of segment i only if the rotations up
        // to and including i sum the bend over [0, (i + 1/2) L]: each segment takes the cell of
        // length L centred on its origin, the first the half cell inside the part. Taking the
        // segment's middle instead (as before issue 9) overshot every segment by half its own
        // rotation, an error of order 1 / segmentsPerPart: the default plant's stem tip moved
        // 6.5% further at 10 segments than at 20. Departs from the paper, which fixes 20.
        float u = seg.length > 0.0f ? (seg.distanceInPart / seg.length) / partLength : 1.0f;
        float share = seg.indexInPart == 0 ? 0.5f : 1.0f;
        // A part's stiffness scales its rigidity under the same law (a thick grammar branch).
        float stiffness = parts[static_cast<size_t>(seg.part)].stiffness;
        st.inverseRigidity[s] = share / (stiffness * rigidityAt(leaf ? def.leaf : def.stem, u));
        bool last = seg.indexInPart == skeleton.segmentsPerPart - 1;
        PartKind kind = parts[static_cast<size_t>(seg.part)].kind;
        if (last && kind == PartKind::Stem && st.stemTip < 0) st.stemTip = static_cast<int>(s);
        if (last && kind == PartKind::Leaf && st.leafTip < 0) st.leafTip = static_cast<int>(s);
    }
    // The leaf a stem segment carries: every leaf segment's length, summed into each segment
    // below it (parents come before children, so one backward sweep). The paper's wind acts on
    // each segment alone, so a stem with twenty leaves bent exactly as a bare one; here the
    // leaves' catch loads the stem that holds them, in proportion to their length (issue 18,
    // docs/motion-model.md "Leaf load").
    std::vector<float> carried(n, 0.0f);
    for (size_t s = n; s-- > 1;) {
        if (st.isLeaf[s]) carried[s] += st.length[s];
        carried[static_cast<size_t>(st.parent[s])] += carried[s];
    }
    // Each leaf's two flutter phases, from a hash of its part: the same plant flutters the same
    // way every run, and its leaves out of step with each other.
    st.flutterPhase.assign(n, glm::vec4(0.0f));
    for (size_t s = 1; s < n; ++s) {
        if (!st.isLeaf[s]) continue;
        const uint32_t h = hashBits(0x9e3779b9u ^ static_cast<uint32_t>(skeleton.segments[s].part));
        const double p1 = kTwoPiDouble * double(h & 0xffffu) / 65536.0, p2 = kTwoPiDouble * double(h >> 16) / 65536.0;
        st.flutterPhase[s] = glm::vec4(float(std::cos(p1)), float(std::sin(p1)), float(std::cos(p2)), float(std::sin(p2)));
    }
    st.windGain.assign(n, 1.0f);
    for (size_t s = 1; s < n; ++s)
        if (!st.isLeaf[s] && carried[s] > 0.0f) st.windGain[s] = 1.0f + def.leafLoad * carried[s];
}

// Skeleton errors are programming errors of the caller (segmentPlant makes valid ones) but are
// still reported, not asserted, since a scene can supply the part list.
Status validateSkeleton(const Skeleton& skeleton, std::span<const Part> parts) {
    if (skeleton.segments.empty()) return Error{"skeleton: has no anchor segment"};
    for (size_t s = 1; s < skeleton.segments.size(); ++s) {
        const Segment& seg = skeleton.segments[s];
        if (seg.parent < 0 || static_cast<size_t>(seg.parent) >= s)
            return fieldError("skeleton.segment.parent", "an earlier segment", seg.parent);
        if (seg.part < 0 || static_cast<size_t>(seg.part) >= parts.size())
            return fieldError("skeleton.segment.part", "an index into the part list", seg.part);
        if (!(std::isfinite(seg.length) && seg.length >= 0.0f))
            return fieldError("skeleton.segment.length", "a finite number >= 0", seg.length);
    }
    for (size_t p = 0; p < parts.size(); ++p) {
        if (parts[p].kind == PartKind::Static || positiveFinite(parts[p].stiffness)) continue;
        char field[48];
        std::snprintf(field, sizeof field, "parts[%zu].stiffness", p);
        return fieldError(field, "a finite number > 0", parts[p].stiffness);
    }
    return {};
}

}  // namespace

SimDef defaultSimDef() { return SimDef{}; }

const char* simPathName(SimPath path) {
    switch (path) {
    case SimPath::Scalar: return "scalar";
    case SimPath::Batched: return "cpu";
    case SimPath::Compute: return "gpu";
    }
    return "?";
}

bool parseSimPath(const std::string& name, SimPath& out) {
    for (SimPath path : {SimPath::Scalar, SimPath::Batched, SimPath::Compute}) {
        if (name == simPathName(path)) {
            out = path;
            return true;
        }
    }
    return false;
}

Status validateSimDef(const SimDef& def) {
    if (Status s = validateRigidity(def.stem, "sim.stem"); !s) return s;
    if (Status s = validateRigidity(def.leaf, "sim.leaf"); !s) return s;
    if (!(std::isfinite(def.gravity) && def.gravity >= 0.0f))
        return fieldError("sim.gravity", "a finite number >= 0", def.gravity);
    if (!positiveFinite(def.windResponseTime))
        return fieldError("sim.windResponseTime", "a finite number > 0", def.windResponseTime);
    if (!positiveFinite(def.restorationThreshold))
        return fieldError("sim.restorationThreshold", "a finite number > 0", def.restorationThreshold);
    if (!positiveFinite(def.restorationWindDrop))
        return fieldError("sim.restorationWindDrop", "a finite number > 0", def.restorationWindDrop);
    if (!(std::isfinite(def.restorationStart) && def.restorationStart >= 0.0f))
        return fieldError("sim.restorationStart", "a finite number >= 0", def.restorationStart);
    if (!positiveFinite(def.restorationGrowth))
        return fieldError("sim.restorationGrowth", "a finite number > 0", def.restorationGrowth);
    if (!(std::isfinite(def.flutter) && def.flutter >= 0.0f && def.flutter <= 10.0f))
        return fieldError("sim.flutter", "a finite number in 0..10", def.flutter);
    if (!(std::isfinite(def.leafLoad) && def.leafLoad >= 0.0f && def.leafLoad <= 100.0f))
        return fieldError("sim.leafLoad", "a finite number in 0..100", def.leafLoad);
    if (!positiveFinite(def.oscillationSpeed))
        return fieldError("sim.oscillationSpeed", "a finite number > 0", def.oscillationSpeed);
    if (def.oscillationCycles < 1 || def.oscillationCycles > 100)
        return fieldError("sim.oscillationCycles", "an integer in 1..100", def.oscillationCycles);
    if (!(std::isfinite(def.dt) && def.dt > 0.0f && def.dt <= kMaxDt))
        return fieldError("sim.dt", "in (0, 1/30] seconds", def.dt);
    return {};
}

// After a cut the wind stays zero, so no axis enters restoration again: each one restores for
// at most restoreTime and oscillates for totalTime. The followed deflections then close what
// is left of their gaps with time constant windResponseTime; 10 of those leave under 5e-5 of it.
float settleTime(const SimDef& def) {
    float modes = std::max(partSettleTime(def, def.stem, 2), partSettleTime(def, def.leaf, 3));
    return modes + 10.0f * def.windResponseTime;
}

Result<SimState> createSim(const Skeleton& skeleton, std::span<const Part> parts, const SimDef& def) {
    if (Status s = validateSimDef(def); !s) return Error{s.error()};
    if (Status s = validateSkeleton(skeleton, parts); !s) return Error{s.error()};
    SimState st;
    copySkeleton(st, skeleton, parts, def);
    size_t n = st.parent.size();
    st.timing[0] = axisTiming(def, def.stem);
    st.timing[1] = axisTiming(def, def.leaf);
    st.segmentFraction = 1.0f / static_cast<float>(std::max(skeleton.segmentsPerPart, 1));
    st.gravity = def.gravity;
    st.windResponseTime = def.windResponseTime;
    st.restorationThreshold = def.restorationThreshold * st.segmentFraction;
    st.restorationStart = def.restorationStart;
    st.restorationWindDrop = def.restorationWindDrop;
    st.flutter = def.flutter;
    setFlutterClock(st, 0);
    st.restDeflection.assign(n, glm::vec3(0.0f));
    st.local.assign(n, glm::quat(1, 0, 0, 0));
    st.mode.assign(n, {AxisMode::None, AxisMode::None, AxisMode::None});
    st.timer.assign(n, glm::vec3(0.0f));
    st.force.assign(n, glm::vec3(0.0f));
    st.worldFrame.assign(n, glm::quat(1, 0, 0, 0));

    st.chainRotation.assign(n, glm::quat(1, 0, 0, 0));
    st.restGravity.assign(n, glm::vec3(0.0f));
    kernel::restShape(st);  // the rest shape (2.3): gravity and rigidity alone
    st.deflection = st.restDeflection;
    st.shown = st.restDeflection;
    return st;
}

StepConstants stepConstants(const SimState& st) {
    StepConstants k;
    for (int kind = 0; kind < 2; ++kind) {
        const AxisTiming& t = st.timing[kind];
        for (int i = 0; i < 3; ++i) {
            k.growth[kind][i] = t.growth[i];
            k.restoreTime[kind][i] = t.restoreTime[i];
            k.speed[kind][i] = t.speed[i];
            k.totalTime[kind][i] = t.totalTime[i];
        }
    }
    k.segmentFraction = st.segmentFraction;
    k.gravity = st.gravity;
    k.restorationThreshold = st.restorationThreshold;
    k.restorationStart = st.restorationStart;
    k.restorationWindDrop = st.restorationWindDrop;
    k.flutter = st.flutter;
    return k;
}

// One step in two passes (engine/sim/step-inl.h derives them), with W_s = D_s F_s the segment's
// current frame (D_s as in skin.h's computeSegmentMatrices) and C_s = F_parent^-1 F_s its
// constant rest frame relative to its parent, so that D_parent F_s = W_parent C_s: every segment
// from the frames of the previous step, then W_s = W_parent (C_s q_s) parents before children.
// The rest shape stays a fixed point: at rest the previous trackers are the rest trackers
// createSim used.
bool stepSim(SimState& st, glm::vec3 wind, float dt) {
    if (!(std::isfinite(wind.x) && std::isfinite(wind.y) && std::isfinite(wind.z))) return false;
    if (!(std::isfinite(dt) && dt > 0.0f && dt <= kMaxDt)) return false;
    kernel::stepPlant(st, wind, dt, followFactor(dt, st.windResponseTime));
    st.time += static_cast<double>(dt);
    return true;
}

// A plant's clock offset: up to 60 s, so that its flutter is unrelated to its neighbours'.
void setFlutterClock(SimState& st, uint32_t plant) {
    st.flutterOffset = 60.0f * float(hashBits(plant * 0x27d4eb2fu + 0x165667b1u) >> 8) / 16777216.0f;
}

glm::vec4 flutterWave(double time, float offset) {
    const double t = time + double(offset);
    double a[2];
    for (int k = 0; k < 2; ++k) {
        const double cycles = t * kFlutterHz[k];
        a[k] = kTwoPiDouble * (cycles - std::floor(cycles));
    }
    return glm::vec4(float(std::sin(a[0])), float(std::cos(a[0])), float(std::sin(a[1])), float(std::cos(a[1])));
}

void enableForces(SimState& st) {
    const size_t n = st.parent.size();
    st.forced = true;
    st.external.assign(n, glm::vec3(0.0f));
    st.heldExternal.assign(n, 0.0f);
    st.ride.assign(n, 0);
    st.contact.assign(n, 0);
}

glm::quat deflectionRotation(glm::vec3 c) { return kernel::deflectionRotation(c); }

glm::vec2 deflectionToward(glm::vec3 direction) { return kernel::deflectionToward(direction); }

// p_s = p_parent + D_parent (o_s - o_parent) = p_parent + W_parent (F_parent^-1 (o_s - o_parent))
// summed up the chain (the anchor has p = o = 0, skin.h); tip = p_s + W_s (0, 0, L).
glm::vec3 segmentTipPosition(const SimState& st, int segment) {
    size_t s = static_cast<size_t>(segment);
    glm::vec3 position = st.worldFrame[s] * glm::vec3(0.0f, 0.0f, st.length[s]);
    for (size_t k = s; k > 0; k = static_cast<size_t>(st.parent[k])) {
        position += st.worldFrame[static_cast<size_t>(st.parent[k])] * st.relativeOffset[k];
    }
    return position;
}

glm::vec3 segmentNormal(const SimState& st, int segment) {
    return glm::normalize(st.worldFrame[static_cast<size_t>(segment)] * glm::vec3(0.0f, 1.0f, 0.0f));
}

ModeCounts countModes(const SimState& st) {
    ModeCounts counts;
    for (const auto& modes : st.mode) {
        for (AxisMode m : modes) {
            counts.restoring += m == AxisMode::Restoration ? 1 : 0;
            counts.oscillating += m == AxisMode::Oscillation ? 1 : 0;
        }
    }
    return counts;
}

}  // namespace frond
