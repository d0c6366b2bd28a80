// What a frame draws (engine/gpu/draw_list.h): culling never removes a visible pixel, a plant
// swinging in from beyond the frame's edge is drawn, the GPU's indirect lists draw what the
// CPU's direct draws do, and levels of detail stay close to the meshes as made. Validation
// and synchronization validation on, as in every GpuTest.
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/stage/stage.h"
#include "tests/gpu/gpu_test.h"

namespace frond::test {
namespace {

struct Frame {
    ImageRgba image;
    gpu::DrawStats stats;
};

class DrawLists : public GpuTest {
protected:
    // One frame of the stage's current matrices drawn with `d` from `viewProj`, one sample.
    Frame draw(const Stage& stage, const Scene& scene, gpu::Skinning skinning, const gpu::DrawOptions& d,
               const glm::mat4& viewProj) {
        Frame f;
        f.image = renderView(stage, {uint32_t(scene.render.width), uint32_t(scene.render.height)}, skinning, 1, d,
                             viewProj, &f.stats);
        return f;
    }

    // The field of `scene` after `seconds` of its wind.
    Stage fieldInWind(const Scene& scene, double seconds) {
        Stage stage = createStage(scene);
        EXPECT_TRUE(startMotion(stage, scene));
        advanceStage(stage, seconds, 1 << 20, &pool);
        return stage;
    }
};

Scene fieldScene(int plants, int width, int height) {
    Scene scene = defaultScene();
    scene.render.width = width;
    scene.render.height = height;
    scene.field.plants = plants;
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.4f);
    return scene;
}

gpu::DrawOptions options(int lod, bool cull, bool gpuLists) {
    gpu::DrawOptions d;
    d.lod = lod;
    d.cull = cull;
    d.gpuLists = gpuLists;
    return d;
}

// Pixels of `image` that are not the clear colour.
size_t drawnPixels(const ImageRgba& image) {
    size_t n = 0;
    const uint8_t* p = image.pixels.data();
    const uint8_t* c = image.pixels.data();  // the top-left corner: sky in every view here
    for (size_t i = 0; i < image.pixels.size(); i += 4)
        n += p[i] != c[0] || p[i + 1] != c[1] || p[i + 2] != c[2];
    return n;
}

// The frame's camera moved in clip space so that NDC x shifts by `dx` (an off-axis view).
glm::mat4 shifted(const glm::mat4& viewProj, float dx) {
    glm::mat4 shift(1.0f);
    shift[3][0] = dx;  // x_clip += dx * w
    return shift * viewProj;
}

// A field of 100 plants seen closely from one side: most plants are outside the frame.
TEST_F(DrawLists, CullingRemovesNoVisiblePixel) {
    const Scene scene = fieldScene(100, 320, 240);
    const Stage stage = fieldInWind(scene, 1.0);
    const glm::mat4 viewProj = shifted(glm::scale(glm::mat4(1.0f), glm::vec3(4.0f, 4.0f, 1.0f)) *
                                           stageViewProjection(stage, scene), 3.0f);
    for (gpu::Skinning skinning : {gpu::Skinning::Gpu, gpu::Skinning::Cpu}) {
        SCOPED_TRACE(gpu::skinningName(skinning));
        const Frame all = draw(stage, scene, skinning, options(0, false, false), viewProj);
        const Frame culled = draw(stage, scene, skinning, options(0, true, false), viewProj);
        EXPECT_EQ(all.stats.plants, 100u);
        EXPECT_LT(culled.stats.plants, 70u) << "the view should leave many plants out";
        EXPECT_GT(culled.stats.plants, 0u);
        EXPECT_GT(drawnPixels(culled.image), size_t(1000)) << "nothing of the field in view";
        const ImageDiff diff = compareImages(all.image, culled.image, 0);
        EXPECT_EQ(diff.differingFraction, 0.0) << "a culled plant would have drawn pixels (max difference "
                                               << diff.maxDifference << ")";
    }
}

// The plant at rest lies wholly beyond the frame's right edge (it draws nothing); the wind bends
// it leftward into view. Culling on its rest bounds would leave it out; the every-pose sphere
// keeps it, on the GPU's lists and the CPU's alike.
TEST_F(DrawLists, PlantSwingingInAtTheEdgeIsNeverCulled) {
    Scene scene = fieldScene(1, 160, 120);
    Stage stage = createStage(scene);
    glm::mat4 viewProj = stageViewProjection(stage, scene);
    // Screen-left in the world, level: the wind's direction.
    const glm::vec3 right = glm::normalize(glm::vec3(viewProj[0][0], 0.0f, viewProj[2][0]));
    // Shift the view until the rest mesh's leftmost point is just past the right edge.
    float minX = 1e30f;
    for (const glm::vec3& p : stage.variants[0].mesh.positions) {
        const glm::vec4 c = viewProj * glm::vec4(p, 1.0f);
        minX = std::min(minX, c.x / c.w);
    }
    viewProj = shifted(viewProj, 1.01f - minX);
    EXPECT_EQ(drawnPixels(draw(stage, scene, gpu::Skinning::Gpu, options(0, false, false), viewProj).image), 0u)
        << "at rest the plant must be out of view, or the test shows nothing";

    scene.wind.vector = -3.0f * right;
    ASSERT_TRUE(startMotion(stage, scene));
    int framesInView = 0;
    for (int f = 0; f < 12; ++f) {
        advanceStage(stage, 0.2, 1 << 20, &pool);
        for (bool gpuLists : {true, false}) {
            const Frame all = draw(stage, scene, gpu::Skinning::Gpu, options(gpu::kLodAuto, false, gpuLists), viewProj);
            const Frame culled = draw(stage, scene, gpu::Skinning::Gpu, options(gpu::kLodAuto, true, gpuLists), viewProj);
            EXPECT_EQ(compareImages(all.image, culled.image, 0).differingFraction, 0.0)
                << "frame " << f << (gpuLists ? " (GPU lists)" : " (CPU lists)");
            EXPECT_EQ(culled.stats.plants, 1u) << "frame " << f;
            framesInView += gpuLists && drawnPixels(all.image) > 0;
        }
    }
    EXPECT_GT(framesInView, 0) << "the wind never brought the plant into view";
}

// The compute pass's lists and indirect draws against the CPU's choice drawn directly.
TEST_F(DrawLists, IndirectDrawsMatchDirectDraws) {
    const Scene scene = fieldScene(100, 320, 240);
    const Stage stage = fieldInWind(scene, 1.5);
    const glm::mat4 viewProj = shifted(glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 2.0f, 1.0f)) *
                                           stageViewProjection(stage, scene), 1.5f);
    for (int lod : {gpu::kLodAuto, 0, 3}) {
        SCOPED_TRACE(lod);
        const Frame direct = draw(stage, scene, gpu::Skinning::Gpu, options(lod, true, false), viewProj);
        const Frame indirect = draw(stage, scene, gpu::Skinning::Gpu, options(lod, true, true), viewProj);
        EXPECT_EQ(direct.stats.plants, indirect.stats.plants);
        EXPECT_EQ(direct.stats.triangles, indirect.stats.triangles);
        EXPECT_LT(indirect.stats.plants, 100u) << "the shifted view should cull some plants";
        // Plants are listed in another order on the device (atomics); where two surfaces meet at
        // one depth the later wins, so a few pixels may differ. None may differ by much.
        const ImageDiff diff = compareImages(direct.image, indirect.image, 8);
        EXPECT_LE(diff.differingFraction, 1e-4) << diff.differingFraction * 100 << "% differ";
        std::printf("indirect against direct, lod %d: %.4f%% of pixels differ by more than 8, %.4f%% at all\n", lod,
                    diff.differingFraction * 100, compareImages(direct.image, indirect.image, 0).differingFraction * 100);
    }
}

// A camera that dollies out, then drifts back and forth by 3% where a plant changed level: the levels coarsen steadily on
// the way out (the triangles drawn never rise), and the drift flips no plant back and forth
// (they never rise either).
// The device's choice (cull.comp, its level state carried across frames) stays the CPU's
// every frame.
TEST_F(DrawLists, SlowCameraMovesChangeLevelsWithoutFlicker) {
    const Scene scene = fieldScene(100, 320, 180);
    Stage stage = createStage(scene);
    updateMatrices(stage);
    const float aspect = 320.0f / 180.0f;
    const Camera start = frameBounds(stage.bounds, scene.camera, aspect);
    gpu::RendererOptions ro;
    ro.size = {320, 180};
    ro.samples = 1;
    ro.framesInFlight = 1;
    ro.readback = false;
    std::vector<gpu::Renderer> renderers;
    for (bool gpuLists : {true, false}) {
        ro.draw = options(gpu::kLodAuto, false, gpuLists);  // culling off: levels alone
        renderers.push_back(gpu::createRenderer(ctx, ro, gpu::stageGeometry(stage)));
    }
    auto frame = [&](float distance) {
        Camera c = start;
        c.distance = distance;
        const gpu::PushConstants constants = gpu::makePushConstants(viewProjection(c, aspect));
        gpu::DrawStats stats[2];
        for (size_t i = 0; i < 2; ++i) {
            gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderers[i], 0);
            EXPECT_TRUE(gpu::writeSegments(renderers[i], slot, stage.matrices));
            gpu::submitFrame(ctx, renderers[i], slot, gpu::Skinning::Gpu, constants);
            stats[i] = gpu::drawStats(renderers[i], gpu::acquireSlot(ctx, renderers[i], 0));
        }
        EXPECT_EQ(stats[0].triangles, stats[1].triangles) << "at distance " << distance;
        EXPECT_EQ(stats[0].plants, stats[1].plants) << "at distance " << distance;
        return stats[0].triangles;
    };
    float distance = 0.3f * start.distance;
    uint64_t last = frame(distance), first = last;
    float switched = 0.0f;  // the last distance at which some plant coarsened
    for (int f = 0; f < 40; ++f) {
        distance *= 1.04f;
        const uint64_t t = frame(distance);
        EXPECT_LE(t, last) << "moving away drew more triangles at frame " << f;
        if (t < last) switched = distance;
        last = t;
    }
    EXPECT_LT(last, first / 2) << "the dolly should have coarsened the field";
    ASSERT_GT(switched, 0.0f);
    // Back to where a plant last coarsened, then drifting 3% either way across that point:
    // without hysteresis it would refine each time the drift comes closer and coarsen again as
    // it goes back, so the triangles would rise and fall. With it, once coarse it stays so
    // (refining takes 1 / 0.7 times closer).
    last = frame(switched);
    for (int f = 0; f < 30; ++f) {
        const uint64_t t = frame(switched / 1.02f * (1.0f + 0.03f * std::sin(0.7f * float(f))));
        EXPECT_LE(t, last) << "a 3% drift refined a plant back at frame " << f;
        last = t;
    }
    for (gpu::Renderer& r : renderers) gpu::destroyRenderer(ctx, r);
}

// Quality, with the bound fixed before the first image was looked at: a 100-plant field at
// 640x360, one sample, with LOD auto differs from LOD off in at most 2% of pixels (any channel
// by more than 8), on both paths; and auto draws fewer triangles.
TEST_F(DrawLists, LodAutoStaysCloseToTheMeshesAsMade) {
    const Scene scene = fieldScene(100, 640, 360);
    const Stage stage = fieldInWind(scene, 1.5);
    const glm::mat4 viewProj = stageViewProjection(stage, scene);
    for (gpu::Skinning skinning : {gpu::Skinning::Gpu, gpu::Skinning::Cpu}) {
        SCOPED_TRACE(gpu::skinningName(skinning));
        const Frame off = draw(stage, scene, skinning, options(0, true, true), viewProj);
        const Frame automatic = draw(stage, scene, skinning, options(gpu::kLodAuto, true, true), viewProj);
        EXPECT_LT(automatic.stats.triangles, off.stats.triangles / 2);
        const ImageDiff diff = compareImages(off.image, automatic.image, 8);
        EXPECT_LE(diff.differingFraction, 0.02) << diff.differingFraction * 100 << "% of pixels differ";
        std::printf("LOD auto against off, %s path: %.3f%% of pixels differ, %llu of %llu triangles drawn\n",
                    gpu::skinningName(skinning), diff.differingFraction * 100,
                    (unsigned long long)automatic.stats.triangles, (unsigned long long)off.stats.triangles);
    }
}

}  // namespace
}  // namespace frond::test
