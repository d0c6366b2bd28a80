#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "sky.glsl"

layout(location = 0) in vec4 inNear;
layout(location = 1) in vec4 inFar;
layout(location = 0) out vec4 outColor;

void main() {
    vec3 dir = normalize(inFar.xyz / inFar.w - inNear.xyz / inNear.w);
    outColor = vec4(pow(clamp(skyColor(dir), 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
