// The geometry of grown parts: tubes along branch axes, surface sheets and polygons. Every
// function appends to the mesh's arrays, which grow.cpp reserves for the whole plant first, so
// nothing here allocates per ring or per row.
#include "engine/lsys/mesh_parts.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/constants.hpp>

#include "engine/plant/mesh_build.h"

namespace frond::lsys {

namespace {

constexpr float kPi = glm::pi<float>();
constexpr int kMaxSides = 16;
// A mitred ring at a sharp turn widens by 1 / cos(half the turn); past this it would flare.
constexpr float kMinMitreCosine = 0.35f;

uint32_t toIndex(size_t v) { return static_cast<uint32_t>(v); }

void addVertex(PlantMesh& mesh, glm::vec3 position, glm::vec3 normal) {
    mesh.positions.push_back(position);
    float len = glm::length(normal);
    mesh.normals.push_back(len > 1e-20f ? normal / len : glm::vec3(0, 1, 0));
}

// The double-reflection rotation-minimising frame (Wang, Juettler, Zheng and Liu 2008): carries
// the reference r from (x0, t0) to (x1, t1) with no twist about the path, then re-orthogonalises
// it so that float rounding cannot accumulate over many rings.
glm::vec3 carryFrame(glm::vec3 r, glm::vec3 x0, glm::vec3 t0, glm::vec3 x1, glm::vec3 t1) {
    glm::vec3 v1 = x1 - x0;
    float c1 = glm::dot(v1, v1);
    if (c1 > 1e-24f) {
        r -= (2.0f / c1) * glm::dot(v1, r) * v1;
        t0 -= (2.0f / c1) * glm::dot(v1, t0) * v1;
        glm::vec3 v2 = t1 - t0;
        float c2 = glm::dot(v2, v2);
        if (c2 > 1e-24f) r -= (2.0f / c2) * glm::dot(v2, r) * v2;
    }
    r -= glm::dot(r, t1) * t1;
    float len = glm::length(r);
    return len > 1e-6f ? r / len : anyPerpendicular(t1);
}

// Rings within the path's segment from points[i] to points[i+1].
uint32_t segmentRings(float length, float spacing) {
    float k = std::ceil(length / spacing - 1e-3f);
    if (!(k > 1.0f)) return 1;  // also a zero or non-finite spacing
    return static_cast<uint32_t>(std::min(k, static_cast<float>(kRingsPerAxis)));
}

float arcLength(const std::vector<glm::vec3>& points) {
    float arc = 0.0f;
    for (size_t i = 0; i + 1 < points.size(); ++i) arc += glm::length(points[i + 1] - points[i]);
    return arc;
}

struct Ring {
    glm::vec3 centre, tangent;
    float radius, slope;  // slope: d radius / d arc, tilts the normals on a taper
};

}  // namespace

void cleanAxis(const DrawnAxis& axis, std::vector<glm::vec3>& points, std::vector<float>& widths) {
    points.clear();
    widths.clear();
    for (size_t i = 0; i < axis.points.size(); ++i) {
        if (!points.empty() && glm::length(axis.points[i] - points.back()) <= 1e-7f * (1.0f + glm::length(points.back()))) {
            widths.back() = axis.widths[i];
            continue;
        }
        points.push_back(axis.points[i]);
        widths.push_back(axis.widths[i]);
    }
    if (points.size() == 1) {
        points.push_back(points.back());
        widths.push_back(widths.back());
    }
}

uint32_t tubeRings(const std::vector<glm::vec3>& points) {
    float spacing = arcLength(points) / static_cast<float>(kRingsPerAxis);
    uint32_t rings = 1;
    for (size_t i = 0; i + 1 < points.size(); ++i) rings += segmentRings(glm::length(points[i + 1] - points[i]), spacing);
    return rings;
}

void addTube(PlantMesh& mesh, Part& part, const std::vector<glm::vec3>& points,
             const std::vector<float>& widths, int sides) {
    startRange(mesh, part);
    sides = std::clamp(sides, 3, kMaxSides);
    float cosine[kMaxSides], sine[kMaxSides];
    for (int j = 0; j < sides; ++j) {
        float theta = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(sides);
        cosine[j] = std::cos(theta), sine[j] = std::sin(theta);
    }
    float spacing = arcLength(points) / static_cast<float>(kRingsPerAxis);
    size_t n = points.size() - 1;  // path segments
    glm::vec3 previousDir{0, 1, 0}, r{0.0f}, lastCentre{0.0f}, lastTangent{0, 1, 0};
    int rings = 0;
    auto emitRing = [&](const Ring& ring, bool first) {
        r = first ? anyPerpendicular(ring.tangent) : carryFrame(r, lastCentre, lastTangent, ring.centre, ring.tangent);
        glm::vec3 b = glm::cross(ring.tangent, r);
        for (int j = 0; j < sides; ++j) {
            glm::vec3 radial = cosine[j] * r + sine[j] * b;
            addVertex(mesh, ring.centre + ring.radius * radial, radial - ring.slope * ring.tangent);
        }
        lastCentre = ring.centre, lastTangent = ring.tangent;
        ++rings;
    };
    for (size_t i = 0; i < n; ++i) {
        glm::vec3 d = points[i + 1] - points[i];
        float len = glm::length(d);
        glm::vec3 dir = len > 0.0f ? d / len : previousDir;
        float slope = len > 0.0f ? 0.5f * (widths[i + 1] - widths[i]) / len : 0.0f;
        uint32_t k = segmentRings(len, spacing);
        for (uint32_t q = 0; q < k; ++q) {
            float f = static_cast<float>(q) / static_cast<float>(k);
            Ring ring{points[i] + f * d, dir, 0.5f * (widths[i] + f * (widths[i + 1] - widths[i])), slope};
            if (q == 0 && i > 0) {
                // A turtle point where the path turns: the ring lies in the mitre plane.
                glm::vec3 bisector = previousDir + dir;
                float bl = glm::length(bisector);
                if (bl > 1e-4f) {
                    ring.tangent = bisector / bl;
                    ring.radius /= std::max(glm::dot(ring.tangent, dir), kMinMitreCosine);
                }
            }
            emitRing(ring, i == 0 && q == 0);
        }
        previousDir = dir;
    }
    emitRing({points[n], previousDir, 0.5f * widths[n], 0.0f}, n == 0);
    addGridIndices(mesh, part.firstVertex, rings, sides, /*wrap=*/true);
    uint32_t tip = toIndex(mesh.positions.size());
    addVertex(mesh, points[n], previousDir);
    uint32_t lastRing = tip - static_cast<uint32_t>(sides);
    for (int j = 0; j < sides; ++j) {
        uint32_t next = static_cast<uint32_t>((j + 1) % sides);
        mesh.indices.insert(mesh.indices.end(), {lastRing + static_cast<uint32_t>(j), lastRing + next, tip});
    }
    finishRange(mesh, part);
    part.axisStart = points.front();
    part.axisEnd = points.back();
    part.curve = points;
}

namespace {

// Half-width of a surface at s (0 at its base, 1 at its tip) as a fraction of its widest.
float leafOutline(float s) {
    // A short narrow petiole, then an ovate blade: sin(pi t^k) peaks where t^k = 1/2, and
    // k = ln(1/2) / ln(0.38) puts the widest point 38% along the blade; pointed at the tip.
    constexpr float kPetiole = 0.1f, kPetioleWidth = 0.08f, kExponent = 0.71637f;
    if (s < kPetiole) return kPetioleWidth;
    float t = (s - kPetiole) / (1.0f - kPetiole);
    return std::max(std::sin(kPi * std::pow(t, kExponent)), kPetioleWidth * (1.0f - t));
}

float petalOutline(float s) {
    // Obovate: widest 65% along (k = ln(1/2) / ln(0.65)); the square root rounds the tip.
    constexpr float kExponent = 1.6091f;
    return std::sqrt(std::max(std::sin(kPi * std::pow(s, kExponent)), 0.0f));
}

float bladeOutline(float s) {
    // Linear: full width from the base, tapering to a point over the last 35%.
    constexpr float kTaper = 0.35f;
    return std::min(1.0f, (1.0f - s) / kTaper);
}

float outline(SurfaceKind kind, float s) {
    switch (kind) {
        case SurfaceKind::Leaf: return leafOutline(s);
        case SurfaceKind::Petal: return petalOutline(s);
        case SurfaceKind::Blade: return bladeOutline(s);
    }
    return 1.0f;
}

}  // namespace

void addSheet(PlantMesh& mesh, Part& part, const DrawnSurface& surface) {
    startRange(mesh, part);
    part.curve.clear();
    part.curve.reserve(kSheetRows);
    // The midrib is a circular arc of length `length` in the heading-up plane, turning by
    // `curl` in total toward -up; it and the sheet normal at s are
    //   mid(s) = P + R sin(phi) H - R (1 - cos(phi)) U,  n(s) = sin(phi) H + cos(phi) U,
    // with phi = curl s and R = length / curl. Across runs along right = -left, so
    // cross(right, d mid / ds) = n is the front face.
    float curl = glm::radians(surface.curl), length = surface.length;
    glm::vec3 h = surface.heading, u = surface.up, right = -surface.left;
    float halfWidth = 0.5f * surface.width * length;
    for (int i = 0; i < kSheetRows; ++i) {
        float s = static_cast<float>(i) / static_cast<float>(kSheetRows - 1);
        float phi = curl * s;
        float along = std::fabs(curl) > 1e-6f ? length * std::sin(phi) / curl : length * s;
        float drop = std::fabs(curl) > 1e-6f ? length * (1.0f - std::cos(phi)) / curl : 0.0f;
        glm::vec3 mid = surface.position + along * h - drop * u;
        glm::vec3 n = std::sin(phi) * h + std::cos(phi) * u;
        float w = halfWidth * outline(surface.kind, s);
        for (int j = 0; j < kSheetColumns; ++j) {
            float across = -1.0f + 2.0f * static_cast<float>(j) / static_cast<float>(kSheetColumns - 1);
            addVertex(mesh, mid + (across * w) * right, n);
        }
        part.curve.push_back(mid);
    }
    addGridIndices(mesh, part.firstVertex, kSheetRows, kSheetColumns, /*wrap=*/false);
    finishRange(mesh, part);
    part.axisStart = part.curve.front();
    part.axisEnd = part.curve.back();
    part.normal = u;
}

void addPolygon(PlantMesh& mesh, Part& part, const DrawnPolygon& polygon) {
    startRange(mesh, part);
    // Newell's area normal: the sum of the edges' cross products, whatever the polygon's shape.
    glm::vec3 area{0.0f};
    size_t count = polygon.points.size();
    glm::vec3 origin = polygon.points.front();
    for (size_t i = 0; i < count; ++i) area += glm::cross(polygon.points[i] - origin, polygon.points[(i + 1) % count] - origin);
    float len = glm::length(area);
    glm::vec3 normal = len > 1e-12f ? area / len : polygon.up;
    glm::vec3 start = polygon.points.front(), far = start;
    for (const glm::vec3& p : polygon.points) {
        addVertex(mesh, p, normal);
        if (glm::length(p - start) > glm::length(far - start)) far = p;
    }
    for (uint32_t i = 1; i + 1 < count; ++i) mesh.indices.insert(mesh.indices.end(), {part.firstVertex, part.firstVertex + i, part.firstVertex + i + 1});
    finishRange(mesh, part);
    part.axisStart = start;
    part.axisEnd = far;
    part.normal = normal;
    part.curve.clear();
}

}  // namespace frond::lsys
