// Bad model files: every one is an error value whose one-line message names the file and, where
// there is one, the glTF field; none crashes or throws (the ASan build runs these too).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/model/model.h"
#include "tests/unit/model_builder.h"

namespace frond {
namespace {

using test::GltfBuilder;

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// Loads `path` and expects an error naming the file's name and each of `words`, on one line.
void expectError(const std::string& path, const std::vector<std::string>& words,
                 const ModelOptions& options = defaultModelOptions()) {
    Result<ModelMesh> m = loadModel(path, options);
    ASSERT_FALSE(m) << path << " loaded";
    const std::string& message = m.error();
    std::string name = std::filesystem::path(path).filename().string();
    EXPECT_NE(message.find(name), std::string::npos) << message;
    for (const std::string& w : words)
        EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

GltfBuilder oneTriangle() {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1, 2});
    return b;
}

void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

TEST(ModelBadInput, MissingFile) { expectError(test::testDirectory() + "/absent.glb", {"no such file"}); }

TEST(ModelBadInput, DirectoryInsteadOfFile) {
    std::string dir = test::testDirectory() + "/plant.gltf";
    std::filesystem::create_directories(dir);
    expectError(dir, {"not a regular file"});
}

TEST(ModelBadInput, TruncatedGlb) {
    std::string dir = test::testDirectory();
    std::string path = oneTriangle().writeGlb(dir, "cut");
    std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
    expectError(path, {"truncated"});
}

TEST(ModelBadInput, GlbShorterThanItsHeader) {
    std::string dir = test::testDirectory();
    std::string path = oneTriangle().writeGlb(dir, "stub");
    std::filesystem::resize_file(path, 10);
    expectError(path, {"truncated"});
}

TEST(ModelBadInput, GlbWithChunkLongerThanTheFile) {
    std::vector<uint8_t> bytes = oneTriangle().glbBytes();
    bytes[12] = 0xff;  // JSON chunk length
    bytes[13] = 0xff;
    std::string path = test::testDirectory() + "/chunk.glb";
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    expectError(path, {"JSON chunk", "runs past the end"});
}

TEST(ModelBadInput, GlbNamedFileThatIsNotBinary) {
    std::string path = test::testDirectory() + "/text.glb";
    writeText(path, oneTriangle().withBuffer("x.bin").dump());
    expectError(path, {"not a binary glTF"});
}

TEST(ModelBadInput, GltfWhoseBufferFileIsMissing) {
    std::string dir = test::testDirectory();
    std::string path = oneTriangle().writeGltf(dir, "nobin");
    std::filesystem::remove(dir + "/nobin.bin");
    expectError(path, {"nobin.bin"});
}

TEST(ModelBadInput, MalformedJson) {
    std::string path = test::testDirectory() + "/broken.gltf";
    writeText(path, "{ \"asset\": { \"version\": \"2.0\" ");
    expectError(path, {});
}

TEST(ModelBadInput, JsonFieldOfTheWrongType) {
    GltfBuilder b = oneTriangle();
    b.doc["accessors"][0]["count"] = "three";
    expectError(b.writeGltf(test::testDirectory(), "count"), {"count"});
}

TEST(ModelBadInput, AccessorOutOfBoundsOfItsBufferView) {
    GltfBuilder b = oneTriangle();
    b.doc["accessors"][0]["count"] = 1000;
    expectError(b.writeGltf(test::testDirectory(), "oob"),
                {"accessors[0]", "POSITION", "out of bounds of bufferViews[0]"});
}

TEST(ModelBadInput, BufferViewPastTheEndOfItsBuffer) {
    GltfBuilder b = oneTriangle();
    b.doc["bufferViews"][1]["byteOffset"] = 40;  // 12 bytes of indices from 40 in a 48-byte buffer
    std::string path = b.writeGltf(test::testDirectory(), "view");
    expectError(path, {"bufferViews[1]", "runs past the end of buffers[0]"});
}

TEST(ModelBadInput, AccessorIndexThatDoesNotExist) {
    GltfBuilder b = oneTriangle();
    b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 42;
    expectError(b.writeGltf(test::testDirectory(), "noaccessor"), {"accessor 42"});
}

TEST(ModelBadInput, MeshWithNoTriangles) {
    GltfBuilder b;
    b.addNode("leaf", b.addMesh("leaf", {b.primitive(kTriangle, {0, 1}, -1, test::kLines)}));
    expectError(b.writeGltf(test::testDirectory(), "lines"), {"no triangles"});
}

TEST(ModelBadInput, TriangleListShorterThanOneTriangle) {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1});
    expectError(b.writeGltf(test::testDirectory(), "two"), {"no triangles"});
}

TEST(ModelBadInput, SceneWithoutMeshes) {
    GltfBuilder b;
    b.addNode("empty", -1);
    expectError(b.writeGltf(test::testDirectory(), "empty"), {"no triangles"});
}

TEST(ModelBadInput, NanPosition) {
    GltfBuilder b;
    b.addObject("leaf", {{0, 0, 0}, {std::nanf(""), 0, 0}, {0, 1, 0}}, {0, 1, 2});
    expectError(b.writeGltf(test::testDirectory(), "nan"), {"POSITION", "vertex 1", "not finite"});
}

TEST(ModelBadInput, InfinitePosition) {
    GltfBuilder b;
    b.addObject("leaf", {{0, 0, 0}, {0, std::numeric_limits<float>::infinity(), 0}, {0, 1, 0}}, {0, 1, 2});
    expectError(b.writeGltf(test::testDirectory(), "inf"), {"POSITION", "not finite"});
}

TEST(ModelBadInput, PositionsAtTheEdgeOfFloatRangeLoadWithoutOverflow) {
    GltfBuilder b;
    b.addObject("leaf", {{-3e38f, 0, 0}, {3e38f, 0, 0}, {0, 3e38f, 0}}, {0, 1, 2});
    Result<ModelMesh> m = loadModel(b.writeGltf(test::testDirectory(), "wide"), defaultModelOptions());
    EXPECT_TRUE(m) << m.error();
}

TEST(ModelBadInput, TenMillionVerticesAreRefusedBeforeReading) {
    // The accessor claims ten million vertices over a 36-byte buffer: the limit is checked on
    // the declared counts, so nothing of that size is ever allocated or read.
    GltfBuilder b;
    int mesh = b.addMesh("leaf", {b.primitive(kTriangle, {})});
    b.addNode("leaf", mesh);
    b.doc["accessors"][0]["count"] = 10'000'000;
    expectError(b.writeGltf(test::testDirectory(), "huge"), {"10000000 vertices", "limit of 2000000"});
}

TEST(ModelBadInput, VertexLimitComesFromTheOptions) {
    ModelOptions options = defaultModelOptions();
    options.maxVertices = 2;
    expectError(oneTriangle().writeGltf(test::testDirectory(), "small"), {"3 vertices", "limit of 2"},
                options);
}

TEST(ModelBadInput, IndexCountAboveTheLimit) {
    ModelOptions options = defaultModelOptions();
    options.maxIndices = 2;
    expectError(oneTriangle().writeGltf(test::testDirectory(), "indices"), {"3 indices"}, options);
}

TEST(ModelBadInput, MorePiecesThanTheLimit) {
    GltfBuilder b;
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    for (int i = 0; i < 3; ++i) test::appendQuad(positions, indices, {float(i), 0}, {float(i) + 0.5f, 1});
    b.addObject("leaves", positions, indices);
    ModelOptions options = defaultModelOptions();
    options.maxParts = 2;
    expectError(b.writeGltf(test::testDirectory(), "pieces"), {"3 separate pieces", "limit of 2"}, options);
}

TEST(ModelBadInput, PositionsOfTheWrongComponentType) {
    GltfBuilder b = oneTriangle();
    b.doc["accessors"][0]["componentType"] = test::kUnsignedByte;
    expectError(b.writeGltf(test::testDirectory(), "ubyte"),
                {"accessors[0]", "componentType UNSIGNED_BYTE", "FLOAT"});
}

TEST(ModelBadInput, PositionsOfTheWrongType) {
    GltfBuilder b = oneTriangle();
    b.doc["accessors"][0]["type"] = "VEC2";
    expectError(b.writeGltf(test::testDirectory(), "vec2"), {"accessors[0]", "type VEC2", "VEC3"});
}

TEST(ModelBadInput, FloatIndices) {
    GltfBuilder b = oneTriangle();
    b.doc["accessors"][1]["componentType"] = test::kFloat;
    expectError(b.writeGltf(test::testDirectory(), "floatindex"),
                {"accessors[1]", "indices", "componentType FLOAT"});
}

TEST(ModelBadInput, NormalsCountDifferentFromPositions) {
    GltfBuilder b;
    nlohmann::json prim = b.primitive(kTriangle, {0, 1, 2});
    prim["attributes"]["NORMAL"] = b.addVec3({{0, 0, 1}, {0, 0, 1}});
    b.addNode("leaf", b.addMesh("leaf", {prim}));
    expectError(b.writeGltf(test::testDirectory(), "normals"), {"NORMAL", "count 2", "expected 3"});
}

TEST(ModelBadInput, IndexOutOfRange) {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1, 7});
    expectError(b.writeGltf(test::testDirectory(), "index"), {"indices", "index 7", "out of range"});
}

TEST(ModelBadInput, UnknownFrondPartInExtras) {
    GltfBuilder b;
    int mesh = b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})});
    b.addNode("leaf", mesh, true, {{"extras", {{"frond", {{"part", "flower"}}}}}});
    expectError(b.writeGltf(test::testDirectory(), "extras"), {"nodes[0].extras.frond.part", "flower"});
}

TEST(ModelBadInput, UnknownKeyInFrondExtras) {
    GltfBuilder b;
    int mesh = b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})});
    b.doc["meshes"][mesh]["extras"] = {{"frond", {{"part", "leaf"}, {"rigidty", 3}}}};
    b.addNode("leaf", mesh);
    expectError(b.writeGltf(test::testDirectory(), "extraskey"), {"meshes[0].extras.frond.rigidty"});
}

TEST(ModelBadInput, RequiredExtensionFrondCannotRead) {
    GltfBuilder b = oneTriangle();
    b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    expectError(b.writeGltf(test::testDirectory(), "draco"), {"KHR_draco_mesh_compression"});
}

TEST(ModelBadInput, NodeThatIsItsOwnAncestor) {
    GltfBuilder b;
    int mesh = b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})});
    b.addNode("a", mesh, true, {{"children", {1}}});
    b.addNode("b", -1, false, {{"children", {0}}});
    expectError(b.writeGltf(test::testDirectory(), "cycle"), {"own ancestor"});
}

TEST(ModelBadInput, ChildIndexOutOfRange) {
    GltfBuilder b;
    b.addNode("a", b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})}), true, {{"children", {9}}});
    expectError(b.writeGltf(test::testDirectory(), "child"), {"nodes[0]"});
}

TEST(ModelBadInput, NonFiniteNodeTransform) {
    GltfBuilder b;
    b.addNode("a", b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})}), true,
              {{"scale", {1.0, 1e300, 1.0}}});
    expectError(b.writeGltf(test::testDirectory(), "scale"), {"nodes[0]"});
}

TEST(ModelBadInput, UnknownAlphaMode) {
    GltfBuilder b;
    int material = b.addMaterial("leaf");
    b.doc["materials"][material]["alphaMode"] = "CUTOUT";
    b.addObject("leaf", kTriangle, {0, 1, 2}, material);
    expectError(b.writeGltf(test::testDirectory(), "alpha"), {"materials[0].alphaMode", "CUTOUT"});
}

}  // namespace
}  // namespace frond
