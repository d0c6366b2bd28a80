#include "engine/camera/camera.h"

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
    const float tanY = std::tan(0.5f * c.fovY);
    const float tanX = tanY * aspect;

    // The camera looks at the box centre from direction `back`. A corner at (x, y) across the
    // view and z toward the camera fits when |x| <= (d - z) tanX and |y| <= (d - z) tanY; the
    // distance d is the least that fits all eight corners, then widened by the margin.
    c.distance = 1.0f;
    const glm::vec3 back = glm::normalize(cameraPosition(c) - c.target);
    const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
    const glm::vec3 up = glm::cross(back, right);
    const glm::vec3 half = 0.5f * (bounds.max - bounds.min);
    float distance = 0.0f, depth = 0.0f;
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner(i & 1 ? half.x : -half.x, i & 2 ? half.y : -half.y,
                               i & 4 ? half.z : -half.z);
        const float x = std::abs(glm::dot(corner, right)) * def.margin;
        const float y = std::abs(glm::dot(corner, up)) * def.margin;
        const float z = glm::dot(corner, back);
        distance = std::max({distance, z + x / tanX, z + y / tanY});
        depth = std::max(depth, std::abs(z));
    }
    const float radius = std::max(glm::length(half), 1e-4f);
    c.distance = std::max(distance, 1e-3f);
    c.nearPlane = std::max(c.distance - 2.0f * radius * def.margin, c.distance * 0.01f);
    c.farPlane = c.distance + 2.0f * radius * def.margin + depth;
    return c;
}

glm::vec3 cameraPosition(const Camera& c) {
    const glm::vec3 dir(std::cos(c.pitch) * std::sin(c.yaw), std::sin(c.pitch),
                        std::cos(c.pitch) * std::cos(c.yaw));
    return c.target + c.distance * dir;
}

glm::vec3 cameraRay(const Camera& c, float aspect, float x, float y) {
    const glm::vec3 forward = glm::normalize(c.target - cameraPosition(c));
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, forward);
    const float h = std::tan(0.5f * c.fovY);
    return glm::normalize(forward + (x * h * aspect) * right + (y * h) * up);
}

namespace {

// Uniform Catmull-Rom between b and c at u in [0, 1], with neighbours a and d.
glm::vec3 catmullRom(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, float u) {
    const float u2 = u * u, u3 = u2 * u;
    return 0.5f * ((2.0f * b) + (c - a) * u + (2.0f * a - 5.0f * b + 4.0f * c - d) * u2 + (3.0f * b - a - 3.0f * c + d) * u3);
}

}  // namespace

Camera cameraOnPath(std::span<const CameraKey> path, double t, float fovY, float farPlane) {
    size_t i = 0;
    while (i + 2 < path.size() && t >= path[i + 1].t) ++i;  // the span [i, i + 1] holding t
    const CameraKey& b = path[i];
    const CameraKey& c = path[i + 1];
    const CameraKey& a = path[i == 0 ? 0 : i - 1];
    const CameraKey& d = path[std::min(i + 2, path.size() - 1)];
    const float u = float(std::clamp((t - b.t) / (c.t - b.t), 0.0, 1.0));
    const glm::vec3 position = catmullRom(a.position, b.position, c.position, d.position, u);
    const glm::vec3 target = catmullRom(a.target, b.target, c.target, d.target, u);
    Camera camera;
    camera.target = target;
    const glm::vec3 back = position - target;
    camera.distance = std::max(glm::length(back), 1e-4f);
    const glm::vec3 dir = back / camera.distance;
    camera.pitch = std::asin(std::clamp(dir.y, -0.999f, 0.999f));  // lookAt needs a direction off +Y
    camera.yaw = std::atan2(dir.x, dir.z);
    camera.fovY = fovY;
    camera.nearPlane = std::max(0.01f, 0.002f * camera.distance);
    camera.farPlane = farPlane;
    return camera;
}

glm::mat4 viewProjection(const Camera& c, float aspect) {
    const glm::mat4 view = glm::lookAt(cameraPosition(c), c.target, glm::vec3(0, 1, 0));
    glm::mat4 proj = glm::perspective(c.fovY, aspect, c.nearPlane, c.farPlane);
    proj[1][1] *= -1.0f;  // Vulkan's clip space has y pointing down
    return proj * view;
}

}  // namespace frond
