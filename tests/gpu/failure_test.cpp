// engine/base/result.h's convention on the device: a Vulkan call that fails throws
// SystemFailure (the process lives on and the error names the call), and a caller's mistake
// (matrices that do not fit the renderer, the CPU path's target without its buffers) comes back
// as a Status or Result, the slot untouched.
#include <cstring>

#include "engine/base/failure.h"
#include "tests/gpu/gpu_test.h"

namespace frond::test {
namespace {

// A query the driver must refuse and validation allows: no device renders into a compressed
// 3D image, so VK_ERROR_FORMAT_NOT_SUPPORTED, an error code rather than undefined behaviour.
TEST_F(GpuTest, AFailedVulkanCallThrowsSystemFailureNamingTheCall) {
    try {
        gpu::imageFormatProperties(ctx, VK_FORMAT_BC1_RGB_UNORM_BLOCK, VK_IMAGE_TYPE_3D,
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
        FAIL() << "VK_CHECK let a failed call through";
    } catch (const SystemFailure& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("vkGetPhysicalDeviceImageFormatProperties"), std::string::npos) << what;
        EXPECT_NE(what.find("VK_ERROR_FORMAT_NOT_SUPPORTED"), std::string::npos) << what;
        EXPECT_NE(what.find("context.cpp"), std::string::npos) << what;
    }
    // The process and the device live on: the renderer's own target is there, and a frame renders.
    const VkImageFormatProperties rgba = gpu::imageFormatProperties(
        ctx, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_TYPE_2D, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
    EXPECT_GE(rgba.maxExtent.width, 4096u);  // Vulkan's required minimum of maxImageDimension2D
    Scene scene = defaultScene();
    Result<Stage> stage = buildStage(scene);
    ASSERT_TRUE(stage) << stage.error();
    const ImageRgba image = renderView(*stage, {64, 48}, gpu::Skinning::Gpu, 1, draw, stageViewProjection(*stage, scene));
    EXPECT_EQ(image.pixels.size(), size_t(64) * 48 * 4);
}

TEST_F(GpuTest, WrongMatrixCountIsAnErrorAndLeavesTheSlot) {
    Scene scene = defaultScene();
    Result<Stage> stage = buildStage(scene);
    ASSERT_TRUE(stage) << stage.error();
    gpu::RendererOptions ro;
    ro.size = {32, 32};
    ro.framesInFlight = 1;
    ro.cpuPath = false;
    gpu::Renderer renderer = gpu::createRenderer(ctx, ro, gpu::stageGeometry(*stage));
    gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, 0);
    ASSERT_TRUE(gpu::writeSegments(renderer, slot, stage->matrices));
    const std::vector<SegmentMatrix> before(gpu::segmentTarget(renderer, slot).begin(),
                                            gpu::segmentTarget(renderer, slot).end());

    std::vector<SegmentMatrix> longer(stage->matrices);
    longer.push_back(longer.back());
    const Status refused = gpu::writeSegments(renderer, slot, longer);
    EXPECT_FALSE(refused);
    const std::string counts = std::to_string(longer.size()) + " segment matrices for a renderer built for " +
                               std::to_string(stage->matrices.size());
    EXPECT_NE(refused.error().find(counts), std::string::npos) << refused.error();
    EXPECT_FALSE(gpu::writeSegments(renderer, slot, std::span(stage->matrices).first(1)));
    const std::span<SegmentMatrix> after = gpu::segmentTarget(renderer, slot);
    EXPECT_EQ(std::memcmp(after.data(), before.data(), before.size() * sizeof(SegmentMatrix)), 0);

    const Result<gpu::CpuSkinTarget> target = gpu::cpuSkinTarget(renderer, slot);
    EXPECT_FALSE(target);
    EXPECT_NE(target.error().find("cpuPath"), std::string::npos) << target.error();
    gpu::destroyRenderer(ctx, renderer);
}

}  // namespace
}  // namespace frond::test
