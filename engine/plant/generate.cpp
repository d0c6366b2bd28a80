// The procedural test plant: a stand-in for the Anim8or model of the paper's section 5
// (Figure 10): a tapered stem of ~500 vertices, 20 leaves of ~200 vertices each and a pot of
// ~450 vertices. Everything random comes from one Rng seeded with def.seed, so a seed names a
// plant on every compiler.
#include "engine/plant/plant.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/constants.hpp>

#include "engine/plant/mesh_build.h"
#include "engine/plant/random.h"

namespace frond {

namespace {

constexpr float kPi = glm::pi<float>();
constexpr float kTwoPi = glm::two_pi<float>();
// Successive leaves are turned by the golden angle (plus jitter) so that they spread evenly
// around the stem instead of clumping, as phyllotaxis does in real plants.
constexpr float kGoldenAngle = 2.39996323f;

float toFloat(int v) { return static_cast<float>(v); }
uint32_t toIndex(size_t v) { return static_cast<uint32_t>(v); }

// Starts a part at the current end of the mesh; finishPart fills in the counts.
Part startPart(const PlantMesh& mesh, PartKind kind, std::string name, glm::vec3 color) {
    Part part;
    part.kind = kind;
    part.name = std::move(name);
    startRange(mesh, part);
    part.color = color;
    return part;
}

void finishPart(PlantMesh& mesh, Part part) {
    finishRange(mesh, part);
    mesh.parts.push_back(std::move(part));
}

void addVertex(PlantMesh& mesh, glm::vec3 position, glm::vec3 normal) {
    mesh.positions.push_back(position);
    mesh.normals.push_back(glm::normalize(normal));
}

// The stem's centreline: the straight chord from base to tip plus a sideways bow that vanishes at
// both ends, so the part axis (the chord) still runs exactly from the stem's base to its tip.
struct StemShape {
    glm::vec3 base{0.0f}, tip{0.0f};
    glm::vec3 bowDirection{1.0f, 0.0f, 0.0f};  // horizontal, unit
    float bow = 0.0f;                           // metres at mid-height
    float baseRadius = 0.0f;

    glm::vec3 centre(float t) const {
        return base + t * (tip - base) + bowDirection * (bow * std::sin(kPi * t));
    }
    glm::vec3 tangent(float t) const {
        return glm::normalize(tip - base + bowDirection * (bow * kPi * std::cos(kPi * t)));
    }
    // Tapers linearly to a third of the base radius at the tip (plant.h).
    float radius(float t) const { return baseRadius * (1.0f - t * (2.0f / 3.0f)); }
};

StemShape chooseStemShape(const PlantDef& def, Rng& rng) {
    StemShape shape;
    shape.base = {0.0f, def.potHeight, 0.0f};
    float leanAzimuth = rng.uniform(0.0f, kTwoPi);
    float lean = def.stemHeight * rng.uniform(0.0f, 0.06f);
    shape.tip = shape.base + glm::vec3(lean * std::cos(leanAzimuth), def.stemHeight,
                                       lean * std::sin(leanAzimuth));
    float bowAzimuth = rng.uniform(0.0f, kTwoPi);
    shape.bowDirection = {std::cos(bowAzimuth), 0.0f, std::sin(bowAzimuth)};
    shape.bow = def.stemHeight * rng.uniform(0.01f, 0.03f);
    shape.baseRadius = def.stemRadius;
    return shape;
}

// stemRings rings of stemSides vertices from base to tip, closed at the tip by one vertex.
void addStem(PlantMesh& mesh, const PlantDef& def, const StemShape& shape) {
    Part part = startPart(mesh, PartKind::Stem, "stem", def.stemColor);
    int rings = std::max(def.stemRings, 2), sides = std::max(def.stemSides, 3);
    float stemLength = glm::length(shape.tip - shape.base);
    // The surface leans inwards as the radius shrinks; tilting the normals by the taper slope
    // keeps the shading right on the cone.
    float taperSlope = shape.baseRadius * (2.0f / 3.0f) / std::max(stemLength, 1e-6f);
    for (int i = 0; i < rings; ++i) {
        float t = toFloat(i) / toFloat(rings - 1);
        glm::vec3 c = shape.centre(t), tangent = shape.tangent(t);
        // The stem is near vertical, so +X is never close to the tangent.
        glm::vec3 n = glm::normalize(glm::vec3(1, 0, 0) - tangent * tangent.x);
        glm::vec3 b = glm::cross(tangent, n);
        for (int j = 0; j < sides; ++j) {
            float theta = kTwoPi * toFloat(j) / toFloat(sides);
            glm::vec3 radial = std::cos(theta) * n + std::sin(theta) * b;
            addVertex(mesh, c + shape.radius(t) * radial, radial + taperSlope * tangent);
        }
    }
    // Around a ring the first tangent is cross(tangent, radial), up the stem the second is the
    // tangent: their cross product is the outward radial.
    addGridIndices(mesh, part.firstVertex, rings, sides, /*wrap=*/true);
    uint32_t tipVertex = toIndex(mesh.positions.size());
    addVertex(mesh, shape.tip, shape.tangent(1.0f));
    uint32_t lastRing = part.firstVertex + static_cast<uint32_t>((rings - 1) * sides);
    for (int j = 0; j < sides; ++j) {
        uint32_t next = static_cast<uint32_t>((j + 1) % sides);
        mesh.indices.insert(mesh.indices.end(),
                            {lastRing + static_cast<uint32_t>(j), lastRing + next, tipVertex});
    }
    part.parent = -1;
    part.axisStart = shape.base;
    part.axisEnd = shape.tip;
    // The bowed centreline, so that the run-time cut follows its arc (segment.cpp).
    for (int i = 0; i < rings; ++i) part.curve.push_back(shape.centre(toFloat(i) / toFloat(rings - 1)));
    part.curve.back() = shape.tip;  // exactly the axis's end, whatever sin(pi) rounds to
    // A stem's frame follows the model axes (segment.cpp): y is model -Z made perpendicular to
    // the axis, so that its rigidity x and y act along model X and Z. The normal says the same.
    glm::vec3 axis = glm::normalize(shape.tip - shape.base);
    part.normal = glm::normalize(glm::vec3(0, 0, -1) + axis * axis.z);
    finishPart(mesh, std::move(part));
}

// A leaf at rest, in its own frame: d from the attachment to the tip, w across the blade and
// n = cross(w, d) the front (upper) surface normal.
struct LeafShape {
    glm::vec3 attachment{0.0f}, d{1, 0, 0}, w{0, 0, 1}, n{0, 1, 0};
    float length = 0.0f, width = 0.0f;
};

constexpr float kPetioleFraction = 0.15f;  // of the leaf's length
constexpr float kPetioleWidth = 0.1f;      // of the leaf's width
constexpr float kArch = 0.05f;             // rise of the midrib above the chord, of the length
constexpr float kCup = 0.35f;              // rise of the blade's edge, of the half width
// sin(pi t^k) peaks where t^k = 1/2; k = ln(1/2) / ln(0.4) puts the widest point 40% along
// the blade and gives a pointed tip (the sine returns to zero at t = 1).
constexpr float kOutlineExponent = 0.75647f;

// Half the blade's width at s (0 at the attachment, 1 at the tip): a narrow petiole, then the
// outline widening to its maximum 40% along the blade and narrowing to a point.
float leafHalfWidth(const LeafShape& leaf, float s) {
    float petiole = 0.5f * kPetioleWidth * leaf.width;
    if (s < kPetioleFraction) return petiole;
    float t = (s - kPetioleFraction) / (1.0f - kPetioleFraction);
    float blade = 0.5f * leaf.width * std::sin(kPi * std::pow(t, kOutlineExponent));
    return std::max(blade, petiole * (1.0f - t));
}

// The leaf surface at (s, u), u across in metres: the midrib arches above the chord (zero at both
// ends so the chord stays attachment->tip) and the blade cups, its edges raised.
glm::vec3 leafPoint(const LeafShape& leaf, float s, float u) {
    float arch = kArch * leaf.length * 4.0f * s * (1.0f - s);
    float cup = kCup * u * u / (0.5f * leaf.width);
    return leaf.attachment + (s * leaf.length) * leaf.d + u * leaf.w + (arch + cup) * leaf.n;
}

// Analytic normal of leafPoint: cross of the partial derivatives across and along.
glm::vec3 leafNormal(const LeafShape& leaf, float s, float u) {
    glm::vec3 across = leaf.w + (kCup * 2.0f * u / (0.5f * leaf.width)) * leaf.n;
    glm::vec3 along = leaf.length * leaf.d + (kArch * leaf.length * 4.0f * (1.0f - 2.0f * s)) * leaf.n;
    return glm::cross(across, along);
}

LeafShape chooseLeafShape(const PlantDef& def, const StemShape& stem, Rng& rng, int index) {
    // Stratified heights: one random height per equal slice of [leafStart, tip) keeps the
    // leaves spread along the stem for every seed while still varying with it.
    constexpr float kHighestLeaf = 0.95f;
    float slice = (kHighestLeaf - def.leafStart) / toFloat(std::max(def.leafCount, 1));
    float h = def.leafStart + slice * (toFloat(index) + rng.uniform(0.1f, 0.9f));
    float azimuth = kGoldenAngle * toFloat(index) + rng.uniform(-0.6f, 0.6f);
    float elevation = glm::radians(rng.uniform(30.0f, 60.0f));
    float roll = glm::radians(rng.uniform(-15.0f, 15.0f));

    glm::vec3 outward{std::cos(azimuth), 0.0f, std::sin(azimuth)};
    LeafShape leaf;
    leaf.attachment = stem.centre(h) + stem.radius(h) * outward;
    leaf.d = std::cos(elevation) * outward + std::sin(elevation) * glm::vec3(0, 1, 0);
    glm::vec3 w{-outward.z, 0.0f, outward.x};
    glm::vec3 n = glm::cross(w, leaf.d);  // upward for a leaf pointing up and out
    // A little roll about the midrib so that the leaves do not all face straight up.
    leaf.w = std::cos(roll) * w + std::sin(roll) * n;
    leaf.n = std::cos(roll) * n - std::sin(roll) * w;
    float scale = rng.uniform(0.85f, 1.1f);
    leaf.length = def.leafLength * scale;
    leaf.width = def.leafWidth * scale * rng.uniform(0.9f, 1.1f);
    return leaf;
}

// leafRows rows of 4 vertices across, from the petiole to the pointed tip; one sheet.
void addLeaf(PlantMesh& mesh, const PlantDef& def, const LeafShape& leaf, int index, int stemPart) {
    char name[16];
    std::snprintf(name, sizeof name, "leaf%02d", index);
    Part part = startPart(mesh, PartKind::Leaf, name, def.leafColor);
    constexpr int kAcross = 4;
    int rows = std::max(def.leafRows, 2);
    for (int i = 0; i < rows; ++i) {
        float s = toFloat(i) / toFloat(rows - 1);
        float halfWidth = leafHalfWidth(leaf, s);
        for (int j = 0; j < kAcross; ++j) {
            float u = halfWidth * (-1.0f + 2.0f * toFloat(j) / toFloat(kAcross - 1));
            addVertex(mesh, leafPoint(leaf, s, u), leafNormal(leaf, s, u));
        }
    }
    // Across is +w and along is +d, so the front face is cross(w, d) = n.
    addGridIndices(mesh, part.firstVertex, rows, kAcross, /*wrap=*/false);
    part.parent = stemPart;
    part.axisStart = leaf.attachment;
    part.axisEnd = leafPoint(leaf, 1.0f, 0.0f);
    // The arched midrib, so that the run-time cut follows its arc (segment.cpp).
    for (int i = 0; i < rows; ++i) part.curve.push_back(leafPoint(leaf, toFloat(i) / toFloat(rows - 1), 0.0f));
    part.normal = leaf.n;
    finishPart(mesh, std::move(part));
}

// A point of the pot's profile: radius from the Y axis and height.
struct ProfilePoint {
    float r = 0.0f, y = 0.0f;
};

// Resamples a polyline at count points spread evenly in a weighted arc length, so that the
// wall, which is what one sees, gets more rings than the flat bottom.
std::vector<ProfilePoint> resampleProfile(const std::vector<ProfilePoint>& keys,
                                          const std::vector<float>& weights, int count) {
    std::vector<float> cumulative{0.0f};
    for (size_t k = 0; k + 1 < keys.size(); ++k) {
        float len = std::hypot(keys[k + 1].r - keys[k].r, keys[k + 1].y - keys[k].y);
        cumulative.push_back(cumulative.back() + len * weights[k]);
    }
    std::vector<ProfilePoint> out;
    size_t k = 0;
    for (int i = 0; i < count; ++i) {
        float target = cumulative.back() * toFloat(i) / toFloat(count - 1);
        while (k + 2 < keys.size() && cumulative[k + 1] < target) ++k;
        float span = std::max(cumulative[k + 1] - cumulative[k], 1e-9f);
        float f = std::clamp((target - cumulative[k]) / span, 0.0f, 1.0f);
        out.push_back({keys[k].r + f * (keys[k + 1].r - keys[k].r),
                       keys[k].y + f * (keys[k + 1].y - keys[k].y)});
    }
    return out;
}

// A flower pot lathed about +Y: from the centre of the bottom out, up the tapered wall, over a
// rolled rim at potHeight and in to the soil.
void addPot(PlantMesh& mesh, const PlantDef& def) {
    Part part = startPart(mesh, PartKind::Static, "pot", def.potColor);
    float R = def.potRadius, H = def.potHeight, bottom = 0.72f * R;
    std::vector<ProfilePoint> keys{{0.0f, 0.0f},     {bottom, 0.0f}, {0.95f * R, 0.86f * H},
                                   {R, 0.88f * H},  {R, H},         {0.9f * R, H}};
    std::vector<float> weights{0.3f, 1.0f, 2.0f, 2.0f, 1.0f};
    int rings = std::max(def.potRings, 2), sides = std::max(def.potSides, 3);
    std::vector<ProfilePoint> profile = resampleProfile(keys, weights, rings);
    for (int i = 0; i < rings; ++i) {
        // Profile tangent from the neighbours (one-sided at the ends); the outward normal is it
        // turned clockwise in the (r, y) plane.
        const ProfilePoint& prev = profile[static_cast<size_t>(std::max(i - 1, 0))];
        const ProfilePoint& next = profile[static_cast<size_t>(std::min(i + 1, rings - 1))];
        float tr = next.r - prev.r, ty = next.y - prev.y;
        for (int j = 0; j < sides; ++j) {
            // Azimuth decreasing with j makes cross(around, up the profile) point outwards.
            float phi = -kTwoPi * toFloat(j) / toFloat(sides);
            float c = std::cos(phi), s = std::sin(phi);
            const ProfilePoint& p = profile[static_cast<size_t>(i)];
            addVertex(mesh, {p.r * c, p.y, p.r * s}, {ty * c, -tr, ty * s});
        }
    }
    addGridIndices(mesh, part.firstVertex, rings, sides, /*wrap=*/true);
    part.axisStart = {0.0f, 0.0f, 0.0f};
    part.axisEnd = {0.0f, H, 0.0f};
    finishPart(mesh, std::move(part));
}

// The soil: a flat disc filling the pot's opening, level with the rim, where the stem stands.
void addSoil(PlantMesh& mesh, const PlantDef& def) {
    Part part = startPart(mesh, PartKind::Static, "soil", glm::vec3(0.16f, 0.10f, 0.06f));
    int sides = std::max(def.potSides, 3);
    uint32_t centre = part.firstVertex;
    addVertex(mesh, {0.0f, def.potHeight, 0.0f}, {0, 1, 0});
    for (int j = 0; j < sides; ++j) {
        float phi = -kTwoPi * toFloat(j) / toFloat(sides);
        float r = 0.9f * def.potRadius;
        addVertex(mesh, {r * std::cos(phi), def.potHeight, r * std::sin(phi)}, {0, 1, 0});
    }
    for (int j = 0; j < sides; ++j) {
        uint32_t a = centre + 1 + static_cast<uint32_t>(j);
        uint32_t b = centre + 1 + static_cast<uint32_t>((j + 1) % sides);
        mesh.indices.insert(mesh.indices.end(), {centre, a, b});
    }
    part.axisStart = {0.0f, def.potHeight, 0.0f};
    part.axisEnd = part.axisStart;
    finishPart(mesh, std::move(part));
}

}  // namespace

const char* partKindName(PartKind kind) {
    switch (kind) {
        case PartKind::Stem: return "stem";
        case PartKind::Leaf: return "leaf";
        case PartKind::Static: return "static";
    }
    return "unknown";
}

PlantDef defaultPlantDef() { return PlantDef{}; }

PlantMesh generatePlant(const PlantDef& def) {
    // The CLI and scene loader validate user input; here a bad definition is a programming error.
    assert(def.leafCount >= 0 && def.stemHeight > 0.0f && def.leafLength > 0.0f);
    assert(def.leafWidth > 0.0f && def.potRadius > 0.0f && def.potHeight > 0.0f);
    Rng rng(def.seed);
    PlantMesh mesh;
    StemShape stem = chooseStemShape(def, rng);
    addStem(mesh, def, stem);
    int stemPart = 0;
    for (int k = 0; k < def.leafCount; ++k) {
        addLeaf(mesh, def, chooseLeafShape(def, stem, rng, k), k, stemPart);
    }
    addPot(mesh, def);
    addSoil(mesh, def);
    return mesh;
}

}  // namespace frond
