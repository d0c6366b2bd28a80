// A window's swapchain: its images and views, one "render finished" semaphore per image (the
// presentation engine holds it until that image comes back, so it cannot be per frame in
// flight), one "image acquired" semaphore per frame in flight, and a classic render pass with
// a framebuffer per image that loads what the frame drew and ends in PRESENT_SRC_KHR, for an
// overlay that needs a VkRenderPass (Dear ImGui 1.86). The surface is the caller's (GLFW
// creates it); OUT_OF_DATE and SUBOPTIMAL come back as values, never through VK_CHECK.
#pragma once

#include <vector>

#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"

namespace frond::gpu {

struct Swapchain {
    VkSurfaceKHR surface = VK_NULL_HANDLE;  // not owned
    VkSwapchainKHR swapchain = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkColorSpaceKHR colorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    VkExtent2D extent{};
    uint32_t minImageCount = 2;
    bool transferSource = false;            // images can be copied from (screenshots)
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkFramebuffer> framebuffers;  // overlayPass, one per image
    std::vector<VkSemaphore> renderFinished;  // per image: signalled by the frame, waited by present
    std::vector<VkSemaphore> imageAcquired;   // per frame in flight
    VkRenderPass overlayPass = VK_NULL_HANDLE;
};

// The UNORM format frond's shaders expect (they write gamma-encoded values), B8G8R8A8 or
// R8G8B8A8, whichever the surface offers; an Error if it offers neither.
Result<VkSurfaceFormatKHR> pickSurfaceFormat(const Context& ctx, VkSurfaceKHR surface);

// Creates the swapchain for `surface` at `framebuffer` pixels (clamped to what the surface
// allows) with `framesInFlight` acquire semaphores. The context's queue must be able to present
// to the surface (an Error otherwise). FIFO present mode: always available, never tears.
Result<Swapchain> createSwapchain(const Context& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer,
                                  uint32_t framesInFlight);
// Re-creates for a new size (resize, restore after minimise). Waits for the device first.
// `framebuffer` must not be 0x0: a minimised window waits for events instead.
void recreateSwapchain(const Context& ctx, Swapchain& swapchain, VkExtent2D framebuffer);
void destroySwapchain(const Context& ctx, Swapchain& swapchain);

enum class SwapchainStatus {
    Ok,
    Suboptimal,  // acquire: the image is usable (its semaphore will signal); re-create after
    OutOfDate,   // acquire: no image, re-create and try again; present: re-create
};

// Acquires the next image; signals swapchain.imageAcquired[slot] when it is ready. Other
// failures throw VK_CHECK's SystemFailure.
SwapchainStatus acquireSwapchainImage(const Context& ctx, const Swapchain& swapchain,
                                      uint32_t slot, uint32_t& imageIndex);
// Presents `imageIndex` once swapchain.renderFinished[imageIndex] is signalled.
SwapchainStatus presentSwapchainImage(const Context& ctx, const Swapchain& swapchain,
                                      uint32_t imageIndex);

// Records a copy of image `imageIndex` (in PRESENT_SRC_KHR after the overlay pass) into
// `buffer` (tightly packed rows of 4 bytes per pixel in swapchain.format, which must hold
// extent.width * extent.height * 4 bytes), visible to the host once the submit's fence
// signals; the image goes back to PRESENT_SRC_KHR. swapchain.transferSource must be true.
void recordSwapchainCopy(VkCommandBuffer cmd, const Swapchain& swapchain, uint32_t imageIndex,
                         const Buffer& buffer);

}  // namespace frond::gpu
