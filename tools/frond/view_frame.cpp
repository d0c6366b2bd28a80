// One frame of frond view. The renderer's frame slot owns the command buffer, the fence and
// the memory the CPU writes (segment matrices or skinned vertices), so waiting for the slot is
// what makes those writes safe; the swapchain adds an "acquired" semaphore per slot and a
// "finished" semaphore per image. The scene is drawn with the renderer's dynamic rendering,
// resolved into the swapchain image, then the panel is drawn over it in the swapchain's
// classic overlay pass (Dear ImGui 1.86 needs a VkRenderPass), which ends in PRESENT_SRC.
// The pose comes from the stage's motion model (startMotion, advanceStage) in updatePose.
#include <algorithm>
#include <chrono>
#include <cstdio>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "engine/io/image.h"
#include "engine/stage/geometry.h"
#include "view_state.h"

namespace frond::cli {

namespace {

using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

// Exponential smoothing over about 20 frames, so the panel's figures can be read.
void smooth(double& average, double sample) {
    average = average <= 0.0 ? sample : average + (sample - average) * 0.05;
}

std::string screenshotName(const ViewerState& st) {
    if (!st.screenshotPath.empty()) return st.screenshotPath;
    char name[48];
    std::snprintf(name, sizeof(name), "frond_view_%06llu.png", static_cast<unsigned long long>(st.frame - 1));  // the frame just drawn
    return name;
}

// Reads the copied image (swapchain format, B8G8R8A8 or R8G8B8A8) into RGBA and writes it.
void saveScreenshot(ViewerState& st, const gpu::Buffer& buffer, VkExtent2D extent) {
    ImageRgba image{extent.width, extent.height, {}};
    const auto* src = static_cast<const uint8_t*>(buffer.mapped);
    image.pixels.assign(src, src + size_t(extent.width) * extent.height * 4);
    const bool bgra = st.swapchain.format == VK_FORMAT_B8G8R8A8_UNORM;
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        if (bgra) std::swap(image.pixels[i], image.pixels[i + 2]);
        image.pixels[i + 3] = 255;  // presentation ignores alpha; a PNG should not
    }
    const std::string path = screenshotName(st);
    Result<bool> ok = writePng(path, image);
    st.message = ok ? "screenshot " + path : ok.error();
    if (!ok) st.failed = true;
    std::fprintf(ok ? stdout : stderr, "frond view: %s\n", st.message.c_str());
}

void recordFrame(ViewerState& st, gpu::FrameSlot& slot, uint32_t image, const gpu::Buffer* copy) {
    VkCommandBuffer cmd = slot.cmd;
    VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    gpu::writeTimestamp(cmd, st.renderer, slot, false);

    // The acquire semaphore is waited at colour output; this barrier chains to that wait.
    const VkPipelineStageFlags2 colorStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    gpu::imageBarrier(cmd, st.swapchain.images[image], VK_IMAGE_ASPECT_COLOR_BIT,
                      VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                      colorStage, 0, colorStage, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    const VkExtent2D extent = st.swapchain.extent;
    gpu::beginSlotRendering(cmd, st.renderer, slot, st.swapchain.views[image], extent);
    const glm::mat4 viewProj = viewProjection(st.camera, aspectRatio(st));
    gpu::recordDraws(cmd, st.renderer, slot, st.skinning, gpu::makePushConstants(viewProj));
    vkCmdEndRendering(cmd);

    VkRenderPassBeginInfo pass = {VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    pass.renderPass = st.swapchain.overlayPass;
    pass.framebuffer = st.swapchain.framebuffers[image];
    pass.renderArea = {{0, 0}, extent};
    vkCmdBeginRenderPass(cmd, &pass, VK_SUBPASS_CONTENTS_INLINE);
    recordViewUi(cmd);
    vkCmdEndRenderPass(cmd);
    if (copy) gpu::recordSwapchainCopy(cmd, st.swapchain, image, *copy);
    gpu::writeTimestamp(cmd, st.renderer, slot, true);
    VK_CHECK(vkEndCommandBuffer(cmd));
}

void submitFrame(ViewerState& st, gpu::FrameSlot& slot, uint32_t slotIndex, uint32_t image) {
    VkSemaphoreSubmitInfo wait = {VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = st.swapchain.imageAcquired[slotIndex];
    wait.stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSemaphoreSubmitInfo signal = {VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = st.swapchain.renderFinished[image];
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cmdInfo = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmdInfo.commandBuffer = slot.cmd;
    VkSubmitInfo2 submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = 1;
    submit.pWaitSemaphoreInfos = &wait;
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmdInfo;
    submit.signalSemaphoreInfoCount = 1;
    submit.pSignalSemaphoreInfos = &signal;
    VK_CHECK(vkQueueSubmit2(st.ctx->queue, 1, &submit, slot.fence));
    slot.pending = true;
    st.slotSubmitted[slotIndex] = true;
}

// The CPU's part of the frame: the pose (unless paused) and what the GPU reads of it.
void updateSlot(ViewerState& st, gpu::FrameSlot& slot, double frameSeconds) {
    const auto t0 = Clock::now();
    if (!st.paused || st.stepOnce) {
        // A step advances one frame at the simulation's own rate, whatever the frame rate.
        updatePose(st, st.stepOnce ? 1.0 / 60.0 : std::min(frameSeconds, 0.1));
        st.stepOnce = false;
    }
    const auto t1 = Clock::now();
    if (st.skinning == gpu::Skinning::Cpu)
        gpu::skinOnCpu(st.renderer, slot, st.stage.matrices, &st.pool);
    else
        gpu::writeSegments(st.renderer, slot, st.stage.matrices);
    const auto t2 = Clock::now();
    smooth(st.timings.simMs, msBetween(t0, t1));
    smooth(st.timings.skinMs, msBetween(t1, t2));
}

}  // namespace

void stopViewSim(ViewerState& st) {
    // resegmentStage and updateMatrices read the motion's per-plant rotations while it is
    // active; they must not see states sized for the old skeleton.
    st.stage.motion.active = false;
    st.stage.motion.sims.clear();
}

void createViewSim(ViewerState& st) {
    st.sim.error.clear();
    Scene scene = st.scene;
    scene.motion = st.sim.def;
    scene.wind = viewWindDef(st);
    if (std::optional<Error> bad = validateWindDef(scene.wind)) {
        st.sim.error = bad->message;
        return;
    }
    Result<bool> started = startMotion(st.stage, scene);
    if (!started) {
        stopViewSim(st);
        st.sim.error = started.error();
    }
}

void updatePose(ViewerState& st, double frameSeconds) {
    st.poseTime += frameSeconds;
    if (!st.stage.motion.active) {
        // No motion model (see sim.error): the deterministic swaying test pose.
        PoseDef pose = st.scene.pose;
        pose.kind = PoseKind::Sway;
        poseStage(st.stage, pose, st.poseTime);
        return;
    }
    advanceStage(st.stage, frameSeconds, 16, &st.pool);
    st.sim.modes = stageModes(st.stage);
    st.sim.currentWind = st.stage.motion.wind;
}

float aspectRatio(const ViewerState& st) {
    const VkExtent2D e = st.swapchain.extent;
    return e.height == 0 ? 1.0f : float(e.width) / float(e.height);
}

void updateSwapchain(ViewerState& st) {
    int width = 0, height = 0;
    glfwGetFramebufferSize(st.window, &width, &height);
    st.framebufferResized = false;
    if (width == 0 || height == 0) return;  // minimised: the loop waits for events
    const VkExtent2D before = st.swapchain.extent;
    gpu::recreateSwapchain(*st.ctx, st.swapchain, {uint32_t(width), uint32_t(height)});
    const VkExtent2D after = st.swapchain.extent;
    if (after.width && (after.width != before.width || after.height != before.height))
        gpu::resizeRenderer(*st.ctx, st.renderer, after);
}

void createViewRenderer(ViewerState& st) {
    gpu::RendererOptions options;
    options.size = st.swapchain.extent;
    options.colorFormat = st.swapchain.format;
    options.offscreen = false;
    options.readback = false;
    options.cpuPath = true;  // the panel switches paths without re-creating the renderer
    st.renderer = gpu::createRenderer(*st.ctx, options, stageGeometry(st.stage));
    st.slotSubmitted.assign(st.renderer.slots.size(), false);
}

void applyChanges(ViewerState& st) {
    ViewChanges& c = st.changes;
    if (!c.segments && !c.plants && !c.rigidity) return;
    if (c.segments || c.plants) {
        gpu::destroyRenderer(*st.ctx, st.renderer);  // waits; it reads the stage's meshes
        stopViewSim(st);
        if (c.plants) {
            st.scene.field.plants = c.plants;
            // A model is read once: the new field shares it.
            std::shared_ptr<const ModelMesh> model = st.stage.variants[0].model;
            st.stage = model ? createModelStage(st.scene, std::move(model)) : createStage(st.scene);
            reframe(st);
        }
        if (c.segments) {
            st.scene.segments = c.segments;
            resegmentStage(st.stage, c.segments);  // re-tags: the renderer's tags are stale
        }
        createViewRenderer(st);
    }
    createViewSim(st);
    c = ViewChanges{};
}

bool drawFrame(ViewerState& st) {
    if (!st.swapchain.swapchain) {
        updateSwapchain(st);
        if (!st.swapchain.swapchain) return false;
    }
    const uint32_t slotIndex = uint32_t(st.frame % st.renderer.slots.size());
    gpu::FrameSlot& slot = gpu::acquireSlot(*st.ctx, st.renderer, slotIndex);
    if (st.slotSubmitted[slotIndex]) {
        const double gpuMs = gpu::gpuMilliseconds(*st.ctx, st.renderer, slotIndex);
        if (gpuMs >= 0.0) smooth(st.timings.gpuMs, gpuMs);
    }
    uint32_t image = 0;
    const gpu::SwapchainStatus acquired = gpu::acquireSwapchainImage(*st.ctx, st.swapchain, slotIndex, image);
    if (acquired == gpu::SwapchainStatus::OutOfDate) {
        updateSwapchain(st);
        return false;
    }
    const auto now = Clock::now();
    const double frameMs = st.frame == 0 ? 0.0 : msBetween(st.lastFrame, now);
    st.lastFrame = now;
    if (frameMs > 0.0) smooth(st.timings.frameMs, frameMs);
    updateSlot(st, slot, frameMs * 1e-3);

    gpu::Buffer copy;
    const bool screenshot = st.screenshotRequested && st.swapchain.transferSource;
    if (st.screenshotRequested && !screenshot) {
        st.message = "screenshots need swapchain images that can be copied from";
        st.failed = true;
    }
    st.screenshotRequested = false;
    const VkExtent2D extent = st.swapchain.extent;
    if (screenshot)
        copy = gpu::createBuffer(*st.ctx, VkDeviceSize(extent.width) * extent.height * 4,
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUse::Readback);
    recordFrame(st, slot, image, screenshot ? &copy : nullptr);
    submitFrame(st, slot, slotIndex, image);
    const gpu::SwapchainStatus presented = gpu::presentSwapchainImage(*st.ctx, st.swapchain, image);
    ++st.frame;
    if (screenshot) {
        gpu::acquireSlot(*st.ctx, st.renderer, slotIndex);  // waits for the copy
        saveScreenshot(st, copy, extent);
        gpu::destroyBuffer(*st.ctx, copy);
    }
    if (acquired == gpu::SwapchainStatus::Suboptimal || presented != gpu::SwapchainStatus::Ok ||
        st.framebufferResized)
        updateSwapchain(st);
    return true;
}

}  // namespace frond::cli
