#include "engine/stage/scenery.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/plant/random.h"
#include "engine/stage/wind_field.h"

namespace frond {

namespace {

constexpr int kAround = 16, kDown = 10;
static_assert(kSphereVertices == uint32_t(kAround * kDown * 6));

// A point of the unit sphere: longitude i of kAround, latitude j of kDown from the top pole.
glm::vec3 spherePoint(int i, int j) {
    const float theta = float(j) * std::numbers::pi_v<float> / float(kDown);
    const float phi = float(i) * 2.0f * std::numbers::pi_v<float> / float(kAround);
    return glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
}

// Lit by a sun up and to the side, as the plants are (camera.h's lighting is not at hand here:
// a sphere reads as a sphere with any such light).
uint32_t shade(glm::vec3 normal) {
    const glm::vec3 sun = glm::normalize(glm::vec3(0.4f, 0.8f, 0.45f));
    const float light = 0.35f + 0.65f * std::max(0.0f, glm::dot(normal, sun));
    return packColor(glm::vec3(0.55f, 0.50f, 0.62f) * light);
}

uint32_t writeSphere(glm::vec3 centre, float radius, SceneryVertex* out) {
    uint32_t n = 0;
    for (int j = 0; j < kDown; ++j) {
        for (int i = 0; i < kAround; ++i) {
            const glm::vec3 a = spherePoint(i, j), b = spherePoint(i + 1, j);
            const glm::vec3 c = spherePoint(i, j + 1), d = spherePoint(i + 1, j + 1);
            const glm::vec3 normal = glm::normalize(a + b + c + d);  // flat per quad
            for (glm::vec3 p : {a, c, b, b, c, d}) out[n++] = {centre + radius * p, shade(normal)};
        }
    }
    return n;
}

// A uniform float in [0, 1) from three integers.
float hashUnit(uint64_t a, uint64_t b, uint64_t c) {
    Rng rng(a * 0x9e3779b97f4a7c15ULL + b, c);
    return rng.nextFloat();
}

// Blue at no wind, white at the mean wind's speed, red at twice it and more: white and red read
// against grass, soil and sky alike.
uint32_t arrowColor(float ratio) {
    const float u = std::clamp(ratio * 0.5f, 0.0f, 1.0f);
    const glm::vec3 calm(0.15f, 0.35f, 1.0f), mean(1.0f, 1.0f, 1.0f), strong(1.0f, 0.08f, 0.04f);
    return packColor(u < 0.5f ? glm::mix(calm, mean, u * 2.0f) : glm::mix(mean, strong, u * 2.0f - 1.0f));
}

// The wind's arrows (kWindArrowVertices each) into `line`; how many vertices were written. Each
// is the field's law at its place and the motion's time over the wind as set now: a plant feels
// a change of the set wind when its front reaches it (its delay), the arrows show it at once.
uint32_t writeWindArrows(const Stage& stage, SceneryVertex* line, size_t room) {
    const StageMotion& m = stage.motion;
    const glm::vec3 lo = stage.bounds.min, hi = stage.bounds.max;
    const float cell = std::max(hi.x - lo.x, hi.z - lo.z) / float(kWindArrows);
    const float meanSpeed = glm::length(m.wind);
    if (!(cell > 0.0f) || meanSpeed <= 0.0f) return 0;
    const glm::vec2 scroll = m.field.present ? windFieldScroll(m.field, m.time) : glm::vec2(0.0f);
    uint32_t n = 0;
    for (int j = 0; j < kWindArrows; ++j) {
        for (int i = 0; i < kWindArrows; ++i) {
            if (n + kWindArrowVertices > room) return n;
            const float x = lo.x + (float(i) + 0.5f) * (hi.x - lo.x) / float(kWindArrows);
            const float z = lo.z + (float(j) + 0.5f) * (hi.z - lo.z) / float(kWindArrows);
            const glm::vec3 wind =
                m.field.present ? sampleWindField(m.fieldLaw, glm::vec2(x, z), scroll, m.wind) : m.wind;
            const float speed = glm::length(wind);
            if (speed <= 0.0f) continue;
            const float floorY = stage.ground.present ? groundHeight(stage.ground, x, z) : lo.y;
            const glm::vec3 tail(x, floorY + kWindArrowLift, z);
            const glm::vec3 shaft = wind * (kWindArrowScale * cell / meanSpeed);
            const glm::vec3 head = tail + shaft;
            // Barbs a quarter of the shaft back from the head, turned 25 degrees either side
            // about the vertical (about x when the wind is vertical).
            const glm::vec3 dir = shaft / glm::length(shaft);
            glm::vec3 side = glm::cross(dir, glm::vec3(0, 1, 0));
            if (glm::length(side) < 1e-3f) side = glm::vec3(1, 0, 0);
            side = glm::normalize(side);
            const float barb = 0.25f * glm::length(shaft);
            const glm::vec3 back = -dir * (barb * 0.906f), out = side * (barb * 0.423f);
            const uint32_t color = arrowColor(speed / meanSpeed);
            for (glm::vec3 p : {tail, head, head, head + back + out, head, head + back - out})
                line[n++] = {p, color};
        }
    }
    return n;
}

// The colliders' spheres and the rain's streaks.
SceneryCounts forceScenery(const Stage& stage, std::span<SceneryVertex> out) {
    SceneryCounts counts;
    const StageMotion& m = stage.motion;
    if (!m.forces.active) return counts;
    const ForcesDef& def = m.forces.def;
    const double t = m.time;
    for (const ColliderDef& c : def.colliders) {
        if (counts.triangleVertices + kSphereVertices > out.size()) break;
        counts.triangleVertices += writeSphere(colliderCentre(c, t), c.radius, out.data() + counts.triangleVertices);
    }
    if (def.rain.rate <= 0.0f) return counts;
    // Over the field's rest bounds and as far again on every side, which a framing camera shows.
    const glm::vec3 size = stage.bounds.max - stage.bounds.min;
    const glm::vec3 lo = stage.bounds.min - size, hi = stage.bounds.max + size;
    const float top = stage.bounds.max.y + kStreakTop;
    const double fall = double(top) / double(kStreakSpeed);
    const double area = double(hi.x - lo.x) * double(hi.z - lo.z);
    const size_t room = (out.size() - counts.triangleVertices) / 2;
    const size_t streaks = std::min({room, size_t(kMaxStreaks), size_t(double(def.rain.rate) * area * fall)});
    const uint32_t color = packColor(glm::vec3(0.16f, 0.22f, 0.36f));
    SceneryVertex* line = out.data() + counts.triangleVertices;
    for (size_t i = 0; i < streaks; ++i) {
        // Streak i falls from the top every `fall` seconds, at its own phase; fall k is at its
        // own seeded place.
        const double phase = double(hashUnit(def.rain.seed, i, 0));
        const double progress = t / fall + phase;
        const double k = std::floor(progress);
        const float u = float(progress - k);
        const float x = lo.x + (hi.x - lo.x) * hashUnit(def.rain.seed, i, uint64_t(k) * 2 + 1);
        const float z = lo.z + (hi.z - lo.z) * hashUnit(def.rain.seed, i, uint64_t(k) * 2 + 2);
        const float y = top * (1.0f - u);
        *line++ = {glm::vec3(x, y + kStreakLength, z), color};
        *line++ = {glm::vec3(x, y, z), color};
    }
    counts.lineVertices = uint32_t(2 * streaks);
    return counts;
}

}  // namespace

SceneryCounts buildScenery(const Stage& stage, std::span<SceneryVertex> out, bool windArrows) {
    SceneryCounts counts = forceScenery(stage, out);
    if (windArrows && stage.motion.active) {
        const size_t used = counts.triangleVertices + counts.lineVertices;
        counts.lineVertices += writeWindArrows(stage, out.data() + used, out.size() - used);
    }
    return counts;
}

}  // namespace frond
