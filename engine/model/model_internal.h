// The stages of loadModel, shared by the files of engine/model and tested through model.h:
// gltf.cpp reads the file into SourceParts, components.cpp splits them into connected pieces,
// classify.cpp decides each piece's kind and parts.cpp gives pieces their axes and parents and
// writes the ModelMesh.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "engine/model/model.h"

namespace frond {

// One glTF primitive as drawn by one node: model space, triangle list, only the vertices its
// triangles use, indices local to it.
struct SourcePart {
    std::string name;  // for display: node (or mesh) name, ":material" when the mesh has several
    std::string nodeName, meshName, materialName;
    uint32_t node = 0, mesh = 0, primitive = 0;
    int material = 0;              // index into ModelMesh::materials
    std::optional<PartKind> kind;  // decided by options, extras or names (classify.cpp)
    std::string reason;
    std::optional<PartKind> extrasKind;  // from "extras": {"frond": {"part": ...}}
    std::string extrasWhere;             // e.g. "meshes[0].extras"
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec4> colors;
    std::vector<uint32_t> indices;
};

// Why the glTF JSON `text` breaks the glTF 2.0 schema in a field that tinygltf reads (a count
// that is not a positive integer, an attribute that is not an accessor index, a missing asset),
// as "accessors[1].count is -1, expected an integer >= 1"; fine when it does not, or when the
// text is not JSON at all (tinygltf then reports where). gltf_schema.cpp. The text's nesting must
// already be bounded (findTooDeep).
Status checkGltfSchema(std::string_view text);

struct SourceModel {
    std::vector<SourcePart> parts;
    std::vector<ModelMaterial> materials;
    std::vector<ModelImage> images;
    std::vector<std::string> warnings;
};

// gltf.cpp. Errors name `path`.
Result<SourceModel> readGltf(const std::string& path, const ModelOptions& options);

// components.cpp. Triangles (index t: indices[3t..3t+2]) grouped into connected pieces: two
// triangles are connected when they share a vertex index or have vertices closer than
// `weldDistance` (exporters split vertices at UV seams). Pieces are ordered by their first
// triangle, triangles within a piece ascending.
std::vector<std::vector<uint32_t>> connectedComponents(const std::vector<glm::vec3>& positions,
                                                       const std::vector<uint32_t>& indices,
                                                       float weldDistance);

// A point set's bounding box and its extents along its principal axes (PCA), largest first.
struct Shape {
    glm::vec3 lo{0.0f}, hi{0.0f}, centroid{0.0f};
    glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // unit
    float extents[3] = {0.0f, 0.0f, 0.0f};                  // full width along each axis
};
Shape measureShape(const std::vector<glm::vec3>& points);
// Distance between two shapes' bounding boxes (0 when they overlap): a lower bound on the
// distance between their points.
float boxDistance(const Shape& a, const Shape& b);
// Thin and round: at least 4 times longer than wide, its cross-section not flat.
bool isTube(const Shape& shape);

// One connected piece of a SourcePart, the unit that becomes a Part.
struct Piece {
    uint32_t source = 0;               // index into SourceModel::parts
    std::vector<uint32_t> triangles;   // into the source's index list
    std::vector<uint32_t> vertices;    // source vertex indices the triangles use, ascending
    std::vector<glm::vec3> positions;  // of those vertices, model space
    std::vector<uint32_t> indices;     // the triangles again, into `positions`
    Shape shape;
    std::string name;
    std::optional<PartKind> kind;
    std::string reason;
};

// The model's extent, and the tolerances of model.h derived from it.
constexpr float kGroundBand = 0.05f;     // of the height: a piece reaching this low is grounded
constexpr float kTouchDistance = 0.02f;  // of the diagonal: pieces this close touch
constexpr float kWeldDistance = 1e-5f;   // of the diagonal: vertices this close are one
struct ModelFrame {
    glm::vec3 lo{0.0f}, hi{0.0f};
    float height = 0.0f, diagonal = 0.0f;
    float ground() const { return lo.y + kGroundBand * height; }
    float touch() const { return kTouchDistance * diagonal; }
};
ModelFrame frameOf(const std::vector<Piece>& pieces);
bool isGrounded(const ModelFrame& frame, const Shape& shape);

// classify.cpp: rules 1-3 of model.h on each source part.
void classifyByRules(std::vector<SourcePart>& parts, const ModelOptions& options);
// Rule 4 of model.h for pieces whose kind is still open.
void classifyByGeometry(std::vector<Piece>& pieces);

// The point of `a` nearest to the surface of triangle mesh `b` (bIndices into bPositions) and
// its distance. To bound the work on big scans, `b` is thinned to at most kNearestTriangles
// triangles and `a` to kNearestPoints points, evenly by index.
constexpr size_t kNearestTriangles = 1024, kNearestPoints = 4096;
struct NearestPair {
    float distance = 0.0f;
    glm::vec3 onA{0.0f};
};
NearestPair nearestPoints(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& bPositions,
                          const std::vector<uint32_t>& bIndices);

// parts.cpp: axes, parents and the final mesh. Pieces' kinds are all decided.
ModelMesh assembleModel(SourceModel&& model, const std::vector<Piece>& pieces);

}  // namespace frond
