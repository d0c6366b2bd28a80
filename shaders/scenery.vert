#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

// The scenery (engine/stage/scenery.h): colliders and rain streaks, world-space vertices with a
// colour each, lit on the CPU.

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec4 inColor;

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec3 outWorld;  // ground.frag's shadow lookup

void main() {
    outColor = inColor;
    outWorld = inPosition;
    gl_Position = pc.viewProj * vec4(inPosition, 1.0);
}
