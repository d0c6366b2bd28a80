// Connected pieces of a triangle list, and nearest points between vertex sets. Many models put
// every leaf of a plant in one primitive; a piece connected through shared vertices is one leaf.
// Exporters duplicate vertices wherever UVs or normals are discontinuous, so vertices at the same
// place are joined too, or a leaf with a UV seam would fall apart into two.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "engine/model/model_internal.h"

namespace frond {

namespace {

struct DisjointSets {
    std::vector<uint32_t> parent;
    explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    uint32_t find(uint32_t x) {
        while (parent[x] != x) {
            parent[x] = parent[parent[x]];  // path halving keeps trees shallow without recursion
            x = parent[x];
        }
        return x;
    }
    void join(uint32_t a, uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

// Joins vertices closer than `weld` by hashing them into cells of that size and joining each
// vertex with the first vertex seen in its own and the 26 neighbouring cells. Cells are keyed
// relative to the bounding box, 21 bits per axis; a box more than 2^21 cells wide is welded on a
// coarser grid, which only joins more vertices that are already within a few cells.
void weldCoincident(const std::vector<glm::vec3>& positions, float weld, DisjointSets& sets) {
    if (positions.empty() || !(weld > 0.0f)) return;
    glm::vec3 lo = positions[0], hi = positions[0];
    for (const glm::vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    constexpr float kMaxCells = 2'000'000.0f;
    float cell = std::max(weld, std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) / kMaxCells);
    if (!std::isfinite(cell)) return;  // a box wider than float range: cell numbers would overflow
    auto cellOf = [&](const glm::vec3& p) {
        glm::vec3 c = glm::floor((p - lo) / cell);
        return glm::ivec3(int(c.x), int(c.y), int(c.z));
    };
    auto key = [](glm::ivec3 c) {
        return (uint64_t(uint32_t(c.x) & 0x1fffffu) << 42) | (uint64_t(uint32_t(c.y) & 0x1fffffu) << 21) |
               uint64_t(uint32_t(c.z) & 0x1fffffu);
    };
    std::unordered_map<uint64_t, uint32_t> first;
    first.reserve(positions.size());
    for (uint32_t v = 0; v < positions.size(); ++v) first.try_emplace(key(cellOf(positions[v])), v);
    for (uint32_t v = 0; v < positions.size(); ++v) {
        glm::ivec3 c = cellOf(positions[v]);
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    auto it = first.find(key(c + glm::ivec3(dx, dy, dz)));
                    if (it != first.end() && glm::distance(positions[it->second], positions[v]) <= weld)
                        sets.join(v, it->second);
                }
    }
}

// Ericson, Real-Time Collision Detection, 5.1.5: the region of the triangle's Voronoi diagram
// that holds p decides whether the nearest point is a corner, on an edge, or inside.
glm::vec3 closestOnTriangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return a;
    glm::vec3 bp = p - b;
    float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return b;
    float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + ab * (d1 / (d1 - d3));
    glm::vec3 cp = p - c;
    float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return c;
    float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + ac * (d2 / (d2 - d6));
    float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && d4 - d3 >= 0.0f && d5 - d6 >= 0.0f)
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    float sum = va + vb + vc;
    if (!(std::abs(sum) > 0.0f)) return a;  // a degenerate triangle: its first corner will do
    return a + ab * (vb / sum) + ac * (vc / sum);
}

}  // namespace

std::vector<std::vector<uint32_t>> connectedComponents(const std::vector<glm::vec3>& positions,
                                                       const std::vector<uint32_t>& indices,
                                                       float weldDistance) {
    DisjointSets sets(positions.size());
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        sets.join(indices[t], indices[t + 1]);
        sets.join(indices[t], indices[t + 2]);
    }
    weldCoincident(positions, weldDistance, sets);
    std::vector<std::vector<uint32_t>> pieces;
    std::unordered_map<uint32_t, size_t> pieceOfRoot;
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        uint32_t root = sets.find(indices[t]);
        auto [it, added] = pieceOfRoot.try_emplace(root, pieces.size());
        if (added) pieces.emplace_back();
        pieces[it->second].push_back(static_cast<uint32_t>(t / 3));
    }
    return pieces;
}

NearestPair nearestPoints(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& bPositions,
                          const std::vector<uint32_t>& bIndices) {
    NearestPair best;
    best.distance = INFINITY;
    size_t triangles = bIndices.size() / 3;
    if (a.empty() || triangles == 0) return best;
    size_t step = std::max<size_t>(1, (triangles + kNearestTriangles - 1) / kNearestTriangles);
    size_t pointStep = std::max<size_t>(1, (a.size() + kNearestPoints - 1) / kNearestPoints);
    float bestSquared = INFINITY;
    for (size_t i = 0; i < a.size(); i += pointStep) {
        const glm::vec3& p = a[i];
        for (size_t t = 0; t < triangles; t += step) {
            const uint32_t* tri = &bIndices[t * 3];
            glm::vec3 d =
                p - closestOnTriangle(p, bPositions[tri[0]], bPositions[tri[1]], bPositions[tri[2]]);
            float squared = glm::dot(d, d);
            if (squared < bestSquared) {
                bestSquared = squared;
                best.onA = p;
            }
        }
    }
    best.distance = std::sqrt(bestSquared);
    return best;
}

}  // namespace frond
