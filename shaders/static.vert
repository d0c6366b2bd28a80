#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

// Vertices already in world space: skinned on the CPU (the baseline), or the unskinned rest
// mesh (the benchmark's floor). The segment attribute is unused.

layout(location = FROND_ATTR_POSITION) in vec3 inPosition;
layout(location = FROND_ATTR_NORMAL) in vec3 inNormal;
layout(location = FROND_ATTR_COLOR) in vec4 inColor;
layout(location = FROND_ATTR_UV) in vec2 inUv;

// FROND_DEPTH_ONLY (the shadow pass, engine/gpu/shadow.h): only what shadow.frag reads.
#ifndef FROND_DEPTH_ONLY
layout(location = 0) out vec3 outNormal;
layout(location = 2) out vec3 outWorld;
layout(location = 4) flat out uint outFade;  // always 0: these paths draw no impostors
#endif
layout(location = 1) out vec4 outColor;
layout(location = 3) out vec2 outUv;

void main() {
#ifndef FROND_DEPTH_ONLY
    outNormal = inNormal;
    outWorld = inPosition;
    outFade = 0u;
#endif
    outColor = inColor;
    outUv = inUv;
    gl_Position = pc.viewProj * vec4(inPosition, 1.0);
}
