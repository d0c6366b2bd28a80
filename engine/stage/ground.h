// The ground under a field (issue 20): a heightfield of fractal value noise, drawn as a grid of
// triangles shaded by slope and height (grass, soil, rock), on which every plant's root stands.
// Pure geometry: engine/gpu lights and draws it (stage_geometry.cpp), the stage places plants
// on it (groundHeight). No Vulkan.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "engine/scene/scene.h"

namespace frond {

// The grid: (cells + 1)^2 vertices, x and z from -size/2 to size/2, row by row along +z.
struct Ground {
    bool present = false;
    float size = 0.0f;
    int cells = 0;
    float minHeight = 0.0f, maxHeight = 0.0f;
    std::vector<glm::vec3> positions, normals;  // world metres, unit normals: the grid's
                                                // (cells + 1)^2, then the skirt's ring
    std::vector<glm::vec3> colors;              // linear base colour per vertex
    std::vector<uint32_t> indices;              // two triangles a cell, counter-clockwise from above
};

// How far the plain around the grid reaches, in ground sizes (engine/stage/ground.cpp addSkirt).
inline constexpr float kSkirtReach = 6.0f;

// Cells per side: fine enough that a plant's footprint (a few cm) sees the relief's curvature.
inline constexpr int kGroundCells = 160;

// The ground of `def` for a field whose plants lie within `fieldHalfExtent` metres of the
// origin in x and z (def.size 0: the field and a margin of three metres about it, so that the
// ground reaches past the frame's edge in the default views). Empty (present false) when the
// def is absent.
Ground createGround(const GroundDef& def, float fieldHalfExtent);

// A greyscale map's value at (u, v) in [0, 1]^2 (u along its rows, v down its columns; clamped
// to the square), bilinear, 0..1. The map is at least 2 x 2 (readGreyPng's maps are).
float mapValue(const ImageGrey16& map, float u, float v);

// The drawn surface's height at (x, z): the grid's triangle under the point interpolated
// linearly, so a root placed here touches the triangles the renderer draws. Outside the grid (on
// the skirt, where no plant stands): the nearest edge's height. 0 without a ground.
float groundHeight(const Ground& ground, float x, float z);

}  // namespace frond
