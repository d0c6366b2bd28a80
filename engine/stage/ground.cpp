#include "engine/stage/ground.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace frond {

namespace {

// A lattice value in [-1, 1] from the integer point and the octave's seed (a 32-bit mix: the
// same on every platform, unlike std::hash).
float latticeValue(int32_t ix, int32_t iz, uint32_t seed) {
    uint32_t h = uint32_t(ix) * 0x8da6b343u ^ uint32_t(iz) * 0xd8163841u ^ seed * 0xcb1ab31fu;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return float(h >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

// Value noise: the lattice values interpolated with a quintic fade, smooth in slope.
float valueNoise(float x, float z, uint32_t seed) {
    const float fx = std::floor(x), fz = std::floor(z);
    const int32_t ix = int32_t(fx), iz = int32_t(fz);
    const float u = fade(x - fx), v = fade(z - fz);
    const float a = latticeValue(ix, iz, seed), b = latticeValue(ix + 1, iz, seed);
    const float c = latticeValue(ix, iz + 1, seed), d = latticeValue(ix + 1, iz + 1, seed);
    return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
}

// Fractal sum of octaves, each twice as fine and `roughness` as strong, normalised to [-1, 1].
float fractalNoise(const GroundDef& def, float x, float z) {
    float sum = 0.0f, amplitude = 1.0f, total = 0.0f, frequency = 1.0f / def.scale;
    for (int o = 0; o < def.octaves; ++o) {
        sum += amplitude * valueNoise(x * frequency, z * frequency, def.seed * 977u + uint32_t(o));
        total += amplitude;
        amplitude *= def.roughness;
        frequency *= 2.0f;
    }
    return sum / total;
}

// Grass on the flat, drying toward the heights, soil where it steepens, rock on the steepest;
// a faint per-vertex variation so that the grid does not read as one flat colour.
glm::vec3 groundColor(float slope, float height01, float variation) {
    const glm::vec3 grass(0.16f, 0.33f, 0.09f), dry(0.36f, 0.40f, 0.16f);
    const glm::vec3 soil(0.30f, 0.22f, 0.14f), rock(0.42f, 0.40f, 0.37f);
    glm::vec3 c = glm::mix(grass, dry, std::clamp(height01 * 1.2f - 0.3f, 0.0f, 1.0f));
    c = glm::mix(c, soil, std::clamp((slope - 0.25f) / 0.2f, 0.0f, 1.0f));
    c = glm::mix(c, rock, std::clamp((slope - 0.55f) / 0.2f, 0.0f, 1.0f));
    return c * (1.0f + 0.12f * variation);
}

// A plain around the grid out to kSkirtReach times its size, so that a sized ground does not end
// in a cliff against the sky: the fog covers it long before its end. Each edge vertex gets a far
// twin straight outward (corners: diagonally), and the ring between is two triangles a cell. The
// far ring lies at one height, the edge's mean, so the plain slopes gently from each edge to one
// level horizon (over 6 sizes: a summit on the edge 0.4 of a size high slopes 4 degrees); a far
// ring at each edge's own height drew a high edge's plateau out to the horizon as a step
// against the sky (docs/images/hillside.png before this).
void addSkirt(Ground& g) {
    const int n = g.cells + 1;
    const float far = kSkirtReach * g.size;
    auto outward = [&](int i, int j) {
        glm::vec3 p = g.positions[size_t(j) * size_t(n) + size_t(i)];
        if (i == 0) p.x -= far;
        if (i == n - 1) p.x += far;
        if (j == 0) p.z -= far;
        if (j == n - 1) p.z += far;
        return p;
    };
    // The boundary once around: along z = min, x = max, z = max, x = min.
    std::vector<std::pair<int, int>> ring;
    for (int i = 0; i < n - 1; ++i) ring.push_back({i, 0});
    for (int j = 0; j < n - 1; ++j) ring.push_back({n - 1, j});
    for (int i = n - 1; i > 0; --i) ring.push_back({i, n - 1});
    for (int j = n - 1; j > 0; --j) ring.push_back({0, j});
    // The far ring takes the edge's mean colour: the edge's per-vertex variation stretched over
    // the plain would streak.
    glm::vec3 mean(0.0f);
    float level = 0.0f;
    for (const auto& [i, j] : ring) {
        mean += g.colors[size_t(j) * size_t(n) + size_t(i)];
        level += g.positions[size_t(j) * size_t(n) + size_t(i)].y;
    }
    mean /= float(ring.size());
    level /= float(ring.size());
    // Its inner ring copies the edge's positions with the plain's one colour and an upward
    // normal, so that nothing of the edge's shading is stretched outward either.
    const uint32_t inner = uint32_t(g.positions.size()), outer = inner + uint32_t(ring.size());
    for (const auto& [i, j] : ring) {
        g.positions.push_back(g.positions[size_t(j) * size_t(n) + size_t(i)]);
        g.normals.push_back(glm::vec3(0, 1, 0));
        g.colors.push_back(mean);
    }
    for (const auto& [i, j] : ring) {
        g.positions.push_back(glm::vec3(outward(i, j).x, level, outward(i, j).z));
        g.normals.push_back(glm::vec3(0, 1, 0));
        g.colors.push_back(mean);
    }
    for (size_t r = 0; r < ring.size(); ++r) {
        const uint32_t next = uint32_t((r + 1) % ring.size());
        const uint32_t a = inner + uint32_t(r), b = inner + next, fa = outer + uint32_t(r), fb = outer + next;
        for (uint32_t v : {a, fa, fb, a, fb, b}) g.indices.push_back(v);
    }
}

}  // namespace

float mapValue(const ImageGrey16& map, float u, float v) {
    const float fx = std::clamp(u, 0.0f, 1.0f) * float(map.width - 1), fy = std::clamp(v, 0.0f, 1.0f) * float(map.height - 1);
    const uint32_t x = std::min(uint32_t(fx), map.width - 2), y = std::min(uint32_t(fy), map.height - 2);
    const float tx = fx - float(x), ty = fy - float(y);
    auto at = [&](uint32_t i, uint32_t j) { return float(map.values[size_t(j) * map.width + i]) / 65535.0f; };
    const float top = at(x, y) + (at(x + 1, y) - at(x, y)) * tx;
    const float bottom = at(x, y + 1) + (at(x + 1, y + 1) - at(x, y + 1)) * tx;
    return top + (bottom - top) * ty;
}

Ground createGround(const GroundDef& def, float fieldHalfExtent) {
    Ground g;
    if (!def.present) return g;
    g.present = true;
    g.size = def.size > 0.0f ? def.size : 2.0f * (fieldHalfExtent + 3.0f);
    g.cells = kGroundCells;
    const int n = g.cells + 1;
    const float step = g.size / float(g.cells), half = 0.5f * g.size;
    g.positions.resize(size_t(n) * size_t(n));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const float x = -half + float(i) * step, z = -half + float(j) * step;
            const float relief = def.map ? 2.0f * mapValue(*def.map, float(i) / float(g.cells), float(j) / float(g.cells)) - 1.0f
                                         : fractalNoise(def, x, z);
            g.positions[size_t(j) * size_t(n) + size_t(i)] = {x, 0.5f * def.height * relief, z};
        }
    g.minHeight = g.maxHeight = g.positions[0].y;
    for (const glm::vec3& p : g.positions) {
        g.minHeight = std::min(g.minHeight, p.y);
        g.maxHeight = std::max(g.maxHeight, p.y);
    }
    auto at = [&](int i, int j) { return g.positions[size_t(std::clamp(j, 0, n - 1)) * size_t(n) + size_t(std::clamp(i, 0, n - 1))]; };
    g.normals.resize(g.positions.size());
    g.colors.resize(g.positions.size());
    const float range = std::max(g.maxHeight - g.minHeight, 1e-6f);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const glm::vec3 dx = at(i + 1, j) - at(i - 1, j), dz = at(i, j + 1) - at(i, j - 1);
            const glm::vec3 normal = glm::normalize(glm::cross(dz, dx));
            const size_t k = size_t(j) * size_t(n) + size_t(i);
            g.normals[k] = normal;
            const float variation = latticeValue(i, j, def.seed ^ 0x5bd1e995u);
            g.colors[k] = groundColor(1.0f - normal.y, (g.positions[k].y - g.minHeight) / range, variation);
        }
    g.indices.reserve(size_t(g.cells) * size_t(g.cells) * 6);
    for (int j = 0; j < g.cells; ++j)
        for (int i = 0; i < g.cells; ++i) {
            const uint32_t a = uint32_t(j * n + i), b = a + 1, c = a + uint32_t(n), d = c + 1;
            // Split along a-d: groundHeight interpolates on the same two triangles.
            for (uint32_t v : {a, c, d, a, d, b}) g.indices.push_back(v);
        }
    addSkirt(g);
    return g;
}

float groundHeight(const Ground& g, float x, float z) {
    if (!g.present) return 0.0f;
    const int n = g.cells + 1;
    const float step = g.size / float(g.cells), half = 0.5f * g.size;
    const float gx = std::clamp((x + half) / step, 0.0f, float(g.cells)), gz = std::clamp((z + half) / step, 0.0f, float(g.cells));
    const int i = std::min(int(gx), g.cells - 1), j = std::min(int(gz), g.cells - 1);
    const float u = gx - float(i), v = gz - float(j);
    auto h = [&](int di, int dj) { return g.positions[size_t(j + dj) * size_t(n) + size_t(i + di)].y; };
    // Triangles (a, c, d) where v >= u and (a, d, b) where u > v, a = (i, j), d = (i+1, j+1).
    if (v >= u) return h(0, 0) + (h(1, 1) - h(0, 1)) * u + (h(0, 1) - h(0, 0)) * v;
    return h(0, 0) + (h(1, 0) - h(0, 0)) * u + (h(1, 1) - h(1, 0)) * v;
}

}  // namespace frond
