// Reading a skinned glTF back: the first skinned mesh node's vertices with their joints and
// weights, the skin's joint hierarchy with rest TRS and inverse bind matrices, and the first
// animation's rotation and translation channels; and evaluating that rig at a time. It is how
// frond checks its own exports (export.h) against its simulation, and reads any single-skin
// file the same way. Errors are one line naming the file and the glTF field.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/base/result.h"
#include "engine/plant/plant.h"

namespace frond {

// One animated property of one joint: keys at `times` (seconds, ascending), LINEAR or STEP.
struct JointTrack {
    std::vector<float> times;
    std::vector<glm::vec4> values;  // rotation: quaternion (x, y, z, w); translation: (x, y, z, 0)
    bool step = false;
};

// The skinned node's FROND_segments extension (docs/gltf-frond-segments.md): the skeleton the
// motion model ran on, as frond wrote it. parts carry kind, parent and stiffness only (no
// vertices): what createSim reads.
struct FrondSegments {
    Skeleton skeleton;
    std::vector<Part> parts;
    std::vector<glm::vec3> rigidity;  // per segment; empty when the file has none
};

struct SkinnedFile {
    // Vertices of every primitive of the skinned mesh, in primitive order.
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec4> joints;    // JOINTS_0, indices into the skin's joints
    std::vector<glm::vec4> weights;    // WEIGHTS_0
    std::vector<PartKind> primitiveKinds;  // per primitive, from extras.frond.part (Static if none)
    std::vector<uint32_t> primitiveVertices;  // per primitive: its vertex count
    // The skin, per joint (skin.joints order).
    std::vector<int> parent;            // index of the parent joint; -1 for a root
    std::vector<std::string> names;
    std::vector<glm::vec3> translation, scale;
    std::vector<glm::quat> rotation;
    std::vector<glm::mat4> inverseBind;
    std::vector<JointTrack> rotationTracks, translationTracks;  // per joint; empty: not animated
    float duration = 0.0f;  // s, the last key of any track
    std::optional<FrondSegments> segments;  // the node's FROND_segments; none in other files
};

// Reads `path` (.gltf or .glb). The skinned node's own transform is ignored (as glTF says);
// joints' parents outside the skin are treated as roots. A FROND_segments extension that does
// not hold together (a parent after its child, a part or joint past the end, a number not
// finite, a frame not a rotation) is an Error naming the file and the field.
Result<SkinnedFile> readSkinnedGltf(const std::string& path);

// Each joint's global transform at time t (seconds; clamped to the tracks' ranges), the
// animation applied over the rest TRS. Rotations interpolate by slerp.
std::vector<glm::mat4> evaluateJoints(const SkinnedFile& file, float t);

// Vertex v skinned by `joints` (from evaluateJoints): sum of w_i J_i IBM_i x.
glm::vec3 skinVertex(const SkinnedFile& file, const std::vector<glm::mat4>& joints, size_t v);

}  // namespace frond
