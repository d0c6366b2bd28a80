#include "engine/view/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace frond {

Bounds computeBounds(std::span<const glm::vec3> points) {
    if (points.empty()) return {};
    Bounds b{points[0], points[0]};
    for (const glm::vec3& p : points) {
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
    }
    return b;
}

CameraDef defaultCameraDef() { return CameraDef{}; }

Camera frameBounds(const Bounds& bounds, const CameraDef& def, float aspect) {
    Camera c;
    c.target = 0.5f * (bounds.min + bounds.max);
    c.yaw = glm::radians(def.yawDegrees);
    c.pitch = glm::radians(def.pitchDegrees);
    c.fovY = glm::radians(def.fovDegrees);
    const float radius = std::max(0.5f * glm::length(bounds.max - bounds.min), 1e-4f) * def.margin;
    const float halfY = 0.5f * c.fovY;
    const float halfX = std::atan(std::tan(halfY) * aspect);
    c.distance = radius / std::sin(std::min(halfX, halfY));
    c.nearPlane = std::max(c.distance - 4.0f * radius, c.distance * 0.01f);
    c.farPlane = c.distance + 4.0f * radius;
    return c;
}

glm::vec3 cameraPosition(const Camera& c) {
    const glm::vec3 dir(std::cos(c.pitch) * std::sin(c.yaw), std::sin(c.pitch),
                        std::cos(c.pitch) * std::cos(c.yaw));
    return c.target + c.distance * dir;
}

glm::mat4 viewProjection(const Camera& c, float aspect) {
    const glm::mat4 view = glm::lookAt(cameraPosition(c), c.target, glm::vec3(0, 1, 0));
    glm::mat4 proj = glm::perspective(c.fovY, aspect, c.nearPlane, c.farPlane);
    proj[1][1] *= -1.0f;  // Vulkan's clip space has y pointing down
    return proj * view;
}

}  // namespace frond
