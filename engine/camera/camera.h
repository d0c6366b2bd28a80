// The camera and light of a frame, and framing a set of points so the plant fills the view at
// any model scale. Pure math: the GPU layer receives the resulting matrices.
#pragma once

#include <span>
#include <vector>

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

// A key of a camera path (scene key camera.path): where the camera stands and looks at time t.
struct CameraKey {
    double t = 0.0;           // s
    glm::vec3 position{0.0f}, target{0.0f};  // world metres; never equal
};

struct CameraDef {
    float yawDegrees = 35.0f;
    float pitchDegrees = 12.0f;
    float fovDegrees = 35.0f;
    float margin = 1.15f;  // >1 leaves room around the framed bounds (for motion)
    std::vector<CameraKey> path;  // empty: frame the bounds; else at least 2 keys, t increasing
};

CameraDef defaultCameraDef();

// Places the camera so the sphere around `bounds` fits the vertical and horizontal field of
// view at the given aspect ratio (width / height).
Camera frameBounds(const Bounds& bounds, const CameraDef& def, float aspect);

glm::vec3 cameraPosition(const Camera& camera);
// The unit direction from the camera through the point (x, y) of the image, each in -1 .. 1
// (x to the right, y up), at the given aspect ratio: the viewer's picking ray.
glm::vec3 cameraRay(const Camera& camera, float aspect, float x, float y);
// The camera of `path` (2 or more keys, times increasing) at time t: position and target each
// on a Catmull-Rom spline through the keys (it passes through every key, with a continuous
// velocity), held at the first key before it and at the last after it. `farPlane` metres deep.
Camera cameraOnPath(std::span<const CameraKey> path, double t, float fovY, float farPlane);

// Vulkan clip space: y down, depth 0..1.
glm::mat4 viewProjection(const Camera& camera, float aspect);

}  // namespace frond
