#include "engine/skin/skin.h"

#include <algorithm>
#include <cassert>
#include <vector>

namespace frond {

namespace {

SegmentMatrix toSegmentMatrix(const glm::mat4& m) {
    // glm is column-major: m[c][r]. The GPU layout is row-major rows of the affine part.
    SegmentMatrix out;
    for (int r = 0; r < 3; ++r) out.rows[r] = glm::vec4(m[0][r], m[1][r], m[2][r], m[3][r]);
    return out;
}

}  // namespace

void computeSegmentMatrices(const Skeleton& skeleton, std::span<const glm::quat> local,
                            const glm::mat4& placement, std::span<SegmentMatrix> out,
                            std::span<glm::quat> D, std::span<glm::vec3> P) {
    const size_t count = skeleton.segments.size();
    assert(local.size() == count && out.size() == count && D.size() == count && P.size() == count);

    // Parents precede children, so one forward pass suffices. The accumulated rotations D and
    // posed origins P are the caller's arrays, so that no skeleton, however large, allocates.
    for (size_t s = 0; s < count; ++s) {
        const Segment& seg = skeleton.segments[s];
        if (seg.parent < 0) {
            D[s] = glm::quat(1, 0, 0, 0);
            P[s] = seg.origin;
        } else {
            const size_t parent = size_t(seg.parent);
            const Segment& ps = skeleton.segments[parent];
            // The tracker: the parent's accumulated rotation carries this segment's rest frame.
            P[s] = P[parent] + D[parent] * (seg.origin - ps.origin);
            D[s] = glm::normalize(D[parent] * (seg.frame * local[s] * glm::conjugate(seg.frame)));
        }
        const glm::mat3 R = glm::mat3_cast(D[s]);
        glm::mat4 m(R);
        m[3] = glm::vec4(P[s] - R * seg.origin, 1.0f);
        out[s] = toSegmentMatrix(placement * m);
    }
}

glm::vec3 transformPoint(const SegmentMatrix& m, glm::vec3 p) {
    const glm::vec4 h(p, 1.0f);
    return {glm::dot(m.rows[0], h), glm::dot(m.rows[1], h), glm::dot(m.rows[2], h)};
}

glm::vec3 transformNormal(const SegmentMatrix& m, glm::vec3 n) {
    // Rotation times uniform scale: the linear part maps normals as it maps directions.
    const glm::vec3 r(glm::dot(glm::vec3(m.rows[0]), n), glm::dot(glm::vec3(m.rows[1]), n),
                      glm::dot(glm::vec3(m.rows[2]), n));
    return glm::normalize(r);
}

void skinVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                  std::span<const uint32_t> tags, uint32_t segmentBase,
                  std::span<const SegmentMatrix> matrices, std::span<glm::vec3> outPositions,
                  std::span<glm::vec3> outNormals) {
    assert(positions.size() == normals.size() && positions.size() == tags.size());
    assert(outPositions.size() == positions.size() && outNormals.size() == positions.size());
    for (size_t v = 0; v < positions.size(); ++v) {
        const SegmentMatrix& m = matrices[segmentBase + tags[v]];
        outPositions[v] = transformPoint(m, positions[v]);
        outNormals[v] = transformNormal(m, normals[v]);
    }
}

void bendPose(const Skeleton& skeleton, float radians, std::span<glm::quat> local) {
    assert(local.size() == skeleton.segments.size());
    for (size_t s = 0; s < local.size(); ++s) {
        const Segment& seg = skeleton.segments[s];
        float angle = 0.0f;
        glm::vec3 axis(1, 0, 0);
        if (seg.part >= 0) {
            // A part's segments are contiguous; its root hangs from the anchor (a stem) or from
            // another part's segment (a leaf). Leaves curl twice as much.
            const Segment& root = skeleton.segments[s - size_t(seg.indexInPart)];
            angle = root.parent > 0 ? 2.0f * radians : radians;
            // A part rooted on the anchor (the generated plant's stem) bends about its local -y,
            // model +Z for a stem (segment.cpp), the axis its local x was before stems took
            // their frame from the model axes; the bend golden image is unchanged.
            if (root.parent == 0) axis = glm::vec3(0, -1, 0);
        }
        local[s] = glm::angleAxis(angle, axis);
    }
}

float poseReach(const Skeleton& skeleton, std::span<const glm::vec3> positions,
                std::span<const uint32_t> tags) {
    std::vector<float> chain(skeleton.segments.size(), 0.0f);  // parents come first
    for (size_t s = 0; s < skeleton.segments.size(); ++s) {
        const Segment& seg = skeleton.segments[s];
        if (seg.parent >= 0)
            chain[s] = chain[size_t(seg.parent)] + glm::length(seg.origin - skeleton.segments[size_t(seg.parent)].origin);
    }
    float reach = 0.0f;
    for (size_t v = 0; v < positions.size() && v < tags.size(); ++v) {
        const size_t s = std::min<size_t>(tags[v], chain.size() - 1);
        const glm::vec3 origin = s == 0 ? glm::vec3(0.0f) : skeleton.segments[s].origin;
        reach = std::max(reach, chain[s] + glm::length(positions[v] - origin));
    }
    return reach;
}

}  // namespace frond
