#version 450
#define FROND_CULL_COMPUTE 1
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

// The GPU path's draw lists (engine/gpu/draw_list.h): one invocation per plant tests its
// every-pose sphere against the frustum, picks its level of detail from the screen-space error
// and appends its segment base to the instance list of its mesh and level, counting it into
// that level's indirect draw commands. The CPU and static paths make the same choice in C++
// (engine/camera/view_choice.h); keep the two alike.
// With shadows it also lists the sun's casters (engine/gpu/shadow.h) for the shadow pass, a
// level coarser: a plant outside the view still casts when its shadow may fall into it, so its
// sphere is swept along the sun's rays down to the lowest ground it may shade.
// With impostors (engine/gpu/impostor.h) a far plant is listed in its mesh's impostor list,
// and one in the fade band in both, each entry carrying the fade in its top byte.

layout(local_size_x = FROND_CULL_GROUP_SIZE) in;

layout(std430, binding = FROND_CULL_BINDING_PLANTS) readonly buffer Plants { CullPlant plants[]; };
layout(std430, binding = FROND_CULL_BINDING_MESHES) readonly buffer Meshes { CullMesh meshes[]; };
layout(std430, binding = FROND_CULL_BINDING_COMMANDS) buffer Commands { uint commands[]; };
layout(std430, binding = FROND_CULL_BINDING_INSTANCES) writeonly buffer Instances { uint instances[]; };
layout(std430, binding = FROND_CULL_BINDING_LEVELS) buffer Levels { uint levels[]; };
layout(std430, binding = FROND_CULL_BINDING_SHADOW_COMMANDS) buffer ShadowCommands { uint shadowCommands[]; };
layout(std430, binding = FROND_CULL_BINDING_SHADOW_INSTANCES) writeonly buffer ShadowInstances { uint shadowInstances[]; };

layout(push_constant) uniform CullPush {
    CullConstants pc;
};

vec4 row(int r) { return vec4(pc.viewProj[0][r], pc.viewProj[1][r], pc.viewProj[2][r], pc.viewProj[3][r]); }

// The sphere at c moved along d (a capsule, d = 0: the sphere) is outside the frustum only if
// both its ends are beyond one plane by its radius: conservative, it never drops what shows.
bool sweptVisible(vec3 c, float radius, vec3 d) {
    const vec4 r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
    vec4 planes[6] = vec4[6](r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2);
    for (int i = 0; i < 6; ++i) {
        const float near = max(dot(planes[i].xyz, c), dot(planes[i].xyz, c + d)) + planes[i].w;
        if (near < -radius * length(planes[i].xyz)) return false;
    }
    return true;
}

// Appends a plant's segment base to its mesh level's list, counting it into every section's
// command.
#define APPEND(cmds, list, m, level, base) { \
    const uint first = m.firstCommand[level]; \
    const uint at = atomicAdd(cmds[first * 5 + 1], 1u); \
    for (uint k = 1; k < m.commandCount[level]; ++k) atomicAdd(cmds[(first + k) * 5 + 1], 1u); \
    list[m.firstInstance[level] + at] = base; }

// The coarsest level whose deviation projects to at most the threshold; with hysteresis
// (FROND_LOD_HYSTERESIS) once the plant has a level.
uint chooseLevel(vec4 error, float pixelsPerMetre, uint previous) {
    const float t = pc.lodPixels;
    uint level = previous;
    if (level == FROND_LOD_NONE) {
        level = 0;
        while (level + 1 < FROND_LOD_LEVELS && error[level + 1] * pixelsPerMetre <= t) ++level;
        return level;
    }
    level = min(level, FROND_LOD_LEVELS - 1);
    while (level + 1 < FROND_LOD_LEVELS && error[level + 1] * pixelsPerMetre <= t * FROND_LOD_HYSTERESIS) ++level;
    while (level > 0 && error[level] * pixelsPerMetre > t) --level;
    return level;
}

// The fade toward the impostor (shared.h FROND_IMPOSTOR_BAND): 0 the mesh alone, FROND_FADE_STEPS
// the impostor alone; draw_list.cpp's impostorFade is its twin.
uint impostorFade(float error, float pixelsPerMetre) {
    const float s = error * pixelsPerMetre / pc.impostorPixels;
    return uint(floor(clamp((FROND_IMPOSTOR_BAND - s) / (FROND_IMPOSTOR_BAND - 1.0), 0.0, 1.0) * float(FROND_FADE_STEPS) + 0.5));
}

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= pc.plants) return;
    const CullPlant p = plants[i];
    const CullMesh m = meshes[p.mesh];
    uint level;
    uint fade = 0u;  // toward the impostor, 0..FROND_FADE_STEPS
    if (pc.forcedLevel >= 0) {
        level = uint(pc.forcedLevel);
    } else {
        // Projected size at the sphere's near side: clip w is the distance along the view axis.
        const float w = max(dot(row(3).xyz, p.sphere.xyz) + row(3).w - p.sphere.w, 1e-3);
        const float perMetre = length(row(1).xyz) * 0.5 * pc.targetHeight * p.scale / w;
        level = chooseLevel(m.error, perMetre, levels[i]);
        levels[i] = level;
        if (pc.impostorPixels > 0.0 && m.impostor.y != 0u) fade = impostorFade(m.impostorError.x, perMetre);
    }
    const uint impostorBase = p.segmentBase | ((FROND_FADE_IMPOSTOR | fade) << FROND_FADE_SHIFT);
    if (pc.shadows != 0u) {
        // A shadow falls at most the sphere's height plus the ground's relief below its top.
        const vec3 sweep = pc.sweep.xyz * (2.0 * p.sphere.w + pc.sweep.w);
        const uint coarser = min(level + pc.shadowShift, FROND_LOD_LEVELS - 1);
        // A caster is the impostor once the view's fade is past half (the shadow is not
        // dithered), or from FROND_SHADOW_CARD_LEVEL on where the plant has one.
        const bool cards = 2u * fade > FROND_FADE_STEPS ||
                           (level >= FROND_SHADOW_CARD_LEVEL && pc.impostorPixels > 0.0 && m.impostor.y != 0u);
        if (pc.cull == 0u || sweptVisible(p.sphere.xyz, p.sphere.w, sweep)) {
            if (cards) {
                const uint at = atomicAdd(shadowCommands[m.impostor.x * 5 + 1], 1u);
                shadowInstances[m.impostor.z + at] = p.segmentBase | ((FROND_FADE_IMPOSTOR | FROND_FADE_STEPS) << FROND_FADE_SHIFT);
            } else {
                APPEND(shadowCommands, shadowInstances, m, coarser, p.segmentBase)
            }
        }
    }
    if (pc.cull != 0u && !sweptVisible(p.sphere.xyz, p.sphere.w, vec3(0.0))) return;
    if (fade > 0u) {
        const uint at = atomicAdd(commands[m.impostor.x * 5 + 1], 1u);
        instances[m.impostor.z + at] = impostorBase;
    }
    if (fade < FROND_FADE_STEPS) APPEND(commands, instances, m, level, p.segmentBase | (fade << FROND_FADE_SHIFT))
}
