// Scenery: what is drawn beside the plants: the colliders as shaded spheres and the rain as short
// falling streaks (issue 10), and on demand the wind's arrows (issue 20 part 3), as world-space
// triangles and lines with a colour per vertex,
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

// The wind's arrows: a kWindArrows x kWindArrows grid over the field's rest bounds, each arrow
// the wind at its place and the stage's motion time (the wind field's law over the wind as set,
// engine/stage/wind_field.h), kWindArrowLift above the ground (over the plants of a meadow,
// which stand under half a metre), coloured from blue (calm) through white (the mean) to red
// (twice the mean or more). An arrow's shaft is kWindArrowScale of a grid cell per unit of the
// mean wind's speed, so a gust is seen as a band of longer, redder arrows rolling downwind.
inline constexpr int kWindArrows = 24;
inline constexpr uint32_t kWindArrowVertices = 6;  // shaft and two barbs, as lines
inline constexpr float kWindArrowLift = 0.6f;      // m above the ground (or the bounds' floor)
inline constexpr float kWindArrowScale = 0.6f;     // cells of shaft at the mean wind's speed

// The scenery of the stage's forces at its motion time (nothing when it has none), and the
// wind's arrows after the rain's streaks when `windArrows` (none when the motion is not running).
// No allocation; writes at most out.size() vertices.
SceneryCounts buildScenery(const Stage& stage, std::span<SceneryVertex> out, bool windArrows = false);

}  // namespace frond
