// The ground on the device (issue 20 part 1): drawn under the field on every skinning path,
// depth-tested against the plants, and absent without the scene key.
#include "gpu_test.h"

namespace frond::test {
namespace {

Scene hillField(bool ground) {
    Scene scene = defaultScene();
    scene.render.width = 320;
    scene.render.height = 180;
    scene.field.plants = 9;
    scene.ground.present = ground;
    scene.ground.height = 0.2f;
    return scene;
}

// Share of the frame's bottom row of pixels that look like grass: green over red and blue by a
// margin no sky or clear colour has (the clear colour is blue over green).
double grassyBottom(const ImageRgba& image) {
    uint32_t grassy = 0;
    const uint32_t y = image.height - 1;
    for (uint32_t x = 0; x < image.width; ++x) {
        const uint8_t* p = &image.pixels[(size_t(y) * image.width + x) * 4];
        grassy += p[1] > p[0] + 10 && p[1] > p[2] + 10;
    }
    return double(grassy) / image.width;
}

TEST_F(GpuTest, TheGroundFillsTheFrameBelowTheFieldOnEveryPath) {
    for (gpu::Skinning skinning : {gpu::Skinning::Gpu, gpu::Skinning::Cpu, gpu::Skinning::Static}) {
        const Scene scene = hillField(true);
        Stage stage = createStage(scene);
        const ImageRgba image = render(stage, scene, skinning);
        EXPECT_GT(grassyBottom(image), 0.95) << gpu::skinningName(skinning);
    }
    const Scene bare = hillField(false);
    Stage stage = createStage(bare);
    EXPECT_LT(grassyBottom(render(stage, bare, gpu::Skinning::Gpu)), 0.05) << "without a ground the void shows";
}

// The plants are drawn in front of the ground where they stand on it: the frame with a ground
// keeps the pots' terracotta (red over green) that the frame without one shows.
TEST_F(GpuTest, ThePlantsStandInFrontOfTheGround) {
    auto terracotta = [](const ImageRgba& image) {
        size_t n = 0;
        for (size_t i = 0; i < size_t(image.width) * image.height; ++i) {
            const uint8_t* p = &image.pixels[i * 4];
            n += p[0] > p[1] + 40 && p[0] > p[2] + 40;
        }
        return double(n) / (double(image.width) * image.height);
    };
    const Scene bare = hillField(false), hills = hillField(true);
    Stage a = createStage(bare), b = createStage(hills);
    const double without = terracotta(render(a, bare, gpu::Skinning::Gpu));
    const double with = terracotta(render(b, hills, gpu::Skinning::Gpu));
    ASSERT_GT(without, 0.01) << "the pots are not in the frame";
    EXPECT_GT(with, 0.5 * without) << "the ground hides the pots";
}

// Behind a landscape the sky is a gradient, not the clear colour: darker blue overhead, paler
// toward the horizon; without a ground the background stays the clear colour (every older
// scene and golden image).
TEST_F(GpuTest, ALandscapeHasASkyThatPalesTowardTheHorizon) {
    auto rowMean = [](const ImageRgba& image, uint32_t y) {
        glm::vec3 sum(0.0f);
        for (uint32_t x = 0; x < image.width; ++x) {
            const uint8_t* p = &image.pixels[(size_t(y) * image.width + x) * 4];
            sum += glm::vec3(p[0], p[1], p[2]);
        }
        return sum / float(image.width);
    };
    const Scene hills = hillField(true);
    Stage stage = createStage(hills);
    const ImageRgba image = render(stage, hills, gpu::Skinning::Gpu);
    const glm::vec3 top = rowMean(image, 0), lower = rowMean(image, image.height / 8);
    EXPECT_GT(top.b, top.r + 40.0f) << "the sky overhead is not blue";
    EXPECT_GT(lower.r, top.r + 3.0f) << "the sky does not pale toward the horizon";
    // (A uniform clear colour would give top == lower: the gradient is the sky's own.)
    const glm::vec3 clear = gpu::RendererOptions{}.clearColor * 255.0f;
    const Scene bare = hillField(false);
    Stage plain = createStage(bare);
    EXPECT_LT(glm::length(rowMean(render(plain, bare, gpu::Skinning::Gpu), 0) - clear), 1.5f);
}

// The fog of a landscape begins inside the field, past the camera's target, and ends beyond the
// ground's far edge; a stage without a ground has none.
TEST(StageLighting, FogCoversTheFarGroundAndNothingWithoutOne) {
    const Scene hills = hillField(true), bare = hillField(false);
    const Stage a = createStage(hills), b = createStage(bare);
    const gpu::Lighting l = gpu::stageLighting(a, 4.0f);
    EXPECT_GT(l.fogStart, 4.0f);
    EXPECT_GT(l.fogEnd, 4.0f + 0.5f * a.ground.size);
    EXPECT_EQ(gpu::stageLighting(b, 4.0f).fogEnd, 0.0f);
}

}  // namespace
}  // namespace frond::test
