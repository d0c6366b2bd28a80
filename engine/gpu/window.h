// A window as the viewer draws into it: its Vulkan surface (GLFW creates it), the Dear ImGui
// overlay's Vulkan side, and one frame of the renderer presented into a swapchain image with
// the overlay drawn over it. The swapchain itself is engine/gpu/swapchain.h.
//
// The frame: the renderer's slot owns the command buffer and fence; the swapchain adds an
// "acquired" semaphore per slot and a "finished" semaphore per image. The field is drawn with
// the renderer's dynamic rendering, resolved into the swapchain image, then the overlay is
// drawn in the swapchain's classic overlay pass (Dear ImGui 1.86 needs a VkRenderPass), which
// ends in PRESENT_SRC.
#pragma once

#include <vector>

#include "engine/gpu/renderer.h"
#include "engine/gpu/swapchain.h"

struct GLFWwindow;

namespace frond::gpu {

// The instance extensions a window surface needs (GLFW's list); call after glfwInit.
std::vector<const char*> windowInstanceExtensions();

// The surface of `window`; an Error naming the VkResult when it cannot be made.
Result<VkSurfaceKHR> createWindowSurface(const Context& ctx, GLFWwindow* window);
void destroyWindowSurface(const Context& ctx, VkSurfaceKHR surface);

// Dear ImGui's Vulkan backend for the swapchain's overlay pass. The ImGui context and its GLFW
// backend must exist first (the caller's); `frames` is the number of frames that can be in
// flight, so the backend's buffers are never rewritten while a frame reads them.
struct Overlay {
    VkDescriptorPool pool = VK_NULL_HANDLE;
};
Overlay createOverlay(const Context& ctx, const Swapchain& swapchain, uint32_t frames);
// Waits for the device, then shuts the backend down.
void destroyOverlay(const Context& ctx, Overlay& overlay);
// Before ImGui::NewFrame each frame.
void beginOverlayFrame();

// Records and submits one frame into swapchain image `image`: the field of `slot` (waiting for
// imageAcquired[slotIndex], signalling renderFinished[image]), then the overlay's draw data
// (ImGui::Render() must have run) when `overlay` is set, then a copy of the image into `copy`
// when it is set (see recordSwapchainCopy). The slot's fence signals when it is done.
void submitSwapchainFrame(const Context& ctx, Renderer& renderer, FrameSlot& slot, uint32_t slotIndex,
                          const Swapchain& swapchain, uint32_t image, Skinning skinning,
                          const PushConstants& constants, const Overlay* overlay, const Buffer* copy);

}  // namespace frond::gpu
