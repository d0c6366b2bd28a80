// A plant as frond animates it: one mesh whose vertices are grouped into parts (stem, leaves,
// static pieces such as the pot), and the skeleton of equal-length segments cut from those parts
// at run time (paper section 2.1). Plain data; no Vulkan, no file I/O.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace frond {

enum class PartKind : uint8_t { Stem, Leaf, Static };

const char* partKindName(PartKind kind);

// A contiguous run of vertices and indices of PlantMesh that moves as one stem, one leaf, or not
// at all. Positions are in model space, metres, +Y up.
struct Part {
    PartKind kind = PartKind::Static;
    std::string name;
    uint32_t firstVertex = 0, vertexCount = 0;
    uint32_t firstIndex = 0, indexCount = 0;  // indices are absolute into PlantMesh::positions
    int parent = -1;              // part this one hangs from (a leaf's stem); -1: the plant anchor
    glm::vec3 axisStart{0.0f};    // the rest axis, root (attachment point) to tip
    glm::vec3 axisEnd{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};  // surface normal of a leaf at rest; not used for a stem,
                                         // whose frame follows the model axes (segment.cpp)
    glm::vec3 color{1.0f};        // linear RGB base colour
    // The rest path from axisStart to axisEnd when the part is curved (a turtle stem, a curled
    // leaf, an imported bent stalk): a polyline, first point axisStart, last axisEnd. The
    // run-time cut spaces its segments by arc length along it. Empty: the straight chord.
    std::vector<glm::vec3> curve;
    float stiffness = 1.0f;  // multiplies the part's rigidity (RigidityDef): a grammar stem's
                             // grows with its width (docs/motion-model.md); 1 otherwise
};

struct PlantMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<uint32_t> indices;  // triangle list
    std::vector<Part> parts;
};

// One segment of the animation skeleton. Segment 0 of every skeleton is the anchor: it never
// moves by itself and carries the plant's placement; static parts are tagged to it. Every other
// segment belongs to a stem or leaf part. Parents come before children.
struct Segment {
    int parent = -1;              // index into Skeleton::segments; -1 only for the anchor
    int part = -1;                // index into PlantMesh::parts; -1 for the anchor
    int indexInPart = 0;          // 0 at the part's root
    glm::vec3 origin{0.0f};       // rest position of the segment's bottom end, model space
    glm::quat frame{1, 0, 0, 0};  // rest local frame: z along the segment, y the leaf's surface
                                  // normal (orthogonalised), x = y cross z; for a stem y is
                                  // model -Z and x model +X, made perpendicular to z
    float length = 0.0f;          // metres, equal for all segments of a part
    float distance = 0.0f;        // distance along the chain from the plant's root to this
                                  // segment's origin, metres (rigidity falls off with it)
    float distanceInPart = 0.0f;  // distance from the part's root to this segment's origin
    float radius = 0.0f;          // metres: the farthest of the vertices tagged to it from its
                                  // rest centre line (a stem's radius, a leaf blade's half-width),
                                  // the capsule that colliders meet; 0 without vertices
};

struct Skeleton {
    std::vector<Segment> segments;  // [0] is the anchor
    std::vector<int> partFirstSegment;  // per part; -1 for static parts. A part's segments are
                                        // contiguous from here, root first
    int segmentsPerPart = 0;
};

// Parameters of the procedurally generated test plant modelled on the paper's section 5 and
// Figure 10: a tapered stem, leaves as thin curved strips with a petiole, and a lathed pot.
struct PlantDef {
    uint32_t seed = 1;
    int leafCount = 20;
    float stemHeight = 0.30f;      // metres, from the top of the pot
    float stemRadius = 0.006f;     // at the base; tapers to a third at the tip
    float leafLength = 0.12f;      // blade plus petiole
    float leafWidth = 0.035f;
    float potHeight = 0.10f;
    float potRadius = 0.07f;
    float leafStart = 0.35f;       // leaves attach between this fraction of the stem and the tip
    int stemRings = 50, stemSides = 10;  // ~500 vertices
    int leafRows = 50;                   // ~200 vertices per leaf (4 across)
    int potRings = 15, potSides = 30;    // ~450 vertices
    glm::vec3 stemColor{0.25f, 0.45f, 0.12f};
    glm::vec3 leafColor{0.18f, 0.55f, 0.14f};
    glm::vec3 potColor{0.55f, 0.27f, 0.15f};
};

PlantDef defaultPlantDef();

// Deterministic in def.seed.
PlantMesh generatePlant(const PlantDef& def);

// Cuts every stem and leaf part into segmentsPerPart equal-length segments along its axis: the
// chord axisStart..axisEnd, or the arc length of Part::curve when it has two points or more
// (segment i's origin at arc i L, its z along the chord of its span, a leaf's blade frame
// carried along by parallel transport). A part's first segment hangs from the parent segment
// whose span holds its attachment (projected on the parent's curve or chord). Each segment's
// radius is measured from the vertices tagVertices tags to it. segmentsPerPart >= 1.
Skeleton segmentPlant(const PlantMesh& mesh, int segmentsPerPart);

// Tags every vertex with the segment that moves it: the segment of its part whose span along the
// part's axis contains the vertex's projection (clamped to the first and last); for a curved
// part, the arc length of the curve's point nearest the vertex. Static parts' vertices are
// tagged 0, the anchor. tags is resized to mesh.positions.size(). Cost: each part's vertices
// times the logarithm of its own curve's points (engine/plant/rest_curve.h).
void tagVertices(const PlantMesh& mesh, const Skeleton& skeleton, std::vector<uint32_t>& tags);

}  // namespace frond
