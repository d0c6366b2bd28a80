#include "engine/stage/stage.h"

#include <cmath>
#include <numbers>

#include "engine/view/camera.h"

namespace frond {

uint32_t packColor(glm::vec3 c) {
    const glm::vec3 q = glm::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f;
    return uint32_t(q.r) | (uint32_t(q.g) << 8) | (uint32_t(q.b) << 16) | (255u << 24);
}

Stage createStage(const Scene& scene) {
    Stage s;
    s.mesh = generatePlant(scene.plant);
    s.colors.resize(s.mesh.positions.size());
    for (const Part& part : s.mesh.parts)
        for (uint32_t v = part.firstVertex; v < part.firstVertex + part.vertexCount; ++v)
            s.colors[v] = packColor(part.color);
    resegmentStage(s, scene.segments);
    return s;
}

void resegmentStage(Stage& s, int segments) {
    s.skeleton = segmentPlant(s.mesh, segments);
    tagVertices(s.mesh, s.skeleton, s.tags);
    s.local.assign(s.skeleton.segments.size(), glm::quat(1, 0, 0, 0));
    s.matrices.resize(s.skeleton.segments.size());
    updateMatrices(s);
}

void poseStage(Stage& s, const PoseDef& pose, double t) {
    float degrees = 0.0f;
    switch (pose.kind) {
    case PoseKind::Rest: break;
    case PoseKind::Bend: degrees = pose.bendDegrees; break;
    case PoseKind::Sway:
        degrees = pose.bendDegrees *
                  float(std::sin(2.0 * std::numbers::pi * t / double(pose.swayPeriod)));
        break;
    }
    bendPose(s.skeleton, glm::radians(degrees), s.local);
    updateMatrices(s);
}

glm::mat4 stageViewProjection(const Stage& s, const Scene& scene) {
    const float aspect = float(scene.render.width) / float(scene.render.height);
    const Camera camera = frameBounds(computeBounds(s.mesh.positions), scene.camera, aspect);
    return viewProjection(camera, aspect);
}

void updateMatrices(Stage& s) {
    computeSegmentMatrices(s.skeleton, s.local, s.placement, s.matrices);
}

}  // namespace frond
