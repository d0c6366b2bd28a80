#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

// One sun, a sky/ground hemisphere ambient, double-sided leaves: a back face is lit with its
// normal flipped, and a little light passes through a thin leaf.

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec3 inColor;
layout(location = 2) in vec3 inWorld;

layout(location = 0) out vec4 outColor;

void main() {
    vec3 n = normalize(inNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 l = pc.sunDir.xyz;
    float direct = max(dot(n, l), 0.0);
    float through = 0.25 * max(dot(-n, l), 0.0);  // translucency of thin leaves
    float hemi = 0.5 + 0.5 * n.y;
    vec3 ambient = mix(pc.ambient.rgb * pc.ambient.w, pc.ambient.rgb, hemi);
    vec3 lit = inColor * (ambient + pc.sunColor.rgb * (direct + through));
    // Linear to display: the colour target is UNORM, so encode gamma here.
    outColor = vec4(pow(clamp(lit, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
