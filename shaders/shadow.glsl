// The sun's shadow map (engine/gpu/shadow.h) as a receiver reads it, for the fragment shaders
// that include it after shared.h with FROND_SHADOW_RECEIVER defined (shared.h then declares
// the ShadowConstants block): plant.frag and ground.frag.

layout(set = FROND_SET_FRAME, binding = FROND_BINDING_SHADOW_MAP) uniform sampler2DShadow shadowMap;

bool shadowsOn() { return shadow.params.x > 0.5; }

// How much of the sun reaches `world` (1 lit, 0 in shadow), filtered over 3x3 texels: four
// taps half a texel from the centre, each a bilinear 2x2 depth comparison, weigh the nine
// texels as a tent (percentage-closer filtering). The receiver is moved a little toward the sun
// first, so that a surface does not shadow itself where its depth rounds below the map's
// (acne); the map's slope-scaled depth bias does the rest. Outside the map nothing casts.
// `coarse`: one tap at the centre, a bilinear 2x2 comparison, for a far plant's cards, whose
// texels are larger than the map's: in a meadow of cards, dropping the four-tap lookup altogether
// took lavapipe's view from 114 to 95 ms.
float sunVisibility(vec3 world, bool coarse) {
    if (!shadowsOn()) return 1.0;
    const vec4 s = shadow.lightViewProj * vec4(world + pc.sunDir.xyz * shadow.params.z, 1.0);
    const vec2 uv = s.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return 1.0;
    // Beyond the map's far side the depth is clamped: anything the map holds lies in front.
    const float depth = min(s.z, 1.0);
    if (coarse) return texture(shadowMap, vec3(uv, depth));
    const float h = 0.5 * shadow.params.y;
    float lit = 0.0;
    lit += texture(shadowMap, vec3(uv + vec2(-h, -h), depth));
    lit += texture(shadowMap, vec3(uv + vec2(h, -h), depth));
    lit += texture(shadowMap, vec3(uv + vec2(-h, h), depth));
    lit += texture(shadowMap, vec3(uv + vec2(h, h), depth));
    return 0.25 * lit;
}
