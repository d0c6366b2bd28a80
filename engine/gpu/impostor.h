// Far plants for almost nothing (issue 20 part 5): each mesh's impostor, a level after its
// coarsest (kImpostorLevel, engine/gpu/draw_list.h).
//
// The bake, once at createRenderer when DrawOptions::impostors asks: every mesh's rest pose is
// drawn from kImpostorSides azimuths around its anchor, each orthographically into a tile of one
// atlas (sRGB colour, alpha the coverage), all tiles in one frame of a throwaway renderer: each
// tile's instance of the mesh gets segment matrices that carry its rest vertices straight into
// the tile's rectangle of clip space. The frame is lit so that it keeps the base colour alone
// (no sun, white ambient, no fog), and the impostor is lit when drawn, as a mesh is. But a card
// lit by one normal is not its leaves, which face every way: each face's normal is tilted so
// that the sky's share of its light is the mean share plant.frag gives the mesh's surfaces seen
// from that side, and the tile's colours are scaled by the mesh's mean light over the card's
// (impostor.cpp's faceLight, for the default sun turned all about the plant, since a field
// turns each plant by its own angle), so that the card is as bright as its mesh in the sun and
// in shadow. Transparent texels carry a floor of
// alpha under the cut (kAlphaFloor), so that a mip keeps a feature smaller than its texels.
//
// The impostor is two crossed vertical planes through the anchor, each with two single-sided
// faces, one per side it was baked from: 4 faces of 4 stacked quads each, 32 triangles in all
// (kImpostorTriangles), alpha-tested at 0.5. Each quad spans only the columns its band of the
// picture covers (and 2 texels more), not the card's whole width: the meadow's pictures cover
// 8% of their rectangles and 16% of the trimmed quads, which halves the fill that the alpha test
// throws away. Its vertices are the mesh's own kind (engine/gpu/renderer.h's buffers)
// and are tagged to the stem's segments (MeshData::stem): the bottom row to the anchor, the
// middle and top rows each to the stem segment whose rest origin lies nearest below it, so
// skin.vert sways the cards with the plant's own matrices and the CPU does nothing per frame.
// Its normal is the face's tilted up or down to where the sky's share of its light is the
// mesh's (impostor.cpp's faceLight).
//
// Its error, the depth its cards flatten, is the mesh's horizontal reach about its anchor times
// sin(180 / kImpostorSides degrees): a point that far from its card, seen from the azimuth
// halfway between two baked sides, lies that far off where the card shows it. cull.comp (and
// draw_list.cpp's CPU twin) draws a plant as its impostor where that error projects to at most
// DrawOptions::impostorPixels, as its mesh alone where it projects to more than
// FROND_IMPOSTOR_BAND times that, and between the two both, dithered by complementary screen
// doors by a fade proportional to where it stands in the band (shaders/shared.h), so nothing
// pops. The shadow pass takes the impostor once the fade is past half, undithered.
//
// Only the GPU path with --lod auto draws impostors: the CPU and static paths draw world-space
// vertices that the caller skins (the impostor's are not among them), and a forced level means
// every plant at that level. A field of more than FROND_SEGMENT_BASE_MASK segments has no room
// for the fade beside its segment bases and is drawn without.
#pragma once

#include <cstdint>

#include "engine/gpu/renderer.h"

namespace frond::gpu {

inline constexpr uint32_t kImpostorSides = 4;      // azimuths baked, 90 degrees apart
inline constexpr uint32_t kImpostorRows = 5;       // rows of vertices up each face: 4 bands, each
                                                   // trimmed to the columns its picture covers
inline constexpr uint32_t kImpostorTriangles = kImpostorSides * (kImpostorRows - 1) * 2;
inline constexpr uint32_t kImpostorTile = 128;     // texels a tile's side (fewer if the atlas would
                                                   // not fit the device)

// Whether createRenderer bakes impostors for `geometry` drawn with `draw`.
bool impostorsWanted(const DrawOptions& draw, const Geometry& geometry);

// Fills renderer.geometry's impostors, atlas and impostorMaterial (adding the atlas to its
// textures and a material), and impostorBakeMs. Before createMaterials reads them. An error
// (the throwaway renderer refused its matrices) leaves the geometry without impostors. The last
// bake is kept, process-wide, and reused for a renderer whose meshes, materials, textures,
// atlas layout and shadows are the same bytes (the viewer's new renderer for the same stage).
Status bakeImpostors(const Context& ctx, Renderer& renderer);

// How many bakes this process has drawn (not counting those reused).
uint64_t impostorBakes();

// The fade toward the impostor, 0 (the mesh alone) to FROND_FADE_STEPS (the impostor alone), of
// an impostor of `error` model metres at `pixelsPerMetre` (model) under `threshold` pixels:
// cull.comp's impostorFade.
uint32_t impostorFade(float error, float pixelsPerMetre, float threshold);

}  // namespace frond::gpu
