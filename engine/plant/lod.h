// Levels of detail of a plant's mesh (issue 11): simplified triangle lists over the same
// vertices, so every vertex keeps its segment tag and the skinning is unchanged. Each part is
// simplified on its own (meshoptimizer), so it stays in its own vertex range and never joins
// another; static parts (pot, soil) too. Borders are locked at levels 1 and 2, except a leaf's
// from level 2 on: a leaf is one open sheet whose every vertex but the middle columns lies on
// its outline, so a locked border leaves it nothing to collapse (the default plant's leaves
// stopped at 102 of 294 triangles). At level 3, drawn only where a part covers a few pixels,
// every border is free. Departures from the "borders locked", measured: with them the
// default plant's level 3 kept 2,262 of 7,740 triangles, and 1,000 plants drew 2.26 M.
// At levels 1 and 2 the simplifier sees each vertex of a static part moved along its normal
// (kLodNormalWeight of the part's extent): an offset surface, flat where the part is flat, bent
// where its normals bend, so that collapsing across a shading crease (a pot's lip) costs error
// like a geometric one; the level's error is measured on that surface (an upper bound of the
// geometric deviation). Without it the pots' shading smeared (4.2% of a 100-plant field's
// pixels differed from the meshes as made; 0.7% with it: tests/gpu/draw_list_test.cpp). Level
// 3, where a pot covers a few pixels, simplifies the surface itself: its pot keeps 76
// triangles instead of 99, and its error (geometric) can be below level 2's (offset). A
// flat-shaded model (each triangle with its own vertices) keeps its triangles at the levels
// with borders locked: the kenney tree does. Welding equal positions first was tried and
// simplified less within the error budget, not more; welding only vertices equal in position
// and normal, at level 3 alone, and keeping it only where it leaves fewer triangles, takes the
// meadow's grass from 371 to 149 triangles a plant (lod.cpp's simplifyPart).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/plant/plant.h"

namespace frond {

inline constexpr int kLodLevels = 4;  // 0: the mesh as made; 1 to 3 simplified

// What each level aims at per part: a share of its triangles, and the largest deviation the
// simplifier may make, as a fraction of the part's extent. A level stops at whichever comes
// first, so a part whose locked border or error budget leaves nothing to collapse keeps more.
inline constexpr float kLodTriangleShare[kLodLevels] = {1.0f, 0.5f, 0.15f, 0.015f};
inline constexpr float kLodRelativeError[kLodLevels] = {0.0f, 0.01f, 0.03f, 0.05f};
inline constexpr int kLodFreeSheetLevel = 2;   // leaves' borders are free from this level
inline constexpr int kLodFreeBorderLevel = 3;  // every border is free from this level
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
