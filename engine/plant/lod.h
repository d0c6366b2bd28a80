// Levels of detail of a plant's mesh (issue 11): simplified triangle lists over the same
// vertices, so every vertex keeps its segment tag and the skinning is unchanged. Each part is
// simplified on its own with its borders locked (meshoptimizer), so a part keeps its outline,
// stays in its own vertex range and never joins another; static parts (pot, soil) too. A
// flat-shaded model (each triangle with its own vertices, so every edge a border) keeps all its
// triangles at every level: the kenney tree does. Welding equal positions first was tried and
// simplified less within the error budget, not more. Not yet done: choosing a level per plant
// when drawing (issue 11); these levels are built and reported by frond info.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/plant/plant.h"

namespace frond {

inline constexpr int kLodLevels = 4;  // 0: the mesh as made; 1 to 3 simplified

// What each level aims at per part: a share of its triangles, and the largest deviation the
// simplifier may make, as a fraction of the part's extent. A level stops at whichever comes
// first, so a part whose locked border or error budget leaves nothing to collapse keeps more.
inline constexpr float kLodTriangleShare[kLodLevels] = {1.0f, 0.5f, 0.15f, 0.04f};
inline constexpr float kLodRelativeError[kLodLevels] = {0.0f, 0.01f, 0.03f, 0.1f};
inline constexpr int kLodFreeSheetLevel = 2;
inline constexpr float kLodNormalWeight = 0.45f;

struct MeshLod {
    std::vector<uint32_t> indices;      // triangle list into PlantMesh::positions, part by part
    std::vector<uint32_t> partFirstIndex, partIndexCount;  // per part of the mesh, into `indices`
    float error = 0.0f;                 // the largest deviation a part's simplification reports,
                                        // metres
};

// kLodLevels levels of `mesh`; [0] is the mesh's own indices. Deterministic; allocates.
std::vector<MeshLod> buildLods(const PlantMesh& mesh);

}  // namespace frond
