#include "engine/gpu/swapchain.h"

#include <algorithm>

namespace frond::gpu {

namespace {

VkSemaphore createSemaphore(const Context& ctx) {
    VkSemaphoreCreateInfo info = {VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore semaphore;
    VK_CHECK(vkCreateSemaphore(ctx.device, &info, nullptr, &semaphore));
    return semaphore;
}

// Loads what the scene's dynamic rendering resolved into the image, draws the overlay on top
// and hands the image to the presentation engine. The outgoing dependency also covers a
// screenshot's copy recorded after the pass.
VkRenderPass createOverlayPass(const Context& ctx, VkFormat format) {
    VkAttachmentDescription attachment = {};
    attachment.format = format;
    attachment.samples = VK_SAMPLE_COUNT_1_BIT;
    attachment.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachment.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachment.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachment.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    attachment.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref = {0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass = {};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &ref;
    VkSubpassDependency deps[2] = {};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo info = {VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = 1;
    info.pAttachments = &attachment;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 2;
    info.pDependencies = deps;
    VkRenderPass pass;
    VK_CHECK(vkCreateRenderPass(ctx.device, &info, nullptr, &pass));
    return pass;
}

// Returns false when the surface is 0x0 right now (minimised between the caller's look at the
// framebuffer and here); the swapchain is then left without images.
bool createImages(const Context& ctx, Swapchain& s, VkExtent2D framebuffer) {
    VkSurfaceCapabilitiesKHR caps;
    VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physicalDevice, s.surface, &caps));
    VkExtent2D extent = caps.currentExtent;
    if (extent.width == UINT32_MAX) {  // the surface takes the swapchain's size
        extent.width = std::clamp(framebuffer.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent.height = std::clamp(framebuffer.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    if (extent.width == 0 || extent.height == 0) return false;
    s.extent = extent;
    s.minImageCount = caps.minImageCount + 1;
    if (caps.maxImageCount > 0) s.minImageCount = std::min(s.minImageCount, caps.maxImageCount);
    s.transferSource = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;

    VkSwapchainKHR old = s.swapchain;
    VkSwapchainCreateInfoKHR info = {VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = s.surface;
    info.minImageCount = s.minImageCount;
    info.imageFormat = s.format;
    info.imageColorSpace = s.colorSpace;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                      (s.transferSource ? VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT) : 0u);
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    // Opaque where offered, else the lowest mode the surface offers.
    const VkCompositeAlphaFlagsKHR alpha = caps.supportedCompositeAlpha;
    info.compositeAlpha = (alpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                              ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                              : VkCompositeAlphaFlagBitsKHR(alpha & (~alpha + 1u));
    info.presentMode = VK_PRESENT_MODE_FIFO_KHR;
    info.clipped = VK_TRUE;
    info.oldSwapchain = old;
    VK_CHECK(vkCreateSwapchainKHR(ctx.device, &info, nullptr, &s.swapchain));
    if (old) vkDestroySwapchainKHR(ctx.device, old, nullptr);

    uint32_t count = 0;
    VK_CHECK(vkGetSwapchainImagesKHR(ctx.device, s.swapchain, &count, nullptr));
    s.images.resize(count);
    VK_CHECK(vkGetSwapchainImagesKHR(ctx.device, s.swapchain, &count, s.images.data()));
    for (VkImage image : s.images) {
        VkImageViewCreateInfo viewInfo = {VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        viewInfo.image = image;
        viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
        viewInfo.format = s.format;
        viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view;
        VK_CHECK(vkCreateImageView(ctx.device, &viewInfo, nullptr, &view));
        s.views.push_back(view);

        VkFramebufferCreateInfo fb = {VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fb.renderPass = s.overlayPass;
        fb.attachmentCount = 1;
        fb.pAttachments = &view;
        fb.width = extent.width;
        fb.height = extent.height;
        fb.layers = 1;
        VkFramebuffer target;
        VK_CHECK(vkCreateFramebuffer(ctx.device, &fb, nullptr, &target));
        s.framebuffers.push_back(target);
        s.renderFinished.push_back(createSemaphore(ctx));
    }
    return true;
}

void destroyImages(const Context& ctx, Swapchain& s) {
    for (VkFramebuffer f : s.framebuffers) vkDestroyFramebuffer(ctx.device, f, nullptr);
    for (VkImageView v : s.views) vkDestroyImageView(ctx.device, v, nullptr);
    for (VkSemaphore sem : s.renderFinished) vkDestroySemaphore(ctx.device, sem, nullptr);
    s.framebuffers.clear();
    s.views.clear();
    s.renderFinished.clear();
    s.images.clear();
}

}  // namespace

Result<VkSurfaceFormatKHR> pickSurfaceFormat(const Context& ctx, VkSurfaceKHR surface) {
    uint32_t count = 0;
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physicalDevice, surface, &count, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(count);
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physicalDevice, surface, &count, formats.data()));
    for (VkFormat wanted : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM})
        for (const VkSurfaceFormatKHR& f : formats)
            if (f.format == wanted && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
    return Error{"the window surface offers no B8G8R8A8_UNORM or R8G8B8A8_UNORM format"};
}

Result<Swapchain> createSwapchain(const Context& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer,
                                  uint32_t framesInFlight) {
    VkBool32 present = VK_FALSE;
    VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice, ctx.queueFamily, surface, &present));
    if (!present)
        return Error{std::string("the graphics queue of ") + ctx.properties.deviceName +
                     " cannot present to the window"};
    Result<VkSurfaceFormatKHR> format = pickSurfaceFormat(ctx, surface);
    if (!format) return Error{format.error()};

    Swapchain s;
    s.surface = surface;
    s.format = format->format;
    s.colorSpace = format->colorSpace;
    s.overlayPass = createOverlayPass(ctx, s.format);
    for (uint32_t i = 0; i < framesInFlight; ++i) s.imageAcquired.push_back(createSemaphore(ctx));
    if (!createImages(ctx, s, framebuffer)) {
        destroySwapchain(ctx, s);
        return Error{"the window has no area (0x0) to draw into"};
    }
    return s;
}

void recreateSwapchain(const Context& ctx, Swapchain& s, VkExtent2D framebuffer) {
    VK_CHECK(vkDeviceWaitIdle(ctx.device));
    destroyImages(ctx, s);
    if (!createImages(ctx, s, framebuffer)) {
        // Minimised again: drop the swapchain; the caller re-creates once it has an area.
        vkDestroySwapchainKHR(ctx.device, s.swapchain, nullptr);
        s.swapchain = VK_NULL_HANDLE;
        s.extent = {0, 0};
    }
}

void destroySwapchain(const Context& ctx, Swapchain& s) {
    if (ctx.device) vkDeviceWaitIdle(ctx.device);
    destroyImages(ctx, s);
    for (VkSemaphore sem : s.imageAcquired) vkDestroySemaphore(ctx.device, sem, nullptr);
    if (s.swapchain) vkDestroySwapchainKHR(ctx.device, s.swapchain, nullptr);
    if (s.overlayPass) vkDestroyRenderPass(ctx.device, s.overlayPass, nullptr);
    s = Swapchain{};
}

SwapchainStatus acquireSwapchainImage(const Context& ctx, const Swapchain& s, uint32_t slot,
                                      uint32_t& imageIndex) {
    if (!s.swapchain) return SwapchainStatus::OutOfDate;
    const VkResult result = vkAcquireNextImageKHR(ctx.device, s.swapchain, UINT64_MAX,
                                                  s.imageAcquired[slot], VK_NULL_HANDLE, &imageIndex);
    if (result == VK_ERROR_OUT_OF_DATE_KHR) return SwapchainStatus::OutOfDate;
    if (result == VK_SUBOPTIMAL_KHR) return SwapchainStatus::Suboptimal;
    VK_CHECK(result);
    return SwapchainStatus::Ok;
}

SwapchainStatus presentSwapchainImage(const Context& ctx, const Swapchain& s, uint32_t imageIndex) {
    VkPresentInfoKHR info = {VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    info.waitSemaphoreCount = 1;
    info.pWaitSemaphores = &s.renderFinished[imageIndex];
    info.swapchainCount = 1;
    info.pSwapchains = &s.swapchain;
    info.pImageIndices = &imageIndex;
    const VkResult result = vkQueuePresentKHR(ctx.queue, &info);
    if (result == VK_ERROR_OUT_OF_DATE_KHR) return SwapchainStatus::OutOfDate;
    if (result == VK_SUBOPTIMAL_KHR) return SwapchainStatus::Suboptimal;
    VK_CHECK(result);
    return SwapchainStatus::Ok;
}

void recordSwapchainCopy(VkCommandBuffer cmd, const Swapchain& s, uint32_t imageIndex,
                         const Buffer& buffer) {
    const VkImage image = s.images[imageIndex];
    // The overlay pass's outgoing dependency made its writes visible to transfer reads.
    imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT, 0,
                 VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy region = {};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {s.extent.width, s.extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer.buffer, 1, &region);
    imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_TRANSFER_BIT, 0,
                 VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, 0);
    VkMemoryBarrier2 host = {VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    host.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    host.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    host.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
    host.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
    VkDependencyInfo dep = {VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &host;
    vkCmdPipelineBarrier2(cmd, &dep);
}

}  // namespace frond::gpu
