// Internal to engine/lsys: the geometry of one grown part (a stem tube along a branch axis, a
// surface sheet, a polygon), appended to a PlantMesh. grow.cpp decides colours, parents, limits
// and scale; these functions only build vertices, indices and the part's rest shape.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "engine/lsys/turtle.h"
#include "engine/plant/plant.h"

namespace frond::lsys {

// Sheet resolution of a surface: rows along the midrib, columns across.
inline constexpr int kSheetRows = 12;
inline constexpr int kSheetColumns = 5;
inline constexpr uint32_t kSheetVertices = kSheetRows * kSheetColumns;
// A stem tube has a ring at least every 1/kRingsPerAxis of its arc length, so that a cut into
// 20 to 40 segments bends it smoothly.
inline constexpr int kRingsPerAxis = 24;

// An axis's path with repeated points (F(0)) merged; at least two points (a zero-length axis
// keeps its one point twice).
void cleanAxis(const DrawnAxis& axis, std::vector<glm::vec3>& points, std::vector<float>& widths);

// Rings of the tube along a cleaned path: one at every turtle point and enough between them
// (addTube makes exactly these).
uint32_t tubeRings(const std::vector<glm::vec3>& points);
// Vertices of a tube of `rings` rings of `sides` vertices, closed at the tip by one vertex.
inline uint64_t tubeVertices(uint32_t rings, int sides) { return uint64_t(rings) * uint64_t(sides) + 1; }

// Appends the tube (radius width/2 along the path, rotation-minimising frames so it does not
// twist) and sets part's vertex and index ranges, axis and curve (the cleaned path).
void addTube(PlantMesh& mesh, Part& part, const std::vector<glm::vec3>& points,
             const std::vector<float>& widths, int sides);

// Appends a kSheetRows x kSheetColumns sheet with the outline of its kind and its midrib bent
// by curl toward -up as a circular arc; sets the part's ranges, axis, curve (the midrib) and
// normal (up).
void addSheet(PlantMesh& mesh, Part& part, const DrawnSurface& surface);

// Appends a triangle fan from the first vertex; sets ranges, axis (first vertex to the
// farthest) and normal (the area normal, or up for a degenerate polygon).
void addPolygon(PlantMesh& mesh, Part& part, const DrawnPolygon& polygon);

}  // namespace frond::lsys
