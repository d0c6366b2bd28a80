// Hostile input to the readers (issue 22): scenes and glTF files built to crash, hang, exhaust
// or escape them. Every one must come back as one short line naming the file and the field or
// URI, quickly, and nothing outside a model's folder may be read. Inputs are generated here.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/base/input_file.h"
#include "engine/image/image.h"
#include "engine/model/model.h"
#include "engine/scene/scene.h"
#include "tests/unit/model_builder.h"

namespace frond {
namespace {

using test::GltfBuilder;
using Clock = std::chrono::steady_clock;

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
constexpr size_t kShortLine = 300;     // characters: a message that echoes a value stays this short
constexpr double kQuickSeconds = 2.0;  // a refusal that must not parse, read or wait first (it takes ms)

std::string nested(size_t depth, char open = '[', char close = ']') {
    return std::string(depth, open) + std::string(depth, close);
}

void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// An error of one short line containing every one of `words`.
void expectErrorLine(const std::string& message, const std::vector<std::string>& words) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message.substr(0, 400);
    EXPECT_LT(message.size(), kShortLine) << message.substr(0, 400);
    for (const std::string& w : words)
        EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message.substr(0, 400);
}

void expectSceneError(const std::string& text, const std::vector<std::string>& words) {
    Result<Scene> s = parseScene(text, "hostile.json");
    ASSERT_FALSE(s) << "parsed";
    std::vector<std::string> all = words;
    all.push_back("hostile.json");
    expectErrorLine(s.error(), all);
}

void expectModelError(const std::string& path, const std::vector<std::string>& words,
                      const ModelOptions& options = defaultModelOptions()) {
    Result<ModelMesh> m = loadModel(path, options);
    ASSERT_FALSE(m) << path << " loaded";
    std::vector<std::string> all = words;
    all.push_back(std::filesystem::path(path).filename().string());
    expectErrorLine(m.error(), all);
}

GltfBuilder oneTriangle() {
    GltfBuilder b;
    b.addObject("leaf", kTriangle, {0, 1, 2});
    return b;
}

// ---- nesting ----

TEST(HostileScene, NestingDeeperThanTheLimitIsRefusedBeforeParsing) {
    const Clock::time_point start = Clock::now();
    expectSceneError(R"({"pushes": )" + nested(100000) + "}", {"nested deeper than 256", "byte 267"});
    expectSceneError(R"({"plant": )" + nested(100000, '{', '}') + "}", {"nested deeper than 256"});
    EXPECT_LT(secondsSince(start), kQuickSeconds);
}

TEST(HostileScene, NestingWithinTheLimitIsReadAsUsual) {
    expectSceneError(R"({"pushes": [)" + nested(200) + "]}", {"pushes[0]", "expected an object"});
}

TEST(HostileScene, BracketsInsideStringsDoNotCountAsNesting) {
    Result<Scene> s = parseScene(R"({"description": ")" + std::string(100000, '[') + R"(\"\\[{"})", "s.json");
    EXPECT_TRUE(s) << s.error();
}

TEST(HostileScene, DeeplyNestedSceneFileIsRefusedByLoadScene) {
    const std::string path = test::testDirectory() + "/deep.json";
    writeText(path, R"({"wind": {"vector": )" + nested(100000) + "}}");
    Result<Scene> s = loadScene(path);
    ASSERT_FALSE(s);
    expectErrorLine(s.error(), {"deep.json", "nested deeper than 256"});
}

// ---- values echoed in messages ----

TEST(HostileScene, WrongTypedHugeArrayIsEchoedAsAShortPrefix) {
    std::string array = "[";
    for (int i = 0; i < 1000000; ++i) array += (i ? ",1234567" : "1234567");
    expectSceneError(R"({"plant": )" + array + "]}", {"plant", "expected an object", "[1234567,1234567", "..."});
}

TEST(HostileScene, HugeStringAndKeyAreCutShort) {
    const std::string big(1000000, 'x');
    expectSceneError(R"({"pose": {"kind": ")" + big + R"("}})", {"pose.kind", "\"xxxx", "..."});
    expectSceneError(R"({"plant": {")" + big + R"(": 1}})", {"plant.xxxx", "unknown key"});
}

TEST(HostileScene, KeyWithANewlineStaysOneLine) {
    expectSceneError("{\"plant\": {\"a\\nb\": 1}}", {"plant.a?b", "unknown key"});
}

// ---- the text itself ----

TEST(HostileScene, NulByteIsAnError) {
    expectSceneError(std::string("{\"plant\": {}}\0{\"plant\": 5}", 26), {"NUL", "byte 13"});
}

TEST(HostileScene, DescriptionOfTheWrongTypeIsAnError) {
    expectSceneError(R"({"description": 5})", {"description", "expected a string", "got 5"});
    expectSceneError(R"({"$schema": [1]})", {"$schema", "expected a string"});
    EXPECT_TRUE(parseScene(R"({"description": "a plant"})", "s.json"));
}

// ---- what the path names ----

// Runs `load` on another thread; a reader that blocks on a FIFO is unblocked by opening the
// FIFO for writing, and fails the test.
template <class Load>
void expectNoBlockOnFifo(const std::string& fifo, Load load) {
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    std::future<std::string> error = std::async(std::launch::async, load);
    if (error.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
        const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0) ::close(fd);
        ADD_FAILURE() << "the reader blocked on the FIFO " << fifo;
    }
    expectErrorLine(error.get(), {std::filesystem::path(fifo).filename().string(), "FIFO", "not a regular file"});
}

TEST(HostileScene, FifoIsRefusedWithoutWaitingForAWriter) {
    const std::string fifo = test::testDirectory() + "/scene.json";
    expectNoBlockOnFifo(fifo, [fifo] {
        Result<Scene> s = loadScene(fifo);
        return s ? std::string("loaded") : s.error();
    });
}

TEST(HostileScene, DeviceIsRefusedBeforeReading) {
    const Clock::time_point start = Clock::now();
    Result<Scene> s = loadScene("/dev/zero");
    ASSERT_FALSE(s);
    expectErrorLine(s.error(), {"/dev/zero", "character device", "not a regular file"});
    EXPECT_LT(secondsSince(start), kQuickSeconds);
}

TEST(HostileScene, DirectoryIsRefusedByName) {
    const std::string dir = test::testDirectory() + "/scene.json";
    std::filesystem::create_directories(dir);
    Result<Scene> s = loadScene(dir);
    ASSERT_FALSE(s);
    expectErrorLine(s.error(), {"scene.json", "directory", "not a regular file"});
}

TEST(HostileScene, FileOverTheSizeLimitIsRefusedBeforeReading) {
    const std::string path = test::testDirectory() + "/big.json";
    writeText(path, "{}");
    std::filesystem::resize_file(path, kMaxSceneBytes + 1);  // sparse: nothing is written
    Result<Scene> s = loadScene(path);
    ASSERT_FALSE(s);
    expectErrorLine(s.error(), {"big.json", std::to_string(kMaxSceneBytes + 1) + " bytes", "limit"});
}

TEST(HostileScene, MissingFileNamesIt) {
    Result<Scene> s = loadScene(test::testDirectory() + "/absent.json");
    ASSERT_FALSE(s);
    expectErrorLine(s.error(), {"absent.json", "no such file"});
}

TEST(HostileModel, FifoIsRefusedWithoutWaitingForAWriter) {
    const std::string fifo = test::testDirectory() + "/plant.gltf";
    expectNoBlockOnFifo(fifo, [fifo] {
        Result<ModelMesh> m = loadModel(fifo, defaultModelOptions());
        return m ? std::string("loaded") : m.error();
    });
}

TEST(HostileModel, DeviceIsRefusedBeforeReading) {
    expectModelError("/dev/zero", {"character device", "not a regular file"});
}

TEST(HostileModel, BufferThatIsAFifoInsideTheFolderIsRefused) {
    const std::string dir = test::testDirectory();
    const std::string path = oneTriangle().writeGltf(dir, "plant");
    std::filesystem::remove(dir + "/plant.bin");
    expectNoBlockOnFifo(dir + "/plant.bin", [path] {
        Result<ModelMesh> m = loadModel(path, defaultModelOptions());
        return m ? std::string("loaded") : m.error();
    });
}

// ---- nesting in glTF ----

TEST(HostileModel, DeepExtrasInAGltfAreRefusedBeforeTinygltfParses) {
    GltfBuilder b = oneTriangle();
    b.doc["nodes"][0]["extras"] = "DEEP";
    std::string text = b.withBuffer("deep.bin").dump();
    text.replace(text.find("\"DEEP\""), 6, nested(100000));
    const std::string dir = test::testDirectory();
    b.writeGltf(dir, "deep");
    writeText(dir + "/deep.gltf", text);
    const Clock::time_point start = Clock::now();
    expectModelError(dir + "/deep.gltf", {"nested deeper than 256"});
    EXPECT_LT(secondsSince(start), kQuickSeconds);
}

TEST(HostileModel, DeepExtrasInAGlbJsonChunkAreRefused) {
    GltfBuilder b = oneTriangle();
    b.doc["asset"]["extras"] = nlohmann::json::array();
    nlohmann::json* at = &b.doc["asset"]["extras"];
    for (int i = 0; i < 300; ++i) {
        at->push_back(nlohmann::json::array());
        at = &(*at)[0];
    }
    expectModelError(b.writeGlb(test::testDirectory(), "deep"), {"nested deeper than 256", "byte "});
}

// ---- the node graph ----

// nodes[0] -> nodes[1] -> ... -> nodes[depth - 1], which draws the triangle; each node but the
// first moves its subtree `step` metres up.
GltfBuilder nodeChain(int depth, float step = 0.0f) {
    GltfBuilder b;
    int mesh = b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})});
    for (int i = 0; i < depth; ++i) {
        nlohmann::json extra = nlohmann::json::object();
        if (i + 1 < depth) extra["children"] = {i + 1};
        if (i > 0 && step != 0.0f) extra["translation"] = {0.0f, step, 0.0f};
        b.addNode("n", i + 1 == depth ? mesh : -1, i == 0, extra);
    }
    return b;
}

// The whole chain's transforms reach the triangle, taken once per node (the walk up each node's
// parents that took 101 s is gone; cli.hostile_readers.node_chain_* bounds the time of the
// release build, a sanitizer build here is too slow to time).
TEST(HostileModel, HundredThousandDeepNodeChainLoadsWithEveryTransform) {
    constexpr int kDepth = 100000;
    constexpr float kStep = 0.25f;  // exact in float: the sum is exact too
    const std::string path = nodeChain(kDepth, kStep).writeGlb(test::testDirectory(), "chain");
    Result<ModelMesh> m = loadModel(path, defaultModelOptions());
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->partInfo.size(), 1u);
    EXPECT_FLOAT_EQ(m->boundsMin.y, kStep * (kDepth - 1));
    EXPECT_FLOAT_EQ(m->boundsMax.y, kStep * (kDepth - 1) + 1.0f);
}

TEST(HostileModel, NodeThatIsItsOwnChildIsRefused) {
    GltfBuilder b;
    b.addNode("a", b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})}), true, {{"children", {0}}});
    expectModelError(b.writeGltf(test::testDirectory(), "self"), {"nodes[0].children[0] is 0", "its own child"});
}

TEST(HostileModel, NodeWithTwoParentsIsRefused) {
    GltfBuilder b;
    int leaf = b.addNode("leaf", b.addMesh("leaf", {b.primitive(kTriangle, {0, 1, 2})}), false);
    b.addNode("a", -1, true, {{"children", {leaf}}});
    b.addNode("b", -1, true, {{"children", {leaf}}});
    expectModelError(b.writeGltf(test::testDirectory(), "two"),
                     {"nodes[2].children[0] is 0", "already a child of nodes[1]"});
}

TEST(HostileModel, CycleOutsideTheSceneIsRefused) {
    GltfBuilder b = oneTriangle();
    b.addNode("x", -1, false, {{"children", {2}}});
    b.addNode("y", -1, false, {{"children", {3}}});
    b.addNode("z", -1, false, {{"children", {1}}});
    expectModelError(b.writeGltf(test::testDirectory(), "cycle"), {"own ancestor"});
}

// ---- URIs stay inside the model's folder ----

// A model in DIR/model/ whose buffer URI is `uri`; DIR/outside.bin holds exactly the bytes the
// buffer needs, so a reader that follows the URI out of the folder loads the model.
std::string modelWithBufferUri(const std::string& uri) {
    const std::string dir = test::testDirectory();
    GltfBuilder b = oneTriangle();
    std::filesystem::create_directories(dir + "/model");
    b.writeGltf(dir, "outside");  // DIR/outside.bin
    const std::string path = dir + "/model/plant.gltf";
    writeText(path, b.withBuffer(uri).dump());
    return path;
}

TEST(HostileModel, BufferUriThatClimbsOutOfTheFolderIsRefused) {
    expectModelError(modelWithBufferUri("../outside.bin"), {"URI \"../outside.bin\"", "climbs out"});
    expectModelError(modelWithBufferUri("../../../../../../../../etc/passwd"),
                     {"URI \"../../../../../../../../etc/passwd\"", "climbs out"});
    expectModelError(modelWithBufferUri("sub/../../outside.bin"), {"climbs out"});
}

TEST(HostileModel, PercentEncodedTraversalIsRefusedAfterDecoding) {
    expectModelError(modelWithBufferUri("%2e%2e/outside.bin"), {"URI \"../outside.bin\"", "climbs out"});
    expectModelError(modelWithBufferUri("%2E%2E%2Foutside.bin"), {"climbs out"});
}

TEST(HostileModel, AbsoluteAndFileUrisAreRefused) {
    const std::string outside = test::testDirectory() + "/outside.bin";
    expectModelError(modelWithBufferUri(outside), {"is an absolute path"});
    expectModelError(modelWithBufferUri("file://" + outside), {"URI \"file://", "scheme"});
    expectModelError(modelWithBufferUri("/etc/passwd"), {"URI \"/etc/passwd\"", "absolute"});
}

TEST(HostileModel, SymlinkOutOfTheFolderIsRefused) {
    const std::string path = modelWithBufferUri("link.bin");
    std::filesystem::create_symlink("../outside.bin", std::filesystem::path(path).parent_path() / "link.bin");
    expectModelError(path, {"URI \"link.bin\"", "symbolic link"});
}

TEST(HostileModel, ImageUriThatClimbsOutIsRefusedNotWarned) {
    GltfBuilder b = oneTriangle();
    b.doc["images"] = {{{"uri", "../../secret.png"}}};
    const std::string dir = test::testDirectory();
    writeText(dir + "/../secret.png", "not a png");
    expectModelError(b.writeGltf(dir, "image"), {"URI \"../../secret.png\"", "climbs out"});
}

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const size_t n = std::min<size_t>(3, bytes.size() - i);
        uint32_t v = 0;
        for (size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? bytes[i + k] : 0u);
        for (size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

TEST(HostileModel, UrisInsideTheFolderAndDataUrisStillLoad) {
    const std::string dir = test::testDirectory();
    GltfBuilder b = oneTriangle();
    std::filesystem::create_directories(dir + "/sub");
    b.writeGltf(dir + "/sub", "plant");  // DIR/sub/plant.bin
    writeText(dir + "/a.gltf", b.withBuffer("sub/./plant.bin").dump());
    Result<ModelMesh> inside = loadModel(dir + "/a.gltf", defaultModelOptions());
    EXPECT_TRUE(inside) << inside.error();
    writeText(dir + "/b.gltf", b.withBuffer("sub%2Fx%2F..%2Fplant.bin").dump());
    std::filesystem::create_directories(dir + "/sub/x");
    Result<ModelMesh> encoded = loadModel(dir + "/b.gltf", defaultModelOptions());
    EXPECT_TRUE(encoded) << encoded.error();
    writeText(dir + "/c.gltf", b.withBuffer("data:application/octet-stream;base64," + base64(b.bin)).dump());
    Result<ModelMesh> embedded = loadModel(dir + "/c.gltf", defaultModelOptions());
    EXPECT_TRUE(embedded) << embedded.error();
}

// ---- the container and the rules of docs/scene-format.md ----

TEST(HostileModel, GlbContainerVersionOtherThanTwoIsRefused) {
    std::vector<uint8_t> bytes = oneTriangle().glbBytes();
    bytes[4] = 1;
    const std::string path = test::testDirectory() + "/v1.glb";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    expectModelError(path, {"GLB container version 1", "only version 2"});
}

TEST(HostileModel, SceneIndexOutOfRangeIsRefused) {
    GltfBuilder b = oneTriangle();
    b.doc["scene"] = 5;
    expectModelError(b.writeGltf(test::testDirectory(), "scene"), {"scene is 5", "1 scenes"});
}

// A texture that is drawn needs the TEXCOORD_n it names (one whose image cannot be read is drawn
// untextured with a warning: ModelImport.MissingTextureImageIsAWarningNotAnError).
TEST(HostileModel, TexCoordNamingNoAttributeIsRefused) {
    const std::string dir = test::testDirectory();
    ASSERT_TRUE(writePng(dir + "/leaf.png", ImageRgba{1, 1, {0, 255, 0, 255}}));
    GltfBuilder b;
    int material = b.addMaterial("leaf");
    b.doc["images"] = {{{"uri", "leaf.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}, {"texCoord", 1}};
    nlohmann::json prim = b.primitive(kTriangle, {0, 1, 2}, material);
    prim["attributes"]["TEXCOORD_0"] = b.addVec2({{0, 0}, {1, 0}, {0, 1}});
    b.addNode("leaf", b.addMesh("leaf", {prim}));
    expectModelError(b.writeGltf(dir, "texcoord"),
                     {"meshes[0].primitives[0] has no TEXCOORD_1", "materials[0]", "texCoord"});
}

// The 33 bytes a PNG decoder reads for its size: signature and IHDR, width x height.
std::string pngHeader(uint32_t width, uint32_t height) {
    std::string png = "\x89PNG\r\n\x1a\n";
    auto be32 = [&](uint32_t v) {
        for (int k = 3; k >= 0; --k) png += char((v >> (8 * k)) & 0xff);
    };
    be32(13);
    png += "IHDR";
    be32(width);
    be32(height);
    png += std::string("\x08\x06\x00\x00\x00", 5);  // 8-bit RGBA
    be32(0);                                        // CRC, not checked for the size
    return png;
}

TEST(HostileModel, TextureOverTheSizeLimitIsRefused) {
    const std::string dir = test::testDirectory();
    writeText(dir + "/huge.png", pngHeader(8193, 1));
    GltfBuilder b = oneTriangle();
    b.doc["images"] = {{{"uri", "huge.png"}}};
    expectModelError(b.writeGltf(dir, "huge"), {"images[0]", "8193x1", "8192 pixels a side"});
}

// ---- fields tinygltf reports without a place, or drops ----

TEST(HostileModel, BadAccessorCountNamesTheAccessorAndValue) {
    GltfBuilder b = oneTriangle();
    b.doc["accessors"][1]["count"] = -1;
    expectModelError(b.writeGltf(test::testDirectory(), "count"), {"accessors[1].count is -1", "integer >= 1"});
}

TEST(HostileModel, AttributeThatIsNotAnIndexIsRefusedNotDropped) {
    GltfBuilder b = oneTriangle();
    b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = "a";
    expectModelError(b.writeGltf(test::testDirectory(), "attribute"),
                     {"meshes[0].primitives[0].attributes.POSITION is \"a\"", "accessor index"});
}

TEST(HostileModel, MissingBufferViewLengthIsNamed) {
    GltfBuilder b = oneTriangle();
    b.doc["bufferViews"][0].erase("byteLength");
    expectModelError(b.writeGltf(test::testDirectory(), "length"), {"bufferViews[0].byteLength is missing"});
}

}  // namespace
}  // namespace frond
