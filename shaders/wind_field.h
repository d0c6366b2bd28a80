// The wind field (issue 20 part 3; scene key wind.field, docs/motion-model.md "The wind field"):
// one law, compiled by C++ (engine/stage/stage.cpp plantWind, for the scalar and batched paths)
// and by GLSL (shaders/sim.comp, the compute path), so that a change to it is one edit. Over the
// mean wind M (the plant's own wind at its delay, wind.h: ramps, the random walk and the cut ride
// on it), a plant at world x-z place p feels
//   (1 + G(p, t)) (M + |M| T N(p, t)),
// N a horizontal vector of two value noises of cell `scale` in the mean wind's frame, scrolled
// downwind at `speed` (frozen turbulence: the pattern a plant meets, one d metres downwind meets
// d / speed later), T the turbulence, and G the gust fronts: bands across the wind, `spacing`
// apart and `width` wide (a raised cosine), each of its own strength in [0.5, 1] x gusts.strength
// (seeded by its index), rolling downwind at the gusts' own speed. Continuous in place and time
// (quintic fades, bumps that vanish at their edges); both patterns tile every FROND_WIND_TILE
// cells or spacings along the wind, so the scrolls are wrapped in double on the CPU
// (windFieldScroll, engine/stage) and the floats here stay small however long it runs.
#ifndef FROND_SHADERS_WIND_FIELD_H
#define FROND_SHADERS_WIND_FIELD_H

#define FROND_WIND_TILE 256  // cells (and gust spacings) before both patterns repeat along the wind

#ifdef __cplusplus
#include <cmath>

#include "glsl_types.h"

namespace frond::gpu {
using glm::mix;  // floats have no ADL: name the overloads GLSL's built-ins resolve to
using std::abs;
using std::cos;
using std::floor;
#define FROND_WIND_INLINE inline
#else
#define FROND_WIND_INLINE
#endif

// The law's constants, as the CPU fills them from WindFieldDef (windFieldConstants) and as the
// compute pass pushes them (SimConstants::fieldAxis, fieldGusts, fieldSeed).
//   axis: xy the mean wind's horizontal unit direction (world x, z); z cells per metre (1 /
//         scale); w the turbulence T
//   gusts: x strength; y fronts per metre (1 / spacing); z the width's share of the spacing
//         (0, 1]; w unused

// A 32-bit integer hash (Chris Wellons' lowbias32): every bit of the input reaches every bit of
// the output, so neighbouring lattice points are unrelated.
FROND_WIND_INLINE uint windHash(uint x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

// The value in [-1, 1) at lattice point c of noise `seed`, tiling every FROND_WIND_TILE points
// on both axes. Exact in float (24 bits), so both languages agree on it bit for bit.
FROND_WIND_INLINE float windLattice(ivec2 c, uint seed) {
    uint h = windHash(uint(c.x & (FROND_WIND_TILE - 1)) + windHash(uint(c.y & (FROND_WIND_TILE - 1)) + seed));
    return float(h >> 8u) * (2.0f / 16777216.0f) - 1.0f;
}

// Value noise at q (cells): the lattice values blended with the quintic fade 6t^5 - 15t^4 +
// 10t^3, whose first and second derivatives vanish at the cell edges (no crease a plant
// crossing a cell would feel as a kink in its wind).
FROND_WIND_INLINE float windNoise(vec2 q, uint seed) {
    vec2 cell = floor(q);
    vec2 f = q - cell;
    vec2 u = f * f * f * (f * (f * 6.0f - 15.0f) + 10.0f);
    ivec2 c = ivec2(int(cell.x), int(cell.y));
    float a = windLattice(c, seed);
    float b = windLattice(c + ivec2(1, 0), seed);
    float d = windLattice(c + ivec2(0, 1), seed);
    float e = windLattice(c + ivec2(1, 1), seed);
    return mix(mix(a, b, u.x), mix(d, e, u.x), u.y);
}

// The field at world x-z place p: xyz T N (world, horizontal), w 1 + G. `scroll`: x how far
// the turbulence has moved downwind (cells, wrapped), y the gusts (spacings, wrapped).
FROND_WIND_INLINE vec4 windFieldAt(vec2 p, vec4 axis, vec4 gusts, uint seed, vec2 scroll) {
    vec2 across = vec2(-axis.y, axis.x);
    float along = dot(p, vec2(axis.x, axis.y));
    vec2 q = vec2(along * axis.z - scroll.x, dot(p, across) * axis.z);
    float nAlong = windNoise(q, windHash(seed));
    float nAcross = windNoise(q, windHash(seed + 0x9e3779b9u));
    vec2 turbulence = (vec2(axis.x, axis.y) * nAlong + across * nAcross) * axis.w;
    float g = along * gusts.y - scroll.y;  // spacings
    float band = floor(g);
    float x = (g - band - 0.5f) / gusts.z;  // -0.5..0.5 across the front's width
    float bump = abs(x) < 0.5f ? 0.5f + 0.5f * cos(6.28318530718f * x) : 0.0f;
    uint h = windHash(uint(int(band) & (FROND_WIND_TILE - 1)) + windHash(seed + 0x85ebca6bu));
    float strength = gusts.x * (0.5f + 0.5f * float(h >> 8u) * (1.0f / 16777216.0f));
    return vec4(turbulence.x, 0.0f, turbulence.y, 1.0f + strength * bump);
}

// The law itself: the mean wind and the field's turbulence (xyz, in the mean's frame) and gust
// factor (w), as the header's comment has it.
FROND_WIND_INLINE vec3 applyWindField(vec3 mean, vec4 field) {
    return field.w * (mean + length(mean) * vec3(field.x, field.y, field.z));
}

#ifdef __cplusplus
}  // namespace frond::gpu
#endif

#endif
