// A Vulkan device with the validation layer on for every rendering test; any warning or error
// the layer reports fails the test. And one helper: render a stage once and read it back.
#pragma once

#include <gtest/gtest.h>

#include "engine/gpu/renderer.h"
#include "engine/io/image.h"
#include "engine/stage/stage.h"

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

    // Renders the stage's current matrices once at scene.render's size.
    ImageRgba render(const Stage& stage, const Scene& scene, gpu::Skinning skinning) {
        const gpu::Geometry geometry = {stage.mesh.positions, stage.mesh.normals, stage.tags,
                                        stage.colors, stage.mesh.indices,
                                        uint32_t(stage.matrices.size())};
        gpu::RendererOptions options;
        options.size = {uint32_t(scene.render.width), uint32_t(scene.render.height)};
        options.skinning = skinning;
        options.framesInFlight = 1;
        gpu::Renderer renderer = gpu::createRenderer(ctx, options, geometry);
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, 0);
        if (skinning == gpu::Skinning::Cpu) gpu::skinOnCpu(renderer, slot, geometry, stage.matrices);
        else gpu::writeSegments(renderer, slot, stage.matrices);
        gpu::submitFrame(ctx, renderer, slot, gpu::makePushConstants(stageViewProjection(stage, scene)));
        gpu::acquireSlot(ctx, renderer, 0);
        const std::span<const uint8_t> pixels = gpu::readbackPixels(slot);
        ImageRgba image{options.size.width, options.size.height, {pixels.begin(), pixels.end()}};
        gpu::destroyRenderer(ctx, renderer);
        return image;
    }

    gpu::Context ctx;
};

}  // namespace frond::test
