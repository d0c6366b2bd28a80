// Writing a plant as a skinned glTF 2.0 asset that any viewer or engine plays: one joint per
// skeleton segment, the mesh skinned one joint per vertex (the segment tags), and optionally one
// animation clip baked from frond's own simulation.
//
// The file:
//   - .glb: binary glTF, one BIN chunk. .gltf: one JSON file with the buffer embedded as a
//     base64 data URI (no separate .bin, so a single atomic rename publishes it). The
//     extension decides, case-insensitively; anything else is an error.
//   - nodes 0..S-1 are the joints, node s for segment s (node 0 the anchor, the root joint);
//     node S is the skinned mesh node; the scene lists nodes 0 and S.
//   - joint frames stay axis-aligned with model space at rest: a joint's rest TRS is the
//     translation o_s - o_parent alone (plant.h's rest origins; the anchor's is its own
//     origin, 0 as segmentPlant cuts it), and its inverse bind matrix is translate(-o_s). The segment's rest frame F_s (z along it, y its normal)
//     is recorded in the node's extras, not in its rotation, so the animated rotation of joint
//     s is r_s = F_s q_s F_s^-1 for the simulation's local rotation q_s (skin.h).
//   - one primitive per stem, leaf or static part, in PlantMesh::parts order, each with
//     POSITION, NORMAL, COLOR_0 (the per-vertex colours given, linear RGBA8), JOINTS_0 = (tag,
//     0, 0, 0), WEIGHTS_0 = (1, 0, 0, 0), TEXCOORD_0 where the part's material has a base
//     colour texture, and extras {"frond": {"part": "stem"|"leaf"|"static"}} which model.h's loader reads
//     back. Concatenating the primitives' vertices gives PlantMesh::positions again.
//   - materials: the model's (base colour textures re-encoded as PNG in the buffer, alpha mode,
//     double-sidedness, KHR_materials_unlit) with baseColorFactor white, because the colours
//     given (ModelMesh::colors) already carry the factor; a generated plant gets one material.
//   - extras: scene "frond" {segmentsPerPart, joints, parts, fps, frames}; joint nodes
//     "frondSegment" {segment, part, kind, indexInPart, length, frame: [x, y, z, w]}.
//   - the skinned mesh node's extension FROND_segments (docs/gltf-frond-segments.md): the whole
//     skeleton the motion model needs, per part (kind, parent, stiffness, first segment) and per
//     segment (joint, parent, part, index in part, rest origin and frame, length, distances,
//     capsule radius, rigidity), every float written exactly; skin_reader.h reads it back.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/base/result.h"
#include "engine/model/model.h"
#include "engine/plant/plant.h"

namespace frond {

// What is exported; views, owned by the caller for the duration of the call. tags and colors
// (packed RGBA8, linear, as Stage's PlantVariant) have one entry per mesh vertex; model is the
// ModelMesh the mesh came from, or null for a generated plant.
struct ExportPlant {
    const PlantMesh* mesh = nullptr;
    const Skeleton* skeleton = nullptr;
    std::span<const uint32_t> tags;
    std::span<const uint32_t> colors;
    const ModelMesh* model = nullptr;
    // Per segment, the rigidity its motion uses (x across, y normal, z along; SimState's
    // 1 / inverseRigidity), written into FROND_segments; empty: the extension has none.
    std::span<const glm::vec3> rigidity;
};

// A clip of poses sampled at t = k / fps, k = 0 .. frames - 1: local[k * segments + s] is
// segment s's local rotation q_s at that time (SimState::local; the anchor's is ignored).
struct BakedClip {
    float fps = 30.0f;
    size_t frames = 0;
    size_t segments = 0;
    std::vector<glm::quat> local;
};

// Keyframes (frames times joints) a clip may hold: about 64 MB of rotations in memory and file.
inline constexpr double kMaxBakedKeys = 4e6;

struct ExportOptions {
    std::string path;                 // .gltf or .glb
    const BakedClip* clip = nullptr;  // null: no animation
    std::string generator = "frond";  // asset.generator
};

// An Error unless `path` ends in .gltf or .glb (any case): the one check on the path itself, so
// that a command can reject a bad --out before any work.
Status checkExportPath(const std::string& path);

// Writes the file to path + ".tmp" and renames it into place, so that a failure leaves nothing
// behind. Errors are one line naming the file: a bad path (checkExportPath), inconsistent
// input (tags, colours or normals of the wrong size, a clip of another segment count), or a
// file that cannot be written.
Status exportGltf(const ExportPlant& plant, const ExportOptions& options);

// The animated rotation of a joint (axis-aligned joints, above) for local rotation q_s and
// rest frame F_s: F_s q_s F_s^-1, normalised.
glm::quat jointRotation(const Segment& segment, glm::quat local);

}  // namespace frond
