// The run-time cut along a part's rest curve (engine/plant/segment.cpp, Part::curve): segments
// of equal arc length, vertices tagged by their arc position, a curled leaf's blade frame and
// tip, children hung by arc length; and Part::stiffness in the rigidity (engine/sim/sim.cpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/model/model.h"
#include "engine/plant/plant.h"
#include "engine/plant/rest_curve.h"
#include "engine/sim/sim.h"
#include "engine/skin/skin.h"
#include "tests/unit/model_builder.h"

namespace frond {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kArcTolerance = 1e-4f;      // metres: a polyline of 64+ edges against its circle
constexpr float kChordTolerance = 1e-6f;    // metres: a straight curve against the chord
constexpr float kUnitTolerance = 1e-4f;     // dot products of unit frame axes
constexpr float kRatioTolerance = 1e-6f;    // inverse rigidities, relative
constexpr float kChordGap = 0.01f;          // of a segment's length: a 20-degree span's chord is
                                            // 0.5% shorter than its arc, so the chain's end
                                            // lies this near the curve's end

// A circular arc of `radius` in the XY plane from the origin, leaving it along +Y and bending
// toward +X: centre (radius, 0, 0), the point at angle t is centre + radius (-cos t, sin t, 0).
glm::vec3 arcPoint(float radius, float t) { return {radius - radius * std::cos(t), radius * std::sin(t), 0.0f}; }
glm::vec3 outward(float t) { return {-std::cos(t), std::sin(t), 0.0f}; }  // unit, from the centre

std::vector<glm::vec3> arcCurve(float radius, float angle, int edges) {
    std::vector<glm::vec3> curve;
    for (int k = 0; k <= edges; ++k) curve.push_back(arcPoint(radius, angle * float(k) / float(edges)));
    return curve;
}

float polylineLength(const std::vector<glm::vec3>& curve) {
    float sum = 0.0f;
    for (size_t k = 1; k < curve.size(); ++k) sum += glm::length(curve[k] - curve[k - 1]);
    return sum;
}

// The angle along arcPoint's circle of a point on it.
float arcAngle(float radius, glm::vec3 p) { return std::atan2(p.y, radius - p.x); }

// A part following arcCurve whose vertices are appended to mesh: for each angle in `angles`, a
// ring of `sides` vertices of radius `tube` about the circle (a stem), or with sides = 3 a row
// across a blade of width 2 tube along Z (a leaf, its normal the outward radius).
Part curvedPart(PlantMesh& mesh, PartKind kind, float radius, float angle, const std::vector<float>& angles,
                int sides, float tube) {
    Part part{.kind = kind, .name = kind == PartKind::Stem ? "stem" : "leaf"};
    part.firstVertex = static_cast<uint32_t>(mesh.positions.size());
    for (float t : angles) {
        glm::vec3 centre = arcPoint(radius, t);
        for (int k = 0; k < sides; ++k) {
            float phi = 2.0f * kPi * float(k) / float(sides);
            glm::vec3 offset = kind == PartKind::Stem
                                   ? tube * (std::cos(phi) * outward(t) + std::sin(phi) * glm::vec3(0, 0, 1))
                                   : glm::vec3(0.0f, 0.0f, tube * float(k - 1));
            mesh.positions.push_back(centre + offset);
            mesh.normals.push_back(outward(t));
        }
    }
    part.vertexCount = static_cast<uint32_t>(mesh.positions.size()) - part.firstVertex;
    part.curve = arcCurve(radius, angle, 64);
    part.axisStart = part.curve.front();
    part.axisEnd = part.curve.back();
    part.normal = outward(0.0f);
    return part;
}

// Angles whose arc positions lie in the middle of segment spans: (k + 1/2) / (count) of the
// way, count a multiple of the segment count, never within a sixth of a span of its ends.
std::vector<float> midSpanAngles(float angle, int segments, int perSegment) {
    std::vector<float> angles;
    int count = segments * perSegment;
    for (int k = 0; k < count; ++k) angles.push_back(angle * (float(k) + 0.5f) / float(count));
    return angles;
}

// ---- Quarter circle: equal arcs, tags by arc position ----

constexpr float kRadius = 0.5f;
constexpr int kSegments = 10;

PlantMesh quarterCircleStem() {
    PlantMesh mesh;
    mesh.parts.push_back(curvedPart(mesh, PartKind::Stem, kRadius, 0.5f * kPi,
                                    midSpanAngles(0.5f * kPi, kSegments, 3), 8, 0.02f));
    return mesh;
}

TEST(ArcCut, QuarterCircleSegmentsHaveEqualArcLengthSummingToTheArc) {
    PlantMesh mesh = quarterCircleStem();
    Skeleton skeleton = segmentPlant(mesh, kSegments);
    float arc = polylineLength(mesh.parts[0].curve);
    float length = skeleton.segments[1].length;
    EXPECT_NEAR(length * kSegments, arc, kArcTolerance);
    for (int i = 0; i < kSegments; ++i) {
        const Segment& seg = skeleton.segments[size_t(1 + i)];
        EXPECT_EQ(seg.length, length);
        EXPECT_NEAR(seg.distanceInPart, length * float(i), kArcTolerance);
        EXPECT_NEAR(glm::length(seg.origin - glm::vec3(kRadius, 0, 0)), kRadius, kArcTolerance) << i;
        glm::vec3 end = i + 1 < kSegments ? skeleton.segments[size_t(2 + i)].origin : mesh.parts[0].axisEnd;
        float span = kRadius * (arcAngle(kRadius, end) - arcAngle(kRadius, seg.origin));
        EXPECT_NEAR(span, length, kArcTolerance) << "segment " << i;
    }
}

TEST(ArcCut, SegmentZPointsAlongTheChordOfItsSpan) {
    PlantMesh mesh = quarterCircleStem();
    Skeleton skeleton = segmentPlant(mesh, kSegments);
    for (int i = 0; i + 1 < kSegments; ++i) {
        const Segment& seg = skeleton.segments[size_t(1 + i)];
        glm::vec3 chord = glm::normalize(skeleton.segments[size_t(2 + i)].origin - seg.origin);
        EXPECT_NEAR(glm::dot(glm::mat3_cast(seg.frame)[2], chord), 1.0f, kUnitTolerance) << i;
    }
}

TEST(ArcCut, VerticesAreTaggedByTheirArcPosition) {
    PlantMesh mesh = quarterCircleStem();
    Skeleton skeleton = segmentPlant(mesh, kSegments);
    std::vector<uint32_t> tags;
    tagVertices(mesh, skeleton, tags);
    std::vector<float> angles = midSpanAngles(0.5f * kPi, kSegments, 3);
    float length = skeleton.segments[1].length;
    for (size_t ring = 0; ring < angles.size(); ++ring) {
        uint32_t expected = 1u + static_cast<uint32_t>(std::floor(kRadius * angles[ring] / length));
        for (uint32_t k = 0; k < 8; ++k) EXPECT_EQ(tags[ring * 8 + k], expected) << "ring " << ring;
    }
}

// The arc length of the point of `curve` nearest p, by trying every edge; of edges equally near,
// the first. Written with RestCurve's arithmetic (engine/plant/rest_curve.cpp), step for step, so
// that the two agree to the last bit and the tests can compare them exactly.
float bruteNearestArc(const std::vector<glm::vec3>& curve, glm::vec3 p) {
    std::vector<float> arcs{0.0f};
    for (size_t k = 1; k < curve.size(); ++k) arcs.push_back(arcs.back() + glm::length(curve[k] - curve[k - 1]));
    float best = INFINITY, bestArc = 0.0f;
    for (size_t k = 0; k + 1 < curve.size(); ++k) {
        glm::vec3 d = curve[k + 1] - curve[k];
        float d2 = glm::dot(d, d);
        float t = d2 > 0.0f ? std::clamp(glm::dot(p - curve[k], d) / d2, 0.0f, 1.0f) : 0.0f;
        glm::vec3 off = p - (curve[k] + t * d);
        float squared = glm::dot(off, off);
        if (squared < best) {
            best = squared;
            bestArc = arcs[k] + t * (arcs[k + 1] - arcs[k]);
        }
    }
    return bestArc;
}

TEST(ArcCut, TagsOnASpiralThatComesBackNearItselfMatchTheNearestPointOfTheCurve) {
    // Two and a half turns whose radius shrinks by 8 mm a turn, vertices scattered up to 6 mm
    // from it: a vertex's nearest point is often on the neighbouring turn, far along the arc.
    PlantMesh mesh;
    Part part{.kind = PartKind::Leaf, .name = "spiral", .normal = {0, 0, 1}};
    for (int k = 0; k <= 150; ++k) {
        float t = 5.0f * kPi * float(k) / 150.0f;
        float r = 0.05f - 0.008f * t / (2.0f * kPi);
        part.curve.push_back({r * std::cos(t), r * std::sin(t), 0.002f * t});
    }
    part.axisStart = part.curve.front();
    part.axisEnd = part.curve.back();
    uint32_t state = 12345u;
    auto next = [&] {  // a small LCG: the data is fixed, not random
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1u << 24) - 0.5f;
    };
    for (int v = 0; v < 600; ++v) {
        glm::vec3 on = part.curve[size_t(v) % part.curve.size()];
        mesh.positions.push_back(on + 0.012f * glm::vec3(next(), next(), next()));
    }
    part.vertexCount = uint32_t(mesh.positions.size());
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));
    mesh.parts.push_back(part);
    Skeleton skeleton = segmentPlant(mesh, 16);
    std::vector<uint32_t> tags;
    tagVertices(mesh, skeleton, tags);
    float length = skeleton.segments[1].length;
    for (uint32_t v = 0; v < part.vertexCount; ++v) {
        float at = bruteNearestArc(part.curve, mesh.positions[v]) / length;
        if (std::abs(at - std::round(at)) < 1e-3f) continue;  // on a span's end: either side
        uint32_t expected = 1u + uint32_t(std::min(std::floor(at), 15.0f));
        EXPECT_EQ(tags[v], expected) << "vertex " << v;
    }
}

// ---- A curled leaf: a crozier half open, bent through 200 degrees ----

constexpr float kCurlRadius = 0.05f;
constexpr float kCurl = 200.0f * kPi / 180.0f;

PlantMesh curledLeaf() {
    PlantMesh mesh;
    std::vector<float> rows = midSpanAngles(kCurl, kSegments, 3);
    rows.push_back(kCurl);  // the tip row
    mesh.parts.push_back(curvedPart(mesh, PartKind::Leaf, kCurlRadius, kCurl, rows, 3, 0.004f));
    return mesh;
}

TEST(ArcCut, CurledLeafRowsAreTaggedByArcPositionAndItsTipToTheLastSegment) {
    PlantMesh mesh = curledLeaf();
    Skeleton skeleton = segmentPlant(mesh, kSegments);
    std::vector<uint32_t> tags;
    tagVertices(mesh, skeleton, tags);
    std::vector<float> rows = midSpanAngles(kCurl, kSegments, 3);
    float length = skeleton.segments[1].length;
    for (size_t row = 0; row < rows.size(); ++row) {
        uint32_t expected = 1u + static_cast<uint32_t>(std::floor(kCurlRadius * rows[row] / length));
        for (uint32_t k = 0; k < 3; ++k) EXPECT_EQ(tags[row * 3 + k], expected) << "row " << row;
    }
    uint32_t tip = static_cast<uint32_t>(mesh.positions.size()) - 2;  // the tip row's middle
    EXPECT_EQ(tags[tip], static_cast<uint32_t>(kSegments));           // segments 1..kSegments
}

TEST(ArcCut, CurledLeafBladeFrameIsCarriedRoundTheCurl) {
    PlantMesh mesh = curledLeaf();
    Skeleton skeleton = segmentPlant(mesh, kSegments);
    for (int i = 0; i < kSegments; ++i) {
        const Segment& seg = skeleton.segments[size_t(1 + i)];
        glm::mat3 frame = glm::mat3_cast(seg.frame);
        // The chord of span i is perpendicular to the radius at the span's middle, and parallel
        // transport of the outward normal keeps the blade's y on that radius, outward throughout.
        float middle = kCurl * (float(i) + 0.5f) / float(kSegments);
        EXPECT_NEAR(glm::dot(frame[1], outward(middle)), 1.0f, kUnitTolerance) << "segment " << i;
        EXPECT_NEAR(glm::dot(frame[0], glm::cross(frame[1], frame[2])), 1.0f, kUnitTolerance);
    }
}

struct PosedLeaf {
    Skeleton skeleton;
    std::vector<uint32_t> tags;
    std::vector<glm::quat> world;
    std::vector<SegmentMatrix> matrices;
    std::vector<glm::vec3> origin;
};

PosedLeaf bendCurledLeaf(const PlantMesh& mesh) {
    PosedLeaf out{.skeleton = segmentPlant(mesh, kSegments)};
    tagVertices(mesh, out.skeleton, out.tags);
    size_t n = out.skeleton.segments.size();
    std::vector<glm::quat> local(n);
    out.world.resize(n);
    out.matrices.resize(n);
    out.origin.resize(n);
    bendPose(out.skeleton, 0.15f, local);
    computeSegmentMatrices(out.skeleton, local, glm::mat4(1.0f), out.matrices, out.world, out.origin);
    return out;
}

// The posed chain of segments at arc length s: segment floor(s / L)'s posed origin plus its
// posed direction times the rest of s.
glm::vec3 posedChainAt(const PosedLeaf& leaf, float s) {
    float length = leaf.skeleton.segments[1].length;
    size_t i = std::min<size_t>(size_t(s / length), size_t(kSegments - 1));
    const Segment& seg = leaf.skeleton.segments[1 + i];
    float along = s - length * float(i);
    return leaf.origin[1 + i] + leaf.world[1 + i] * (seg.frame * glm::vec3(0, 0, along));
}

TEST(ArcCut, CurledLeafTipMovesWithItsOwnTipSegmentUnderABend) {
    PlantMesh mesh = curledLeaf();
    PosedLeaf leaf = bendCurledLeaf(mesh);
    uint32_t tip = static_cast<uint32_t>(mesh.positions.size()) - 2;
    glm::vec3 rest = mesh.positions[tip];
    glm::vec3 posed = transformPoint(leaf.matrices[leaf.tags[tip]], rest);
    float length = leaf.skeleton.segments[1].length;
    EXPECT_NEAR(glm::length(posed - posedChainAt(leaf, length * kSegments)), 0.0f, kChordGap * length);
    EXPECT_GT(glm::length(posed - rest), 10.0f * kChordGap * length);  // the bend moved it
}

TEST(ArcCut, CurledLeafRowsMoveWithTheSegmentsAtTheirArcPositionUnderABend) {
    // A row's vertices lie within the blade's half width of the curve, and the curve within a
    // span's sagitta (R (1 - cos 10 degrees)) of the segment chords; moving rigidly with the
    // segment at their arc position, they stay that near the posed chain.
    constexpr float kBladeReach = 0.004f + kCurlRadius * 0.016f;
    PlantMesh mesh = curledLeaf();
    PosedLeaf leaf = bendCurledLeaf(mesh);
    std::vector<float> rows = midSpanAngles(kCurl, kSegments, 3);
    for (size_t row = 0; row < rows.size(); ++row) {
        glm::vec3 chain = posedChainAt(leaf, kCurlRadius * rows[row]);
        for (uint32_t k = 0; k < 3; ++k) {
            uint32_t v = uint32_t(row * 3 + k);
            glm::vec3 posed = transformPoint(leaf.matrices[leaf.tags[v]], mesh.positions[v]);
            EXPECT_LE(glm::length(posed - chain), kBladeReach) << "row " << row;
        }
    }
}

// ---- A child on a curved parent ----

TEST(ArcCut, ChildHangsFromTheParentSegmentWhoseArcSpanHoldsItsAttachment) {
    // An arch (half circle): the point 35% along its arc projects to 27% of its chord, so the
    // chord would hang the leaf from segment 2 at the wrong distance; the arc gives segment 3.
    PlantMesh mesh;
    mesh.parts.push_back(curvedPart(mesh, PartKind::Stem, kRadius, kPi, midSpanAngles(kPi, kSegments, 1), 6, 0.01f));
    mesh.parts[0].curve = arcCurve(kRadius, kPi, 128);
    glm::vec3 at = arcPoint(kRadius, 0.35f * kPi);
    mesh.positions.push_back(at + glm::vec3(0, 0, 0.05f));
    mesh.normals.push_back(glm::vec3(0, 1, 0));
    mesh.parts.push_back(Part{.kind = PartKind::Leaf, .name = "leaf", .firstVertex = uint32_t(mesh.positions.size() - 1),
                              .vertexCount = 1, .parent = 0, .axisStart = at, .axisEnd = at + glm::vec3(0, 0, 0.1f),
                              .normal = {0, 1, 0}});
    Skeleton skeleton = segmentPlant(mesh, kSegments);
    const Segment& root = skeleton.segments[size_t(skeleton.partFirstSegment[1])];
    EXPECT_EQ(root.parent, skeleton.partFirstSegment[0] + 3);
    EXPECT_NEAR(root.distance, 0.35f * polylineLength(mesh.parts[0].curve), kArcTolerance);
}

// ---- No curve: the chord ----

PlantMesh straightStemAndLeaf() {
    PlantMesh mesh;
    mesh.positions = {{0.01f, 0.1f, 0}, {0.03f, 0.5f, 0.01f}, {0.05f, 0.85f, 0.02f},
                      {0.04f, 0.61f, 0.03f}, {0.1f, 0.63f, 0.1f}};
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));
    mesh.parts = {Part{.kind = PartKind::Stem, .name = "stem", .firstVertex = 0, .vertexCount = 3,
                       .axisStart = {0, 0, 0}, .axisEnd = {0.06f, 0.9f, 0.03f}},
                  Part{.kind = PartKind::Leaf, .name = "leaf", .firstVertex = 3, .vertexCount = 2, .parent = 0,
                       .axisStart = {0.04f, 0.6f, 0.02f}, .axisEnd = {0.14f, 0.65f, 0.12f}, .normal = {0, 1, 0}}};
    return mesh;
}

std::vector<glm::vec3> straightCurve(const Part& part) {
    return {part.axisStart, glm::mix(part.axisStart, part.axisEnd, 0.3f), glm::mix(part.axisStart, part.axisEnd, 0.8f),
            part.axisEnd};
}

TEST(ArcCut, AStraightCurveCutsLikeTheChord) {
    PlantMesh chord = straightStemAndLeaf();
    PlantMesh curved = chord;
    for (Part& part : curved.parts) part.curve = straightCurve(part);
    Skeleton a = segmentPlant(chord, 7), b = segmentPlant(curved, 7);
    ASSERT_EQ(a.segments.size(), b.segments.size());
    for (size_t s = 1; s < a.segments.size(); ++s) {
        EXPECT_EQ(a.segments[s].parent, b.segments[s].parent) << s;
        EXPECT_NEAR(glm::length(a.segments[s].origin - b.segments[s].origin), 0.0f, kChordTolerance) << s;
        EXPECT_NEAR(std::abs(glm::dot(a.segments[s].frame, b.segments[s].frame)), 1.0f, kUnitTolerance) << s;
        EXPECT_NEAR(a.segments[s].distance, b.segments[s].distance, kChordTolerance) << s;
    }
    std::vector<uint32_t> tagsA, tagsB;
    tagVertices(chord, a, tagsA);
    tagVertices(curved, b, tagsB);
    EXPECT_EQ(tagsA, tagsB);
}

TEST(ArcCut, ACurveOfOnePointIsTheChord) {
    PlantMesh chord = straightStemAndLeaf();
    PlantMesh onePoint = chord;
    onePoint.parts[0].curve = {glm::vec3(0.3f, 0.3f, 0.3f)};
    Skeleton a = segmentPlant(chord, 5), b = segmentPlant(onePoint, 5);
    for (size_t s = 1; s < a.segments.size(); ++s) EXPECT_EQ(a.segments[s].origin, b.segments[s].origin) << s;
}

// ---- Imported parts (engine/model/parts.cpp) ----

// A stalk of `rings` rings of 8 vertices, radius `tube`, along arcPoint's circle through
// `angle`, as one glTF object named "stem"; triangles wind outward.
ModelMesh importedStalk(float radius, float angle, float tube, const std::string& name) {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    constexpr uint32_t kSides = 8, kRings = 40;
    for (uint32_t j = 0; j <= kRings; ++j) {
        float t = angle * float(j) / float(kRings);
        for (uint32_t k = 0; k < kSides; ++k) {
            float phi = 2.0f * kPi * float(k) / float(kSides);
            glm::vec3 along = radius > 0.0f ? arcPoint(radius, t) : glm::vec3(0, 0.5f * float(j) / float(kRings), 0);
            glm::vec3 across = radius > 0.0f ? outward(t) : glm::vec3(-1, 0, 0);
            positions.push_back(along + tube * (std::cos(phi) * across + std::sin(phi) * glm::vec3(0, 0, 1)));
        }
    }
    for (uint32_t j = 0; j < kRings; ++j)
        for (uint32_t k = 0; k < kSides; ++k) {
            uint32_t a = j * kSides + k, b = j * kSides + (k + 1) % kSides;
            indices.insert(indices.end(), {a, b, b + kSides, a, b + kSides, a + kSides});
        }
    test::GltfBuilder builder;
    builder.addObject("stem", positions, indices);
    Result<ModelMesh> m = loadModel(builder.writeGltf(test::testDirectory(), name), defaultModelOptions());
    EXPECT_TRUE(m) << m.error();
    return m ? std::move(*m) : ModelMesh{};
}

TEST(ArcCut, AnImportedBentStalkGetsACurveAlongItsCentre) {
    constexpr float kTube = 0.01f;
    ModelMesh model = importedStalk(0.3f, 0.5f * kPi, kTube, "bent");
    ASSERT_EQ(model.plant.parts.size(), 1u);
    const Part& stem = model.plant.parts[0];
    ASSERT_EQ(stem.kind, PartKind::Stem);
    ASSERT_GE(stem.curve.size(), 8u);
    EXPECT_EQ(stem.curve.front(), stem.axisStart);
    EXPECT_EQ(stem.curve.back(), stem.axisEnd);
    // A surface distance from the base ring runs shorter round the inside of the bend, so a
    // bin mixes a ring's inner side with the next ring's outer: its centre stays within the
    // tube's radius of the centreline.
    for (size_t k = 1; k + 1 < stem.curve.size(); ++k)
        EXPECT_NEAR(glm::length(stem.curve[k] - glm::vec3(0.3f, 0, 0)), 0.3f, kTube) << "point " << k;
    EXPECT_NEAR(polylineLength(stem.curve), 0.3f * 0.5f * kPi, 2.0f * kTube);
}

TEST(ArcCut, AnImportedStraightStalkKeepsItsChord) {
    ModelMesh model = importedStalk(0.0f, 0.0f, 0.01f, "straight");
    ASSERT_EQ(model.plant.parts.size(), 1u);
    EXPECT_TRUE(model.plant.parts[0].curve.empty());
}

// ---- Stiffness ----

// A stem 0.3 m along +X from the anchor: gravity bends it most.
PlantMesh horizontalStem(float stiffness) {
    PlantMesh mesh;
    mesh.positions = {{0.1f, 0, 0}, {0.29f, 0, 0}};
    mesh.normals.assign(2, glm::vec3(0, 1, 0));
    mesh.parts = {Part{.kind = PartKind::Stem, .name = "stem", .firstVertex = 0, .vertexCount = 2,
                       .axisStart = {0, 0, 0}, .axisEnd = {0.3f, 0, 0}, .stiffness = stiffness}};
    return mesh;
}

SimState simOf(const PlantMesh& mesh, const Skeleton& skeleton) {
    Result<SimState> sim = createSim(skeleton, mesh.parts, defaultSimDef());
    EXPECT_TRUE(sim) << sim.error();
    return sim ? std::move(*sim) : SimState{};
}

TEST(ArcCut, StiffnessTwoHalvesTheInverseRigidity) {
    PlantMesh soft = horizontalStem(1.0f), stiff = horizontalStem(2.0f);
    Skeleton skeleton = segmentPlant(soft, kSegments);
    SimState a = simOf(soft, skeleton), b = simOf(stiff, skeleton);
    ASSERT_EQ(a.inverseRigidity.size(), b.inverseRigidity.size());
    for (size_t s = 1; s < a.inverseRigidity.size(); ++s)
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(b.inverseRigidity[s][i] / a.inverseRigidity[s][i], 0.5f, kRatioTolerance) << s;
}

TEST(ArcCut, AStifferPartDroopsLess) {
    float drop[2];
    float stiffness[2] = {1.0f, 2.0f};
    for (int k = 0; k < 2; ++k) {
        PlantMesh mesh = horizontalStem(stiffness[k]);
        Skeleton skeleton = segmentPlant(mesh, kSegments);
        SimState sim = simOf(mesh, skeleton);
        ASSERT_FALSE(sim.parent.empty());
        drop[k] = -segmentTipPosition(sim, kSegments).y;
    }
    EXPECT_GT(drop[0], 0.0f);  // gravity bends the horizontal stem down
    EXPECT_LT(drop[1], drop[0]);
}

TEST(ArcCut, AStiffnessThatIsNotPositiveAndFiniteIsRefusedByName) {
    for (float bad : {0.0f, -1.0f, NAN, INFINITY}) {
        PlantMesh mesh = horizontalStem(bad);
        Result<SimState> sim = createSim(segmentPlant(mesh, kSegments), mesh.parts, defaultSimDef());
        ASSERT_FALSE(sim) << bad;
        EXPECT_NE(sim.error().find("parts[0].stiffness"), std::string::npos) << sim.error();
    }
}

// ---- RestCurve's search (engine/plant/rest_curve.h) ----

// A stem folded like an accordion: `passes` straight runs of `edgesPerPass` edges up and down a
// metre, each 2 mm beside the last, as a grammar whose turtle turns back on itself draws one.
std::vector<glm::vec3> accordion(int passes, int edgesPerPass) {
    std::vector<glm::vec3> curve;
    for (int pass = 0; pass < passes; ++pass)
        for (int k = 0; k <= edgesPerPass; ++k) {
            float y = float(k) / float(edgesPerPass);
            curve.push_back({0.002f * float(pass), pass % 2 == 0 ? y : 1.0f - y, 0.0f});
        }
    return curve;
}

// Points near, on and far from a curve, in an order that jumps about (a small LCG: fixed data).
std::vector<glm::vec3> probes(const std::vector<glm::vec3>& curve, int count) {
    uint32_t state = 777u;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1u << 24) - 0.5f;
    };
    std::vector<glm::vec3> points;
    for (int v = 0; v < count; ++v) {
        glm::vec3 on = curve[size_t(v * 7919) % curve.size()];
        float reach = v % 4 == 0 ? 0.0f : v % 4 == 1 ? 0.003f : v % 4 == 2 ? 0.05f : 5.0f;
        points.push_back(on + reach * glm::vec3(next(), next(), next()));
    }
    return points;
}

TEST(RestCurve, NearestArcIsWhatTestingEveryEdgeGives) {
    std::vector<std::vector<glm::vec3>> curves{accordion(12, 9), accordion(3, 40), arcCurve(0.1f, 2.0f * kPi, 64)};
    std::vector<glm::vec3> spiral;  // the turns 8 mm apart of the test above
    for (int k = 0; k <= 150; ++k) {
        float t = 5.0f * kPi * float(k) / 150.0f;
        float r = 0.05f - 0.008f * t / (2.0f * kPi);
        spiral.push_back({r * std::cos(t), r * std::sin(t), 0.002f * t});
    }
    curves.push_back(spiral);
    std::vector<glm::vec3> stutter = arcCurve(0.2f, 1.0f, 20);  // edges of no length
    stutter.insert(stutter.begin() + 5, 3, stutter[5]);
    curves.push_back(stutter);
    for (size_t c = 0; c < curves.size(); ++c) {
        RestCurve curve(curves[c]);
        ASSERT_TRUE(curve.curved()) << c;
        RestCurve::Search carried;  // the hint carried from probe to probe, as tagVertices does
        for (glm::vec3 p : probes(curves[c], 1500)) {
            float expected = bruteNearestArc(curves[c], p);
            EXPECT_EQ(curve.nearestArc(p, carried), expected) << "curve " << c;
            RestCurve::Search fresh;
            EXPECT_EQ(curve.nearestArc(p, fresh), expected) << "curve " << c;
        }
    }
}

TEST(RestCurve, OfEdgesEquallyNearTheFirstWins) {
    // A unit square of 16 edges (every number exact in float) from the origin along +X: its
    // centre is as near the middle of every side, the origin as near the first and last edges.
    std::vector<glm::vec3> square;
    for (int k = 0; k <= 16; ++k) {
        float s = 0.25f * float(k % 4);
        glm::vec3 side[4] = {{s, 0, 0}, {1, s, 0}, {1 - s, 1, 0}, {0, 1 - s, 0}};
        square.push_back(k == 16 ? glm::vec3(0) : side[k / 4]);
    }
    RestCurve curve(square);
    for (size_t hint = 0; hint < 16; ++hint) {
        RestCurve::Search search{.hint = hint};
        EXPECT_EQ(curve.nearestArc({0.5f, 0.5f, 0.0f}, search), 0.5f) << hint;  // edge 1's end
        search.hint = hint;
        EXPECT_EQ(curve.nearestArc({0.0f, 0.0f, 0.0f}, search), 0.0f) << hint;
    }
}

TEST(RestCurve, ANonFinitePointIsAtTheStart) {
    RestCurve curve(arcCurve(0.1f, 1.0f, 8));
    for (glm::vec3 p : {glm::vec3(NAN, 0, 0), glm::vec3(0, INFINITY, 0), glm::vec3(0, 0, -INFINITY)}) {
        RestCurve::Search search{.hint = 5};
        EXPECT_EQ(curve.nearestArc(p, search), 0.0f);
    }
}

TEST(RestCurve, ACurveOfNoLengthOrWithANonFinitePointIsNotCurved) {
    EXPECT_FALSE(RestCurve({{1, 2, 3}}).curved());
    EXPECT_FALSE(RestCurve({{1, 2, 3}, {1, 2, 3}}).curved());
    EXPECT_FALSE(RestCurve({{0, 0, 0}, {0, NAN, 0}}).curved());
    EXPECT_TRUE(RestCurve({{0, 0, 0}, {0, 1, 0}}).curved());
}

// Work per vertex (edges and boxes tested) of tagging a folded stem's tube, ring after ring in
// the curve's order as a mesh lists them, with rings of 0.5 mm about 2 mm passes.
double workPerVertex(const std::vector<glm::vec3>& points) {
    RestCurve curve(points);
    RestCurve::Search search;
    size_t vertices = 0;
    for (glm::vec3 centre : points)
        for (int k = 0; k < 6; ++k, ++vertices) {
            float phi = 2.0f * kPi * float(k) / 6.0f;
            curve.nearestArc(centre + 0.0005f * glm::vec3(std::cos(phi), 0.0f, std::sin(phi)), search);
        }
    return double(search.edgeTests + search.boxTests) / double(vertices);
}

TEST(RestCurve, WorkPerVertexGrowsWithTheLogarithmOfTheEdgesNotWithTheEdges) {
    // A stem folded back on itself is what made the scan of every edge (its cost per vertex the
    // number of edges) take 0.9 to 1.5 s to cut a fuzzed grammar's 15,480-edge stem
    // (tests/fuzz/seeds/lsys/fold_back.lsys). 64 times the
    // edges add 6 levels to the tree: log2(64,000 / 4) = 14 against log2(1,000 / 4) = 8.
    double small = workPerVertex(accordion(20, 50)), large = workPerVertex(accordion(1280, 50));
    std::printf("edges and boxes tested per vertex: %.1f at 1,000 edges, %.1f at 64,000\n", small, large);
    EXPECT_LT(large, 2.0 * small);
}

}  // namespace
}  // namespace frond
