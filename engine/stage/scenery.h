// Scenery: what is drawn beside the plants: the colliders as shaded spheres and the rain as short
// falling streaks (issue 10), as world-space triangles and lines with a colour per vertex,
// which engine/gpu/scenery.h draws after the plants, depth-tested against them. No Vulkan.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "engine/stage/stage.h"

namespace frond {

struct SceneryVertex {
    glm::vec3 position;  // world metres
    uint32_t color;      // packed RGBA8, linear (packColor)
};

// Vertices one frame may draw: every sphere (kSphereVertices each) and then as many streaks
// (two vertices each) as fit.
inline constexpr uint32_t kSceneryVertices = 65536;
inline constexpr uint32_t kSphereVertices = 16 * 10 * 6;  // 16 around, 10 from pole to pole

// Streaks: they fall at kStreakSpeed from kStreakTop above the field's rest bounds to the
// ground (over those bounds widened by their size on every side), kStreakLength long. What they show is the rain's rate and seed: each streak reappears
// at a new seeded place every fall, and as many fall at once as the rate gives over the field's
// ground in one fall time; the drops that land (forces.h) are drawn per plant from that rate.
inline constexpr float kStreakSpeed = 4.0f;   // m/s
inline constexpr float kStreakLength = 0.03f; // m
inline constexpr float kStreakTop = 0.3f;     // m
// At most this many streaks a frame: past a few thousand more lines read no more as rain, and
// on lavapipe 32,768 of them cost 8 ms a frame (frond bench, 100 plants, 640x360).
inline constexpr uint32_t kMaxStreaks = 8192;

struct SceneryCounts {
    uint32_t triangleVertices = 0;  // out[0 .. triangleVertices): triangles
    uint32_t lineVertices = 0;      // then out[triangleVertices ..): lines
};

// The scenery of the stage's forces at its motion time (nothing when it has none). No
// allocation; writes at most out.size() vertices.
SceneryCounts buildScenery(const Stage& stage, std::span<SceneryVertex> out);

}  // namespace frond
