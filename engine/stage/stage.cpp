#include "engine/stage/stage.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/plant/random.h"
#include "engine/view/camera.h"

namespace frond {

uint32_t packColor(glm::vec3 c) {
    const glm::vec3 q = glm::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f;
    return uint32_t(q.r) | (uint32_t(q.g) << 8) | (uint32_t(q.b) << 16) | (255u << 24);
}

namespace {

PlantVariant createVariant(PlantDef def) {
    PlantVariant v;
    v.mesh = generatePlant(def);
    v.colors.resize(v.mesh.positions.size());
    for (const Part& part : v.mesh.parts)
        for (uint32_t i = part.firstVertex; i < part.firstVertex + part.vertexCount; ++i)
            v.colors[i] = packColor(part.color);
    return v;
}

// Jittered grid, centred on the origin. One plant stands at the origin unturned and unscaled,
// so a single-plant scene is exactly the generated plant.
void layOutField(Stage& s, const FieldDef& field, float plantWidth) {
    const int n = field.plants;
    if (n == 1) {
        s.plants.push_back({0, 0, glm::mat4(1.0f)});
        return;
    }
    const int columns = int(std::ceil(std::sqrt(double(n))));
    const int rows = (n + columns - 1) / columns;
    const float spacing = field.spacing > 0.0f ? field.spacing : plantWidth;
    Rng rng(field.seed);
    for (int i = 0; i < n; ++i) {
        const float gx = (float(i % columns) - 0.5f * float(columns - 1)) * spacing;
        const float gz = (float(i / columns) - 0.5f * float(rows - 1)) * spacing;
        const float jx = rng.uniform(-field.jitter, field.jitter) * spacing;
        const float jz = rng.uniform(-field.jitter, field.jitter) * spacing;
        const float turn = rng.uniform(0.0f, 2.0f * std::numbers::pi_v<float>);
        const float scale = rng.uniform(1.0f - field.scaleJitter, 1.0f + field.scaleJitter);
        const uint32_t variant = rng.nextU32() % uint32_t(s.variants.size());
        glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(gx + jx, 0.0f, gz + jz));
        m = glm::rotate(m, turn, glm::vec3(0, 1, 0));
        m = glm::scale(m, glm::vec3(scale));
        s.plants.push_back({variant, 0, m});
    }
}

void computeStageBounds(Stage& s) {
    bool first = true;
    for (const PlantInstance& p : s.plants) {
        const Bounds b = computeBounds(s.variants[p.variant].mesh.positions);
        for (int i = 0; i < 8; ++i) {
            const glm::vec3 corner(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y,
                                   i & 4 ? b.max.z : b.min.z);
            const glm::vec3 w = glm::vec3(p.placement * glm::vec4(corner, 1.0f));
            s.bounds.min = first ? w : glm::min(s.bounds.min, w);
            s.bounds.max = first ? w : glm::max(s.bounds.max, w);
            first = false;
        }
    }
}

}  // namespace

Stage createStage(const Scene& scene) {
    Stage s;
    const int variants = std::min(scene.field.plants, scene.field.variants);
    for (int v = 0; v < variants; ++v) {
        PlantDef def = scene.plant;
        def.seed = scene.plant.seed + uint32_t(v);
        s.variants.push_back(createVariant(def));
    }
    const Bounds b = computeBounds(s.variants[0].mesh.positions);
    const float width = std::max(b.max.x - b.min.x, b.max.z - b.min.z);
    layOutField(s, scene.field, 1.2f * width);
    resegmentStage(s, scene.segments);
    computeStageBounds(s);
    return s;
}

void resegmentStage(Stage& s, int segments) {
    for (PlantVariant& v : s.variants) {
        v.skeleton = segmentPlant(v.mesh, segments);
        tagVertices(v.mesh, v.skeleton, v.tags);
    }
    uint32_t base = 0;
    for (PlantInstance& p : s.plants) {
        p.segmentBase = base;
        base += uint32_t(s.variants[p.variant].skeleton.segments.size());
    }
    s.local.assign(base, glm::quat(1, 0, 0, 0));
    s.matrices.resize(base);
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
    for (const PlantInstance& p : s.plants) {
        const Skeleton& skeleton = s.variants[p.variant].skeleton;
        bendPose(skeleton, glm::radians(degrees),
                 std::span(s.local).subspan(p.segmentBase, skeleton.segments.size()));
    }
    updateMatrices(s);
}

void updateMatrices(Stage& s) {
    for (const PlantInstance& p : s.plants) {
        const Skeleton& skeleton = s.variants[p.variant].skeleton;
        const size_t n = skeleton.segments.size();
        computeSegmentMatrices(skeleton, std::span(s.local).subspan(p.segmentBase, n),
                               p.placement, std::span(s.matrices).subspan(p.segmentBase, n));
    }
}

size_t stageVertexCount(const Stage& s) {
    size_t n = 0;
    for (const PlantInstance& p : s.plants) n += s.variants[p.variant].mesh.positions.size();
    return n;
}

glm::mat4 stageViewProjection(const Stage& s, const Scene& scene) {
    const float aspect = float(scene.render.width) / float(scene.render.height);
    const Camera camera = frameBounds(s.bounds, scene.camera, aspect);
    return viewProjection(camera, aspect);
}

}  // namespace frond
