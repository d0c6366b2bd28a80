#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "gpu_test.h"

namespace frond::test {
namespace {

// Per-channel difference (of 255) two renders may show at a pixel and still count as equal:
// GPU and CPU skinning round differently, which moves a few edge pixels by a few levels.
constexpr int kChannelTolerance = 8;
// Share of pixels allowed to differ beyond that: edge pixels that flip coverage.
constexpr double kDifferingPixelsTolerance = 0.002;

Scene smallScene() {
    Scene scene = defaultScene();
    scene.render.width = 320;
    scene.render.height = 240;
    return scene;
}

void bend(Stage& stage, float degrees) {
    PoseDef pose;
    pose.kind = PoseKind::Bend;
    pose.bendDegrees = degrees;
    poseStage(stage, pose, 0.0);
}

std::string outputPath(const std::string& name) {
    std::filesystem::create_directories(FROND_TEST_OUTPUT_DIR);
    return std::string(FROND_TEST_OUTPUT_DIR) + "/" + name;
}

// On failure, leaves the actual and the diff image next to the test output.
void expectImagesMatch(const ImageRgba& actual, const ImageRgba& expected, const std::string& name) {
    ASSERT_EQ(actual.width, expected.width);
    ASSERT_EQ(actual.height, expected.height);
    const ImageDiff diff = compareImages(actual, expected, kChannelTolerance);
    EXPECT_LE(diff.differingFraction, kDifferingPixelsTolerance)
        << name << ": " << diff.differingFraction * 100 << "% of pixels differ by more than "
        << kChannelTolerance << " (max " << diff.maxDifference << "); wrote "
        << outputPath(name + "_actual.png") << " and " << outputPath(name + "_diff.png");
    if (diff.differingFraction > kDifferingPixelsTolerance) {
        (void)writePng(outputPath(name + "_actual.png"), actual);
        (void)writePng(outputPath(name + "_expected.png"), expected);
        (void)writePng(outputPath(name + "_diff.png"), diffImage(actual, expected));
    }
}

// `image` against tests/golden/`file`; FROND_UPDATE_GOLDEN=1 rewrites the golden image instead
// (check it by eye before committing). The caller's last statement.
void expectMatchesGolden(const ImageRgba& image, const std::string& file, const std::string& name) {
    const std::string golden = std::string(FROND_GOLDEN_DIR) + "/" + file;
    if (std::getenv("FROND_UPDATE_GOLDEN")) {
        ASSERT_TRUE(writePng(golden, image));
        GTEST_SKIP() << "golden image rewritten: " << golden;
    }
    Result<ImageRgba> expected = readPng(golden);
    ASSERT_TRUE(expected) << expected.error()
                          << " (create it with FROND_UPDATE_GOLDEN=1 and check it by eye)";
    expectImagesMatch(image, *expected, name);
}

TEST_F(GpuTest, GpuSkinningMatchesCpuSkinningForTheSamePose) {
    const Scene scene = smallScene();
    Stage stage = createStage(scene);
    bend(stage, 4.0f);
    const ImageRgba gpuImage = render(stage, scene, gpu::Skinning::Gpu);
    const ImageRgba cpuImage = render(stage, scene, gpu::Skinning::Cpu);
    expectImagesMatch(gpuImage, cpuImage, "gpu_vs_cpu");
}

TEST_F(GpuTest, BentPoseMovesThePlant) {
    // Guards the equivalence test above: both paths must really apply the matrices.
    const Scene scene = smallScene();
    Stage stage = createStage(scene);
    const ImageRgba rest = render(stage, scene, gpu::Skinning::Gpu);
    bend(stage, 4.0f);
    const ImageRgba bent = render(stage, scene, gpu::Skinning::Gpu);
    EXPECT_GT(compareImages(rest, bent, kChannelTolerance).differingFraction, 0.01);
}

TEST_F(GpuTest, IdentityPoseReproducesTheRestMesh) {
    const Scene scene = smallScene();
    Stage stage = createStage(scene);  // identity pose
    const ImageRgba skinned = render(stage, scene, gpu::Skinning::Gpu);
    const ImageRgba rest = render(stage, scene, gpu::Skinning::Static);
    expectImagesMatch(skinned, rest, "identity_vs_rest");
}

TEST_F(GpuTest, PlantFillsTheFrameWithoutTouchingItsEdges) {
    const Scene scene = smallScene();
    Stage stage = createStage(scene);
    const ImageRgba image = render(stage, scene, gpu::Skinning::Gpu);
    const glm::vec3 clear = gpu::RendererOptions{}.clearColor;  // written raw, not gamma-encoded
    const uint8_t background[3] = {uint8_t(clear.r * 255 + 0.5f), uint8_t(clear.g * 255 + 0.5f),
                                   uint8_t(clear.b * 255 + 0.5f)};
    // A plant is mostly air: its silhouette is a few percent of its bounding box. What must
    // hold is that it is drawn at all, is framed large (its silhouette spans most of the
    // frame's height), and is framed whole (it keeps clear of the borders).
    EXPECT_GT(coverage(image, background, 4), 0.02) << "the plant is missing or a speck";
    uint32_t top = image.height, bottom = 0, left = image.width, right = 0;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const uint8_t* p = &image.pixels[(size_t(y) * image.width + x) * 4];
            if (std::abs(p[0] - background[0]) + std::abs(p[1] - background[1]) +
                    std::abs(p[2] - background[2]) > 12) {
                top = std::min(top, y), bottom = std::max(bottom, y);
                left = std::min(left, x), right = std::max(right, x);
            }
        }
    ASSERT_LT(top, bottom);
    EXPECT_GT(bottom - top, image.height / 2) << "the plant is framed too small";
    EXPECT_GT(top, 0u);
    EXPECT_LT(bottom, image.height - 1);
    EXPECT_GT(left, 0u);
    EXPECT_LT(right, image.width - 1);
}

// Multisampling changes only pixels a triangle's edge crosses. Tolerances fixed before the
// first run: a pixel "differs" past kChannelTolerance; it is "at an edge" when one of its eight
// neighbours in the one-sample image differs from it by more than kEdgeContrast; at most
// kMsaaDifferingTolerance of all pixels may differ, and at most kMsaaInteriorTolerance may
// differ away from any edge (none should; the margin is for rounding in the resolve).
constexpr int kEdgeContrast = 16;
constexpr double kMsaaDifferingTolerance = 0.05;
constexpr double kMsaaInteriorTolerance = 0.001;

int channelDifference(const ImageRgba& a, size_t i, const ImageRgba& b, size_t j) {
    int most = 0;
    for (int c = 0; c < 3; ++c) most = std::max(most, std::abs(a.pixels[i * 4 + c] - b.pixels[j * 4 + c]));
    return most;
}

bool atEdge(const ImageRgba& image, uint32_t x, uint32_t y) {
    const size_t here = size_t(y) * image.width + x;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int nx = int(x) + dx, ny = int(y) + dy;
            if (nx < 0 || ny < 0 || nx >= int(image.width) || ny >= int(image.height)) continue;
            if (channelDifference(image, here, image, size_t(ny) * image.width + size_t(nx)) > kEdgeContrast)
                return true;
        }
    return false;
}

TEST_F(GpuTest, OneSampleAndFourSamplesDifferOnlyAtEdges) {
    const Scene scene = smallScene();
    Stage stage = createStage(scene);
    bend(stage, 3.0f);
    const ImageRgba one = render(stage, scene, gpu::Skinning::Gpu, 1);
    const ImageRgba four = render(stage, scene, gpu::Skinning::Gpu, 4);
    ASSERT_EQ(one.pixels.size(), four.pixels.size());
    size_t differing = 0, interior = 0;
    for (uint32_t y = 0; y < one.height; ++y)
        for (uint32_t x = 0; x < one.width; ++x) {
            const size_t i = size_t(y) * one.width + x;
            if (channelDifference(one, i, four, i) <= kChannelTolerance) continue;
            ++differing;
            if (!atEdge(one, x, y)) ++interior;
        }
    const double pixels = double(one.width) * one.height;
    EXPECT_GT(differing, 0u) << "4 samples drew exactly what 1 did: the sample count had no effect";
    EXPECT_LE(double(differing) / pixels, kMsaaDifferingTolerance) << differing << " pixels differ";
    EXPECT_LE(double(interior) / pixels, kMsaaInteriorTolerance) << interior << " pixels differ away from edges";
    if (::testing::Test::HasFailure()) {
        (void)writePng(outputPath("msaa_1_sample.png"), one);
        (void)writePng(outputPath("msaa_4_samples.png"), four);
        (void)writePng(outputPath("msaa_diff.png"), diffImage(one, four));
    }
}

TEST_F(GpuTest, DefaultPlantMatchesGoldenImage) {
    const Scene scene = smallScene();
    Stage stage = createStage(scene);
    bend(stage, 3.0f);
    const ImageRgba image = render(stage, scene, gpu::Skinning::Gpu);
    expectMatchesGolden(image, "default_plant_bend3_320x240.png", "golden_default_plant");
}

// The motion model's pose, not a test pose: the default plant after 180 fixed steps (1.5 s at
// dt 1/120) of a steady wind (1, 0.3, 0), rendered with GPU skinning.
TEST_F(GpuTest, SimulatedPlantInWindMatchesGoldenImage) {
    Scene scene = smallScene();
    scene.wind.vector = glm::vec3(1.0f, 0.3f, 0.0f);
    Stage stage = createStage(scene);
    const ImageRgba rest = render(stage, scene, gpu::Skinning::Gpu);
    ASSERT_TRUE(startMotion(stage, scene));
    for (int i = 0; i < 180; ++i) ASSERT_TRUE(stepStage(stage));
    updateMatrices(stage);
    const ImageRgba image = render(stage, scene, gpu::Skinning::Gpu);
    EXPECT_GT(compareImages(rest, image, kChannelTolerance).differingFraction, 0.01) << "the wind moved nothing";
    expectMatchesGolden(image, "default_plant_sim_wind_1.5s_320x240.png", "golden_simulated_plant");
}

}  // namespace
}  // namespace frond::test
