#version 450
#extension GL_GOOGLE_include_directive : require
#define FROND_SIM_COMPUTE 1
#include "shared.h"

// The motion model's step (engine/sim/sim.cpp, stepSim) on the device: one invocation per
// plant, which takes one fixed step as stepSim does (pass 1 over every segment from the
// previous step's frames, then the forward pass W_s = W_parent C_s q_s, parents before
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
        a.base += sign_ * move;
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
bool detectWindDrop(uint p, float windMagnitude, float dropThreshold) {
    float heldWind = plantInfo[p].heldWind;
    float held = heldWind + (windMagnitude - heldWind) * sc.alpha;
    held = max(held, windMagnitude);
    bool dropped = held - windMagnitude > dropThreshold;
    plantInfo[p].heldWind = dropped ? windMagnitude : held;
    return dropped;
}

// Pass 1 of stepSim for segment s (state index g, constants index c); with forces, sim.cpp's
// stepSegments<true>: the segment's own force added to the wind, its drop, its contact.
void updateSegment(uint g, uint c, uint first, uint v, vec3 wind, bool windDropped, bool forced) {
    int parent = constants[c].parent;
    vec4 tracker = quatMul(state[first + uint(parent)].worldFrame, constants[c].relativeFrame);
    bool dropped = windDropped;
    bool ride = false;
    vec3 segmentWind = wind * constants[c].windGain;  // the leaf load it carries (stepSegment)
    if (forced) {
        vec3 pushed = state[g].externalForce.xyz;
        float heldExternal = state[g].heldExternal;
        float magnitude = length(pushed);
        float held = max(heldExternal + (magnitude - heldExternal) * sc.alpha, magnitude);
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
                                        variants[v].speed[kind][i], variants[v].totalTime[kind][i], sc.alpha);
        Axis a = Axis(st.mode[i], st.deflection[i], st.timer[i], st.force[i]);
        shown[i] = updateAxis(a, target[i], constants[c].restDeflection[i], k, sc.dt, dropped);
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

// forces.cpp's applyRecords: the step's records spread over the plant's segments.
void applyRecords(uint first, uint count, uint constantBase, uint firstRecord, uint recordCount) {
    for (uint s = 1u; s < count; ++s) {
        state[first + s].externalForce.xyz = vec3(0.0);
        state[first + s].ride = 0u;
    }
    for (uint r = firstRecord; r < firstRecord + recordCount; ++r) {
        int segment = int(records[r].segment);
        uint kind = records[r].kind;
        vec3 force = records[r].force.xyz;
        if (kind == FROND_FORCE_SPHERE) continue;  // after the step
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

// forces.cpp's resolveColliders, with the spheres of the step's records (kind 3: force.xyz the
// centre, force.w the radius, contactMargin the margin, all in model units).
float segmentDistance(vec3 c, vec3 origin, vec3 dir, float len) {
    float along = clamp(dot(c - origin, dir), 0.0, len);
    return length(c - (origin + along * dir));
}

// forces.cpp's turnOut and turnPointOut, line for line: continuous where a child's origin
// lands on the contact radius, and the least angle as its cosine and sine, with no asin, acos
// or atan, whose device versions may be much coarser than float.
bool turnOut(vec3 origin, inout vec3 dir, float len, vec3 c, float r, float surface, vec3 sideways) {
    vec3 toCentre = c - origin;
    float d = length(toCentre);
    if (!(d > 0.0) || len <= 0.0) return false;
    vec3 u = toCentre / d;
    if (d <= surface) {
        if (dot(dir, -u) > 0.9999) return false;
        dir = -u;
        return true;
    }
    float cosLeast = 0.0, sinLeast = 1.0;
    if (d > r && len * len >= d * d - r * r) {
        sinLeast = r / d;
        cosLeast = sqrt((d - r) * (d + r)) / d;
    } else if (d > r) {
        cosLeast = clamp((d * d + len * len - r * r) / (2.0 * d * len), -1.0, 1.0);
        sinLeast = sqrt(max(0.0, 1.0 - cosLeast * cosLeast));
    }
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
    if (!(d > r) || !(rho > 1e-7) || length(origin + arm - c) >= r) return false;
    vec3 u = toCentre / d, a = arm / rho;
    float cosLeast = clamp((d * d + rho * rho - r * r) / (2.0 * d * rho), -1.0, 1.0);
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

void setDirection(uint g, uint c, uint first, vec3 dir) {
    vec4 parentFrame = state[first + uint(constants[c].parent)].worldFrame;
    vec4 tracker = quatMul(parentFrame, constants[c].relativeFrame);
    vec2 swing = pitchYawTarget(quatRotate(quatConjugate(tracker), dir));
    state[g].shown.xy = swing;
    state[g].deflection.xy = swing;
    state[g].mode.xy = uvec2(FROND_AXIS_FOLLOWING);
    state[g].timer.xy = vec2(0.0);
    state[g].force.xy = vec2(0.0);
    vec4 local = rotationFromDeflection(state[g].shown.xyz);
    state[g].local = local;
    state[g].worldFrame = quatNormalize(quatMul(parentFrame, quatMul(constants[c].relativeFrame, local)));
    state[g].contact = 1u;
}

float resolveColliders(uint first, uint count, uint constantBase, uint firstRecord, uint recordCount) {
    float deepest = 0.0;
    state[first].posedOrigin = vec4(0.0);  // scratch until writeMatrices: the origins p_s
    state[first].turned = 0u;
    for (uint s = 1u; s < count; ++s) {
        uint c = constantBase + s, g = first + s;
        uint gp = first + uint(constants[c].parent);
        vec3 origin = state[gp].posedOrigin.xyz + quatRotate(state[gp].worldFrame, constants[c].relativeOffset.xyz);
        state[g].posedOrigin = vec4(origin, 0.0);
        uint moved = state[gp].turned;
        if (moved != 0u)
            state[g].worldFrame = quatNormalize(quatMul(state[gp].worldFrame, quatMul(constants[c].relativeFrame, state[g].local)));
        float len = constants[c].segmentLength, extent = constants[c].extent;
        for (int round = 0; round < 4; ++round) {
            bool turned = false;
            for (uint r = firstRecord; r < firstRecord + recordCount; ++r) {
                if (records[r].kind != FROND_FORCE_SPHERE) continue;
                vec3 centre = records[r].force.xyz;
                float radius = records[r].force.w + records[r].contactMargin;
                if (length(centre - origin) > radius + extent) continue;
                vec3 dir = quatRotate(state[g].worldFrame, vec3(0.0, 0.0, 1.0));
                vec3 sideways = quatRotate(state[g].worldFrame, vec3(1.0, 0.0, 0.0));
                if (turnOut(origin, dir, len, centre, radius, records[r].force.w, sideways)) {
                    setDirection(g, c, first, dir);
                    turned = true;
                }
                for (uint k = s + 1u; k < count; ++k) {  // the points the children hang from
                    if (constants[constantBase + k].parent != int(s)) continue;
                    vec3 arm = quatRotate(state[g].worldFrame, constants[constantBase + k].relativeOffset.xyz);
                    vec4 turn;
                    if (!turnPointOut(origin, arm, centre, radius, turn)) continue;
                    setDirection(g, c, first, quatRotate(turn, quatRotate(state[g].worldFrame, vec3(0.0, 0.0, 1.0))));
                    turned = true;
                }
            }
            if (!turned) break;
            moved = 1u;
        }
        state[g].turned = moved;
        vec3 dir = quatRotate(state[g].worldFrame, vec3(0.0, 0.0, 1.0));
        for (uint r = firstRecord; r < firstRecord + recordCount; ++r) {
            if (records[r].kind != FROND_FORCE_SPHERE) continue;
            deepest = max(deepest, records[r].force.w - segmentDistance(records[r].force.xyz, origin, dir, len));
        }
    }
    return deepest;
}

void stepPlant(uint p, uint first, uint count, uint constantBase, uint v, uint step) {
    SimStep stepInput = steps[p * sc.steps + step];
    vec3 wind = stepInput.wind.xyz;
    stepFlutterWave = stepInput.flutterWave;
    uint firstRecord = stepInput.firstRecord, recordCount = stepInput.recordCount;
    bool forced = plantInfo[p].forced != 0u;
    if (forced) applyRecords(first, count, constantBase, firstRecord, recordCount);
    bool windDropped = detectWindDrop(p, length(wind), variants[v].restorationWindDrop);
    for (uint s = 1u; s < count; ++s) updateSegment(first + s, constantBase + s, first, v, wind, windDropped, forced);
    for (uint s = 1u; s < count; ++s) {
        uint c = constantBase + s;
        vec4 chainRotation = quatMul(constants[c].relativeFrame, state[first + s].local);
        uint parent = uint(constants[c].parent);
        state[first + s].worldFrame = renormalise(quatMul(state[first + parent].worldFrame, chainRotation));
    }
    if (!forced) return;
    bool spheres = false;
    for (uint r = firstRecord; r < firstRecord + recordCount; ++r) spheres = spheres || records[r].kind == FROND_FORCE_SPHERE;
    plantInfo[p].deepest = spheres ? resolveColliders(first, count, constantBase, firstRecord, recordCount) : 0.0;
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
    else stepPlant(p, plant.firstSegment, plant.segmentCount, plant.firstConstant, plant.variant, sc.step);
}
