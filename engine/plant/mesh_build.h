// Building blocks shared by the code that makes plant meshes and their parts: the generated plant
// (generate.cpp), the grammar mesher (engine/lsys/mesh_parts.cpp) and the glTF reader's parts
// (engine/model/parts.cpp).
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "engine/plant/plant.h"

namespace frond {

// A part's vertex and index ranges: start them at the mesh's current end, then finish them
// once the part's vertices and indices are appended.
inline void startRange(const PlantMesh& mesh, Part& part) {
    part.firstVertex = static_cast<uint32_t>(mesh.positions.size());
    part.firstIndex = static_cast<uint32_t>(mesh.indices.size());
}
inline void finishRange(const PlantMesh& mesh, Part& part) {
    part.vertexCount = static_cast<uint32_t>(mesh.positions.size()) - part.firstVertex;
    part.indexCount = static_cast<uint32_t>(mesh.indices.size()) - part.firstIndex;
}

// Two triangles per quad of a rows x cols vertex grid starting at vertex first, row-major.
// With (i, j) -> (i, j+1) along the first tangent and (i, j) -> (i+1, j) along the second, the
// front face is the side cross(first tangent, second tangent) points to. wrap closes the grid
// into a tube by joining the last column to the first.
inline void addGridIndices(PlantMesh& mesh, uint32_t first, int rows, int cols, bool wrap) {
    int quadCols = wrap ? cols : cols - 1;
    for (int i = 0; i + 1 < rows; ++i) {
        for (int j = 0; j < quadCols; ++j) {
            int jNext = (j + 1) % cols;
            uint32_t a = first + static_cast<uint32_t>(i * cols + j);
            uint32_t b = first + static_cast<uint32_t>(i * cols + jNext);
            uint32_t c = first + static_cast<uint32_t>((i + 1) * cols + jNext);
            uint32_t d = first + static_cast<uint32_t>((i + 1) * cols + j);
            mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
        }
    }
}

// A unit vector perpendicular to unit d: the world axis least parallel to d, made perpendicular.
inline glm::vec3 anyPerpendicular(glm::vec3 d) {
    glm::vec3 a = glm::abs(d);
    glm::vec3 helper = (a.x <= a.y && a.x <= a.z) ? glm::vec3(1, 0, 0)
                     : (a.y <= a.z)               ? glm::vec3(0, 1, 0)
                                                  : glm::vec3(0, 0, 1);
    return glm::normalize(helper - glm::dot(helper, d) * d);
}

}  // namespace frond
