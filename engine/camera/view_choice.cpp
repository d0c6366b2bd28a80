#include "engine/camera/view_choice.h"

#include <algorithm>

namespace frond {

namespace {

glm::vec4 row(const glm::mat4& m, int r) { return {m[0][r], m[1][r], m[2][r], m[3][r]}; }

}  // namespace

bool sphereInFrustum(const glm::mat4& viewProj, glm::vec3 centre, float radius) {
    const glm::vec4 r0 = row(viewProj, 0), r1 = row(viewProj, 1), r2 = row(viewProj, 2), r3 = row(viewProj, 3);
    const glm::vec4 planes[6] = {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2};
    for (const glm::vec4& p : planes)
        if (glm::dot(glm::vec3(p), centre) + p.w < -radius * glm::length(glm::vec3(p))) return false;
    return true;
}

float pixelsPerMetre(const glm::mat4& viewProj, float height, glm::vec3 centre, float radius) {
    const glm::vec4 r1 = row(viewProj, 1), r3 = row(viewProj, 3);
    const float w = std::max(glm::dot(glm::vec3(r3), centre) + r3.w - radius, 1e-3f);
    return glm::length(glm::vec3(r1)) * 0.5f * height / w;
}

uint32_t chooseLevel(const std::array<float, kViewLevels>& error, float perMetre, uint32_t previous,
                     float threshold) {
    uint32_t level = previous;
    if (level == kNoLevel) {
        level = 0;
        while (level + 1 < kViewLevels && error[level + 1] * perMetre <= threshold) ++level;
        return level;
    }
    level = std::min<uint32_t>(level, kViewLevels - 1);
    while (level + 1 < kViewLevels && error[level + 1] * perMetre <= threshold * kLodHysteresis) ++level;
    while (level > 0 && error[level] * perMetre > threshold) --level;
    return level;
}

}  // namespace frond
