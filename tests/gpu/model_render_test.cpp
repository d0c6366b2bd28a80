// glTF models on the GPU: the real models of tests/data/external render and move in wind, and
// tiny inline models pin the materials: base colour textures, alpha mask, double- and
// single-sided faces. (What the loader makes of each model is tested in tests/unit.)
#include <array>
#include <cmath>
#include <set>

#include "../unit/model_builder.h"
#include "gpu_test.h"

namespace frond::test {
namespace {

constexpr int kChannelTolerance = 8;      // of 255: two renders of one pose
// Of 255: a texel's colour after filtering and shading. Linear filtering at a point that
// perspective puts a little off the texel's centre leaks a trace of the neighbouring texel,
// which the display encoding (pow 1/2.2) lifts to some 30 levels in a channel that should be 0.
constexpr int kColourTolerance = 40;
constexpr double kMinCoverage = 0.02;     // share of the frame a model's pixels must cover...
constexpr double kMaxCoverage = 0.6;      // ...and at most (framed whole, not filling the sky)
constexpr double kMinMotion = 0.01;       // share of pixels a second of wind must change
constexpr double kSameImage = 0.002;      // share of pixels allowed to differ in "the same"

Scene smallScene() {
    Scene scene = defaultScene();
    scene.render.width = 240;
    scene.render.height = 180;
    return scene;
}

const uint8_t* pixelAt(const ImageRgba& image, uint32_t x, uint32_t y) {
    return &image.pixels[(size_t(y) * image.width + x) * 4];
}

std::array<uint8_t, 3> background() {
    const glm::vec3 c = gpu::RendererOptions{}.clearColor;  // written raw, not gamma-encoded
    return {uint8_t(c.r * 255 + 0.5f), uint8_t(c.g * 255 + 0.5f), uint8_t(c.b * 255 + 0.5f)};
}

// Colours among the pixels that are not background.
size_t plantColours(const ImageRgba& image) {
    const std::array<uint8_t, 3> bg = background();
    std::set<uint32_t> colours;
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        const uint8_t* p = &image.pixels[i];
        if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 12)
            colours.insert(uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16);
    }
    return colours.size();
}

// Where a model-space point of the (single, unplaced) plant lands in the image.
glm::ivec2 project(const Stage& stage, const Scene& scene, glm::vec3 p) {
    const glm::vec4 clip = stageViewProjection(stage, scene) * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return {int((ndc.x * 0.5f + 0.5f) * float(scene.render.width)),
            int((ndc.y * 0.5f + 0.5f) * float(scene.render.height))};
}

void expectColourNear(const ImageRgba& image, glm::ivec2 at, std::array<int, 3> expected,
                      const char* what) {
    ASSERT_TRUE(at.x >= 0 && at.y >= 0 && at.x < int(image.width) && at.y < int(image.height)) << what;
    const uint8_t* p = pixelAt(image, uint32_t(at.x), uint32_t(at.y));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(int(p[c]), expected[size_t(c)], kColourTolerance)
            << what << " at (" << at.x << ", " << at.y << "), channel " << c << ": got " << int(p[0])
            << " " << int(p[1]) << " " << int(p[2]);
}

// What plant.frag writes for an unlit texel of sRGB value `srgb` on a face whose normal is
// horizontal (the sky gradient at its middle, 0.9).
std::array<int, 3> unlitOnVerticalFace(std::array<int, 3> srgb) {
    std::array<int, 3> out{};
    for (int c = 0; c < 3; ++c) {
        const double s = srgb[size_t(c)] / 255.0;
        const double linear = s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
        out[size_t(c)] = int(std::lround(255.0 * std::pow(0.9 * linear, 1.0 / 2.2)));
    }
    return out;
}

Result<Stage> externalStage(const std::string& relative, const Scene& scene) {
    Scene s = scene;
    s.model.file = std::string(FROND_EXTERNAL_MODELS_DIR) + "/" + relative;
    return buildStage(s);
}

const char* const kExternalModels[] = {"google_poly_flower/Flower.glb", "kenney_grass/grass.glb",
                                       "kenney_tree_detailed_fall/tree_detailed_fall.glb"};

TEST_F(GpuTest, ExternalModelsRenderFramedAndShaded) {
    const Scene scene = smallScene();
    const std::array<uint8_t, 3> bg = background();
    for (const char* model : kExternalModels) {
        Result<Stage> stage = externalStage(model, scene);
        ASSERT_TRUE(stage) << stage.error();
        const ImageRgba image = render(*stage, scene, gpu::Skinning::Gpu);
        const double covered = coverage(image, bg.data(), 4);
        EXPECT_GT(covered, kMinCoverage) << model << ": missing or a speck";
        EXPECT_LT(covered, kMaxCoverage) << model << ": not framed whole";
        EXPECT_GT(plantColours(image), 20u) << model << ": drawn in one flat colour";
    }
}

TEST_F(GpuTest, ExternalModelsMoveInWind) {
    Scene scene = smallScene();
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.3f);
    for (const char* model : kExternalModels) {
        Result<Stage> stage = externalStage(model, scene);
        ASSERT_TRUE(stage) << stage.error();
        ASSERT_TRUE(startMotion(*stage, scene));
        const ImageRgba rest = render(*stage, scene, gpu::Skinning::Gpu);
        advanceStage(*stage, 1.0, 1 << 20, &pool);
        const ImageRgba windy = render(*stage, scene, gpu::Skinning::Gpu);
        EXPECT_GT(compareImages(rest, windy, kChannelTolerance).differingFraction, kMinMotion)
            << model << ": a second of wind changed too little";
    }
}

TEST_F(GpuTest, ModelSkinnedOnCpuMatchesGpu) {
    Scene scene = smallScene();
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.3f);
    Result<Stage> stage = externalStage(kExternalModels[2], scene);  // three materials
    ASSERT_TRUE(stage) << stage.error();
    ASSERT_TRUE(startMotion(*stage, scene));
    advanceStage(*stage, 1.0, 1 << 20, &pool);
    const ImageRgba gpuImage = render(*stage, scene, gpu::Skinning::Gpu);
    const ImageRgba cpuImage = render(*stage, scene, gpu::Skinning::Cpu);
    EXPECT_LE(compareImages(gpuImage, cpuImage, kChannelTolerance).differingFraction, kSameImage);
}

// A unit quad standing in the XY plane (x -0.5..0.5, y 0..1), facing +Z (toward the default
// camera) unless `away`, with uvs putting the image's first row at the top.
struct QuadModel {
    GltfBuilder gltf;
    int material = -1;

    QuadModel(const std::string& dir, ImageRgba texture, nlohmann::json materialJson, bool away = false) {
        std::vector<glm::vec3> positions;
        std::vector<uint32_t> indices;
        appendQuad(positions, indices, {-0.5f, 0.0f}, {0.5f, 1.0f});
        if (away) std::swap(indices[1], indices[2]), std::swap(indices[4], indices[5]);
        const std::vector<glm::vec3> normals(4, glm::vec3(0, 0, away ? -1.0f : 1.0f));
        const std::vector<glm::vec2> uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
        EXPECT_TRUE(writePng(dir + "/texture.png", texture));
        gltf.doc["images"] = {{{"uri", "texture.png"}}};
        gltf.doc["textures"] = {{{"source", 0}}};
        materialJson["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
        material = gltf.push("materials", materialJson);
        nlohmann::json p = gltf.primitive(positions, indices, material);
        p["attributes"]["NORMAL"] = gltf.addVec3(normals);
        p["attributes"]["TEXCOORD_0"] = gltf.addVec2(uvs);
        gltf.addNode("leaf", gltf.addMesh("leaf", {p}));
    }
};

ImageRgba checker() {  // red green / blue white
    return {2, 2, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255}};
}

nlohmann::json unlitMaterial(bool doubleSided = true) {
    nlohmann::json m = {{"name", "checker"}, {"doubleSided", doubleSided}};
    m["extensions"]["KHR_materials_unlit"] = nlohmann::json::object();
    return m;
}

Result<Stage> quadStage(const QuadModel& quad, const std::string& dir, const Scene& scene) {
    Scene s = scene;
    s.model.file = quad.gltf.writeGltf(dir, "quad");
    return buildStage(s);
}

TEST_F(GpuTest, BaseColourTextureIsSampledWithTexcoord0) {
    const std::string dir = testDirectory();
    QuadModel quad(dir, checker(), unlitMaterial());
    quad.gltf.doc["extensionsUsed"] = {"KHR_materials_unlit"};
    const Scene scene = smallScene();
    Result<Stage> stage = quadStage(quad, dir, scene);
    ASSERT_TRUE(stage) << stage.error();
    const ImageRgba image = render(*stage, scene, gpu::Skinning::Gpu);
    expectColourNear(image, project(*stage, scene, {-0.25f, 0.75f, 0}), unlitOnVerticalFace({255, 0, 0}), "top left, red");
    expectColourNear(image, project(*stage, scene, {0.25f, 0.75f, 0}), unlitOnVerticalFace({0, 255, 0}), "top right, green");
    expectColourNear(image, project(*stage, scene, {-0.25f, 0.25f, 0}), unlitOnVerticalFace({0, 0, 255}), "bottom left, blue");
    expectColourNear(image, project(*stage, scene, {0.25f, 0.25f, 0}), unlitOnVerticalFace({255, 255, 255}), "bottom right, white");
}

TEST_F(GpuTest, AlphaMaskShowsTheBackgroundWhereAlphaIsBelowTheCutoff) {
    const std::string dir = testDirectory();
    nlohmann::json material = unlitMaterial();
    material["alphaMode"] = "MASK";
    material["alphaCutoff"] = 0.5;
    const ImageRgba halfClear = {2, 1, {255, 0, 0, 255, 255, 0, 0, 0}};  // right texel transparent
    QuadModel quad(dir, halfClear, material);
    const Scene scene = smallScene();
    Result<Stage> stage = quadStage(quad, dir, scene);
    ASSERT_TRUE(stage) << stage.error();
    const ImageRgba image = render(*stage, scene, gpu::Skinning::Gpu);
    const std::array<uint8_t, 3> bg = background();
    expectColourNear(image, project(*stage, scene, {-0.25f, 0.5f, 0}), unlitOnVerticalFace({255, 0, 0}), "opaque half");
    expectColourNear(image, project(*stage, scene, {0.25f, 0.5f, 0}), {bg[0], bg[1], bg[2]}, "masked half");
}

// The same lit leaf seen from its front and from its back: a double-sided material lights a
// back face with its normal flipped, so both look the same.
TEST_F(GpuTest, DoubleSidedLeafLightsTheSameFromEitherSide) {
    const std::string dir = testDirectory();
    const ImageRgba white = {1, 1, {255, 255, 255, 255}};
    const Scene scene = smallScene();
    nlohmann::json lit = {{"name", "leaf"}, {"doubleSided", true}};
    QuadModel front(dir, white, lit), back(dir, white, lit, true);
    Result<Stage> frontStage = quadStage(front, dir, scene);
    ASSERT_TRUE(frontStage) << frontStage.error();
    const ImageRgba frontImage = render(*frontStage, scene, gpu::Skinning::Gpu);
    Result<Stage> backStage = quadStage(back, dir, scene);
    ASSERT_TRUE(backStage) << backStage.error();
    const ImageRgba backImage = render(*backStage, scene, gpu::Skinning::Gpu);
    const std::array<uint8_t, 3> bg = background();
    EXPECT_GT(coverage(frontImage, bg.data(), 4), kMinCoverage);
    EXPECT_LE(compareImages(frontImage, backImage, kChannelTolerance).differingFraction, kSameImage);
}

TEST_F(GpuTest, SingleSidedFaceIsCulledFromBehindAndDrawnFromTheFront) {
    const std::string dir = testDirectory();
    const ImageRgba white = {1, 1, {255, 255, 255, 255}};
    const Scene scene = smallScene();
    nlohmann::json single = {{"name", "leaf"}, {"doubleSided", false}};
    QuadModel front(dir, white, single), back(dir, white, single, true);
    const std::array<uint8_t, 3> bg = background();
    Result<Stage> frontStage = quadStage(front, dir, scene);
    ASSERT_TRUE(frontStage) << frontStage.error();
    EXPECT_GT(coverage(render(*frontStage, scene, gpu::Skinning::Gpu), bg.data(), 4), kMinCoverage);
    Result<Stage> backStage = quadStage(back, dir, scene);
    ASSERT_TRUE(backStage) << backStage.error();
    EXPECT_EQ(coverage(render(*backStage, scene, gpu::Skinning::Gpu), bg.data(), 4), 0.0);
}

}  // namespace
}  // namespace frond::test
