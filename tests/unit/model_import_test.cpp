// glTF reading (engine/model/gltf.cpp, accessor.cpp): file kinds, transforms, the scene walk,
// primitive modes, normals, colours and materials, on tiny documents built in each test.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/image/image.h"
#include "engine/model/model.h"
#include "tests/unit/model_builder.h"

namespace frond {
namespace {

using test::GltfBuilder;

constexpr float kPositionTolerance = 1e-5f;  // metres, after a transform
constexpr float kUnitTolerance = 1e-5f;      // components of unit normals
constexpr float kColorTolerance = 1e-6f;

void expectVecNear(glm::vec3 expected, glm::vec3 actual, float tolerance) {
    EXPECT_NEAR(expected.x, actual.x, tolerance);
    EXPECT_NEAR(expected.y, actual.y, tolerance);
    EXPECT_NEAR(expected.z, actual.z, tolerance);
}

// A triangle in the XY plane facing +Z.
const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

Result<ModelMesh> load(const std::string& path) { return loadModel(path, defaultModelOptions()); }

TEST(ModelImport, ReadsGltfWithExternalBuffer) {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1, 2});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "tri"));
    ASSERT_TRUE(m) << m.error();
    ASSERT_EQ(m->plant.positions.size(), 3u);
    expectVecNear({1, 0, 0}, m->plant.positions[1], kPositionTolerance);
    EXPECT_EQ(m->plant.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ModelImport, ReadsGlbLikeTheSameGltf) {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1, 2});
    std::string dir = test::testDirectory();
    Result<ModelMesh> text = load(b.writeGltf(dir, "tri"));
    Result<ModelMesh> binary = load(b.writeGlb(dir, "tri"));
    ASSERT_TRUE(text) << text.error();
    ASSERT_TRUE(binary) << binary.error();
    EXPECT_EQ(text->plant.positions, binary->plant.positions);
    EXPECT_EQ(text->plant.indices, binary->plant.indices);
}

TEST(ModelImport, AppliesNodeTransformsAlongTheParentChain) {
    GltfBuilder b;
    int mesh = b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})});
    int child =
        b.addNode("child", mesh, false, {{"translation", {0.0, 0.0, 2.0}}, {"scale", {2.0, 2.0, 2.0}}});
    // A quarter turn about +Y: x -> -z, z -> x. glTF quaternions are x, y, z, w.
    const double s = std::sqrt(0.5);
    b.addNode("parent", -1, true,
              {{"translation", {10.0, 0.0, 0.0}}, {"rotation", {0.0, s, 0.0, s}}, {"children", {child}}});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "chain"));
    ASSERT_TRUE(m) << m.error();
    // Vertex (1,0,0): child scale 2 -> (2,0,0), child translation -> (2,0,2), parent turn -> (2,0,-2),
    // parent translation -> (12,0,-2).
    ASSERT_EQ(m->plant.positions.size(), 3u);
    expectVecNear({12, 0, -2}, m->plant.positions[1], kPositionTolerance);
    expectVecNear({12, 0, 0}, m->plant.positions[0], kPositionTolerance);
    // The +Z face normal turns to +X.
    expectVecNear({1, 0, 0}, m->plant.normals[0], kUnitTolerance);
}

TEST(ModelImport, NormalsUseTheInverseTransposeUnderNonUniformScale) {
    GltfBuilder b;
    // A sloped triangle with normal (1,1,0)/sqrt2; scaling x by 2 tilts it to (1,2,0)/sqrt5.
    std::vector<glm::vec3> slope = {{1, 0, 0}, {0, 1, 0}, {1, 0, 1}};
    std::vector<glm::vec3> normal(3, glm::normalize(glm::vec3(1, 1, 0)));
    nlohmann::json prim = b.primitive(slope, {0, 1, 2});
    prim["attributes"]["NORMAL"] = b.addVec3(normal);
    b.addNode("leaf", b.addMesh("leaf", {prim}), true, {{"scale", {2.0, 1.0, 1.0}}});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "scaled"));
    ASSERT_TRUE(m) << m.error();
    expectVecNear(glm::normalize(glm::vec3(1, 2, 0)), m->plant.normals[0], kUnitTolerance);
}

TEST(ModelImport, MirroringTransformKeepsFacesFacingTheirNormals) {
    GltfBuilder b;
    b.addNode("leaf", b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})}), true,
              {{"scale", {-1.0, 1.0, 1.0}}});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "mirror"));
    ASSERT_TRUE(m) << m.error();
    const auto& p = m->plant.positions;
    const auto& i = m->plant.indices;
    glm::vec3 face = glm::cross(p[i[1]] - p[i[0]], p[i[2]] - p[i[0]]);
    EXPECT_GT(glm::dot(face, m->plant.normals[i[0]]), 0.0f);
}

TEST(ModelImport, NodeListedInSceneAndAsChildIsDrawnOnce) {
    GltfBuilder b;
    int mesh = b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})});
    int child = b.addNode("leaf", mesh, true);               // listed by the scene (SCENE_NON_ROOT_NODE) ...
    b.addNode("holder", -1, true, {{"children", {child}}});  // ... and a child of a root
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "twice"));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->plant.positions.size(), 3u);
    EXPECT_EQ(m->plant.parts.size(), 1u);
}

TEST(ModelImport, MeshUsedByTwoNodesIsDrawnTwice) {
    GltfBuilder b;
    int mesh = b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})});
    b.addNode("a", mesh, true);
    b.addNode("b", mesh, true, {{"translation", {5.0, 0.0, 0.0}}});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "instances"));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->plant.positions.size(), 6u);
}

TEST(ModelImport, ReadsNonIndexedTriangles) {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "flat"));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->plant.indices.size(), 3u);
}

TEST(ModelImport, TurnsStripsAndFansIntoTriangleLists) {
    std::vector<glm::vec3> square = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    for (int mode : {test::kStrip, test::kFan}) {
        GltfBuilder b;
        // A strip zigzags across the square; a fan goes round its corner 0.
        std::vector<uint32_t> order =
            mode == test::kStrip ? std::vector<uint32_t>{0, 1, 2, 3} : std::vector<uint32_t>{0, 1, 3, 2};
        b.addNode("leaf", b.addMesh("leaf", {b.primitive(square, order, -1, mode)}));
        Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "mode" + std::to_string(mode)));
        ASSERT_TRUE(m) << m.error();
        ASSERT_EQ(m->plant.indices.size(), 6u) << "mode " << mode;
        // Every triangle of the square faces +Z, as strips and fans define their winding.
        for (size_t t = 0; t < 6; t += 3) {
            const auto& p = m->plant.positions;
            const auto& i = m->plant.indices;
            EXPECT_GT(glm::cross(p[i[t + 1]] - p[i[t]], p[i[t + 2]] - p[i[t]]).z, 0.0f) << "mode " << mode;
        }
    }
}

TEST(ModelImport, AppliesSparseAccessorSubstitutions) {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1, 2});
    // Vertex 2 moves from (0,1,0) to (0,3,0) through a sparse substitution.
    uint32_t index = 2;
    glm::vec3 value(0, 3, 0);
    int indices = b.addView(&index, sizeof index), values = b.addView(&value, sizeof value);
    b.doc["accessors"][0]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", indices}, {"componentType", test::kUnsignedInt}}},
        {"values", {{"bufferView", values}}}};
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "sparse"));
    ASSERT_TRUE(m) << m.error();
    expectVecNear({0, 3, 0}, m->plant.positions[2], kPositionTolerance);
    expectVecNear({1, 0, 0}, m->plant.positions[1], kPositionTolerance);
}

TEST(ModelImport, ComputesSmoothNormalsWhenMissing) {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1, 2});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "nonormals"));
    ASSERT_TRUE(m) << m.error();
    for (const glm::vec3& n : m->plant.normals) expectVecNear({0, 0, 1}, n, kUnitTolerance);
}

TEST(ModelImport, KeepsOnlyTheVerticesEachPrimitiveUses) {
    GltfBuilder b;
    // Two primitives sharing one vertex accessor, as the Kenney models do.
    std::vector<glm::vec3> shared = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}};
    int positions = b.addVec3(shared);
    nlohmann::json a = {{"attributes", {{"POSITION", positions}}}, {"indices", b.addIndices({0, 1, 2})}};
    nlohmann::json c = {{"attributes", {{"POSITION", positions}}}, {"indices", b.addIndices({3, 4, 5})}};
    b.addNode("plant", b.addMesh("plant", {a, c}));
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "shared"));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->plant.positions.size(), 6u);
    ASSERT_EQ(m->plant.parts.size(), 2u);
    EXPECT_EQ(m->plant.parts[0].vertexCount, 3u);
    EXPECT_EQ(m->plant.parts[1].vertexCount, 3u);
}

TEST(ModelImport, VertexColourIsBaseColourFactorTimesColor0) {
    GltfBuilder b;
    int material = b.addMaterial("leaf", {0.5f, 1.0f, 0.25f, 1.0f});
    nlohmann::json prim = b.primitive(kTriangle, {0, 1, 2}, material);
    prim["attributes"]["COLOR_0"] = b.addVec4(std::vector<glm::vec4>(3, glm::vec4(0.5f, 0.5f, 1.0f, 0.5f)));
    b.addNode("leaf", b.addMesh("leaf", {prim}));
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "colour"));
    ASSERT_TRUE(m) << m.error();
    glm::vec4 c = m->colors[0];
    EXPECT_NEAR(c.r, 0.25f, kColorTolerance);
    EXPECT_NEAR(c.g, 0.5f, kColorTolerance);
    EXPECT_NEAR(c.b, 0.25f, kColorTolerance);
    EXPECT_NEAR(c.a, 0.5f, kColorTolerance);
    EXPECT_NEAR(m->plant.parts[0].color.g, 0.5f, kColorTolerance);
}

TEST(ModelImport, ReadsMaterialAlphaAndSidedness) {
    GltfBuilder b;
    int material = b.addMaterial("leaf");
    b.doc["materials"][material]["alphaMode"] = "MASK";
    b.doc["materials"][material]["alphaCutoff"] = 0.25;
    b.doc["materials"][material]["doubleSided"] = true;
    b.addObject("leaf", kTriangle, {0, 1, 2}, material);
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "alpha"));
    ASSERT_TRUE(m) << m.error();
    const ModelMaterial& mat = m->materials[static_cast<size_t>(m->partInfo[0].material)];
    EXPECT_EQ(mat.alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(mat.alphaCutoff, 0.25f);
    EXPECT_TRUE(mat.doubleSided);
}

TEST(ModelImport, PrimitiveWithoutMaterialGetsTheDefaultMaterial) {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1, 2});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "nomaterial"));
    ASSERT_TRUE(m) << m.error();
    ASSERT_EQ(m->materials.size(), 1u);
    EXPECT_EQ(m->partInfo[0].material, 0);
    EXPECT_EQ(m->materials[0].baseColorFactor, glm::vec4(1.0f));
    EXPECT_FALSE(m->materials[0].doubleSided);
}

TEST(ModelImport, DecodesExternalBaseColourTextureToRgba8) {
    std::string dir = test::testDirectory();
    ImageRgba image{2, 1, {255, 0, 0, 255, 0, 0, 255, 128}};
    ASSERT_TRUE(writePng(dir + "/leaf.png", image));
    GltfBuilder b;
    int material = b.addMaterial("leaf");
    b.doc["images"] = {{{"uri", "leaf.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    nlohmann::json prim = b.primitive(kTriangle, {0, 1, 2}, material);
    prim["attributes"]["TEXCOORD_0"] = b.addVec2({{0, 0}, {1, 0}, {0, 1}});
    b.addNode("leaf", b.addMesh("leaf", {prim}));
    Result<ModelMesh> m = load(b.writeGltf(dir, "textured"));
    ASSERT_TRUE(m) << m.error();
    const ModelMaterial& mat = m->materials[0];
    ASSERT_EQ(mat.baseColorImage, 0);
    const ModelImage& decoded = m->images[0];
    EXPECT_EQ(decoded.width, 2u);
    EXPECT_EQ(decoded.height, 1u);
    EXPECT_EQ(decoded.rgba, image.pixels);
    EXPECT_EQ(m->uvs[1], glm::vec2(1, 0));
}

TEST(ModelImport, MissingTextureImageIsAWarningNotAnError) {
    GltfBuilder b;
    int material = b.addMaterial("leaf");
    b.doc["images"] = {{{"uri", "absent.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    b.addObject("leaf", kTriangle, {0, 1, 2}, material);
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "notexture"));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->materials[0].baseColorImage, -1);
    EXPECT_FALSE(m->warnings.empty());
}

TEST(ModelImport, PointsAndLinesAreSkippedWithAWarning) {
    GltfBuilder b;
    b.addNode("plant", b.addMesh("plant", {b.primitive(kTriangle, {0, 1, 2}),
                                           b.primitive(kTriangle, {0, 1}, -1, test::kLines)}));
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "lines"));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->plant.parts.size(), 1u);
    EXPECT_EQ(m->warnings.size(), 1u);
}

TEST(ModelImport, BoundsEncloseEveryVertex) {
    GltfBuilder b;
    b.addObject("leaf", {{-1, 0, 2}, {3, 0, 2}, {0, 5, -4}}, {0, 1, 2});
    Result<ModelMesh> m = load(b.writeGltf(test::testDirectory(), "bounds"));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->boundsMin, glm::vec3(-1, 0, -4));
    EXPECT_EQ(m->boundsMax, glm::vec3(3, 5, 2));
}

}  // namespace
}  // namespace frond
