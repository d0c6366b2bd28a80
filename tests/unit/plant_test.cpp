// The procedural plant (engine/plant/generate.cpp), its segmentation and vertex tagging
// (engine/plant/segment.cpp) and the deterministic Rng (engine/plant/random.h).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/plant/plant.h"
#include "engine/plant/random.h"

namespace frond {
namespace {

constexpr float kUnitTolerance = 1e-4f;    // |n| - 1 for normals and frame axes
constexpr float kLengthTolerance = 1e-6f;  // metres, between segment lengths of a part
constexpr float kSpanTolerance = 1e-5f;    // metres, a vertex's projection outside its span
constexpr float kVertexCountSlack = 0.2f;  // the paper's counts are "approximately"

const PlantMesh& defaultPlant() {
    static const PlantMesh mesh = generatePlant(defaultPlantDef());
    return mesh;
}

// The default plant with its rest curves dropped: the chord cut, which a part without a curve
// still gets (the arc cut is tested in arc_cut_test.cpp and below).
const PlantMesh& chordPlant() {
    static const PlantMesh mesh = [] {
        PlantMesh m = generatePlant(defaultPlantDef());
        for (Part& part : m.parts) part.curve.clear();
        return m;
    }();
    return mesh;
}

int countParts(const PlantMesh& mesh, PartKind kind) {
    return static_cast<int>(std::count_if(mesh.parts.begin(), mesh.parts.end(),
                                          [&](const Part& p) { return p.kind == kind; }));
}

int movingParts(const PlantMesh& mesh) {
    return countParts(mesh, PartKind::Stem) + countParts(mesh, PartKind::Leaf);
}

float axisLength(const Part& part) { return glm::length(part.axisEnd - part.axisStart); }
glm::vec3 axisDirection(const Part& part) { return glm::normalize(part.axisEnd - part.axisStart); }

// Distance of p's projection along the part's axis from the axis start, metres.
float along(const Part& part, glm::vec3 p) { return glm::dot(p - part.axisStart, axisDirection(part)); }

void expectCountNear(float expected, uint32_t count, const std::string& what) {
    EXPECT_NEAR(static_cast<float>(count), expected, expected * kVertexCountSlack) << what;
}

// A stem one metre up +Y with three vertices and a leaf attached at y = 0.6 pointing +X, plus a
// static part; small enough to know every tag by hand.
PlantMesh handBuiltPlant() {
    PlantMesh mesh;
    mesh.positions = {{0, 0.1f, 0}, {0, 0.5f, 0}, {0, 0.99f, 0},           // stem
                      {0.05f, 0.6f, 0}, {0.15f, 0.6f, 0}, {0.2f, 0.6f, 0},  // leaf
                      {0, 0, 0}};                                            // static
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));
    mesh.indices = {0, 1, 2, 3, 4, 5};
    Part stem{.kind = PartKind::Stem, .name = "stem", .firstVertex = 0, .vertexCount = 3,
              .firstIndex = 0, .indexCount = 3, .parent = -1, .axisStart = {0, 0, 0},
              .axisEnd = {0, 1, 0}, .normal = {0, 0, 1}};
    Part leaf{.kind = PartKind::Leaf, .name = "leaf", .firstVertex = 3, .vertexCount = 3,
              .firstIndex = 3, .indexCount = 3, .parent = 0, .axisStart = {0, 0.6f, 0},
              .axisEnd = {0.2f, 0.6f, 0}, .normal = {0, 1, 0}};
    Part base{.kind = PartKind::Static, .name = "pot", .firstVertex = 6, .vertexCount = 1};
    mesh.parts = {stem, leaf, base};
    return mesh;
}

// ---- Rng ----

TEST(PlantRng, MatchesPcg32ReferenceSequence) {
    // pcg32_srandom_r(&rng, 42, 54) from the PCG reference implementation's demo.
    Rng rng(42, 54);
    const uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u,
                                 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
    for (uint32_t value : expected) EXPECT_EQ(rng.nextU32(), value);
}

TEST(PlantRng, UniformStaysInItsRange) {
    Rng rng(7);
    for (int i = 0; i < 10000; ++i) {
        float x = rng.uniform(-2.0f, 3.0f);
        EXPECT_GE(x, -2.0f);
        EXPECT_LE(x, 3.0f);
    }
}

// ---- Generation ----

TEST(PlantGenerate, DefaultPlantHasThePapersVertexCounts) {
    const PlantMesh& mesh = defaultPlant();
    // Section 5: a stem of ~500 vertices, 20 leaves of ~200, a pot of ~450.
    EXPECT_EQ(countParts(mesh, PartKind::Stem), 1);
    EXPECT_EQ(countParts(mesh, PartKind::Leaf), 20);
    for (const Part& part : mesh.parts) {
        if (part.kind == PartKind::Stem) expectCountNear(500.0f, part.vertexCount, part.name);
        if (part.kind == PartKind::Leaf) expectCountNear(200.0f, part.vertexCount, part.name);
        if (part.name == "pot") expectCountNear(450.0f, part.vertexCount, part.name);
    }
}

TEST(PlantGenerate, PartsCoverTheMeshContiguously) {
    const PlantMesh& mesh = defaultPlant();
    uint32_t nextVertex = 0, nextIndex = 0;
    for (const Part& part : mesh.parts) {
        EXPECT_EQ(part.firstVertex, nextVertex) << part.name;
        EXPECT_EQ(part.firstIndex, nextIndex) << part.name;
        EXPECT_EQ(part.indexCount % 3, 0u) << part.name;
        nextVertex += part.vertexCount;
        nextIndex += part.indexCount;
    }
    EXPECT_EQ(nextVertex, mesh.positions.size());
    EXPECT_EQ(nextIndex, mesh.indices.size());
    EXPECT_EQ(mesh.normals.size(), mesh.positions.size());
}

TEST(PlantGenerate, IndicesAreInRangeOfTheirOwnPart) {
    const PlantMesh& mesh = defaultPlant();
    for (const Part& part : mesh.parts) {
        for (uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i) {
            ASSERT_GE(mesh.indices[i], part.firstVertex) << part.name;
            ASSERT_LT(mesh.indices[i], part.firstVertex + part.vertexCount) << part.name;
        }
    }
}

TEST(PlantGenerate, NormalsAreUnitLength) {
    for (glm::vec3 n : defaultPlant().normals) EXPECT_NEAR(glm::length(n), 1.0f, kUnitTolerance);
}

TEST(PlantGenerate, TrianglesWindCounterClockwiseSeenFromTheFront) {
    // The geometric normal of a counter-clockwise triangle agrees with its smooth vertex normals.
    constexpr float kDegenerateArea = 1e-12f;
    const PlantMesh& mesh = defaultPlant();
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        glm::vec3 face = glm::cross(mesh.positions[b] - mesh.positions[a],
                                    mesh.positions[c] - mesh.positions[a]);
        if (glm::length(face) < kDegenerateArea) continue;
        glm::vec3 smooth = mesh.normals[a] + mesh.normals[b] + mesh.normals[c];
        ASSERT_GT(glm::dot(face, smooth), 0.0f) << "triangle " << t / 3;
    }
}

TEST(PlantGenerate, StemStandsOnThePotAndGrowsUp) {
    const PlantDef def = defaultPlantDef();
    const Part& stem = defaultPlant().parts[0];
    ASSERT_EQ(stem.kind, PartKind::Stem);
    EXPECT_EQ(stem.parent, -1);
    EXPECT_NEAR(stem.axisStart.y, def.potHeight, kLengthTolerance);
    EXPECT_NEAR(stem.axisEnd.y, def.potHeight + def.stemHeight, kLengthTolerance);
    EXPECT_NEAR(glm::length(stem.normal), 1.0f, kUnitTolerance);
    EXPECT_NEAR(glm::dot(stem.normal, axisDirection(stem)), 0.0f, kUnitTolerance);
}

TEST(PlantGenerate, LeavesPointOutwardAndUpBeforeGravity) {
    const PlantMesh& mesh = defaultPlant();
    for (const Part& leaf : mesh.parts) {
        if (leaf.kind != PartKind::Leaf) continue;
        glm::vec3 d = axisDirection(leaf);
        float elevation = glm::degrees(std::asin(d.y));
        EXPECT_GE(elevation, 30.0f - 1e-3f) << leaf.name;
        EXPECT_LE(elevation, 60.0f + 1e-3f) << leaf.name;
        glm::vec3 fromStem = leaf.axisEnd - mesh.parts[0].axisStart;
        EXPECT_GT(glm::dot(glm::vec2(d.x, d.z), glm::vec2(fromStem.x, fromStem.z)), 0.0f) << leaf.name;
        EXPECT_NEAR(glm::length(leaf.normal), 1.0f, kUnitTolerance) << leaf.name;
        EXPECT_NEAR(glm::dot(leaf.normal, d), 0.0f, kUnitTolerance) << leaf.name;
        EXPECT_GT(leaf.normal.y, 0.0f) << leaf.name;  // the upper surface faces up
    }
}

TEST(PlantGenerate, LeavesAttachAlongTheUpperStem) {
    const PlantDef def = defaultPlantDef();
    const PlantMesh& mesh = defaultPlant();
    const Part& stem = mesh.parts[0];
    constexpr float kSurfaceSlack = 0.02f;  // attachment is on the surface, off the axis chord
    for (const Part& leaf : mesh.parts) {
        if (leaf.kind != PartKind::Leaf) continue;
        EXPECT_EQ(leaf.parent, 0) << leaf.name;
        float fraction = along(stem, leaf.axisStart) / axisLength(stem);
        EXPECT_GE(fraction, def.leafStart - kSurfaceSlack) << leaf.name;
        EXPECT_LE(fraction, 1.0f) << leaf.name;
    }
}

TEST(PlantGenerate, SameSeedGivesTheSameMesh) {
    PlantMesh a = generatePlant(defaultPlantDef());
    PlantMesh b = generatePlant(defaultPlantDef());
    ASSERT_EQ(a.positions.size(), b.positions.size());
    EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(glm::vec3)), 0);
    EXPECT_EQ(a.indices, b.indices);
}

TEST(PlantGenerate, AnotherSeedGivesAnotherMesh) {
    PlantDef def = defaultPlantDef();
    PlantMesh a = generatePlant(def);
    def.seed += 1;
    PlantMesh b = generatePlant(def);
    ASSERT_EQ(a.positions.size(), b.positions.size());  // same topology, different shape
    EXPECT_NE(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(glm::vec3)), 0);
}

TEST(PlantGenerate, PartKindNamesAreDistinct) {
    EXPECT_STREQ(partKindName(PartKind::Stem), "stem");
    EXPECT_STREQ(partKindName(PartKind::Leaf), "leaf");
    EXPECT_STREQ(partKindName(PartKind::Static), "static");
}

// ---- Segmentation ----

TEST(Segment, AnchorIsSegmentZero) {
    Skeleton skeleton = segmentPlant(defaultPlant(), 20);
    const Segment& anchor = skeleton.segments[0];
    EXPECT_EQ(anchor.parent, -1);
    EXPECT_EQ(anchor.part, -1);
    EXPECT_EQ(anchor.length, 0.0f);
    EXPECT_EQ(anchor.origin, glm::vec3(0.0f));
    EXPECT_EQ(anchor.frame, glm::quat(1, 0, 0, 0));
}

TEST(Segment, CountIsOnePlusNPerStemAndLeaf) {
    const PlantMesh& mesh = defaultPlant();
    for (int n : {1, 2, 20, 64}) {
        Skeleton skeleton = segmentPlant(mesh, n);
        EXPECT_EQ(skeleton.segments.size(), static_cast<size_t>(1 + n * movingParts(mesh))) << n;
        EXPECT_EQ(skeleton.segmentsPerPart, n);
        ASSERT_EQ(skeleton.partFirstSegment.size(), mesh.parts.size());
    }
}

TEST(Segment, StaticPartsHaveNoSegments) {
    const PlantMesh& mesh = defaultPlant();
    Skeleton skeleton = segmentPlant(mesh, 20);
    for (size_t p = 0; p < mesh.parts.size(); ++p) {
        bool isStatic = mesh.parts[p].kind == PartKind::Static;
        EXPECT_EQ(skeleton.partFirstSegment[p] < 0, isStatic) << mesh.parts[p].name;
    }
}

TEST(Segment, ChordLengthsWithinAPartAreEqualAndSumToTheAxis) {
    const PlantMesh& mesh = chordPlant();
    Skeleton skeleton = segmentPlant(mesh, 20);
    for (size_t p = 0; p < mesh.parts.size(); ++p) {
        int first = skeleton.partFirstSegment[p];
        if (first < 0) continue;
        float length = skeleton.segments[static_cast<size_t>(first)].length;
        for (int i = 0; i < 20; ++i) {
            const Segment& s = skeleton.segments[static_cast<size_t>(first + i)];
            EXPECT_EQ(s.part, static_cast<int>(p));
            EXPECT_EQ(s.indexInPart, i);
            EXPECT_NEAR(s.length, length, kLengthTolerance);
            EXPECT_NEAR(s.distanceInPart, length * static_cast<float>(i), kLengthTolerance);
        }
        EXPECT_NEAR(length * 20.0f, axisLength(mesh.parts[p]), kLengthTolerance);
    }
}

// The generated plant's stem bows and its leaves' midribs arch: each part carries its rest
// curve, and its segments share the curve's arc length, a little longer than the chord.
TEST(Segment, GeneratedPartsAreCutAlongTheirCurves) {
    const PlantMesh& mesh = defaultPlant();
    Skeleton skeleton = segmentPlant(mesh, 20);
    for (size_t p = 0; p < mesh.parts.size(); ++p) {
        const Part& part = mesh.parts[p];
        if (part.kind == PartKind::Static) continue;
        ASSERT_GE(part.curve.size(), 2u) << part.name;
        EXPECT_EQ(part.curve.front(), part.axisStart) << part.name;
        EXPECT_EQ(part.curve.back(), part.axisEnd) << part.name;
        float arc = 0.0f;
        for (size_t i = 1; i < part.curve.size(); ++i) arc += glm::distance(part.curve[i - 1], part.curve[i]);
        EXPECT_GT(arc, axisLength(part)) << part.name;
        const Segment& first = skeleton.segments[static_cast<size_t>(skeleton.partFirstSegment[p])];
        EXPECT_NEAR(first.length * 20.0f, arc, kLengthTolerance) << part.name;
    }
}

TEST(Segment, ParentsPrecedeChildren) {
    Skeleton skeleton = segmentPlant(defaultPlant(), 20);
    for (size_t s = 1; s < skeleton.segments.size(); ++s) {
        EXPECT_GE(skeleton.segments[s].parent, 0);
        EXPECT_LT(skeleton.segments[s].parent, static_cast<int>(s));
    }
}

TEST(Segment, StemHangsFromTheAnchorAndChainsUpward) {
    Skeleton skeleton = segmentPlant(defaultPlant(), 20);
    int first = skeleton.partFirstSegment[0];
    EXPECT_EQ(skeleton.segments[static_cast<size_t>(first)].parent, 0);
    for (int i = 1; i < 20; ++i) {
        EXPECT_EQ(skeleton.segments[static_cast<size_t>(first + i)].parent, first + i - 1);
    }
}

TEST(Segment, ChordLeafHangsFromTheStemSegmentHoldingItsAttachment) {
    const PlantMesh& mesh = chordPlant();
    Skeleton skeleton = segmentPlant(mesh, 20);
    const Part& stem = mesh.parts[0];
    for (size_t p = 0; p < mesh.parts.size(); ++p) {
        if (mesh.parts[p].kind != PartKind::Leaf) continue;
        const Segment& root = skeleton.segments[static_cast<size_t>(skeleton.partFirstSegment[p])];
        const Segment& host = skeleton.segments[static_cast<size_t>(root.parent)];
        EXPECT_EQ(host.part, 0) << mesh.parts[p].name;
        float at = std::clamp(along(stem, mesh.parts[p].axisStart), 0.0f, axisLength(stem));
        EXPECT_GE(at, host.distanceInPart - kSpanTolerance) << mesh.parts[p].name;
        EXPECT_LE(at, host.distanceInPart + host.length + kSpanTolerance) << mesh.parts[p].name;
        // Distance along the chain continues from the attachment's distance up the stem.
        EXPECT_NEAR(root.distance, at, kSpanTolerance) << mesh.parts[p].name;
    }
}

TEST(Segment, ChordFramesPointZAlongTheAxisAndYAlongTheNormal) {
    const PlantMesh& mesh = chordPlant();
    Skeleton skeleton = segmentPlant(mesh, 20);
    for (size_t s = 1; s < skeleton.segments.size(); ++s) {
        const Segment& seg = skeleton.segments[s];
        const Part& part = mesh.parts[static_cast<size_t>(seg.part)];
        glm::mat3 frame = glm::mat3_cast(seg.frame);
        EXPECT_NEAR(glm::dot(frame[2], axisDirection(part)), 1.0f, kUnitTolerance);
        EXPECT_NEAR(glm::dot(frame[1], part.normal), 1.0f, kUnitTolerance);
        EXPECT_NEAR(glm::dot(frame[0], glm::cross(frame[1], frame[2])), 1.0f, kUnitTolerance);
        glm::vec3 expectedOrigin = part.axisStart + axisDirection(part) * seg.distanceInPart;
        EXPECT_NEAR(glm::length(seg.origin - expectedOrigin), 0.0f, kSpanTolerance);
    }
}

TEST(Segment, NormalAlongTheAxisStillGivesAnOrthonormalFrame) {
    PlantMesh mesh = handBuiltPlant();
    mesh.parts[0].normal = {0, 1, 0};  // parallel to the stem's axis
    Skeleton skeleton = segmentPlant(mesh, 4);
    glm::mat3 frame = glm::mat3_cast(skeleton.segments[1].frame);
    EXPECT_NEAR(glm::dot(frame[2], glm::vec3(0, 1, 0)), 1.0f, kUnitTolerance);
    EXPECT_NEAR(glm::dot(frame[1], frame[2]), 0.0f, kUnitTolerance);
    EXPECT_NEAR(glm::length(frame[1]), 1.0f, kUnitTolerance);
}

TEST(Segment, HandBuiltPlantGetsTheExpectedSkeleton) {
    Skeleton skeleton = segmentPlant(handBuiltPlant(), 4);
    ASSERT_EQ(skeleton.segments.size(), 9u);  // anchor + 4 stem + 4 leaf
    EXPECT_EQ(skeleton.partFirstSegment, (std::vector<int>{1, 5, -1}));
    // The leaf attaches at y = 0.6, in the stem's third quarter: segment 1 + 2.
    EXPECT_EQ(skeleton.segments[5].parent, 3);
    EXPECT_NEAR(skeleton.segments[5].distance, 0.6f, kSpanTolerance);
    EXPECT_NEAR(skeleton.segments[8].distance, 0.6f + 0.15f, kSpanTolerance);
    EXPECT_NEAR(skeleton.segments[4].origin.y, 0.75f, kSpanTolerance);
}

// ---- Tagging ----

TEST(SegmentTag, HandBuiltPlantGetsTheExpectedTags) {
    PlantMesh mesh = handBuiltPlant();
    Skeleton skeleton = segmentPlant(mesh, 4);
    std::vector<uint32_t> tags;
    tagVertices(mesh, skeleton, tags);
    // Stem y = 0.1, 0.5, 0.99 -> quarters 0, 2, 3; leaf x = 0.05, 0.15, 0.2 -> quarters 1, 3,
    // and the tip clamped to the last; the static vertex -> anchor.
    EXPECT_EQ(tags, (std::vector<uint32_t>{1, 3, 4, 6, 8, 8, 0}));
}

TEST(SegmentTag, EveryVertexIsTaggedToItsOwnPartOrTheAnchor) {
    const PlantMesh& mesh = defaultPlant();
    for (int n : {1, 2, 20, 64}) {
        Skeleton skeleton = segmentPlant(mesh, n);
        std::vector<uint32_t> tags;
        tagVertices(mesh, skeleton, tags);
        ASSERT_EQ(tags.size(), mesh.positions.size());
        for (size_t p = 0; p < mesh.parts.size(); ++p) {
            const Part& part = mesh.parts[p];
            for (uint32_t v = part.firstVertex; v < part.firstVertex + part.vertexCount; ++v) {
                ASSERT_LT(tags[v], skeleton.segments.size());
                int expectedPart = part.kind == PartKind::Static ? -1 : static_cast<int>(p);
                ASSERT_EQ(skeleton.segments[tags[v]].part, expectedPart) << part.name << " n=" << n;
                if (part.kind == PartKind::Static) {
                    ASSERT_EQ(tags[v], 0u);
                }
            }
        }
    }
}

TEST(SegmentTag, ChordVertexProjectionLiesInItsSegmentSpan) {
    const PlantMesh& mesh = chordPlant();
    Skeleton skeleton = segmentPlant(mesh, 20);
    std::vector<uint32_t> tags;
    tagVertices(mesh, skeleton, tags);
    for (const Part& part : mesh.parts) {
        if (part.kind == PartKind::Static) continue;
        float length = axisLength(part);
        for (uint32_t v = part.firstVertex; v < part.firstVertex + part.vertexCount; ++v) {
            float at = along(part, mesh.positions[v]);
            if (at <= 0.0f || at >= length) continue;  // beyond the ends: clamped, tested above
            const Segment& seg = skeleton.segments[tags[v]];
            EXPECT_GE(at, seg.distanceInPart - kSpanTolerance) << part.name << " vertex " << v;
            EXPECT_LE(at, seg.distanceInPart + seg.length + kSpanTolerance) << part.name << " vertex " << v;
        }
    }
}

TEST(SegmentTag, RetaggingWithAnotherCountChangesOnlyTheTags) {
    PlantMesh mesh = generatePlant(defaultPlantDef());
    const std::vector<glm::vec3> positionsBefore = mesh.positions;
    const std::vector<glm::vec3> normalsBefore = mesh.normals;
    const std::vector<uint32_t> indicesBefore = mesh.indices;
    std::vector<uint32_t> tags20, tags5;
    tagVertices(mesh, segmentPlant(mesh, 20), tags20);
    tagVertices(mesh, segmentPlant(mesh, 5), tags5);
    size_t bytes = positionsBefore.size() * sizeof(glm::vec3);
    EXPECT_EQ(std::memcmp(mesh.positions.data(), positionsBefore.data(), bytes), 0);
    EXPECT_EQ(std::memcmp(mesh.normals.data(), normalsBefore.data(), bytes), 0);
    EXPECT_EQ(mesh.indices, indicesBefore);
    EXPECT_NE(tags20, tags5);
}

}  // namespace
}  // namespace frond
