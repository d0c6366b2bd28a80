// The stage as the renderer draws it: one MeshData per plant variant, one Instance per plant.
// The spans point into the stage, which must outlive the renderer.
#pragma once

#include "engine/gpu/renderer.h"
#include "engine/stage/stage.h"

namespace frond {

inline gpu::Geometry stageGeometry(const Stage& stage) {
    gpu::Geometry g;
    for (const PlantVariant& v : stage.variants)
        g.meshes.push_back({v.mesh.positions, v.mesh.normals, v.tags, v.colors, v.mesh.indices});
    // Instances of one mesh must be contiguous for its instanced draw.
    for (uint32_t m = 0; m < stage.variants.size(); ++m)
        for (const PlantInstance& p : stage.plants)
            if (p.variant == m) g.instances.push_back({m, p.segmentBase});
    g.segmentCount = uint32_t(stage.matrices.size());
    return g;
}

}  // namespace frond
