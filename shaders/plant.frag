#version 450
#extension GL_GOOGLE_include_directive : require
#define FROND_SHADOW_RECEIVER 1
#include "shared.h"
#include "sky.glsl"
#include "shadow.glsl"

// One sun, a sky/ground hemisphere ambient, double-sided leaves: a back face is lit with its
// normal flipped, and a little light passes through a thin leaf. (Single-sided materials are
// drawn with back faces culled, so only double-sided ones ever show a back face.)
// With shadows (engine/gpu/shadow.h) the sun is masked by the shadow map, light through a leaf
// lit from behind glows more (a thin leaf scatters forward: strongest looking toward the sun),
// and the ambient is the sky's own colours, zenith overhead and horizon to the side, over a
// bounce from the ground below. Without shadows the light is as it was before them.
// The base colour is the vertex colour (glTF's baseColorFactor times COLOR_0, linear) times the
// base colour texture (sRGB, decoded by the sampler; 1x1 white when there is none). Alpha mask
// materials discard below their cutoff. Unlit materials (KHR_materials_unlit) show the base
// colour with only a mild sky-to-ground gradient, so their shape still reads in motion.

layout(set = FROND_SET_MATERIAL, binding = FROND_BINDING_BASE_COLOR) uniform sampler2D baseColorTexture;

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inColor;
layout(location = 2) in vec3 inWorld;
layout(location = 3) in vec2 inUv;
layout(location = 4) flat in uint inFade;  // shared.h FROND_FADE_SHIFT: 0 draws every pixel

layout(location = 0) out vec4 outColor;

// The share of the sun a leaf lit from behind passes on (without shadows 0.25: the leaves then
// glowed in every shade).
const float kThrough = 0.4;

// The sky's light on a surface facing n: its colours (sky.glsl) scaled to the plain ambient's
// brightness, with the ground's bounce (ambient.w of it) from below.
vec3 skyAmbient(vec3 n) {
    const float kSkyToAmbient = 0.7;  // kSkyHorizon's luminance (0.60) to pc.ambient's (0.42)
    vec3 sky = kSkyToAmbient * mix(kSkyHorizon, kSkyZenith, 0.5 * clamp(n.y, 0.0, 1.0));
    return mix(pc.ambient.rgb * pc.ambient.w, sky, 0.5 + 0.5 * n.y);
}

// An 8x8 ordered-dither threshold (Bayer): 64 levels, neighbours far apart in it, so a fade of
// q / 127 keeps an even scatter of the pixels rather than a growing blob.
float ditherThreshold(uvec2 p) {
    const uint x = p.x & 7u, xy = (p.x ^ p.y) & 7u;
    const uint b = ((xy & 1u) << 5) | ((x & 1u) << 4) | ((xy & 2u) << 2) | ((x & 2u) << 1) | ((xy & 4u) >> 1) | ((x & 4u) >> 2);
    return (float(b) + 0.5) / 64.0;
}

void main() {
    if (inFade != 0u) {  // a plant between its mesh and its impostor: complementary screen doors
        const bool keep = ditherThreshold(uvec2(gl_FragCoord.xy)) < float(inFade & FROND_FADE_STEPS) / float(FROND_FADE_STEPS);
        if (keep != ((inFade & FROND_FADE_IMPOSTOR) != 0u)) discard;
    }
    vec4 base = inColor * texture(baseColorTexture, inUv);
    if (base.a < material.alphaCutoff) discard;
    vec3 n = normalize(inNormal);
    if (!gl_FrontFacing) n = -n;
    float hemi = 0.5 + 0.5 * n.y;
    vec3 lit;
    if (material.unlit == FROND_MATERIAL_UNLIT) {
        lit = base.rgb * mix(0.8, 1.0, hemi);
    } else if (!shadowsOn()) {
        vec3 l = pc.sunDir.xyz;
        float direct = max(dot(n, l), 0.0);
        float through = 0.25 * max(dot(-n, l), 0.0);  // translucency of thin leaves
        vec3 ambient = mix(pc.ambient.rgb * pc.ambient.w, pc.ambient.rgb, hemi);
        lit = base.rgb * (ambient + pc.sunColor.rgb * (direct + through));
    } else {  // shadows on
        vec3 l = pc.sunDir.xyz;
        float sun = sunVisibility(inWorld, (inFade & FROND_FADE_IMPOSTOR) != 0u);  // cards: one tap
        float direct = max(dot(n, l), 0.0);
        // A leaf lit from behind glows with the light through it, unless the leaf is shaded.
        float through = kThrough * max(dot(-n, l), 0.0);
        lit = base.rgb * (skyAmbient(n) + pc.sunColor.rgb * sun * (direct + through));
    }
    lit = mix(lit, kSkyHorizon, fogAmount(1.0 / gl_FragCoord.w));  // 1 / w: the eye distance
    // Linear to display: the colour target is UNORM, so encode gamma here.
    outColor = vec4(pow(clamp(lit, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
