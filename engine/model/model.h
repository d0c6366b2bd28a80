// Plants from glTF 2.0 files (.gltf with external or embedded buffers and images, or .glb),
// turned into the PlantMesh that run-time segmentation cuts (paper section 2.1): every drawn
// primitive is split into connected pieces, and each piece becomes a stem, leaf or static part.
//
// How a piece gets its kind, first rule that decides wins:
//   1. ModelOptions::partKinds: a node, mesh or material name mapped to a kind (scene files).
//   2. glTF extras, most specific first: primitive, material, mesh, node, each as
//        "extras": { "frond": { "part": "stem" | "leaf" | "static" } }
//   3. Names of the node, then mesh, then material, split into words (at non-letters and at
//      camelCase humps): stem stalk trunk branch bark wood twig -> stem; leaf leaves blade frond
//      petal -> leaf; pot vase soil ground -> static (a trailing "s"/"es" is allowed).
//   4. Geometry, for what is still undecided (model height H, ground = lowest point + 5% H):
//      - static: a low (<= H/2) bulky or horizontal piece on the ground under the model's
//        centre (a pot, soil, a base plate);
//      - stem: when no rule above named a stem, a grounded piece that is the nearest support of
//        a floating piece (a flower head above the ground needs a stalk); then any floating
//        thin tube touching a stem (a branch);
//      - leaf: everything else (sheets, blades, flower heads, leaf clusters).
// Stems: the tallest stem hangs from the anchor; each further stem hangs from a stem it touches
// (a branch, axis from the touching point) or else from the anchor (axis from its lowest
// point). A stem's axis ends at its point farthest from the start; both ends are the centroids
// of the end caps (vertices within 2% of the length of the extreme projections).
// Leaves: a leaf that floats or touches a stem hangs from the nearest stem, attached at its
// point nearest that stem; a grounded leaf touching no stem, or any leaf of a stemless model (a
// grass tuft), hangs from the anchor, attached at its lowest point. Its axis runs from the
// attachment to its farthest point; its normal is the area-weighted face normal made
// perpendicular to the axis.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/plant/plant.h"

namespace frond {

struct ModelOptions {
    std::map<std::string, PartKind> partKinds;  // exact node, mesh or material name -> kind
    uint64_t maxVertices = 2'000'000;           // sum of POSITION counts over drawn primitives; more is
                                                // refused before any vertex is read
    uint64_t maxIndices = 12'000'000;           // likewise for triangle-list indices
    uint32_t maxParts = 4096;                   // stems and leaves after splitting into pieces
    uint64_t maxFileBytes = 1ull << 30;         // the .gltf/.glb itself
    uint32_t maxTextureSize = 8192;             // width or height of a decoded image
};

ModelOptions defaultModelOptions();

enum class AlphaMode : uint8_t { Opaque, Mask, Blend };

struct ModelImage {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba;  // width * height * 4, sRGB-encoded RGBA8, rows top to bottom
};

struct ModelMaterial {
    std::string name;
    glm::vec4 baseColorFactor{1.0f};  // linear RGBA
    int baseColorImage = -1;          // index into ModelMesh::images; -1: no texture (or it
                                      // could not be read: see warnings)
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;  // AlphaMode::Mask only
    bool doubleSided = false;
    bool unlit = false;  // KHR_materials_unlit
};

// What the loader knows about a part beyond plant.h's Part; parallel to PlantMesh::parts.
struct ModelPart {
    int material = 0;                            // index into ModelMesh::materials, always valid
    std::string reason;                          // why the part got its kind, for `frond info`
    uint32_t node = 0, mesh = 0, primitive = 0;  // glTF indices it came from
};

struct ModelMesh {
    PlantMesh plant;  // model space, metres, +Y up, node transforms applied; what segmentPlant takes
    std::vector<glm::vec2> uvs;     // per vertex: the TEXCOORD set of the base colour texture
    std::vector<glm::vec4> colors;  // per vertex, linear RGBA: baseColorFactor times COLOR_0
    std::vector<ModelPart> partInfo;
    std::vector<ModelMaterial> materials;  // glTF's, plus a default one if a primitive has none
    std::vector<ModelImage> images;
    glm::vec3 boundsMin{0.0f}, boundsMax{0.0f};
    std::vector<std::string> warnings;  // one line each: ignored primitives, unreadable images
};

// Reads a .gltf or .glb and makes parts of it as described above. Nodes reachable from the
// default scene (or every root node when there is none) are drawn once each with their world
// transform, even when a node is reached twice (a scene listing a child node). Triangle strips
// and fans become lists; points and lines are skipped with a warning. Missing normals are
// computed (smooth, area-weighted). Any bad input is an Error whose message is one line naming
// the file, the glTF field and what is wrong; nothing is thrown.
Result<ModelMesh> loadModel(const std::string& path, const ModelOptions& options);

}  // namespace frond
