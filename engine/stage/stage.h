// What is drawn: a field of one or more plants. Plants share a few mesh variants (each a
// generated plant with its own leaf arrangement, its skeleton and vertex tags); each plant has
// its placement and its own run of segments in one array of all plants' poses and matrices.
// No Vulkan: engine/gpu uploads these arrays (see engine/stage/geometry.h).
#pragma once

#include <vector>

#include "engine/plant/plant.h"
#include "engine/scene/scene.h"
#include "engine/skin/skin.h"

namespace frond {

struct PlantVariant {
    PlantMesh mesh;
    Skeleton skeleton;
    std::vector<uint32_t> tags;    // per vertex: segment within the plant
    std::vector<uint32_t> colors;  // per vertex: packed RGBA8, linear
};

struct PlantInstance {
    uint32_t variant = 0;
    uint32_t segmentBase = 0;      // first of this plant's segments in Stage::local/matrices
    glm::mat4 placement{1.0f};     // model to world: position, turn about +Y, uniform scale
};

struct Stage {
    std::vector<PlantVariant> variants;
    std::vector<PlantInstance> plants;
    std::vector<glm::quat> local;          // per segment of every plant: the pose
    std::vector<SegmentMatrix> matrices;   // per segment of every plant
    Bounds bounds;                         // world-space bounds of the field at rest
};

// Lays out scene.field.plants plants; deterministic in scene.plant.seed and scene.field.seed.
Stage createStage(const Scene& scene);

// Re-cuts every variant into `segments` per part and re-tags every vertex; meshes untouched.
void resegmentStage(Stage& stage, int segments);

// A deterministic test pose at time t seconds (see PoseDef), then the matrices from it.
void poseStage(Stage& stage, const PoseDef& pose, double t);
// Matrices of every plant from Stage::local.
void updateMatrices(Stage& stage);

size_t stageVertexCount(const Stage& stage);  // over all plants

uint32_t packColor(glm::vec3 linear);

// The camera of a frame: the field's rest bounds framed at the render's aspect ratio, with
// the scene camera's margin leaving room for motion. Clip space as Vulkan wants it.
glm::mat4 stageViewProjection(const Stage& stage, const Scene& scene);

}  // namespace frond
