// Which plants a frame draws and how finely (issue 11): a plant is drawn unless its every-pose
// sphere lies wholly outside the view frustum, at the coarsest level of detail whose deviation
// projects to at most a threshold in pixels (its screen-space error). shaders/cull.comp makes
// the same choice on the GPU path; these are its twins for the CPU and static paths and tests.
#pragma once

#include <array>
#include <cstdint>

#include <glm/glm.hpp>

namespace frond {

inline constexpr int kViewLevels = 4;              // engine/plant/lod.h kLodLevels
inline constexpr uint32_t kNoLevel = 0xffffffffu;  // no level chosen yet (FROND_LOD_NONE)
// FROND_LOD_HYSTERESIS: a plant moves to a coarser level once that level's error is below this
// share of the threshold, and back to a finer one once its own error exceeds the threshold.
inline constexpr float kLodHysteresis = 0.7f;
// The default threshold: a level's largest deviation may cover one pixel.
inline constexpr float kDefaultLodPixels = 1.0f;

// Vulkan clip space (0 <= z <= w): false only when the sphere is wholly outside one of the six
// planes.
bool sphereInFrustum(const glm::mat4& viewProj, glm::vec3 centre, float radius);

// Pixels that one world metre covers at the sphere's near side, for a target `height` pixels
// tall (from the projection's vertical scale and the clip w there; large up close).
float pixelsPerMetre(const glm::mat4& viewProj, float height, glm::vec3 centre, float radius);

// The coarsest level whose error (metres; error[0] is the mesh as made, usually 0) times
// pixelsPerMetre is at most `threshold`; once a plant has a level (`previous` is not
// kNoLevel), it moves coarser only below kLodHysteresis * threshold, finer above threshold.
uint32_t chooseLevel(const std::array<float, kViewLevels>& error, float pixelsPerMetre,
                     uint32_t previous, float threshold);

}  // namespace frond
