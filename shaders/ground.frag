#version 450
#extension GL_GOOGLE_include_directive : require
#define FROND_SHADOW_RECEIVER 1
#include "shared.h"
#include "sky.glsl"
#include "shadow.glsl"

// The ground (engine/stage/ground.h) receiving the plants' shadows. Its colours were lit on the
// CPU (stageGeometry: ambient plus sun, display-encoded); where the shadow map hides the sun,
// only the ambient share of that light is left, the share found from the triangle's own normal
// (its screen derivatives) as the CPU found it from the vertex's.
layout(location = 0) in vec4 inColor;
layout(location = 1) in vec3 inWorld;
layout(location = 0) out vec4 outColor;

void main() {
    vec3 color = inColor.rgb;
    if (shadowsOn()) {
        vec3 n = normalize(cross(dFdx(inWorld), dFdy(inWorld)));
        if (n.y < 0.0) n = -n;  // the ground faces up whichever way the screen winds it
        const vec3 ambient = mix(pc.ambient.rgb * pc.ambient.w, pc.ambient.rgb, 0.5 + 0.5 * n.y);
        const vec3 sun = pc.sunColor.rgb * max(dot(n, pc.sunDir.xyz), 0.0);
        const vec3 kept = (ambient + sun * sunVisibility(inWorld, false)) / (ambient + sun);
        color = pow(pow(color, vec3(2.2)) * kept, vec3(1.0 / 2.2));
    }
    vec3 haze = pow(kSkyHorizon, vec3(1.0 / 2.2));
    outColor = vec4(mix(color, haze, fogAmount(1.0 / gl_FragCoord.w)), inColor.a);
}
