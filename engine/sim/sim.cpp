// The motion model's step: Algorithms 1-3 of the paper per segment, the restoration and
// oscillation modes of section 4 per segment and per axis, then one forward pass of the frames.
// The per-segment helpers are forced inline: the step is a tight loop over a few hundred
// segments and a call per segment costs spills of the whole quaternion state.
#include "engine/sim/sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace frond {

namespace {

constexpr float kTwoPi = 6.28318530718f;

// Algorithm 2 (pitch and yaw) in chord coordinates. The rotation from the target axis (local +z)
// to the rotated target v is the half-way quaternion q = normalize(|v| + v.z, z x v), whose
// vector part (-v.y, v.x, 0) / N with N = sqrt(2 |v| (|v| + v.z)) is the normalised cross
// product times sin(rho / 2); rho = acos(z . v / |v|) as the paper has it, without the acos.
// A target pointing straight back (|v| + v.z ~ 0) has no defined axis: no rotation.
glm::vec2 pitchYawTarget(glm::vec3 rotatedTarget) {
    float len = glm::length(rotatedTarget);
    float h = len + rotatedTarget.z;
    if (!(h > 1e-6f * len)) return glm::vec2(0.0f);
    float scale = 2.0f / std::sqrt(2.0f * len * h);
    return glm::vec2(rotatedTarget.x, rotatedTarget.y) * scale;
}

// Algorithm 3 (roll, leaves only): drop the wind's z; the target axis is the surface normal
// (+y) when the effective wind has a positive y, else -y; the rotation takes it toward
// target + wind, about local z. With sigma = +-1 the half-way quaternion's z part is
// -sigma u.x / N, and sigma u.y = 1 + |w.y| > 0 keeps N away from zero.
float rollTarget(glm::vec3 scaledWind) {
    float sigma = scaledWind.y > 0.0f ? 1.0f : -1.0f;
    glm::vec2 u(scaledWind.x, sigma + scaledWind.y);
    float len = glm::length(u);
    float n = std::sqrt(2.0f * len * (len + sigma * u.y));
    return -2.0f * sigma * u.x / n;
}

// One Newton step toward unit length, q (3 - |q|^2) / 2: exact to float rounding for the
// near-unit products here, and without the sqrt and division that would lengthen the chain of
// dependent work from parent to child.
glm::quat renormalise(glm::quat q) {
    float n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    return q * (1.5f - 0.5f * n2);
}

// Local rotation from chord deflections: the pitch/yaw quaternion times the roll quaternion
// (3.1.3), renormalised. Deflections beyond a half turn are clamped to keep w real.
inline __attribute__((always_inline)) glm::quat rotationFromDeflection(glm::vec3 c) {
    glm::vec2 swing(c.x, c.y);
    float swing2 = glm::dot(swing, swing);
    if (swing2 > 4.0f) {
        swing *= 2.0f / std::sqrt(swing2);
        swing2 = 4.0f;
    }
    float roll = std::clamp(c.z, -2.0f, 2.0f);
    // (w1, x1, y1, 0) * (w2, 0, 0, z2) written out.
    float w1 = std::sqrt(std::max(0.0f, 1.0f - 0.25f * swing2)), x1 = -0.5f * swing.y, y1 = 0.5f * swing.x;
    float w2 = std::sqrt(std::max(0.0f, 1.0f - 0.25f * roll * roll)), z2 = 0.5f * roll;
    return renormalise(glm::quat(w1 * w2, x1 * w2 + y1 * z2, y1 * w2 - x1 * z2, w1 * z2));
}

struct Targets {
    glm::vec3 deflection{0.0f};
    glm::vec3 effectiveWind{0.0f};
};

// Algorithm 1 and the targets of Algorithms 2 and 3 for segment s, whose tracker (its rest
// frame carried by the parents' accumulated rotation) is `tracker`.
//
// Effective wind: w_local = tracker^-1 * wind, divided by the rigidity per axis. Gravity enters
// the same way (2.3) and bends through pitch and yaw only, not roll. The target axis is
// (0, 0, L/2) to the segment's middle; the rotated target is that plus the effective force
// scaled by (L/2) * f, f = L / part length. frond departs from the paper in the factor f, which
// keeps the bend of a whole part independent of the segment count (docs/motion-model.md).
// After dividing by L/2: v = (0, 0, 1) + f * (effectiveWind + effectiveGravity).
// tracker^-1 * v is R^T v with R the tracker's matrix; gravity (0, -g, 0) needs only R's row 1.
// Gravity (0, -g, 0) through a tracker whose matrix is r, divided by the rigidity: R^T g needs
// only R's row 1.
inline __attribute__((always_inline)) glm::vec3 effectiveGravity(const glm::mat3& r, float gravity,
                                                                 glm::vec3 invRigidity) {
    return glm::vec3(r[0].y, r[1].y, r[2].y) * (-gravity) * invRigidity;
}

// A segment that rides a push (SimState::ride) takes gravity through its rest tracker instead.
inline __attribute__((always_inline)) Targets computeTargets(const SimState& st, size_t s, const glm::quat& tracker,
                                                             glm::vec3 wind, float gravity, bool ride = false) {
    glm::mat3 r = glm::mat3_cast(tracker);
    glm::vec3 invRigidity = st.inverseRigidity[s];
    Targets t;
    t.effectiveWind = glm::vec3(glm::dot(r[0], wind), glm::dot(r[1], wind), glm::dot(r[2], wind)) * invRigidity;
    const glm::vec3 gravityForce = ride ? st.restGravity[s] : effectiveGravity(r, gravity, invRigidity);
    float f = st.segmentFraction;
    glm::vec3 rotatedTarget = glm::vec3(0.0f, 0.0f, 1.0f) + f * (t.effectiveWind + gravityForce);
    glm::vec2 swing = pitchYawTarget(rotatedTarget);
    float roll = st.isLeaf[s] ? rollTarget(f * t.effectiveWind) : 0.0f;
    t.deflection = glm::vec3(swing, roll);
    return t;
}

// The paper's damped cosine oF = (rF - t rF / T) cos(t / speed) read as the axis's angular
// velocity; its integral from the switch is the offset from the followed deflection:
//   rF w [(1 - t/T) sin(t/w) + (w/T)(1 - cos(t/w))],
// zero with zero velocity at t = T because T is a whole number of periods 2 pi w.
float oscillationOffset(float rF, float t, float speed, float totalTime) {
    float phase = t / speed;
    return rF * speed * ((1.0f - t / totalTime) * std::sin(phase) + (speed / totalTime) * (1.0f - std::cos(phase)));
}

struct AxisConstants {
    float threshold, start, growth, restoreTime, speed, totalTime, alpha;
};

// Restoration mode (4.1) for one axis. The restoration speed starts at start * |d0| (d0 the
// deflection the previous wind left, so it scales with that wind) and grows linearly:
//   speed(t) = |d0| (start + growth t),  growth = restorationGrowth * rigidity.
// Moving by its exact integral each step keeps it independent of dt; the step in which the
// deflection reaches the target is split at the crossing time tc, the root of
//   (growth / 2) tc^2 + (start + growth t) tc = remaining / |d0|,
// and the rest of the step is spent in oscillation mode with rF = the speed at tc (4.2).
// A still target is reached at restoreTime. A target that the parents' motion carries away is
// not chased for longer: at restoreTime the axis oscillates anyway and its followed deflection
// closes the rest of the gap, which bounds the settle time.
float restoreAxis(AxisMode& mode, float& base, float& timer, float& force, float target,
                  const AxisConstants& k, float dt) {
    float d0 = std::fabs(force);
    float sign = force >= 0.0f ? 1.0f : -1.0f;
    float remaining = (target - base) * sign;
    float speed = k.start + k.growth * timer;
    if (remaining <= 0.0f) {  // the target moved past the segment: it has reached it
        force = sign * d0 * speed;
        mode = AxisMode::Oscillation;
        timer = 0.0f;
        return base;
    }
    float span = std::clamp(k.restoreTime - timer, 0.0f, dt);
    float move = d0 * span * (speed + 0.5f * k.growth * span);
    if (move < remaining && span == dt && timer + dt < k.restoreTime) {
        base += sign * move;
        timer += dt;
        return base;
    }
    float tc = span;
    if (move >= remaining) {
        float q = remaining / d0;
        tc = std::min(2.0f * q / (speed + std::sqrt(speed * speed + 2.0f * k.growth * q)), span);
        base = target;
    } else {
        base += sign * move;
    }
    force = sign * d0 * (speed + k.growth * tc);
    mode = AxisMode::Oscillation;
    timer = std::max(dt - tc, 0.0f);
    return base + oscillationOffset(force, timer, k.speed, k.totalTime);
}

// One axis of one segment; returns the deflection to show. Outside restoration the followed
// deflection `base` approaches the target exponentially, base += (target - base) alpha with
// alpha = 1 - exp(-dt / windResponseTime), exact for a still target at any dt. Restoration
// starts in the step where the wind dropped (windDropped) for the axes whose target now lies
// toward rest by more than the threshold, from what is shown, so the motion stays continuous.
// Targets that move because the parents move are only followed: a parent's swing must not
// restart its children, or restoration would cascade down the chain without end.
float updateAxis(AxisMode& mode, float& base, float& timer, float& force, float target, float rest,
                 const AxisConstants& k, float dt, bool windDropped) {
    if (mode != AxisMode::Restoration) {
        float gap = target - base;
        if (windDropped && std::fabs(gap) > k.threshold && gap * (base - rest) < 0.0f) {
            float shown = mode == AxisMode::Oscillation ? base + oscillationOffset(force, timer, k.speed, k.totalTime)
                                                        : base;
            float d0 = target - shown;
            base = shown;
            force = d0 < 0.0f ? -std::max(-d0, k.threshold) : std::max(d0, k.threshold);
            timer = 0.0f;
            mode = AxisMode::Restoration;
            return restoreAxis(mode, base, timer, force, target, k, dt);
        }
        base += gap * k.alpha;
        if (mode == AxisMode::None) return base;
        timer += dt;
        if (timer >= k.totalTime) {
            mode = AxisMode::None;
            timer = 0.0f;
            force = 0.0f;
            return base;
        }
        return base + oscillationOffset(force, timer, k.speed, k.totalTime);
    }
    return restoreAxis(mode, base, timer, force, target, k, dt);
}

std::optional<Error> fieldError(const char* field, const char* rule, double value) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "%s: must be %s, got %g", field, rule, value);
    return Error{buffer};
}

std::optional<Error> validateRigidity(const RigidityDef& def, const char* prefix) {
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
    return std::nullopt;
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
}

// Skeleton errors are programming errors of the caller (segmentPlant makes valid ones) but are
// still reported, not asserted, since a scene can supply the part list.
std::optional<Error> validateSkeleton(const Skeleton& skeleton, std::span<const Part> parts) {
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
    return std::nullopt;
}

// Restoration mode "is activated when an external force (such as wind) is cut off" (4.1) or
// reduced. heldWind is the wind magnitude the plant is following: it rises with the wind at
// once and falls with the plant's response time; a wind that falls faster than that, by more
// than restorationWindDrop, is a drop. Judged on the magnitude over time rather than per
// step, the same gust is a drop or not at every dt.
bool detectWindDrop(SimState& st, float windMagnitude, float alpha) {
    float held = st.heldWind + (windMagnitude - st.heldWind) * alpha;
    held = std::max(held, windMagnitude);
    bool dropped = held - windMagnitude > st.restorationWindDrop;
    st.heldWind = dropped ? windMagnitude : held;
    return dropped;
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

std::optional<Error> validateSimDef(const SimDef& def) {
    if (auto e = validateRigidity(def.stem, "sim.stem")) return e;
    if (auto e = validateRigidity(def.leaf, "sim.leaf")) return e;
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
    if (!positiveFinite(def.oscillationSpeed))
        return fieldError("sim.oscillationSpeed", "a finite number > 0", def.oscillationSpeed);
    if (def.oscillationCycles < 1 || def.oscillationCycles > 100)
        return fieldError("sim.oscillationCycles", "an integer in 1..100", def.oscillationCycles);
    if (!(std::isfinite(def.dt) && def.dt > 0.0f && def.dt <= kMaxDt))
        return fieldError("sim.dt", "in (0, 1/30] seconds", def.dt);
    return std::nullopt;
}

// After a cut the wind stays zero, so no axis enters restoration again: each one restores for
// at most restoreTime and oscillates for totalTime. The followed deflections then close what
// is left of their gaps with time constant windResponseTime; 10 of those leave under 5e-5 of it.
float settleTime(const SimDef& def) {
    float modes = std::max(partSettleTime(def, def.stem, 2), partSettleTime(def, def.leaf, 3));
    return modes + 10.0f * def.windResponseTime;
}

Result<SimState> createSim(const Skeleton& skeleton, std::span<const Part> parts, const SimDef& def) {
    if (auto e = validateSimDef(def)) return *e;
    if (auto e = validateSkeleton(skeleton, parts)) return *e;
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
    st.restDeflection.assign(n, glm::vec3(0.0f));
    st.local.assign(n, glm::quat(1, 0, 0, 0));
    st.mode.assign(n, {AxisMode::None, AxisMode::None, AxisMode::None});
    st.timer.assign(n, glm::vec3(0.0f));
    st.force.assign(n, glm::vec3(0.0f));
    st.worldFrame.assign(n, glm::quat(1, 0, 0, 0));

    // The rest shape (2.3): the same forward pass as stepSim with no wind, each segment taking
    // its target at once. Parents come first, so each tracker already carries the parents' droop.
    st.chainRotation.assign(n, glm::quat(1, 0, 0, 0));
    st.restGravity.assign(n, glm::vec3(0.0f));
    for (size_t s = 1; s < n; ++s) {
        const glm::quat& parentFrame = st.worldFrame[static_cast<size_t>(st.parent[s])];
        const glm::quat tracker = parentFrame * st.relativeFrame[s];
        st.restGravity[s] = effectiveGravity(glm::mat3_cast(tracker), st.gravity, st.inverseRigidity[s]);
        Targets t = computeTargets(st, s, tracker, glm::vec3(0.0f), st.gravity);
        st.restDeflection[s] = t.deflection;
        st.local[s] = rotationFromDeflection(t.deflection);
        st.chainRotation[s] = st.relativeFrame[s] * st.local[s];
        st.worldFrame[s] = renormalise(parentFrame * st.chainRotation[s]);
    }
    st.deflection = st.restDeflection;
    st.shown = st.restDeflection;
    return st;
}

// One step in two passes, with W_s = D_s F_s the segment's current frame (D_s as in skin.h's
// computeSegmentMatrices) and C_s = F_parent^-1 F_s its constant rest frame relative to its
// parent, so that D_parent F_s = W_parent C_s.
// Pass 1, every segment independently, from the frames of the previous step:
//   tracker_s = W_parent C_s                       the rest frame carried by the parents (3.2)
//   effective wind, targets                        Algorithms 1-3 (computeTargets)
//   shown_s,a = updateAxis(...)                    following, restoration or oscillation per axis
//   q_s = pitchYaw(shown.xy) * roll(shown.z)        3.1.3
// Pass 2, the forward pass, parents before children (rule 11):
//   W_s = W_parent (C_s q_s)
// Taking the tracker from the previous step (a lag of one dt, docs/motion-model.md) leaves
// pass 2 as the only chain of dependent work, one quaternion product per segment; pass 1 has
// none, so the CPU overlaps segments. The rest shape stays a fixed point: at rest the previous
// trackers are the rest trackers createSim used. Roll is updated for leaves only.
//
// With forces (SimState::forced, engine/sim/forces.h) a segment blows with the wind plus its own
// external force, detects a drop of that force as the plant does of the wind, takes a
// collider's release as a drop too, and a segment riding a push takes gravity at rest.
namespace {

template <bool kForced>
void stepSegments(SimState& st, glm::vec3 wind, float dt, float alpha, bool windDropped) {
    const size_t n = st.parent.size();
    for (size_t s = 1; s < n; ++s) {
        glm::quat tracker = st.worldFrame[static_cast<size_t>(st.parent[s])] * st.relativeFrame[s];
        bool dropped = windDropped;
        glm::vec3 segmentWind = wind;
        bool ride = false;
        if constexpr (kForced) {
            const float magnitude = glm::length(st.external[s]);
            float held = st.heldExternal[s] + (magnitude - st.heldExternal[s]) * alpha;
            held = std::max(held, magnitude);
            const bool externalDropped = held - magnitude > st.restorationWindDrop;
            st.heldExternal[s] = externalDropped ? magnitude : held;
            dropped = dropped || externalDropped || st.contact[s] != 0;
            st.contact[s] = 0;
            segmentWind += st.external[s];
            ride = st.ride[s] != 0;
        }
        Targets t = computeTargets(st, s, tracker, segmentWind, st.gravity, ride);
        const AxisTiming& timing = st.timing[st.isLeaf[s]];
        glm::vec3 shown(0.0f);
        int axes = st.isLeaf[s] ? 3 : 2;
        for (int a = 0; a < axes; ++a) {
            AxisConstants k{st.restorationThreshold, st.restorationStart, timing.growth[a], timing.restoreTime[a],
                            timing.speed[a], timing.totalTime[a], alpha};
            shown[a] = updateAxis(st.mode[s][static_cast<size_t>(a)], st.deflection[s][a], st.timer[s][a],
                                  st.force[s][a], t.deflection[a], st.restDeflection[s][a], k, dt, dropped);
        }
        st.shown[s] = shown;
        glm::quat q = rotationFromDeflection(shown);
        st.local[s] = q;
        st.chainRotation[s] = st.relativeFrame[s] * q;
    }
}

}  // namespace

bool stepSim(SimState& st, glm::vec3 wind, float dt) {
    if (!(std::isfinite(wind.x) && std::isfinite(wind.y) && std::isfinite(wind.z))) return false;
    if (!(std::isfinite(dt) && dt > 0.0f && dt <= kMaxDt)) return false;
    const float alpha = 1.0f - std::exp(-dt / st.windResponseTime);
    const bool windDropped = detectWindDrop(st, glm::length(wind), alpha);
    const size_t n = st.parent.size();
    if (st.forced) {
        stepSegments<true>(st, wind, dt, alpha, windDropped);
    } else {
        stepSegments<false>(st, wind, dt, alpha, windDropped);
    }
    for (size_t s = 1; s < n; ++s) {
        st.worldFrame[s] = renormalise(st.worldFrame[static_cast<size_t>(st.parent[s])] * st.chainRotation[s]);
    }
    st.time += static_cast<double>(dt);
    return true;
}

void enableForces(SimState& st) {
    const size_t n = st.parent.size();
    st.forced = true;
    st.external.assign(n, glm::vec3(0.0f));
    st.heldExternal.assign(n, 0.0f);
    st.ride.assign(n, 0);
    st.contact.assign(n, 0);
}

glm::quat deflectionRotation(glm::vec3 c) { return rotationFromDeflection(c); }

glm::vec2 deflectionToward(glm::vec3 direction) { return pitchYawTarget(direction); }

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
