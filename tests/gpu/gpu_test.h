// A Vulkan device with the validation layer on for every rendering test; any warning or error
// the layer reports fails the test. And one helper: render a stage once and read it back.
#pragma once

#include <gtest/gtest.h>

#include "engine/app/player.h"
#include "engine/gpu/renderer.h"
#include "engine/gpu/stage_geometry.h"
#include "tests/support/image_diff.h"

namespace frond::test {

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override {
        gpu::ContextOptions options;
        options.validation = true;
        Result<gpu::Context> created = gpu::createContext(options);
        ASSERT_TRUE(created) << created.error();
        ctx = std::move(*created);
    }
    void TearDown() override {
        const int messages = gpu::validationMessages(ctx);
        gpu::destroyContext(ctx);
        EXPECT_EQ(messages, 0) << "the validation layer reported messages (printed above)";
    }

    // Renders the stage's current matrices once at scene.render's size with `samples` per
    // pixel (4, what the golden images were made with, unless a test asks otherwise), drawn as
    // `draw` says, from the scene's camera.
    ImageRgba render(const Stage& stage, const Scene& scene, gpu::Skinning skinning, uint32_t samples = 4) {
        return renderView(stage, {uint32_t(scene.render.width), uint32_t(scene.render.height)}, skinning, samples,
                          draw, stageViewProjection(stage, scene));
    }

    // The same from `viewProj`, drawn with `options`; `stats`, when given, receives what the
    // frame drew.
    ImageRgba renderView(const Stage& stage, VkExtent2D size, gpu::Skinning skinning, uint32_t samples,
                         const gpu::DrawOptions& options, const glm::mat4& viewProj,
                         gpu::DrawStats* stats = nullptr) {
        return renderGeometry(stage, gpu::stageGeometry(stage), size, skinning, samples, options, viewProj, {}, stats);
    }

    // The same of `geometry` (the stage's, or built from it) posed by the stage's matrices, lit
    // by `lighting`.
    ImageRgba renderGeometry(const Stage& stage, gpu::Geometry geometry, VkExtent2D size, gpu::Skinning skinning,
                             uint32_t samples, const gpu::DrawOptions& options, const glm::mat4& viewProj,
                             const gpu::Lighting& lighting, gpu::DrawStats* stats = nullptr) {
        gpu::RendererOptions ro;
        ro.size = size;
        ro.samples = samples;
        ro.framesInFlight = 1;
        ro.draw = options;
        gpu::Renderer renderer = gpu::createRenderer(ctx, ro, std::move(geometry));
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, 0);
        if (skinning == gpu::Skinning::Static) {
            std::vector<glm::vec3> world(2 * size_t(renderer.worldVertexCount));
            const std::span<glm::vec3> all(world);
            app::skinOnCpu(renderer, {all.first(renderer.worldVertexCount), all.subspan(renderer.worldVertexCount)},
                           stage.matrices, nullptr);
            gpu::placeStatic(ctx, renderer, world);
        }
        if (skinning == gpu::Skinning::Cpu) {
            Result<gpu::CpuSkinTarget> target = gpu::cpuSkinTarget(renderer, slot);
            EXPECT_TRUE(target) << target.error();
            if (target) app::skinOnCpu(renderer, *target, stage.matrices, &pool);
        }
        const Status written = gpu::writeSegments(renderer, slot, stage.matrices);
        EXPECT_TRUE(written) << written.error();
        gpu::submitFrame(ctx, renderer, slot, skinning, gpu::makePushConstants(viewProj, lighting));
        gpu::acquireSlot(ctx, renderer, 0);
        const std::span<const uint8_t> pixels = gpu::readbackPixels(slot);
        ImageRgba image{size.width, size.height, {pixels.begin(), pixels.end()}};
        if (stats) *stats = gpu::drawStats(renderer, slot);
        gpu::destroyRenderer(ctx, renderer);
        return image;
    }

    gpu::Context ctx;
    ThreadPool pool{2};
    // The mesh as made, culled: what the golden images pin. Tests of levels of detail set it.
    gpu::DrawOptions draw = {.lod = 0};
};

// The default scene's plant as a field of `plants` on low rolling ground (0.2 m of relief) in a
// steady wind across it, drawn at `width` x `height`: the shadow tests' field.
inline Scene fieldOnGround(int plants, int width, int height) {
    Scene scene = defaultScene();
    scene.field.plants = plants;
    scene.render.width = width;
    scene.render.height = height;
    scene.ground.present = true;
    scene.ground.height = 0.2f;
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.4f);
    return scene;
}

}  // namespace frond::test
