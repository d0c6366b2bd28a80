// From triangles to parts (engine/model/components.cpp, classify.cpp, parts.cpp): connected
// pieces, the kind rules of model.h in their order, attachments, axes and normals, on small
// inline meshes loaded through loadModel.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/model/model.h"
#include "engine/plant/plant.h"
#include "tests/unit/model_builder.h"

namespace frond {
namespace {

using test::appendQuad;
using test::appendTube;
using test::GltfBuilder;

constexpr float kPositionTolerance = 1e-5f;  // metres
constexpr float kUnitTolerance = 1e-4f;

struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
};

Mesh quad(glm::vec2 a, glm::vec2 b, float z = 0.0f) {
    Mesh m;
    appendQuad(m.positions, m.indices, a, b, z);
    return m;
}

Mesh tube(glm::vec3 bottom, float top, float radius) {
    Mesh m;
    appendTube(m.positions, m.indices, bottom, top, radius);
    return m;
}

// A grass blade in the plane z = `z`: a base edge from x0 to x0 + 0.02 at y = 0, narrowing
// to a tip at (x0 + 0.01 + lean, height).
void appendBlade(Mesh& m, float x0, float z, float height, float lean) {
    uint32_t b = static_cast<uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), {{x0, 0, z},
                                           {x0 + 0.02f, 0, z},
                                           {x0 + 0.02f + lean / 2, height / 2, z},
                                           {x0 + lean / 2, height / 2, z},
                                           {x0 + 0.01f + lean, height, z}});
    m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3, b + 3, b + 2, b + 4});
}

int addObject(GltfBuilder& b, const std::string& name, const Mesh& m, int material = -1) {
    return b.addObject(name, m.positions, m.indices, material);
}

ModelMesh loadOrFail(const GltfBuilder& b, const std::string& name,
                     const ModelOptions& options = defaultModelOptions()) {
    Result<ModelMesh> m = loadModel(b.writeGltf(test::testDirectory(), name), options);
    EXPECT_TRUE(m) << m.error();
    return m ? *m : ModelMesh{};
}

void expectVecNear(glm::vec3 expected, glm::vec3 actual, float tolerance) {
    EXPECT_NEAR(expected.x, actual.x, tolerance);
    EXPECT_NEAR(expected.y, actual.y, tolerance);
    EXPECT_NEAR(expected.z, actual.z, tolerance);
}

int countKind(const ModelMesh& m, PartKind kind) {
    return static_cast<int>(std::count_if(m.plant.parts.begin(), m.plant.parts.end(),
                                          [&](const Part& p) { return p.kind == kind; }));
}

const Part* partNamed(const ModelMesh& m, const std::string& name) {
    for (const Part& p : m.plant.parts)
        if (p.name == name) return &p;
    return nullptr;
}

// A named stem from the ground at the origin to y = 1, and a named leaf triangle beside it
// whose corner (0.02, 0.5, 0) is nearest the stem and (0.2, 0.6, 0) farthest from that corner.
GltfBuilder stemAndLeaf() {
    GltfBuilder b;
    addObject(b, "stem", tube({0, 0, 0}, 1.0f, 0.01f));
    addObject(b, "leaf", Mesh{{{0.02f, 0.5f, 0}, {0.2f, 0.45f, 0}, {0.2f, 0.6f, 0}}, {0, 1, 2}});
    return b;
}

// ---- connected pieces ----

TEST(ModelParts, TwoQuadsSharingNoVerticesAreTwoLeaves) {
    Mesh m = quad({0, 0}, {0.1f, 0.3f});
    appendQuad(m.positions, m.indices, {0.5f, 0}, {0.6f, 0.3f});
    GltfBuilder b;
    addObject(b, "leaves", m);
    ModelMesh model = loadOrFail(b, "twoquads");
    ASSERT_EQ(model.plant.parts.size(), 2u);
    for (const Part& p : model.plant.parts) {
        EXPECT_EQ(p.kind, PartKind::Leaf);
        EXPECT_EQ(p.vertexCount, 4u);
        EXPECT_EQ(p.indexCount, 6u);
    }
}

TEST(ModelParts, QuadSplitAtASeamWithCoincidentPositionsIsOneLeaf) {
    // Two triangles with vertices of their own, as an exporter writes a UV seam along the
    // diagonal: (1,0) and (0,1) appear twice.
    Mesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {0, 1, 2, 3, 4, 5}};
    GltfBuilder b;
    addObject(b, "leaf", m);
    ModelMesh model = loadOrFail(b, "seam");
    ASSERT_EQ(model.plant.parts.size(), 1u);
    EXPECT_EQ(model.plant.parts[0].vertexCount, 6u);
}

TEST(ModelParts, PiecesAreNamedAfterTheirSourceWithAnIndex) {
    Mesh m = quad({0, 0}, {0.1f, 0.3f});
    appendQuad(m.positions, m.indices, {0.5f, 0}, {0.6f, 0.3f});
    GltfBuilder b;
    addObject(b, "leaves", m);
    ModelMesh model = loadOrFail(b, "names");
    ASSERT_EQ(model.plant.parts.size(), 2u);
    EXPECT_EQ(model.plant.parts[0].name, "leaves#0");
    EXPECT_EQ(model.plant.parts[1].name, "leaves#1");
}

TEST(ModelParts, PartsAreContiguousAndIndexOnlyTheirOwnVertices) {
    GltfBuilder b = stemAndLeaf();
    Mesh pot = tube({0, -0.1f, 0}, 0.0f, 0.08f);
    addObject(b, "pot", pot);
    ModelMesh model = loadOrFail(b, "contiguous");
    uint32_t nextVertex = 0, nextIndex = 0;
    for (const Part& p : model.plant.parts) {
        EXPECT_EQ(p.firstVertex, nextVertex);
        EXPECT_EQ(p.firstIndex, nextIndex);
        for (uint32_t i = p.firstIndex; i < p.firstIndex + p.indexCount; ++i) {
            EXPECT_GE(model.plant.indices[i], p.firstVertex);
            EXPECT_LT(model.plant.indices[i], p.firstVertex + p.vertexCount);
        }
        nextVertex += p.vertexCount;
        nextIndex += p.indexCount;
    }
    EXPECT_EQ(nextVertex, model.plant.positions.size());
    EXPECT_EQ(nextIndex, model.plant.indices.size());
    EXPECT_EQ(model.uvs.size(), model.plant.positions.size());
    EXPECT_EQ(model.colors.size(), model.plant.positions.size());
    EXPECT_EQ(model.partInfo.size(), model.plant.parts.size());
}

// ---- attachment and axes ----

TEST(ModelParts, StemlessTuftAnchorsEachBladeAtItsLowestPoint) {
    Mesh tuft;
    appendBlade(tuft, 0.0f, 0.0f, 0.3f, 0.05f);
    appendBlade(tuft, 0.1f, 0.05f, 0.25f, -0.04f);
    appendBlade(tuft, -0.1f, -0.05f, 0.2f, 0.0f);
    GltfBuilder b;
    addObject(b, "tuft", tuft);
    ModelMesh model = loadOrFail(b, "tuft");
    ASSERT_EQ(model.plant.parts.size(), 3u);
    EXPECT_EQ(countKind(model, PartKind::Stem), 0);
    const Part& first = model.plant.parts[0];
    EXPECT_EQ(first.kind, PartKind::Leaf);
    EXPECT_EQ(first.parent, -1);
    expectVecNear({0.01f, 0.0f, 0.0f}, first.axisStart, kPositionTolerance);  // middle of the base
    expectVecNear({0.06f, 0.3f, 0.0f}, first.axisEnd, kPositionTolerance);    // the tip
    for (const Part& p : model.plant.parts) {
        EXPECT_EQ(p.parent, -1) << p.name;
        EXPECT_NEAR(p.axisStart.y, 0.0f, kPositionTolerance) << p.name;
    }
}

TEST(ModelParts, LeafAttachesAtItsPointNearestTheStem) {
    ModelMesh model = loadOrFail(stemAndLeaf(), "attach");
    const Part* leaf = partNamed(model, "leaf");
    ASSERT_NE(leaf, nullptr);
    EXPECT_EQ(leaf->parent, 0);
    expectVecNear({0.02f, 0.5f, 0.0f}, leaf->axisStart, kPositionTolerance);
    expectVecNear({0.2f, 0.6f, 0.0f}, leaf->axisEnd, kPositionTolerance);
}

TEST(ModelParts, LeafNormalIsItsFaceNormalPerpendicularToItsAxis) {
    ModelMesh model = loadOrFail(stemAndLeaf(), "normal");
    const Part* leaf = partNamed(model, "leaf");
    ASSERT_NE(leaf, nullptr);
    glm::vec3 axis = glm::normalize(leaf->axisEnd - leaf->axisStart);
    EXPECT_NEAR(glm::length(leaf->normal), 1.0f, kUnitTolerance);
    EXPECT_NEAR(glm::dot(leaf->normal, axis), 0.0f, kUnitTolerance);
    EXPECT_NEAR(leaf->normal.z, 1.0f, kUnitTolerance);  // the triangle winds counter-clockwise seen from +Z
}

TEST(ModelParts, StemAxisRunsBetweenTheCentresOfItsEndCaps) {
    GltfBuilder b;
    addObject(b, "stem", tube({0.3f, 0.1f, 0.2f}, 1.1f, 0.02f));
    ModelMesh model = loadOrFail(b, "stemaxis");
    ASSERT_EQ(model.plant.parts.size(), 1u);
    const Part& stem = model.plant.parts[0];
    EXPECT_EQ(stem.kind, PartKind::Stem);
    EXPECT_EQ(stem.parent, -1);
    expectVecNear({0.3f, 0.1f, 0.2f}, stem.axisStart, kPositionTolerance);
    expectVecNear({0.3f, 1.1f, 0.2f}, stem.axisEnd, kPositionTolerance);
}

TEST(ModelParts, StemPiecesTouchingTheTallestHangFromItAsBranches) {
    Mesh stems = tube({0, 0, 0}, 1.0f, 0.01f);
    Mesh branch = tube({0.01f, 0.6f, 0}, 0.9f, 0.005f);  // its bottom cap rests on the main stem's side
    uint32_t base = static_cast<uint32_t>(stems.positions.size());
    stems.positions.insert(stems.positions.end(), branch.positions.begin(), branch.positions.end());
    for (uint32_t i : branch.indices) stems.indices.push_back(base + i);
    Mesh far = tube({0.5f, 0, 0}, 0.4f, 0.01f);  // standing on its own
    base = static_cast<uint32_t>(stems.positions.size());
    stems.positions.insert(stems.positions.end(), far.positions.begin(), far.positions.end());
    for (uint32_t i : far.indices) stems.indices.push_back(base + i);
    GltfBuilder b;
    addObject(b, "stems", stems);
    ModelMesh model = loadOrFail(b, "branches");
    ASSERT_EQ(model.plant.parts.size(), 3u);
    EXPECT_EQ(countKind(model, PartKind::Stem), 3);
    EXPECT_EQ(model.plant.parts[0].parent, -1);  // the tallest
    EXPECT_EQ(model.plant.parts[1].parent, 0);   // the branch
    EXPECT_NEAR(model.plant.parts[1].axisStart.y, 0.6f, 0.01f);
    EXPECT_EQ(model.plant.parts[2].parent, -1);  // the separate stem
}

TEST(ModelParts, ImportedLeafHangsFromTheStemSegmentAtItsAttachment) {
    ModelMesh model = loadOrFail(stemAndLeaf(), "segments");
    constexpr int kSegments = 4;
    Skeleton skeleton = segmentPlant(model.plant, kSegments);
    int stemFirst = skeleton.partFirstSegment[0], leafFirst = skeleton.partFirstSegment[1];
    ASSERT_GE(stemFirst, 0);
    ASSERT_GE(leafFirst, 0);
    // The attachment at y = 0.5 of a stem from 0 to 1 lies in its third segment (index 2).
    EXPECT_EQ(skeleton.segments[size_t(leafFirst)].parent, stemFirst + 2);
}

// ---- kinds: the rules in their order ----

TEST(ModelParts, NamesDecideKinds) {
    GltfBuilder b;
    addObject(b, "Stem.001", tube({0, 0.1f, 0}, 1.0f, 0.01f));
    addObject(b, "BigLeaves", quad({0.02f, 0.5f}, {0.2f, 0.6f}));
    addObject(b, "clay_pot", tube({0, 0, 0}, 0.1f, 0.1f));
    ModelMesh model = loadOrFail(b, "names");
    ASSERT_EQ(model.plant.parts.size(), 3u);
    EXPECT_EQ(model.plant.parts[0].kind, PartKind::Stem);
    EXPECT_EQ(model.plant.parts[1].kind, PartKind::Leaf);
    EXPECT_EQ(model.plant.parts[2].kind, PartKind::Static);
    EXPECT_NE(model.partInfo[0].reason.find("name"), std::string::npos) << model.partInfo[0].reason;
}

TEST(ModelParts, MaterialNameDecidesWhenNodeAndMeshSayNothing) {
    GltfBuilder b;
    int bark = b.addMaterial("darkBark");
    addObject(b, "Cylinder", tube({0, 0, 0}, 1.0f, 0.01f), bark);
    ModelMesh model = loadOrFail(b, "material");
    ASSERT_EQ(model.plant.parts.size(), 1u);
    EXPECT_EQ(model.plant.parts[0].kind, PartKind::Stem);
}

TEST(ModelParts, NameStatingTwoKindsIsLeftToGeometry) {
    GltfBuilder b;
    addObject(b, "stem_and_leaves", quad({0, 0}, {0.1f, 0.3f}));
    ModelMesh model = loadOrFail(b, "ambiguous");
    ASSERT_EQ(model.plant.parts.size(), 1u);
    EXPECT_NE(model.partInfo[0].reason.find("geometry"), std::string::npos) << model.partInfo[0].reason;
}

TEST(ModelParts, ExtrasBeatNames) {
    GltfBuilder b;
    Mesh m = quad({0, 0}, {0.1f, 0.3f});
    b.addNode("leaf", b.addMesh("leaf", {b.primitive(m.positions, m.indices)}), true,
              {{"extras", {{"frond", {{"part", "static"}}}}}});
    ModelMesh model = loadOrFail(b, "extras");
    ASSERT_EQ(model.plant.parts.size(), 1u);
    EXPECT_EQ(model.plant.parts[0].kind, PartKind::Static);
    EXPECT_NE(model.partInfo[0].reason.find("nodes[0].extras.frond.part"), std::string::npos);
}

TEST(ModelParts, PrimitiveExtrasBeatNodeExtras) {
    GltfBuilder b;
    Mesh m = quad({0, 0}, {0.1f, 0.3f});
    nlohmann::json prim = b.primitive(m.positions, m.indices);
    prim["extras"] = {{"frond", {{"part", "stem"}}}};
    b.addNode("plant", b.addMesh("plant", {prim}), true, {{"extras", {{"frond", {{"part", "static"}}}}}});
    ModelMesh model = loadOrFail(b, "primextras");
    ASSERT_EQ(model.plant.parts.size(), 1u);
    EXPECT_EQ(model.plant.parts[0].kind, PartKind::Stem);
}

TEST(ModelParts, OptionsMappingBeatsExtrasAndNames) {
    GltfBuilder b;
    Mesh m = quad({0, 0}, {0.1f, 0.3f});
    b.addNode("leaf", b.addMesh("leaf", {b.primitive(m.positions, m.indices)}), true,
              {{"extras", {{"frond", {{"part", "leaf"}}}}}});
    ModelOptions options = defaultModelOptions();
    options.partKinds["leaf"] = PartKind::Static;
    ModelMesh model = loadOrFail(b, "mapping", options);
    ASSERT_EQ(model.plant.parts.size(), 1u);
    EXPECT_EQ(model.plant.parts[0].kind, PartKind::Static);
    EXPECT_NE(model.partInfo[0].reason.find("mapped"), std::string::npos);
}

// ---- kinds from geometry ----

TEST(ModelParts, GroundedPieceHoldingUpAFloatingPieceIsItsStem) {
    GltfBuilder b;
    addObject(b, "Cylinder", tube({0, 0, 0}, 1.0f, 0.01f));
    addObject(b, "Plane", quad({-0.1f, 0.9f}, {0.1f, 1.1f}, 0.011f));  // a flower head on top
    ModelMesh model = loadOrFail(b, "support");
    ASSERT_EQ(model.plant.parts.size(), 2u);
    EXPECT_EQ(model.plant.parts[0].kind, PartKind::Stem);
    EXPECT_EQ(model.plant.parts[1].kind, PartKind::Leaf);
    EXPECT_EQ(model.plant.parts[1].parent, 0);
}

TEST(ModelParts, LowWidePieceUnderThePlantIsStatic) {
    GltfBuilder b;
    addObject(b, "Box", tube({0, 0, 0}, 0.1f, 0.08f));          // a pot
    addObject(b, "Cylinder", tube({0, 0.1f, 0}, 1.0f, 0.01f));  // standing in it
    addObject(b, "Plane", quad({0.02f, 0.6f}, {0.2f, 0.7f}));   // a leaf
    ModelMesh model = loadOrFail(b, "pot");
    ASSERT_EQ(model.plant.parts.size(), 3u);
    EXPECT_EQ(model.plant.parts[0].kind, PartKind::Static);
    EXPECT_EQ(model.plant.parts[1].kind, PartKind::Stem);
    EXPECT_EQ(model.plant.parts[2].kind, PartKind::Leaf);
    EXPECT_EQ(model.plant.parts[2].parent, 1);
}

TEST(ModelParts, FloatingTubeTouchingAStemIsABranch) {
    GltfBuilder b;
    addObject(b, "stem", tube({0, 0, 0}, 1.0f, 0.01f));
    addObject(b, "Cylinder", tube({0.01f, 0.5f, 0}, 0.8f, 0.004f));
    ModelMesh model = loadOrFail(b, "branch");
    ASSERT_EQ(model.plant.parts.size(), 2u);
    EXPECT_EQ(model.plant.parts[1].kind, PartKind::Stem);
    EXPECT_EQ(model.plant.parts[1].parent, 0);
}

TEST(ModelParts, GroundedLeafAwayFromTheStemIsAnchoredAtTheGround) {
    GltfBuilder b = stemAndLeaf();
    Mesh blade;
    appendBlade(blade, 0.5f, 0.0f, 0.3f, 0.0f);
    addObject(b, "blade", blade);
    ModelMesh model = loadOrFail(b, "grounded");
    const Part* p = partNamed(model, "blade");
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->kind, PartKind::Leaf);
    EXPECT_EQ(p->parent, -1);
}

}  // namespace
}  // namespace frond
