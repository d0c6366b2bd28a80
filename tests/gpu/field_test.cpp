#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>

#include "gpu_test.h"

// Counts operator new on threads that asked to be counted: frond's frame work must not allocate,
// on the frame thread or on the thread pool's workers. (The Vulkan driver's own threads, and
// the Vulkan calls, are not counted; frond's code is.)
namespace {
thread_local bool countAllocations = false;
std::atomic<int> allocations{0};
}  // namespace

// AddressSanitizer replaces operator new itself; the allocation test is for the plain builds
// (tools/test runs the rendering tests in Release).
#ifndef __SANITIZE_ADDRESS__
#define FROND_COUNT_ALLOCATIONS 1
// GCC sees malloc inside the replaced new and free inside the replaced delete, and warns that
// they pair across the replacement; they are this file's own pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
// Only the throwing forms of new are replaced (libstdc++'s other forms call these); the deletes
// that pair with them free what malloc returned.
void* operator new(size_t size) {
    if (countAllocations) allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(size ? size : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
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
    syncPlantStates(stage);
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
    for (SimPath path : {SimPath::Scalar, SimPath::Batched}) {
        Scene scene = fieldScene(37);  // batches of 16, some partly filled, over 8 variants
        scene.sim = path;
        Stage one = createStage(scene), many = createStage(scene);
        ASSERT_TRUE(startMotion(one, scene));
        ASSERT_TRUE(startMotion(many, scene));
        ThreadPool pool(2);
        advanceStage(one, 1.0, 1 << 20);
        advanceStage(many, 1.0, 1 << 20, &pool);
        ASSERT_EQ(one.matrices.size(), many.matrices.size());
        EXPECT_EQ(std::memcmp(one.matrices.data(), many.matrices.data(),
                              one.matrices.size() * sizeof(SegmentMatrix)), 0)
            << simPathName(path);
    }
}

#ifdef FROND_COUNT_ALLOCATIONS
// frond's side of a frame as the frame player does it (app::advanceFrame: the motion model's
// steps, the segment matrices, and the upload into the mapped buffer or the CPU skinning into
// it) must not allocate on any of frond's threads: the frame thread and every worker of the
// pool, which count from the first frame on. The Vulkan calls in between are the driver's and
// the validation layer's, which allocate on nearly every call, so counting on the frame thread
// stops around them; the calls themselves are those of the validated tests above.
struct AllocationCase {
    const char* name;
    gpu::Skinning skinning;
    const char* model;  // under tests/data/external; null: a field of generated plants
    int segments;       // per part
    SimPath sim = SimPath::Batched;  // Compute: the compute pass steps, the CPU writes winds
};

class FrameWorkAllocations : public GpuTest, public ::testing::WithParamInterface<AllocationCase> {};

TEST_P(FrameWorkAllocations, NoHeapAllocationOnAnyFrondThread) {
    const AllocationCase c = GetParam();
    Scene scene = fieldScene(c.model ? 2 : 10);
    scene.segments = c.segments;
    scene.sim = c.sim;
    if (c.model) scene.model.file = std::string(FROND_EXTERNAL_MODELS_DIR) + "/" + c.model;
    Result<app::Player> player = app::createPlayer(scene, c.skinning);
    ASSERT_TRUE(player) << player.error();
    if (c.model) {  // the point of this case: a skeleton past skin.cpp's old 2,048-segment stack
        const size_t perPlant = player->stage.matrices.size() / player->stage.plants.size();
        ASSERT_GT(perPlant, 2048u);
    }
    gpu::RendererOptions options;
    options.size = {64, 48};
    options.readback = false;
    gpu::Renderer renderer = app::createPlayerRenderer(ctx, *player, options);
    // Every worker of the pool counts from now on.
    auto markWorkers = [](size_t thread) { if (thread > 0) countAllocations = true; };
    pool.onEveryThread(markWorkers);
    const gpu::PushConstants constants = gpu::makePushConstants(stageViewProjection(player->stage, scene));
    int steps = 0;
    auto frame = [&](uint32_t f) {
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, f);
        countAllocations = true;
        steps += app::advanceFrame(*player, renderer, slot, 1.0 / 60.0, &pool).steps;
        countAllocations = false;
        gpu::submitFrame(ctx, renderer, slot, c.skinning, constants);
    };
    for (uint32_t f = 0; f < 4; ++f) frame(f);  // warm-up: first use of every slot
    allocations = 0;
    steps = 0;
    for (uint32_t f = 4; f < 24; ++f) frame(f);
    auto unmark = [](size_t) { countAllocations = false; };
    pool.onEveryThread(unmark);
    EXPECT_GT(steps, 0) << "the motion model did not run, so nothing was measured";
    EXPECT_EQ(allocations.load(), 0) << "frond's frame work allocated on the heap";
    gpu::destroyRenderer(ctx, renderer);
}

INSTANTIATE_TEST_SUITE_P(
    Paths, FrameWorkAllocations,
    ::testing::Values(AllocationCase{"GpuPathField", gpu::Skinning::Gpu, nullptr, 20},
                      AllocationCase{"ComputeSimField", gpu::Skinning::Gpu, nullptr, 20, SimPath::Compute},
                      AllocationCase{"CpuPathField", gpu::Skinning::Cpu, nullptr, 20},
                      AllocationCase{"GpuPathModelOver2048Segments", gpu::Skinning::Gpu,
                                     "kenney_grass/grass.glb", 256},
                      AllocationCase{"CpuPathModelOver2048Segments", gpu::Skinning::Cpu,
                                     "kenney_grass/grass.glb", 256},
                      AllocationCase{"ScalarSimGpuPathField", gpu::Skinning::Gpu, nullptr, 20, SimPath::Scalar},
                      AllocationCase{"ScalarSimCpuPathField", gpu::Skinning::Cpu, nullptr, 20, SimPath::Scalar}),
    [](const ::testing::TestParamInfo<AllocationCase>& p) { return std::string(p.param.name); });
#endif

}  // namespace
}  // namespace frond::test
