// The sky and the distance fog of a landscape (a stage with a ground, issue 20), for the
// fragment shaders that include it after shared.h. Colours are linear; callers encode gamma.
// pc.sunDir.w and pc.sunColor.w carry the fog's start and end (eye distance, metres; an end of
// 0: no fog, and no sky is drawn).

// The haze at the horizon: what the far ground fades into, and the sky's colour at eye level.
const vec3 kSkyHorizon = vec3(0.50, 0.62, 0.78);
const vec3 kSkyZenith = vec3(0.10, 0.24, 0.56);

vec3 skyColor(vec3 dir) {
    float e = dir.y;
    vec3 c = mix(kSkyHorizon, kSkyZenith, pow(clamp(e, 0.0, 1.0), 0.55));
    c = mix(c, kSkyHorizon * 0.9, clamp(-e * 6.0, 0.0, 1.0));  // below the horizon: haze
    float s = max(dot(dir, pc.sunDir.xyz), 0.0);
    return c + pc.sunColor.rgb * (8.0 * pow(s, 2000.0) + 0.35 * pow(s, 24.0));  // the disc and its glow
}

// How much of the haze covers a point `eyeDistance` metres away: none before the fog's start,
// rising smoothly to all of it at its end, so the far ground and its skirt melt into
// kSkyHorizon, the sky's own colour at eye level, and the ground has no edge against the sky.
float fogAmount(float eyeDistance) {
    if (pc.sunColor.w <= 0.0) return 0.0;
    float t = clamp((eyeDistance - pc.sunDir.w) / (pc.sunColor.w - pc.sunDir.w), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}
