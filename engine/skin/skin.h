// From a pose (one local rotation per segment) to the matrix that moves each segment's tagged
// vertices, and the CPU skinning path that applies those matrices to every vertex. The GPU path
// uploads the same matrices and does the per-vertex part in shaders/skin.vert.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/plant/plant.h"

namespace frond {

// One segment's transform as the GPU reads it (std430, 48 bytes): the first three rows of an
// affine 4x4, row-major, so that world = vec3(dot(rows[0], p), dot(rows[1], p), dot(rows[2], p))
// with p = vec4(restPosition, 1). The mirror in GLSL is `SegmentMatrix` in shaders/shared.h.
struct SegmentMatrix {
    glm::vec4 rows[3];
};
static_assert(sizeof(SegmentMatrix) == 48);

// Pose of a skeleton: local[s] is segment s's rotation in its own local frame (paper 3.2), that
// is, in the rest frame Segment::frame carried by the accumulated rotations of its parents (the
// tracker). local[0], the anchor, is ignored. Identity everywhere is the rest mesh.
//
// Writes, for every segment s, the affine map from rest model space to world space:
//   M_s(x) = placement * (p_s + D_s (x - o_s)),  D_s = D_parent * F_s * q_s * F_s^-1,
//   p_s = p_parent + D_parent (o_s - o_parent),
// where o_s is the rest origin, F_s the rest frame and q_s = local[s]; the anchor has D = 1,
// p = o = 0. `worldRotation` receives D_s (the tracker after the segment's own rotation) and
// `posedOrigin` p_s; both are the caller's, one entry per segment, so that nothing is allocated.
// One forward pass; parents before children. Every span has skeleton.segments.size() entries.
void computeSegmentMatrices(const Skeleton& skeleton, std::span<const glm::quat> local,
                            const glm::mat4& placement, std::span<SegmentMatrix> out,
                            std::span<glm::quat> worldRotation, std::span<glm::vec3> posedOrigin);

glm::vec3 transformPoint(const SegmentMatrix& m, glm::vec3 p);
glm::vec3 transformNormal(const SegmentMatrix& m, glm::vec3 n);  // normalised

// The CPU skinning baseline: outPositions[v] = M[tags[v]](positions[v]), normals alike.
// `segmentBase` is added to every tag (for many plants sharing one matrix array). Spans of
// vertices must be the same size. Single-threaded: callers split the vertex range across threads.
void skinVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                  std::span<const uint32_t> tags, uint32_t segmentBase,
                  std::span<const SegmentMatrix> matrices, std::span<glm::vec3> outPositions,
                  std::span<glm::vec3> outNormals);

// A deterministic test pose: the segments of a part rooted on the anchor (a stem) bend by
// `radians` about their local -y (model +Z for a stem), those of every other part by 2 `radians`
// about their local x (across a leaf's blade), so the plant curls visibly. Stands in for the motion model in
// rendering tests.
void bendPose(const Skeleton& skeleton, float radians, std::span<glm::quat> local);

// The radius about the anchor's origin (model space) of a sphere that holds the mesh in every
// pose the skeleton can take, whatever the rotations: a segment's posed origin p_s lies at most
// the sum of its ancestors' rest offsets |o_s - o_parent| from the anchor (p_anchor = 0), and a
// vertex at most |x - o_s| from its segment's posed origin. The culling sphere of a plant
// (issue 11): looser than its rest bounds grown by a largest swing, but never wrong.
float poseReach(const Skeleton& skeleton, std::span<const glm::vec3> positions,
                std::span<const uint32_t> tags);

}  // namespace frond
