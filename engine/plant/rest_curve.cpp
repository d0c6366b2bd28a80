// The nearest point of a rest curve. Tagging a vertex asks for the edge nearest it; the search
// first tries the last vertex's edge (a mesh's consecutive vertices mostly lie by the same one),
// then descends a tree of boxes over runs of consecutive edges, nearer child first, skipping
// every box farther than the nearest edge found so far. Before the tree the search scanned every
// edge whenever the curve came back near itself: a fuzzed grammar's stem of 15,480 edges folded
// on itself (46,447 vertices) took 0.9 to 1.5 s to cut that way, 12 to 19 ms with the tree.
#include "engine/plant/rest_curve.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace frond {

namespace {

// Edges per leaf box: fewer boxes to test against more edges in each.
constexpr uint32_t kLeafEdges = 4;

// Boxes are widened by this fraction of the largest coordinate in play, about 8 ulps (1.2e-7
// each), so that float rounding in the box test cannot skip an edge whose computed distance is
// the smallest: the point on an edge nearest p, and the box's distance, are each rounded within a
// few ulps of the coordinates. (Much wider would cost pruning on a large plant: a margin of 1e-5
// is 8 cm on a grammar's stem 8 km tall.)
constexpr float kBoxMargin = 1e-6f;

struct Nearest {
    size_t edge = 0;
    float squared = INFINITY, arc = 0.0f;
};

}  // namespace

RestCurve::RestCurve(const std::vector<glm::vec3>& curve) {
    if (curve.size() < 2 || curve.size() > UINT32_MAX) return;
    arc_.reserve(curve.size());
    arc_.push_back(0.0f);
    for (size_t k = 1; k < curve.size(); ++k) arc_.push_back(arc_.back() + glm::length(curve[k] - curve[k - 1]));
    if (!(length() > 1e-9f) || !std::isfinite(length())) {
        arc_.clear();
        return;
    }
    points_ = curve;
    for (glm::vec3 p : points_) scale_ = std::max({scale_, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    nodes_.reserve(2 * (points_.size() - 1) / kLeafEdges + 1);
    build(0, static_cast<uint32_t>(points_.size() - 1));
}

uint32_t RestCurve::build(uint32_t first, uint32_t count) {
    uint32_t index = static_cast<uint32_t>(nodes_.size());
    Node node{points_[first], points_[first], first, count, 0};
    for (uint32_t k = first + 1; k <= first + count; ++k) {
        node.lo = glm::min(node.lo, points_[k]);
        node.hi = glm::max(node.hi, points_[k]);
    }
    nodes_.push_back(node);
    if (count > kLeafEdges) {
        build(first, count / 2);
        nodes_[index].second = build(first + count / 2, count - count / 2);
    }
    return index;
}

glm::vec3 RestCurve::pointAt(float s) const {
    if (!(s > 0.0f)) return points_.front();
    if (s >= length()) return points_.back();
    size_t k = static_cast<size_t>(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin());
    k = std::clamp<size_t>(k, 1, points_.size() - 1);  // s lies on edge k - 1
    float edge = arc_[k] - arc_[k - 1];
    float t = edge > 0.0f ? (s - arc_[k - 1]) / edge : 0.0f;
    return glm::mix(points_[k - 1], points_[k], t);
}

float RestCurve::nearestArc(glm::vec3 p, Search& search) const {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) return 0.0f;  // no edge nearer: the first
    size_t edges = points_.size() - 1;
    Nearest best;
    auto tryEdge = [&](size_t k) {
        ++search.edgeTests;
        glm::vec3 a = points_[k], d = points_[k + 1] - a;
        float d2 = glm::dot(d, d);
        float t = d2 > 0.0f ? std::clamp(glm::dot(p - a, d) / d2, 0.0f, 1.0f) : 0.0f;
        glm::vec3 off = p - (a + t * d);
        float squared = glm::dot(off, off);
        if (squared < best.squared || (squared == best.squared && k < best.edge))
            best = Nearest{k, squared, arc_[k] + t * (arc_[k + 1] - arc_[k])};
    };
    const size_t start = std::min(search.hint, edges - 1);
    tryEdge(start);

    // A box is skipped only when it is farther than the nearest edge yet, so an edge as near as
    // the nearest is still tried and the first of them wins, as testing every edge would give.
    float margin = kBoxMargin * std::max({scale_, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    auto boxSquared = [&](const Node& node) {
        ++search.boxTests;
        glm::vec3 out = glm::max(glm::max(node.lo - margin - p, p - node.hi - margin), glm::vec3(0.0f));
        return glm::dot(out, out);
    };
    struct Pending {
        uint32_t node;
        float squared;
    };
    std::array<Pending, 64> stack;  // a tree of 2^32 edges is 31 deep; one entry per level and the root
    size_t top = 0;
    stack[top++] = {0, 0.0f};  // the root holds the hint edge: never farther than it
    while (top > 0) {
        Pending pending = stack[--top];
        if (pending.squared > best.squared) continue;
        const Node& node = nodes_[pending.node];
        if (node.count <= kLeafEdges) {
            for (uint32_t k = node.first; k < node.first + node.count; ++k)
                if (k != start) tryEdge(k);
            continue;
        }
        Pending near{pending.node + 1, boxSquared(nodes_[pending.node + 1])};
        Pending far{node.second, boxSquared(nodes_[node.second])};
        if (far.squared < near.squared) std::swap(near, far);
        assert(top + 2 <= stack.size());
        stack[top++] = far;
        stack[top++] = near;
    }
    search.hint = best.edge;
    return best.arc;
}

}  // namespace frond
