// What is drawn: the plant mesh, its skeleton and tags, per-vertex colours, and the pose and
// segment matrices of the current frame. No Vulkan: engine/gpu uploads Stage's arrays.
#pragma once

#include <vector>

#include "engine/plant/plant.h"
#include "engine/scene/scene.h"
#include "engine/skin/skin.h"

namespace frond {

struct Stage {
    PlantMesh mesh;
    Skeleton skeleton;
    std::vector<uint32_t> tags;      // per vertex: segment index (global: one plant for now)
    std::vector<uint32_t> colors;    // per vertex: packed RGBA8, linear
    std::vector<glm::quat> local;    // per segment: the pose
    std::vector<SegmentMatrix> matrices;
    glm::mat4 placement{1.0f};
};

Stage createStage(const Scene& scene);

// Re-cuts the skeleton into `segments` per part and re-tags every vertex; the mesh is untouched.
void resegmentStage(Stage& stage, int segments);

// A deterministic test pose at time t seconds (see PoseDef), then the matrices from it.
void poseStage(Stage& stage, const PoseDef& pose, double t);
void updateMatrices(Stage& stage);

uint32_t packColor(glm::vec3 linear);

// The camera of a frame of the scene: the rest mesh framed at the render's aspect ratio, with
// the scene camera's margin leaving room for motion. Clip space as Vulkan wants it.
glm::mat4 stageViewProjection(const Stage& stage, const Scene& scene);

}  // namespace frond
