#include "engine/gpu/window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include "engine/gpu/scenery.h"

namespace frond::gpu {

std::vector<const char*> windowInstanceExtensions() {
    uint32_t count = 0;
    const char** required = glfwGetRequiredInstanceExtensions(&count);
    return required ? std::vector<const char*>(required, required + count) : std::vector<const char*>{};
}

Result<VkSurfaceKHR> createWindowSurface(const Context& ctx, GLFWwindow* window) {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    if (VkResult r = glfwCreateWindowSurface(ctx.instance, window, nullptr, &surface); r != VK_SUCCESS)
        return Error{std::string("cannot create a Vulkan surface for the window (") + vkResultName(r) + ")"};
    return surface;
}

void destroyWindowSurface(const Context& ctx, VkSurfaceKHR surface) {
    if (surface) vkDestroySurfaceKHR(ctx.instance, surface, nullptr);
}

namespace {

void checkImgui(VkResult result) {
    if (result != VK_SUCCESS) vkCheckFailed("Dear ImGui's Vulkan backend", __FILE__, __LINE__, result);
}

void uploadFonts(const Context& ctx) {
    VkCommandPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    VkCommandPool pool;
    VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &pool));
    submitOnce(ctx, pool, [](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    vkDestroyCommandPool(ctx.device, pool, nullptr);
}

}  // namespace

// The backend's vertex buffers are a ring of ImageCount entries advanced once per recorded
// frame; one more entry than frames in flight means it never rewrites a buffer a pending frame
// reads.
Overlay createOverlay(const Context& ctx, const Swapchain& swapchain, uint32_t frames) {
    Overlay overlay;
    VkDescriptorPoolSize size = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8};
    VkDescriptorPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    poolInfo.maxSets = 8;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &size;
    VK_CHECK(vkCreateDescriptorPool(ctx.device, &poolInfo, nullptr, &overlay.pool));
    ImGui_ImplVulkan_InitInfo info = {};
    info.Instance = ctx.instance;
    info.PhysicalDevice = ctx.physicalDevice;
    info.Device = ctx.device;
    info.QueueFamily = ctx.queueFamily;
    info.Queue = ctx.queue;
    info.DescriptorPool = overlay.pool;
    info.Subpass = 0;
    info.MinImageCount = 2;
    info.ImageCount = frames + 1;
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkImgui;
    ImGui_ImplVulkan_Init(&info, swapchain.overlayPass);
    uploadFonts(ctx);
    return overlay;
}

void destroyOverlay(const Context& ctx, Overlay& overlay) {
    VK_CHECK(vkDeviceWaitIdle(ctx.device));
    ImGui_ImplVulkan_Shutdown();
    vkDestroyDescriptorPool(ctx.device, overlay.pool, nullptr);
    overlay = Overlay{};
}

void beginOverlayFrame() { ImGui_ImplVulkan_NewFrame(); }

namespace {

void recordSwapchainFrame(Renderer& r, FrameSlot& slot, const Swapchain& swapchain, uint32_t image,
                          Skinning skinning, const PushConstants& constants, const Overlay* overlay,
                          const Buffer* copy) {
    VkCommandBuffer cmd = beginFrameCommands(r, slot);
    prepareDraws(cmd, r, slot, skinning, constants, swapchain.extent.height);

    // The acquire semaphore is waited at colour output; this barrier chains to that wait.
    const VkPipelineStageFlags2 colorStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    imageBarrier(cmd, swapchain.images[image], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, colorStage, 0, colorStage,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    beginSlotRendering(cmd, r, slot, swapchain.views[image], swapchain.extent);
    recordDraws(cmd, r, slot, skinning, constants);
    recordScenery(cmd, r, slot, constants);
    vkCmdEndRendering(cmd);

    VkRenderPassBeginInfo pass = {VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    pass.renderPass = swapchain.overlayPass;
    pass.framebuffer = swapchain.framebuffers[image];
    pass.renderArea = {{0, 0}, swapchain.extent};
    vkCmdBeginRenderPass(cmd, &pass, VK_SUBPASS_CONTENTS_INLINE);
    if (overlay) ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
    if (copy) recordSwapchainCopy(cmd, swapchain, image, *copy);
    writeTimestamp(cmd, r, slot, Stamp::End);
    VK_CHECK(vkEndCommandBuffer(cmd));
}

}  // namespace

void submitSwapchainFrame(const Context& ctx, Renderer& r, FrameSlot& slot, uint32_t slotIndex,
                          const Swapchain& swapchain, uint32_t image, Skinning skinning,
                          const PushConstants& constants, const Overlay* overlay, const Buffer* copy) {
    recordSwapchainFrame(r, slot, swapchain, image, skinning, constants, overlay, copy);
    VkSemaphoreSubmitInfo wait = {VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = swapchain.imageAcquired[slotIndex];
    wait.stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSemaphoreSubmitInfo signal = {VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = swapchain.renderFinished[image];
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
    VK_CHECK(vkQueueSubmit2(ctx.queue, 1, &submit, slot.fence));
    slot.pending = true;
    slot.submitted = true;
}

}  // namespace frond::gpu
