#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

// GPU skinning: every vertex is moved by the matrix of the segment it is tagged to (paper
// section 3.2, done here in a vertex shader as the paper's future work proposes).

layout(location = FROND_ATTR_POSITION) in vec3 inPosition;
layout(location = FROND_ATTR_NORMAL) in vec3 inNormal;
layout(location = FROND_ATTR_SEGMENT) in uint inSegment;
layout(location = FROND_ATTR_COLOR) in vec4 inColor;
layout(location = FROND_ATTR_UV) in vec2 inUv;
layout(location = FROND_ATTR_SEGMENT_BASE) in uint inSegmentBase;

layout(std430, set = FROND_SET_FRAME, binding = FROND_BINDING_SEGMENTS) readonly buffer Segments {
    SegmentMatrix segments[];
};

// FROND_DEPTH_ONLY (the shadow pass, engine/gpu/shadow.h): only what shadow.frag reads.
#ifndef FROND_DEPTH_ONLY
layout(location = 0) out vec3 outNormal;
layout(location = 2) out vec3 outWorld;
layout(location = 4) flat out uint outFade;  // the entry's top byte (shared.h FROND_FADE_SHIFT)
#endif
layout(location = 1) out vec4 outColor;
layout(location = 3) out vec2 outUv;

void main() {
    // The instance list's entry: the segment base, and above it the plant's fade (impostor.h).
    SegmentMatrix m = segments[(inSegmentBase & FROND_SEGMENT_BASE_MASK) + inSegment];
    vec4 p = vec4(inPosition, 1.0);
    vec3 world = vec3(dot(m.rows[0], p), dot(m.rows[1], p), dot(m.rows[2], p));
#ifndef FROND_DEPTH_ONLY
    outNormal = vec3(dot(m.rows[0].xyz, inNormal), dot(m.rows[1].xyz, inNormal), dot(m.rows[2].xyz, inNormal));
    outWorld = world;
    outFade = inSegmentBase >> FROND_FADE_SHIFT;
#endif
    outColor = inColor;
    outUv = inUv;
    gl_Position = pc.viewProj * vec4(world, 1.0);
}
