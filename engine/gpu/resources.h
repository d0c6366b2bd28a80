// Buffers and images as plain structs of handles with a create/destroy pair.
#pragma once

#include <cstdint>
#include <string>

#include "engine/gpu/context.h"

namespace frond::gpu {

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // non-null for host-visible buffers, mapped for their lifetime
};

enum class MemoryUse { Device, Upload, Readback };

// Upload: host-visible and coherent, persistently mapped (per-frame data, staging).
// Readback: host-visible, cached where available, persistently mapped.
Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use);
void destroyBuffer(const Context& ctx, Buffer& buffer);

// Records commands with `record(cmd)` into a one-time command buffer from `pool`, submits it
// and waits for the queue: for uploads at load time, never in a frame loop.
template <class Record>
void submitOnce(const Context& ctx, VkCommandPool pool, Record&& record) {
    VkCommandBufferAllocateInfo alloc = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &cmd));
    VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkSubmitInfo submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    VK_CHECK(vkQueueSubmit(ctx.queue, 1, &submit, VK_NULL_HANDLE));
    VK_CHECK(vkQueueWaitIdle(ctx.queue));
    vkFreeCommandBuffers(ctx.device, pool, 1, &cmd);
}

// Copies `size` bytes into a device-local buffer through a staging buffer; waits for the copy.
void uploadBuffer(const Context& ctx, VkCommandPool pool, Buffer& dst, const void* data,
                  VkDeviceSize size);

struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};
};

Image createImage(const Context& ctx, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage,
                  VkSampleCountFlagBits samples, VkImageAspectFlags aspect);
void destroyImage(const Context& ctx, Image& image);

uint32_t findMemoryType(const Context& ctx, uint32_t typeBits, VkMemoryPropertyFlags wanted,
                        VkMemoryPropertyFlags fallback = 0);

// Device memory ctx's device may still give: its largest device-local heap's budget less its
// use (VK_EXT_memory_budget) or, without that extension, the heap's size; on a CPU device
// (lavapipe), whose device memory is this process's own, no more than availableMemory()
// (engine/base/memory.h) either.
uint64_t availableDeviceMemory(const Context& ctx);
// Throws OutOfMemory "<what> needs about N of device memory; <device> has M available" when
// `bytes` is more than availableDeviceMemory(ctx). createBuffer and createImage check each
// allocation so; callers check the sum of theirs first, to say what was asked.
void requireDeviceMemory(const Context& ctx, uint64_t bytes, const std::string& what);
// Throws OutOfMemory "<what> take N of device memory in one storage buffer, more than <device>
// can bind in one" when `bytes` exceed maxStorageBufferRange (128 MiB on lavapipe); `what` is
// plural. createBuffer checks every storage buffer so; callers check first, to say what was asked.
void requireStorageRange(const Context& ctx, uint64_t bytes, const std::string& what);

// An image layout transition as one synchronization2 barrier.
void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                  VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 srcStage,
                  VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                  VkAccessFlags2 dstAccess, uint32_t baseLevel = 0, uint32_t levelCount = 1);

}  // namespace frond::gpu
