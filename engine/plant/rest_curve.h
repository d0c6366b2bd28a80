// A part's rest curve (Part::curve) as the run-time cut reads it (engine/plant/segment.cpp): arc
// lengths along it, the point at an arc length, and the arc length of the curve's point nearest a
// vertex. The nearest point is found in a tree of bounding boxes over runs of consecutive edges,
// so that tagging a part costs about log(edges) per vertex whatever the curve's shape: a grammar's
// stem can fold back past itself thousands of times.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace frond {

class RestCurve {
public:
    // Empty (curved() false) for fewer than two points, a curve of no length or one with a
    // non-finite point: the chord's handling of the part applies then.
    RestCurve() = default;
    explicit RestCurve(const std::vector<glm::vec3>& curve);

    bool curved() const { return !points_.empty(); }
    float length() const { return arc_.back(); }  // curved() only
    glm::vec3 front() const { return points_.front(); }
    glm::vec3 back() const { return points_.back(); }
    // The point at arc length s along the curve, s clamped to [0, length].
    glm::vec3 pointAt(float s) const;

    // What a search carries from one vertex to the next, and the work it has done.
    struct Search {
        size_t hint = 0;  // the edge the last vertex was nearest: a mesh's next vertex mostly is too
        uint64_t edgeTests = 0, boxTests = 0;
    };
    // Arc length of the curve's point nearest p, the same as testing every edge would give (of
    // edges equally near, the first); 0 for a non-finite p. curved() only.
    float nearestArc(glm::vec3 p, Search& search) const;

private:
    // A box around edges [first, first + count); a leaf when count <= kLeafEdges, else its
    // children are the next node and node `second`.
    struct Node {
        glm::vec3 lo, hi;
        uint32_t first, count, second;
    };
    uint32_t build(uint32_t first, uint32_t count);

    std::vector<glm::vec3> points_;
    std::vector<float> arc_;  // arc_[k]: length along the curve from points_[0] to points_[k]
    std::vector<Node> nodes_;
    float scale_ = 0.0f;  // the largest coordinate's magnitude: the boxes' rounding margin
};

}  // namespace frond
