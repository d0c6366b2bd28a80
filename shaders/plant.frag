#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "sky.glsl"

// One sun, a sky/ground hemisphere ambient, double-sided leaves: a back face is lit with its
// normal flipped, and a little light passes through a thin leaf. (Single-sided materials are
// drawn with back faces culled, so only double-sided ones ever show a back face.)
// The base colour is the vertex colour (glTF's baseColorFactor times COLOR_0, linear) times the
// base colour texture (sRGB, decoded by the sampler; 1x1 white when there is none). Alpha mask
// materials discard below their cutoff. Unlit materials (KHR_materials_unlit) show the base
// colour with only a mild sky-to-ground gradient, so their shape still reads in motion.

layout(set = FROND_SET_MATERIAL, binding = FROND_BINDING_BASE_COLOR) uniform sampler2D baseColorTexture;

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inColor;
layout(location = 2) in vec3 inWorld;
layout(location = 3) in vec2 inUv;

layout(location = 0) out vec4 outColor;

void main() {
    vec4 base = inColor * texture(baseColorTexture, inUv);
    if (base.a < material.alphaCutoff) discard;
    vec3 n = normalize(inNormal);
    if (!gl_FrontFacing) n = -n;
    float hemi = 0.5 + 0.5 * n.y;
    vec3 lit;
    if (material.unlit == FROND_MATERIAL_UNLIT) {
        lit = base.rgb * mix(0.8, 1.0, hemi);
    } else {
        vec3 l = pc.sunDir.xyz;
        float direct = max(dot(n, l), 0.0);
        float through = 0.25 * max(dot(-n, l), 0.0);  // translucency of thin leaves
        vec3 ambient = mix(pc.ambient.rgb * pc.ambient.w, pc.ambient.rgb, hemi);
        lit = base.rgb * (ambient + pc.sunColor.rgb * (direct + through));
    }
    lit = mix(lit, kSkyHorizon, fogAmount(1.0 / gl_FragCoord.w));  // 1 / w: the eye distance
    // Linear to display: the colour target is UNORM, so encode gamma here.
    outColor = vec4(pow(clamp(lit, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
