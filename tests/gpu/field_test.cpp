#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>

#include "gpu_test.h"

// Counts operator new on threads that asked to be counted: the frame loop of the GPU path must
// not allocate. (The Vulkan driver's own threads are not counted; frond's code is.)
namespace {
thread_local bool countAllocations = false;
std::atomic<int> allocations{0};
}  // namespace

// AddressSanitizer replaces operator new itself; the allocation test is for the plain builds
// (tools/test runs the rendering tests in Release).
#ifndef __SANITIZE_ADDRESS__
#define FROND_COUNT_ALLOCATIONS 1
// Only the throwing forms are replaced; libstdc++'s other forms of new call these, and its
// default operator delete frees what malloc returned.
void* operator new(size_t size) {
    if (countAllocations) allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(size ? size : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](size_t size) { return operator new(size); }
#endif

namespace frond::test {
namespace {

constexpr int kChannelTolerance = 8;
constexpr double kDifferingPixelsTolerance = 0.005;

Scene fieldScene(int plants) {
    Scene scene = defaultScene();
    scene.render.width = 320;
    scene.render.height = 240;
    scene.field.plants = plants;
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.4f);
    return scene;
}

TEST_F(GpuTest, FieldOfHundredPlantsLooksTheSameSkinnedOnGpuAndCpu) {
    const Scene scene = fieldScene(100);
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 1.5, 1 << 20, &pool);  // well into the wind's bend
    const ImageRgba gpuImage = render(stage, scene, gpu::Skinning::Gpu);
    const ImageRgba cpuImage = render(stage, scene, gpu::Skinning::Cpu);
    const ImageDiff diff = compareImages(gpuImage, cpuImage, kChannelTolerance);
    EXPECT_LE(diff.differingFraction, kDifferingPixelsTolerance)
        << diff.differingFraction * 100 << "% of pixels differ (max " << diff.maxDifference << ")";
    // And the bend is real: the field at rest looks different.
    Stage rest = createStage(scene);
    const ImageRgba restImage = render(rest, scene, gpu::Skinning::Gpu);
    EXPECT_GT(compareImages(gpuImage, restImage, kChannelTolerance).differingFraction, 0.01);
}

TEST(Field, PlantsOfOneVariantDoNotShareOnePose) {
    const Scene scene = fieldScene(100);
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 2.0, 1 << 20);
    // Find two plants of the same mesh variant; the gust front and their own turns must give
    // them different local rotations somewhere along their chains.
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        for (size_t j = i + 1; j < stage.plants.size(); ++j) {
            if (stage.plants[i].variant != stage.plants[j].variant) continue;
            const auto& a = stage.motion.sims[i].local;
            const auto& b = stage.motion.sims[j].local;
            float largest = 0.0f;
            for (size_t s = 0; s < a.size(); ++s)
                largest = std::max(largest, glm::length(glm::vec4(a[s].x - b[s].x, a[s].y - b[s].y,
                                                                    a[s].z - b[s].z, a[s].w - b[s].w)));
            EXPECT_GT(largest, 1e-3f) << "plants " << i << " and " << j << " move in lockstep";
        }
    }
}

TEST(Field, ThreadedStepIsIdenticalToSingleThreaded) {
    const Scene scene = fieldScene(20);
    Stage one = createStage(scene), many = createStage(scene);
    ASSERT_TRUE(startMotion(one, scene));
    ASSERT_TRUE(startMotion(many, scene));
    ThreadPool pool(2);
    advanceStage(one, 1.0, 1 << 20);
    advanceStage(many, 1.0, 1 << 20, &pool);
    ASSERT_EQ(one.matrices.size(), many.matrices.size());
    EXPECT_EQ(std::memcmp(one.matrices.data(), many.matrices.data(),
                          one.matrices.size() * sizeof(SegmentMatrix)), 0);
}

#ifdef FROND_COUNT_ALLOCATIONS
// frond's side of a GPU-path frame (stepping every plant, its matrices, the upload into the
// mapped buffer, and recording the frame) must not allocate. The Vulkan calls in between are
// the driver's and the validation layer's, which allocates on nearly every call, so counting
// stops around them; the calls themselves are the same as in the validated tests above.
TEST_F(GpuTest, GpuPathFrameWorkDoesNotAllocate) {
    const Scene scene = fieldScene(10);
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    gpu::RendererOptions options;
    options.size = {64, 48};
    options.readback = false;
    options.cpuPath = false;
    gpu::Renderer renderer = gpu::createRenderer(ctx, options, gpu::stageGeometry(stage));
    auto counted = [](auto&& work) {
        countAllocations = true;
        work();
        countAllocations = false;
    };
    auto frame = [&](uint32_t f) {
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, f);
        gpu::PushConstants constants;
        counted([&] {
            advanceStage(stage, 1.0 / 60.0, 16, &pool);
            gpu::writeSegments(renderer, slot, stage.matrices);
            constants = gpu::makePushConstants(stageViewProjection(stage, scene));
        });
        gpu::submitFrame(ctx, renderer, slot, gpu::Skinning::Gpu, constants);
    };
    for (uint32_t f = 0; f < 4; ++f) frame(f);  // warm-up: first use of every slot
    allocations = 0;
    for (uint32_t f = 4; f < 24; ++f) frame(f);
    EXPECT_EQ(allocations.load(), 0) << "the GPU path's frame work allocated on the heap";
    gpu::destroyRenderer(ctx, renderer);
}
#endif

}  // namespace
}  // namespace frond::test
