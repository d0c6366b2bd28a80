#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "sky.glsl"

// The scenery's colours are display values (lit and encoded on the CPU): the haze is mixed in
// encoded too.
layout(location = 0) in vec4 inColor;
layout(location = 1) in vec3 inWorld;  // scenery.vert's for ground.frag; unread here
layout(location = 0) out vec4 outColor;

void main() {
    vec3 haze = pow(kSkyHorizon, vec3(1.0 / 2.2));
    outColor = vec4(mix(inColor.rgb, haze, fogAmount(1.0 / gl_FragCoord.w)), inColor.a);
}
