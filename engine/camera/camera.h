// The camera and light of a frame, and framing a set of points so the plant fills the view at
// any model scale. Pure math: the GPU layer receives the resulting matrices.
#pragma once

#include <span>

#include <glm/glm.hpp>

namespace frond {

struct Bounds {
    glm::vec3 min{0.0f}, max{0.0f};
};

Bounds computeBounds(std::span<const glm::vec3> points);

struct Camera {
    glm::vec3 target{0.0f};
    float yaw = 0.6f;     // radians about +Y, 0 looks along -Z
    float pitch = 0.25f;  // radians above the horizon
    float distance = 1.0f;
    float fovY = 0.6f;    // radians
    float nearPlane = 0.01f, farPlane = 100.0f;
};

struct CameraDef {
    float yawDegrees = 35.0f;
    float pitchDegrees = 12.0f;
    float fovDegrees = 35.0f;
    float margin = 1.15f;  // >1 leaves room around the framed bounds (for motion)
};

CameraDef defaultCameraDef();

// Places the camera so the sphere around `bounds` fits the vertical and horizontal field of
// view at the given aspect ratio (width / height).
Camera frameBounds(const Bounds& bounds, const CameraDef& def, float aspect);

glm::vec3 cameraPosition(const Camera& camera);
// The unit direction from the camera through the point (x, y) of the image, each in -1 .. 1
// (x to the right, y up), at the given aspect ratio: the viewer's picking ray.
glm::vec3 cameraRay(const Camera& camera, float aspect, float x, float y);
// Vulkan clip space: y down, depth 0..1.
glm::mat4 viewProjection(const Camera& camera, float aspect);

}  // namespace frond
