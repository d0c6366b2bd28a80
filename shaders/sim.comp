#version 450
#extension GL_GOOGLE_include_directive : require
#define FROND_SIM_COMPUTE 1
#include "shared.h"
#include "wind_field.h"

// The motion model's step (engine/sim/sim.cpp, stepSim) on the device: one invocation per
// plant, which takes one fixed step as stepSim does (pass 1 over every segment from the
// previous step's frames, then the forward pass W_s = (W_parent C_s) q_s, parents before
// children); the frame's last dispatch builds each plant's segment matrices as
// computeSegmentMatrices (engine/skin/skin.cpp) does, placement included, into the buffer that
// skin.vert reads in the same submission. Every formula is written in the order of the C++ it
// ports (glm's quaternion products included), so that the two paths agree to float rounding;
// docs/motion-model.md states the tolerance that tests/gpu/sim_compute_test.cpp pins.

layout(local_size_x = FROND_SIM_GROUP_SIZE) in;

// One dispatch takes one step of every plant (step `step` of the frame's `steps`), or, with
// `matrices` set, writes the matrices: llvmpipe (lavapipe) ends a shader's loops after 65,535
// iterations in one invocation, which a frame of many steps over a plant of a few hundred
// segments passes (79 steps of the default plant's 420 segments), so the steps are not a loop.
layout(push_constant) uniform SimPush {
    SimConstants sc;
};

layout(std430, set = 0, binding = FROND_SIM_BINDING_SEGMENTS) writeonly buffer Segments {
    SegmentMatrix segments[];
};
layout(std430, set = 0, binding = FROND_SIM_BINDING_STEPS) readonly buffer Steps {
    SimStep steps[];
};
layout(std430, set = 0, binding = FROND_SIM_BINDING_STATE) buffer State {
    SimSegmentState state[];
};
layout(std430, set = 0, binding = FROND_SIM_BINDING_PLANTS) buffer Plants {
    SimPlant plantInfo[];
};
layout(std430, set = 0, binding = FROND_SIM_BINDING_CONSTANTS) readonly buffer Constants {
    SimSegmentConstants constants[];
};
layout(std430, set = 0, binding = FROND_SIM_BINDING_VARIANTS) readonly buffer Variants {
    SimVariant variants[];
};
layout(std430, set = 0, binding = FROND_SIM_BINDING_FORCES) readonly buffer Forces {
    SimForceRecord records[];
};
layout(std430, set = 0, binding = FROND_SIM_BINDING_RAIN) buffer Rain {
    SimRainHit rainHits[];
};

// glm's quaternion product p * q, term for term.
vec4 quatMul(vec4 p, vec4 q) {
    return vec4(p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
                p.w * q.y + p.y * q.w + p.z * q.x - p.x * q.z,
                p.w * q.z + p.z * q.w + p.x * q.y - p.y * q.x,
                p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z);
}

vec4 quatConjugate(vec4 q) { return vec4(-q.xyz, q.w); }

// glm's quat * vec3.
vec3 quatRotate(vec4 q, vec3 v) {
    vec3 uv = cross(q.xyz, v);
    vec3 uuv = cross(q.xyz, uv);
    return v + ((uv * q.w) + uuv) * 2.0;
}

// glm::mat3_cast: columns.
mat3 quatMatrix(vec4 q) {
    float qxx = q.x * q.x, qyy = q.y * q.y, qzz = q.z * q.z;
    float qxz = q.x * q.z, qxy = q.x * q.y, qyz = q.y * q.z;
    float qwx = q.w * q.x, qwy = q.w * q.y, qwz = q.w * q.z;
    return mat3(1.0 - 2.0 * (qyy + qzz), 2.0 * (qxy + qwz), 2.0 * (qxz - qwy),
                2.0 * (qxy - qwz), 1.0 - 2.0 * (qxx + qzz), 2.0 * (qyz + qwx),
                2.0 * (qxz + qwy), 2.0 * (qyz - qwx), 1.0 - 2.0 * (qxx + qyy));
}

// glm::normalize(quat).
vec4 quatNormalize(vec4 q) {
    float len = sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (len <= 0.0) return vec4(0.0, 0.0, 0.0, 1.0);
    return q * (1.0 / len);
}

// sim.cpp's renormalise: one Newton step toward unit length.
vec4 renormalise(vec4 q) {
    float n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    return q * (1.5 - 0.5 * n2);
}

// Algorithm 2 (pitch and yaw), sim.cpp's pitchYawTarget.
vec2 pitchYawTarget(vec3 rotatedTarget) {
    float len = length(rotatedTarget);
    float h = len + rotatedTarget.z;
    if (!(h > 1e-6 * len)) return vec2(0.0);
    float scale = 2.0 / sqrt(2.0 * len * h);
    return rotatedTarget.xy * scale;
}

// Algorithm 3 (roll, leaves only), sim.cpp's rollTarget.
float rollTarget(vec3 scaledWind) {
    float sigma = scaledWind.y > 0.0 ? 1.0 : -1.0;
    vec2 u = vec2(scaledWind.x, sigma + scaledWind.y);
    float len = length(u);
    float n = sqrt(2.0 * len * (len + sigma * u.y));
    return -2.0 * sigma * u.x / n;
}

// sim.cpp's rotationFromDeflection: pitch/yaw times roll, renormalised.
vec4 rotationFromDeflection(vec3 c) {
    vec2 swing = c.xy;
    float swing2 = dot(swing, swing);
    if (swing2 > 4.0) {
        swing *= 2.0 / sqrt(swing2);
        swing2 = 4.0;
    }
    float roll = clamp(c.z, -2.0, 2.0);
    float w1 = sqrt(max(0.0, 1.0 - 0.25 * swing2)), x1 = -0.5 * swing.y, y1 = 0.5 * swing.x;
    float w2 = sqrt(max(0.0, 1.0 - 0.25 * roll * roll)), z2 = 0.5 * roll;
    return renormalise(vec4(x1 * w2 + y1 * z2, y1 * w2 - x1 * z2, w1 * z2, w1 * w2));
}

// The plant's flutterWave for the step being taken (SimStep::flutterWave), set by stepPlant.
vec4 stepFlutterWave;

// Algorithm 1 and the targets of Algorithms 2 and 3 (sim.cpp's computeTargets): the target
// deflection of segment c under `wind` with tracker `tracker`.
// A segment that rides a push takes gravity through its rest tracker (forces.h).
vec3 computeTargets(uint c, uint v, vec4 tracker, vec3 wind, bool ride) {
    mat3 r = quatMatrix(tracker);
    vec3 invRigidity = constants[c].inverseRigidity.xyz;
    float gravity = variants[v].gravity;
    vec3 effectiveWind = vec3(dot(r[0], wind), dot(r[1], wind), dot(r[2], wind)) * invRigidity;
    vec3 effectiveGravity = vec3(r[0].y, r[1].y, r[2].y) * (-gravity) * invRigidity;
    if (ride) effectiveGravity = constants[c].restGravity.xyz;
    float f = variants[v].segmentFraction;
    vec3 rotatedTarget = vec3(0.0, 0.0, 1.0) + f * (effectiveWind + effectiveGravity);
    vec2 swing = pitchYawTarget(rotatedTarget);
    float roll = constants[c].isLeaf != 0u ? rollTarget(f * effectiveWind) : 0.0;
    if (constants[c].isLeaf != 0u && variants[v].flutter != 0.0) {  // step-inl.h's addFlutter
        vec4 w = stepFlutterWave, ph = constants[c].flutterPhase;
        float amplitude = variants[v].flutter * length(f * effectiveWind);
        float pitch = 0.5 * ((w.x * ph.x + w.y * ph.y) + (w.z * ph.z + w.w * ph.w));
        float twist = 0.5 * ((w.y * ph.x - w.x * ph.y) + (w.w * ph.z - w.z * ph.w));
        swing.y += amplitude * pitch;
        roll += amplitude * twist;
    }
    return vec3(swing, roll);
}

float oscillationOffset(float rF, float t, float speed, float totalTime) {
    float phase = t / speed;
    return rF * speed * ((1.0 - t / totalTime) * sin(phase) + (speed / totalTime) * (1.0 - cos(phase)));
}

struct Axis {
    uint mode;
    float base, timer, force;
};

struct AxisConstants {
    float threshold, start, growth, restoreTime, speed, totalTime, alpha;
};

// Restoration mode (4.1), sim.cpp's restoreAxis; returns the deflection to show.
float restoreAxis(inout Axis a, float target, AxisConstants k, float dt) {
    float d0 = abs(a.force);
    float sign_ = a.force >= 0.0 ? 1.0 : -1.0;
    float remaining = (target - a.base) * sign_;
    float speed = k.start + k.growth * a.timer;
    if (remaining <= 0.0) {  // reached at the step's start (tc = 0): the whole step oscillates
        a.force = sign_ * d0 * speed;
        a.mode = FROND_AXIS_OSCILLATION;
        a.timer = dt;
        return a.base + oscillationOffset(a.force, a.timer, k.speed, k.totalTime);
    }
    float span = clamp(k.restoreTime - a.timer, 0.0, dt);
    float move = d0 * span * (speed + 0.5 * k.growth * span);
    if (move < remaining && span == dt && a.timer + dt < k.restoreTime) {
        // What a target carried away moved beyond the schedule is followed (step-inl.h).
        float t1 = a.timer + dt;
        float scheduled = d0 * (1.0 - t1 * (k.start + 0.5 * k.growth * t1));
        float carried = max(remaining - move - scheduled, 0.0);
        a.base += sign_ * move;
        a.base += sign_ * (carried * k.alpha);
        a.timer += dt;
        return a.base;
    }
    float tc = span;
    if (move >= remaining) {
        float q = remaining / d0;
        tc = min(2.0 * q / (speed + sqrt(speed * speed + 2.0 * k.growth * q)), span);
        a.base = target;
    } else {
        a.base += sign_ * move;
    }
    a.force = sign_ * d0 * (speed + k.growth * tc);
    a.mode = FROND_AXIS_OSCILLATION;
    a.timer = max(dt - tc, 0.0);
    return a.base + oscillationOffset(a.force, a.timer, k.speed, k.totalTime);
}

// Following, the start of restoration and oscillation (sim.cpp's updateAxis).
float updateAxis(inout Axis a, float target, float rest, AxisConstants k, float dt, bool windDropped) {
    if (a.mode != FROND_AXIS_RESTORATION) {
        float gap = target - a.base;
        if (windDropped && abs(gap) > k.threshold && gap * (a.base - rest) < 0.0) {
            float shown = a.mode == FROND_AXIS_OSCILLATION ? a.base + oscillationOffset(a.force, a.timer, k.speed, k.totalTime)
                                                 : a.base;
            float d0 = target - shown;
            a.base = shown;
            a.force = d0 < 0.0 ? -max(-d0, k.threshold) : max(d0, k.threshold);
            a.timer = 0.0;
            a.mode = FROND_AXIS_RESTORATION;
            return restoreAxis(a, target, k, dt);
        }
        a.base += gap * k.alpha;
        if (a.mode == FROND_AXIS_FOLLOWING) return a.base;
        a.timer += dt;
        if (a.timer >= k.totalTime) {
            a.mode = FROND_AXIS_FOLLOWING;
            a.timer = 0.0;
            a.force = 0.0;
            return a.base;
        }
        return a.base + oscillationOffset(a.force, a.timer, k.speed, k.totalTime);
    }
    return restoreAxis(a, target, k, dt);
}

// sim.cpp's detectWindDrop.
bool detectWindDrop(uint p, float windMagnitude, float dropThreshold, float alpha) {
    float heldWind = plantInfo[p].heldWind;
    float held = heldWind + (windMagnitude - heldWind) * alpha;
    held = max(held, windMagnitude);
    bool dropped = held - windMagnitude > dropThreshold;
    plantInfo[p].heldWind = dropped ? windMagnitude : held;
    return dropped;
}

// Pass 1 of stepSim for segment s (state index g, constants index c) over dt, following by
// alpha (followFactor of dt); with forces, sim.cpp's stepSegments<true>: the segment's own force
// added to the wind, its drop, its contact.
void updateSegment(uint g, uint c, uint first, uint v, vec3 wind, bool windDropped, bool forced, float dt, float alpha) {
    int parent = constants[c].parent;
    vec4 tracker = quatMul(state[first + uint(parent)].worldFrame, constants[c].relativeFrame);
    bool dropped = windDropped;
    bool ride = false;
    vec3 segmentWind = wind * constants[c].windGain;  // the leaf load it carries (stepSegment)
    if (forced) {
        vec3 pushed = state[g].externalForce.xyz;
        float heldExternal = state[g].heldExternal;
        float magnitude = length(pushed);
        float held = max(heldExternal + (magnitude - heldExternal) * alpha, magnitude);
        bool externalDropped = held - magnitude > variants[v].restorationWindDrop;
        state[g].heldExternal = externalDropped ? magnitude : held;
        dropped = dropped || externalDropped || state[g].contact != 0u;
        state[g].contact = 0u;
        segmentWind += pushed;
        ride = state[g].ride != 0u;
    }
    vec3 target = computeTargets(c, v, tracker, segmentWind, ride);
    uint kind = constants[c].isLeaf;
    int axes = kind != 0u ? 3 : 2;
    vec3 shown = vec3(0.0);
    SimSegmentState st = state[g];
    for (int i = 0; i < axes; ++i) {
        AxisConstants k = AxisConstants(variants[v].restorationThreshold, variants[v].restorationStart,
                                        variants[v].growth[kind][i], variants[v].restoreTime[kind][i],
                                        variants[v].speed[kind][i], variants[v].totalTime[kind][i], alpha);
        Axis a = Axis(st.mode[i], st.deflection[i], st.timer[i], st.force[i]);
        shown[i] = updateAxis(a, target[i], constants[c].restDeflection[i], k, dt, dropped);
        st.mode[i] = a.mode;
        st.deflection[i] = a.base;
        st.timer[i] = a.timer;
        st.force[i] = a.force;
    }
    st.shown = vec4(shown, 0.0);
    st.local = rotationFromDeflection(shown);
    state[g].deflection = st.deflection;
    state[g].shown = st.shown;
    state[g].timer = st.timer;
    state[g].force = st.force;
    state[g].mode = st.mode;
    state[g].local = st.local;
}

// forces.cpp's applyRecords: the step's records that act in `part` of it (FROND_FIRST_PART,
// FROND_SECOND_PART) spread over the plant's segments.
void applyRecords(uint first, uint count, uint constantBase, uint firstRecord, uint recordCount, uint part) {
    for (uint s = 1u; s < count; ++s) {
        state[first + s].externalForce.xyz = vec3(0.0);
        state[first + s].ride = 0u;
    }
    for (uint r = firstRecord; r < firstRecord + recordCount; ++r) {
        int segment = int(records[r].segment);
        uint kind = records[r].kind;
        vec3 force = records[r].force.xyz;
        if (kind == FROND_FORCE_SPHERE || kind == FROND_FORCE_DROP) continue;  // after the step; rainStep
        if ((records[r].parts & part) == 0u) continue;
        if (kind == FROND_FORCE_RIDERS) {  // parents come before children
            for (uint s = uint(segment) + 1u; s < count; ++s) {
                int up = constants[constantBase + s].parent;
                if (up == segment || (up > segment && state[first + uint(up)].ride != 0u)) state[first + s].ride = 1u;
            }
            continue;
        }
        for (int k = segment; k > 0; k = constants[constantBase + uint(k)].parent) {
            if (kind == FROND_FORCE_LEAF_CHAIN && constants[constantBase + uint(k)].isLeaf == 0u) break;
            state[first + uint(k)].externalForce.xyz += force;
        }
    }
}

// forces.cpp's poseOrigins: every segment's origin as the state's frames pose it (model space),
// into posedOrigin (scratch until writeMatrices).
void poseOrigins(uint first, uint count, uint constantBase) {
    state[first].posedOrigin = vec4(0.0);
    for (uint s = 1u; s < count; ++s) {
        uint c = constantBase + s, gp = first + uint(constants[c].parent);
        state[first + s].posedOrigin =
            vec4(state[gp].posedOrigin.xyz + quatRotate(state[gp].worldFrame, constants[c].relativeOffset.xyz), 0.0);
    }
}

// forces.cpp's groundDistance: from q to the segment centre +- halfArm in the x-z plane.
float groundDistance(vec2 q, vec3 centre, vec3 halfArm, out float along) {
    vec2 c = vec2(centre.x, centre.z), h = vec2(halfArm.x, halfArm.z);
    float h2 = dot(h, h);
    along = h2 > 0.0 ? clamp(dot(q - c, h) / h2, -1.0, 1.0) : 0.0;
    return length(q - (c + along * h));
}

// forces.cpp's catchDrop: the highest leaf segment whose centre line, as the leaf stands now,
// passes within catchRadius of the drop's model x-z point q; -1 when the drop misses.
int catchDrop(uint first, uint count, uint constantBase, vec2 q, float catchRadius) {
    int best = -1;
    float bestHeight = -1e30;
    for (uint s = 1u; s < count; ++s) {
        uint c = constantBase + s;
        if (constants[c].isLeaf == 0u) continue;
        vec3 halfArm = quatRotate(state[first + s].worldFrame, vec3(0.0, 0.0, 0.5 * constants[c].segmentLength));
        vec3 centre = state[first + s].posedOrigin.xyz + halfArm;
        float along = 0.0;
        if (groundDistance(q, centre, halfArm, along) > catchRadius) continue;
        float height = centre.y + along * halfArm.y;
        if (height > bestHeight) {
            bestHeight = height;
            best = int(s);
        }
    }
    return best;
}

// The pushes of the drops still pushing (rainStep's hits), each by its age's share, added down
// its leaf: in both parts of a split step alike, as forceRecords' LeafChain records act.
void rainForces(uint p, uint first, uint constantBase, SimStep stepInput) {
    uint hitBase = p * FROND_SIM_RAIN_HITS, hitCount = plantInfo[p].hitCount;
    vec3 down = plantInfo[p].rainForce.xyz;
    for (uint h = 0u; h < hitCount; ++h) {
        SimRainHit hit = rainHits[hitBase + h];
        vec3 force = down * records[stepInput.firstPulse + hit.age].force.x;
        for (int k = hit.segment; k > 0; k = constants[constantBase + uint(k)].parent) {
            if (constants[constantBase + uint(k)].isLeaf == 0u) break;
            state[first + uint(k)].externalForce.xyz += force;
        }
    }
}

// forces.cpp's rainStep and the records forceRecords makes of its drops, on the device: the
// drops older than the step's pulse table let go, the step's drops (FROND_FORCE_DROP records,
// drawn on the CPU from the same seeded stream) caught by the leaves as they stand at the
// step's start, and every drop still pushing adds its age's share of the plant's rainForce
// down its leaf, in the CPU's order.
void rainStep(uint p, uint first, uint count, uint constantBase, SimStep stepInput) {
    uint hitBase = p * FROND_SIM_RAIN_HITS;
    uint hitCount = plantInfo[p].hitCount, kept = 0u;
    for (uint h = 0u; h < hitCount; ++h) {
        SimRainHit hit = rainHits[hitBase + h];
        hit.age += 1u;
        if (hit.age >= stepInput.pulseCount) continue;
        rainHits[hitBase + kept] = hit;
        ++kept;
    }
    hitCount = kept;
    bool posed = false;
    for (uint r = stepInput.firstRecord; r < stepInput.firstRecord + stepInput.recordCount; ++r) {
        if (records[r].kind != FROND_FORCE_DROP) continue;
        if (!posed) poseOrigins(first, count, constantBase);
        posed = true;
        int s = catchDrop(first, count, constantBase, records[r].force.xy, records[r].force.z);
        if (s < 0 || hitCount >= FROND_SIM_RAIN_HITS) continue;
        rainHits[hitBase + hitCount] = SimRainHit(s, 0u);
        ++hitCount;
        plantInfo[p].rainHits += 1u;
    }
    plantInfo[p].hitCount = hitCount;
    rainForces(p, first, constantBase, stepInput);
}

// forces.cpp's segmentDistance.
float segmentDistance(vec3 c, vec3 origin, vec3 dir, float len) {
    float along = clamp(dot(c - origin, dir), 0.0, len);
    return length(c - (origin + along * dir));
}

// forces.cpp's turnOut and turnPointOut, line for line: the least angle the larger of the
// body's bound (against `surface`) and the tip's (on r), so that a child's origin on r lies a
// margin off the radius its own tangent is taken to; the angle as its cosine and sine, with no
// asin, acos or atan, whose device versions may be much coarser than float.
bool turnOut(vec3 origin, inout vec3 dir, float len, vec3 c, float r, float surface, vec3 sideways) {
    vec3 toCentre = c - origin;
    float d = length(toCentre);
    if (!(d > 0.0) || len <= 0.0) return false;
    vec3 u = toCentre / d;
    float off = (d - surface) * (d + surface), twice = 2.0 * d * len;
    float body = 0.0;
    if (d > surface) body = len * len >= off ? sqrt(off) / d : (off + len * len) / twice;
    float tip = ((d - r) * (d + r) + len * len) / twice;
    float cosLeast = clamp(min(body, tip), -1.0, 1.0);
    float sinLeast = sqrt(max(0.0, 1.0 - cosLeast * cosLeast));
    float along = clamp(dot(dir, u), -1.0, 1.0);
    if (along <= cosLeast) return false;
    vec3 e = dir - along * u;
    if (dot(e, e) < 1e-12) e = sideways - dot(sideways, u) * u;
    if (dot(e, e) < 1e-12) e = abs(u.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    e = normalize(e - dot(e, u) * u);
    dir = cosLeast * u + sinLeast * e;
    return true;
}

bool turnPointOut(vec3 origin, vec3 arm, vec3 c, float r, out vec4 turn) {
    turn = vec4(0.0, 0.0, 0.0, 1.0);
    vec3 toCentre = c - origin;
    float d = length(toCentre), rho = length(arm);
    if (!(d > 0.0) || !(rho > 1e-7) || length(origin + arm - c) >= r) return false;
    vec3 u = toCentre / d, a = arm / rho;
    float cosLeast = clamp(((d - r) * (d + r) + rho * rho) / (2.0 * d * rho), -1.0, 1.0);
    float sinLeast = sqrt(max(0.0, 1.0 - cosLeast * cosLeast));
    float along = clamp(dot(a, u), -1.0, 1.0);
    vec3 e = a - along * u;
    if (dot(e, e) < 1e-12) e = abs(u.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    e = normalize(e - dot(e, u) * u);
    vec3 target = cosLeast * u + sinLeast * e;
    vec3 axis = cross(a, target);
    if (!(length(axis) > 1e-9)) return false;
    turn = quatNormalize(vec4(axis, 1.0 + dot(a, target)));  // the half-way quaternion
    return true;
}

// forces.cpp's Sweep, for the plant this invocation steps: the step's swept contact. The pose
// at sub-step u of the step is the step's start pose (startShown, when the last step ended in
// a resolve; else the end pose) moved toward its end pose by u, plus every turn that contacts
// gave in the sub-steps before; at each sub-step the spheres stand on the straight line from
// their start to their end, and every segment is cleared of them, parents first. Scratch per
// segment: posedOrigin (forces.cpp's origins), rotation (sweepFrame), sweepShown, turned (1
// touched, 2 moved).
uint sweepFirst, sweepBase, sweepCount, sweepRecord, sweepRecords;
bool sweepFromStart;
float sweepU, sweepMargin, sweepMaxRadius, sweepDeepest;

// A sphere record at the sub-step: its end place for u = 1 exactly.
vec4 sphereAt(uint r) {
    vec3 end = records[r].force.xyz, start = records[r].start.xyz;
    return sweepU == 1.0 ? records[r].force : vec4(start + (end - start) * sweepU, records[r].force.w);
}

// Sweep::free: what the step alone gives segment g at u.
vec3 sweepFree(uint g) {
    vec3 shown = state[g].shown.xyz;
    vec3 before = sweepFromStart ? state[g].startShown.xyz : shown;
    return shown - (1.0 - sweepU) * (shown - before);
}

// Sweep::place.
void sweepPlace(uint s) {
    uint g = sweepFirst + s, c = sweepBase + s;
    uint gp = sweepFirst + uint(constants[c].parent);
    state[g].posedOrigin = vec4(state[gp].posedOrigin.xyz + quatRotate(state[gp].rotation, constants[c].relativeOffset.xyz), 0.0);
    uint touched = state[g].turned & 1u;
    uint moved = ((state[gp].turned & 2u) >> 1u) | touched;
    state[g].turned = touched | (moved << 1u);
    if (touched == 0u) state[g].sweepShown = vec4(sweepFree(g), 0.0);
    if (sweepU == 1.0 && moved == 0u) {
        state[g].rotation = state[g].worldFrame;
        return;
    }
    vec4 chain = touched != 0u || sweepU != 1.0 ? quatMul(constants[c].relativeFrame, rotationFromDeflection(state[g].sweepShown.xyz))
                                                : quatMul(constants[c].relativeFrame, state[g].local);
    state[g].rotation = quatNormalize(quatMul(state[gp].rotation, chain));
}

// Sweep::point: segment s along `dir` by its pitch/yaw deflection (roll kept).
void sweepPoint(uint s, vec3 dir) {
    uint g = sweepFirst + s, c = sweepBase + s;
    uint gp = sweepFirst + uint(constants[c].parent);
    vec4 tracker = quatMul(state[gp].rotation, constants[c].relativeFrame);
    vec2 swing = pitchYawTarget(quatRotate(quatConjugate(tracker), dir));
    state[g].sweepShown.xy = swing;
    state[g].turned = 3u;
    vec4 chain = quatMul(constants[c].relativeFrame, rotationFromDeflection(state[g].sweepShown.xyz));
    state[g].rotation = quatNormalize(quatMul(state[gp].rotation, chain));
}

// Sweep::yieldBelow: the chain below s on its part moves s's point p by its share of `move`,
// by compliance times lever squared (`own` s's own term).
bool sweepYield(uint s, vec3 p, vec3 move, float own) {
    uint root = uint(constants[sweepBase + s].partRoot);
    if (root >= s || FROND_CONTACT_YIELD <= 0.0) return false;
    float sum = own;
    for (uint a = root; a < s; ++a) {
        vec3 lever = p - state[sweepFirst + a].posedOrigin.xyz;
        sum += constants[sweepBase + a].compliance * dot(lever, lever);
    }
    if (!(sum > 0.0)) return false;
    for (uint a = root; a < s; ++a) {
        vec3 w = (FROND_CONTACT_YIELD * constants[sweepBase + a].compliance / sum) * cross(p - state[sweepFirst + a].posedOrigin.xyz, move);
        sweepPlace(a);
        vec4 q = quatNormalize(vec4(0.5 * w, 1.0));
        sweepPoint(a, quatRotate(q, quatRotate(state[sweepFirst + a].rotation, vec3(0.0, 0.0, 1.0))));
    }
    sweepPlace(s);
    return true;
}

// Sweep::clearCapsule: s's capsule out of `sphere`, shared with the chain below when `yield`.
bool sweepClearCapsule(uint s, vec4 sphere, bool yield, inout bool yielded) {
    uint g = sweepFirst + s, c = sweepBase + s;
    float surface = sphere.w + constants[c].radius, len = constants[c].segmentLength;
    vec3 dir = quatRotate(state[g].rotation, vec3(0.0, 0.0, 1.0));
    if (!turnOut(state[g].posedOrigin.xyz, dir, len, sphere.xyz, surface + sweepMargin, surface,
                 quatRotate(state[g].rotation, vec3(1.0, 0.0, 0.0))))
        return false;
    if (yield && !yielded) {
        vec3 from = quatRotate(state[g].rotation, vec3(0.0, 0.0, 1.0));
        float own = constants[c].compliance * len * len;
        vec3 past = from;  // the turn to three margins past the contact radius, for the chain
        turnOut(state[g].posedOrigin.xyz, past, len, sphere.xyz, surface + 4.0 * sweepMargin, surface,
                quatRotate(state[g].rotation, vec3(1.0, 0.0, 0.0)));
        if (sweepYield(s, state[g].posedOrigin.xyz + len * from, len * (past - from), own)) {
            yielded = true;
            dir = quatRotate(state[g].rotation, vec3(0.0, 0.0, 1.0));
            if (!turnOut(state[g].posedOrigin.xyz, dir, len, sphere.xyz, surface + sweepMargin, surface,
                         quatRotate(state[g].rotation, vec3(1.0, 0.0, 0.0))))
                return true;
        }
    }
    sweepPoint(s, dir);
    return true;
}

// Sweep::clearChildPoint: the point child k hangs from on s out of `sphere`, likewise.
bool sweepClearChildPoint(uint s, uint k, vec4 sphere, bool yield, inout bool yielded) {
    uint g = sweepFirst + s, c = sweepBase + s;
    float r = sphere.w + constants[sweepBase + k].radius + sweepMargin;
    vec3 arm = quatRotate(state[g].rotation, constants[sweepBase + k].relativeOffset.xyz);
    vec4 q;
    if (!turnPointOut(state[g].posedOrigin.xyz, arm, sphere.xyz, r, q)) return false;
    if (yield && !yielded && sweepYield(s, state[g].posedOrigin.xyz + arm, quatRotate(q, arm) - arm, constants[c].compliance * dot(arm, arm))) {
        yielded = true;
        arm = quatRotate(state[g].rotation, constants[sweepBase + k].relativeOffset.xyz);
        if (!turnPointOut(state[g].posedOrigin.xyz, arm, sphere.xyz, r, q)) return true;
    }
    sweepPoint(s, quatRotate(q, quatRotate(state[g].rotation, vec3(0.0, 0.0, 1.0))));
    return true;
}

// Sweep::clear: segment s's capsule and the points its children hang from out of every
// sphere, every turn shared with the chain below when `yield` (which also moves an origin
// inside a sphere out to its surface); whether the chain below moved.
bool sweepClear(uint s, bool yield) {
    uint g = sweepFirst + s, c = sweepBase + s;
    bool yielded = false;
    for (int round = 0; round < 4; ++round) {
        bool turned = false;
        for (uint r = sweepRecord; r < sweepRecord + sweepRecords; ++r) {
            if (records[r].kind != FROND_FORCE_SPHERE) continue;
            vec4 sphere = sphereAt(r);
            vec3 centre = sphere.xyz;
            if (length(centre - state[g].posedOrigin.xyz) > sphere.w + sweepMaxRadius + sweepMargin + constants[c].extent) continue;
            vec3 outward = state[g].posedOrigin.xyz - centre;
            float d = length(outward), surface = sphere.w + constants[c].radius;
            if (yield && d > 0.0 && d < surface && sweepYield(s, state[g].posedOrigin.xyz, outward * ((surface - d) / d), 0.0)) {
                yielded = true;
                turned = true;
            }
            turned = sweepClearCapsule(s, sphere, yield, yielded) || turned;
            for (int k = constants[c].firstChild; k >= 0; k = constants[sweepBase + uint(k)].nextSibling)
                turned = sweepClearChildPoint(s, uint(k), sphere, yield, yielded) || turned;
        }
        if (!turned) break;
    }
    return yielded;
}

// Sweep::measure and Sweep::pass: the deepest point at the sub-step before any clearing, then
// every segment placed and cleared, parents first.
void sweepPass() {
    state[sweepFirst].posedOrigin = vec4(0.0);
    state[sweepFirst].rotation = state[sweepFirst].worldFrame;
    state[sweepFirst].turned = 0u;
    for (uint s = 1u; s < sweepCount; ++s) {
        sweepPlace(s);
        uint g = sweepFirst + s, c = sweepBase + s;
        vec3 dir = quatRotate(state[g].rotation, vec3(0.0, 0.0, 1.0));
        for (uint r = sweepRecord; r < sweepRecord + sweepRecords; ++r) {
            if (records[r].kind != FROND_FORCE_SPHERE) continue;
            vec4 sphere = sphereAt(r);
            sweepDeepest = max(sweepDeepest, sphere.w + constants[c].radius -
                                                 segmentDistance(sphere.xyz, state[g].posedOrigin.xyz, dir, constants[c].segmentLength));
        }
    }
    for (uint s = 1u; s < sweepCount; ++s) {  // where the chain yielded, cleared again up to s
        sweepPlace(s);
        if (!sweepClear(s, true)) continue;
        for (uint a = uint(constants[sweepBase + s].partRoot); a <= s; ++a) {
            sweepPlace(a);
            sweepClear(a, false);
        }
    }
}

// forces.cpp's sweepSteps: the spheres' travel over the step plus the farthest any segment's
// tip moves over it, over FROND_SWEEP_SPACING of the smallest sphere's and segment's radii.
int sweepSteps(float minRadius) {
    float travel = 0.0, smallest = 1e30;
    for (uint r = sweepRecord; r < sweepRecord + sweepRecords; ++r) {
        if (records[r].kind != FROND_FORCE_SPHERE) continue;
        travel = max(travel, length(records[r].force.xyz - records[r].start.xyz));
        smallest = min(smallest, records[r].force.w);
    }
    float moved = 0.0;
    if (sweepFromStart) {  // the start pose's tips (into sweepShown) against the end pose's
        state[sweepFirst].posedOrigin = vec4(0.0);
        state[sweepFirst].rotation = state[sweepFirst].worldFrame;
        for (uint s = 1u; s < sweepCount; ++s) {
            uint g = sweepFirst + s, c = sweepBase + s;
            uint gp = sweepFirst + uint(constants[c].parent);
            vec3 origin = state[gp].posedOrigin.xyz + quatRotate(state[gp].rotation, constants[c].relativeOffset.xyz);
            state[g].posedOrigin = vec4(origin, 0.0);
            vec4 chain = quatMul(constants[c].relativeFrame, rotationFromDeflection(state[g].startShown.xyz));
            state[g].rotation = quatNormalize(quatMul(state[gp].rotation, chain));
            state[g].sweepShown = vec4(origin + quatRotate(state[g].rotation, vec3(0.0, 0.0, constants[c].segmentLength)), 0.0);
        }
        poseOrigins(sweepFirst, sweepCount, sweepBase);
        for (uint s = 1u; s < sweepCount; ++s) {
            uint g = sweepFirst + s;
            vec3 tip = state[g].posedOrigin.xyz + quatRotate(state[g].worldFrame, vec3(0.0, 0.0, constants[sweepBase + s].segmentLength));
            moved = max(moved, length(tip - state[g].sweepShown.xyz));
        }
    }
    float spacing = FROND_SWEEP_SPACING * (smallest + max(minRadius, sweepMargin));
    float steps = ceil((travel + moved) / spacing);
    return steps > 1.0 ? int(min(steps, float(FROND_MAX_SWEEP_STEPS))) : 1;
}

// The sweep's globals for plant p's step, its spheres the step's FROND_FORCE_SPHERE records.
void sweepSetup(uint p, uint first, uint count, uint constantBase, uint firstRecord, uint recordCount) {
    sweepFirst = first;
    sweepBase = constantBase;
    sweepCount = count;
    sweepRecord = firstRecord;
    sweepRecords = recordCount;
    sweepFromStart = plantInfo[p].swept != 0u;
    sweepMaxRadius = plantInfo[p].maxRadius;
    sweepMargin = 0.0;
    for (uint r = firstRecord; r < firstRecord + recordCount; ++r)
        if (records[r].kind == FROND_FORCE_SPHERE) sweepMargin = records[r].contactMargin;
}

// The end of resolveColliders: the end pose into the state (each turned segment's deflection,
// shown and followed alike, its pitch and yaw back to following, the frames of what it
// carries), and the deepest point inside any sphere before and after the resolve.
void sweepEnd(uint p) {
    uint first = sweepFirst, count = sweepCount, constantBase = sweepBase;
    uint firstRecord = sweepRecord, recordCount = sweepRecords;
    float after = 0.0;
    for (uint s = 1u; s < count; ++s) {
        uint g = first + s, c = constantBase + s;
        uint turned = state[g].turned;
        if ((turned & 1u) != 0u) {
            state[g].shown.xy = state[g].sweepShown.xy;
            state[g].deflection.xy = state[g].sweepShown.xy;
            state[g].mode.xy = uvec2(FROND_AXIS_FOLLOWING);
            state[g].timer.xy = vec2(0.0);
            state[g].force.xy = vec2(0.0);
            state[g].local = rotationFromDeflection(state[g].shown.xyz);
            state[g].contact = 1u;
        }
        if ((turned & 2u) != 0u) state[g].worldFrame = state[g].rotation;
        vec3 dir = quatRotate(state[g].worldFrame, vec3(0.0, 0.0, 1.0));
        for (uint r = firstRecord; r < firstRecord + recordCount; ++r) {
            if (records[r].kind != FROND_FORCE_SPHERE) continue;
            after = max(after, records[r].force.w + constants[c].radius -
                                   segmentDistance(records[r].force.xyz, state[g].posedOrigin.xyz, dir, constants[c].segmentLength));
        }
    }
    plantInfo[p].swept = 1u;
    plantInfo[p].sweepSteps = 0u;
    plantInfo[p].deepestBefore = max(0.0, sweepDeepest);
    plantInfo[p].deepest = max(0.0, after);
}

// Sub-steps from..(at most FROND_SWEEP_CHUNK of them) of a sweep of `subSteps`; the last ends
// the resolve. A sweep of many sub-steps over a plant of a few hundred segments passes
// llvmpipe's 65,535 loop iterations an invocation (see the steps' dispatches above), so one
// dispatch takes a chunk and the step's sweep dispatches take the rest.
void sweepRun(uint p, int from, int subSteps) {
    int to = min(subSteps, from + FROND_SWEEP_CHUNK - 1);
    sweepDeepest = plantInfo[p].deepestBefore;
    for (int j = from; j <= to; ++j) {
        sweepU = j == subSteps ? 1.0 : float(j) / float(subSteps);
        sweepPass();
    }
    plantInfo[p].deepestBefore = sweepDeepest;
    if (to == subSteps) sweepEnd(p);
}

// forces.cpp's resolveColliders with the spheres of the step's records (FROND_FORCE_SPHERE,
// model units), from its step's dispatch: the sweep's sub-steps and its first chunk.
void resolveColliders(uint p, uint first, uint count, uint constantBase, uint firstRecord, uint recordCount) {
    sweepSetup(p, first, count, constantBase, firstRecord, recordCount);
    int subSteps = sweepSteps(plantInfo[p].minRadius);
    plantInfo[p].sweepSteps = uint(subSteps);
    for (uint s = 0u; s < count; ++s) state[first + s].turned = 0u;
    plantInfo[p].deepestBefore = 0.0;
    sweepRun(p, 1, subSteps);
}

// A sweep dispatch of the step: its chunk of the sweep in progress, if any.
void continueSweep(uint p, uint first, uint count, uint constantBase, uint step) {
    int subSteps = int(plantInfo[p].sweepSteps);
    int from = int(sc.sweepChunk) * FROND_SWEEP_CHUNK + 1;
    if (from > subSteps) return;
    SimStep stepInput = steps[p * sc.steps + step];
    sweepSetup(p, first, count, constantBase, stepInput.firstRecord, stepInput.recordCount);
    sweepRun(p, from, subSteps);
}

// The wind field's law (wind_field.h) over the mean wind the CPU wrote (model frame), sampled at
// the plant's place; the turbulence, horizontal in the world, turned into the model frame as
// StageMotion::toModel turns the CPU's (the placement's turn undone, its scale divided out).
vec3 fieldWind(uint p, vec3 mean, vec2 scroll) {
    vec4 f = windFieldAt(plantInfo[p].windPlace.xy, sc.fieldAxis, sc.fieldGusts, sc.fieldSeed, scroll);
    mat3 linear = mat3(plantInfo[p].placement);
    vec3 turbulence = transpose(linear) * f.xyz / length(linear[0]);
    return applyWindField(mean, vec4(turbulence, f.w));
}

// stepSim over dt (a whole step or one part of a split one): the drop of the wind, pass 1 and
// the forward pass.
void stepPart(uint p, uint first, uint count, uint constantBase, uint v, vec3 wind, bool forced, float dt, float alpha) {
    bool windDropped = detectWindDrop(p, length(wind), variants[v].restorationWindDrop, alpha);
    for (uint s = 1u; s < count; ++s)
        updateSegment(first + s, constantBase + s, first, v, wind, windDropped, forced, dt, alpha);
    for (uint s = 1u; s < count; ++s) {
        uint c = constantBase + s;
        // step-inl.h's advanceFrame: W_s = (W_parent C_s) q_s, the bracket being the next step's tracker.
        uint parent = uint(constants[c].parent);
        vec4 nextTracker = quatMul(state[first + parent].worldFrame, constants[c].relativeFrame);
        state[first + s].worldFrame = renormalise(quatMul(nextTracker, state[first + s].local));
    }
}

// A step holding an event is taken in two parts, split at it (forces.h stepInParts): the same
// stepPart over firstDt with what acts at the step's start, then over secondDt with the second
// part's forces (the drops caught at the start keep pushing) and the wind cut or not.
void stepPlant(uint p, uint first, uint count, uint constantBase, uint v, uint step) {
    SimStep stepInput = steps[p * sc.steps + step];
    vec3 wind = stepInput.wind.xyz;
    if (sc.fieldAxis.z > 0.0) wind = fieldWind(p, wind, stepInput.fieldScroll.xy);
    stepFlutterWave = stepInput.flutterWave;
    uint firstRecord = stepInput.firstRecord, recordCount = stepInput.recordCount;
    bool forced = plantInfo[p].forced != 0u;
    if (forced) applyRecords(first, count, constantBase, firstRecord, recordCount, FROND_FIRST_PART);
    if (forced && stepInput.pulseCount > 0u) rainStep(p, first, count, constantBase, stepInput);
    for (uint s = 1u; forced && s < count; ++s) state[first + s].startShown = state[first + s].shown;  // where a swept step starts
    stepPart(p, first, count, constantBase, v, wind, forced, stepInput.firstDt, stepInput.firstAlpha);
    if (stepInput.split > 0.0) {
        if (forced) applyRecords(first, count, constantBase, firstRecord, recordCount, FROND_SECOND_PART);
        if (forced && stepInput.pulseCount > 0u) rainForces(p, first, constantBase, stepInput);
        stepFlutterWave = stepInput.secondFlutterWave;
        vec3 after = stepInput.cutAfterSplit != 0u ? vec3(0.0) : wind;
        stepPart(p, first, count, constantBase, v, after, forced, stepInput.secondDt, stepInput.secondAlpha);
    }
    if (!forced) return;
    bool spheres = false;
    for (uint r = firstRecord; r < firstRecord + recordCount; ++r) spheres = spheres || records[r].kind == FROND_FORCE_SPHERE;
    if (spheres) {
        resolveColliders(p, first, count, constantBase, firstRecord, recordCount);
        return;
    }
    plantInfo[p].swept = 0u;  // collidersNear: no sphere near, nothing inside
    plantInfo[p].sweepSteps = 0u;
    plantInfo[p].deepest = 0.0;
    plantInfo[p].deepestBefore = 0.0;
}

// computeSegmentMatrices for one plant, from the local rotations of its last step.
void writeMatrices(uint p, uint first, uint count, uint constantBase) {
    mat4 placement = plantInfo[p].placement;
    for (uint s = 0u; s < count; ++s) {
        uint c = constantBase + s;
        int parent = constants[c].parent;
        vec4 frame = constants[c].frame;
        vec3 origin = constants[c].origin.xyz;
        vec4 d = vec4(0.0, 0.0, 0.0, 1.0);
        vec3 o = origin;
        if (parent >= 0) {
            uint up = first + uint(parent);
            vec4 parentRotation = state[up].rotation;
            vec3 parentOrigin = constants[constantBase + uint(parent)].origin.xyz;
            o = state[up].posedOrigin.xyz + quatRotate(parentRotation, origin - parentOrigin);
            vec4 turn = quatMul(quatMul(frame, state[first + s].local), quatConjugate(frame));
            d = quatNormalize(quatMul(parentRotation, turn));
        }
        state[first + s].rotation = d;
        state[first + s].posedOrigin = vec4(o, 0.0);
        mat3 r = quatMatrix(d);
        mat4 m = mat4(vec4(r[0], 0.0), vec4(r[1], 0.0), vec4(r[2], 0.0), vec4(o - r * origin, 1.0));
        mat4 world = placement * m;
        segments[first + s].rows[0] = vec4(world[0][0], world[1][0], world[2][0], world[3][0]);
        segments[first + s].rows[1] = vec4(world[0][1], world[1][1], world[2][1], world[3][1]);
        segments[first + s].rows[2] = vec4(world[0][2], world[1][2], world[2][2], world[3][2]);
    }
}

void main() {
    uint p = gl_GlobalInvocationID.x;
    if (p >= sc.plants) return;
    SimPlant plant = plantInfo[p];
    if (sc.matrices != 0u) writeMatrices(p, plant.firstSegment, plant.segmentCount, plant.firstConstant);
    else if (sc.sweepChunk != 0u) continueSweep(p, plant.firstSegment, plant.segmentCount, plant.firstConstant, sc.step);
    else stepPlant(p, plant.firstSegment, plant.segmentCount, plant.firstConstant, plant.variant, sc.step);
}
