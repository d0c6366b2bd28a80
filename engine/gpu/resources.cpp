#include "engine/gpu/resources.h"

#include <algorithm>
#include <cstring>

#include "engine/base/memory.h"

namespace frond::gpu {

uint32_t findMemoryType(const Context& ctx, uint32_t typeBits, VkMemoryPropertyFlags wanted,
                        VkMemoryPropertyFlags fallback) {
    for (VkMemoryPropertyFlags flags : {wanted, fallback}) {
        for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i) {
            if ((typeBits & (1u << i)) &&
                (ctx.memory.memoryTypes[i].propertyFlags & flags) == flags)
                return i;
        }
        if (fallback == 0) break;
    }
    vkCheckFailed("findMemoryType", __FILE__, __LINE__, VK_ERROR_OUT_OF_DEVICE_MEMORY);
}

uint64_t availableDeviceMemory(const Context& ctx) {
    VkPhysicalDeviceMemoryBudgetPropertiesEXT budget = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MEMORY_BUDGET_PROPERTIES_EXT};
    VkPhysicalDeviceMemoryProperties2 props = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MEMORY_PROPERTIES_2};
    const bool budgets = ctx.memoryBudget;
    if (budgets) props.pNext = &budget;
    vkGetPhysicalDeviceMemoryProperties2(ctx.physicalDevice, &props);
    uint64_t best = 0;
    for (uint32_t h = 0; h < props.memoryProperties.memoryHeapCount; ++h) {
        if (!(props.memoryProperties.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)) continue;
        uint64_t left = props.memoryProperties.memoryHeaps[h].size;
        if (budgets) left = budget.heapBudget[h] > budget.heapUsage[h] ? budget.heapBudget[h] - budget.heapUsage[h] : 0;
        best = std::max(best, left);
    }
    if (ctx.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) best = std::min(best, availableMemory());
    return best;
}

void requireDeviceMemory(const Context& ctx, uint64_t bytes, const std::string& what) {
    const uint64_t available = availableDeviceMemory(ctx);
    if (bytes <= available) return;
    throw OutOfMemory(what + " needs about " + formatBytes(bytes) + " of device memory; " +
                      ctx.properties.deviceName + " has " + formatBytes(available) + " available");
}

void requireStorageRange(const Context& ctx, uint64_t bytes, const std::string& what) {
    const uint64_t range = ctx.properties.limits.maxStorageBufferRange;
    if (bytes <= range) return;
    throw OutOfMemory(what + " take " + formatBytes(bytes) + " of device memory in one storage buffer, more than " +
                      ctx.properties.deviceName + " can bind in one (maxStorageBufferRange, " + formatBytes(range) +
                      ")");
}

Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use) {
    // Every storage buffer is bound whole (VK_WHOLE_SIZE), which the device's range must cover.
    if (usage & VK_BUFFER_USAGE_STORAGE_BUFFER_BIT) requireStorageRange(ctx, size, "the contents of a storage buffer");
    Buffer b;
    b.size = size;
    VkBufferCreateInfo info = {VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VK_CHECK(vkCreateBuffer(ctx.device, &info, nullptr, &b.buffer));

    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
    const VkMemoryPropertyFlags visible =
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    uint32_t type = 0;
    switch (use) {
    case MemoryUse::Device:
        type = findMemoryType(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, visible);
        break;
    case MemoryUse::Upload:
        type = findMemoryType(ctx, req.memoryTypeBits, visible);
        break;
    case MemoryUse::Readback:
        type = findMemoryType(ctx, req.memoryTypeBits, visible | VK_MEMORY_PROPERTY_HOST_CACHED_BIT,
                              visible);
        break;
    }
    requireDeviceMemory(ctx, req.size, "a buffer of " + formatBytes(req.size));
    VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = type;
    VK_CHECK(vkAllocateMemory(ctx.device, &alloc, nullptr, &b.memory));
    VK_CHECK(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0));
    if (use != MemoryUse::Device ||
        (ctx.memory.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT))
        VK_CHECK(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    return b;
}

void destroyBuffer(const Context& ctx, Buffer& b) {
    if (b.buffer) vkDestroyBuffer(ctx.device, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(ctx.device, b.memory, nullptr);
    b = Buffer{};
}

void uploadBuffer(const Context& ctx, VkCommandPool pool, Buffer& dst, const void* data,
                  VkDeviceSize size) {
    Buffer staging = createBuffer(ctx, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
    std::memcpy(staging.mapped, data, size);

    submitOnce(ctx, pool, [&](VkCommandBuffer cmd) {
        VkBufferCopy region = {0, 0, size};
        vkCmdCopyBuffer(cmd, staging.buffer, dst.buffer, 1, &region);
    });
    destroyBuffer(ctx, staging);
}

Image createImage(const Context& ctx, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage,
                  VkSampleCountFlagBits samples, VkImageAspectFlags aspect) {
    Image img;
    img.format = format;
    img.extent = extent;
    VkImageCreateInfo info = {VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {extent.width, extent.height, 1};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = samples;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = usage;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VK_CHECK(vkCreateImage(ctx.device, &info, nullptr, &img.image));

    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device, img.image, &req);
    requireDeviceMemory(ctx, req.size,
                        "an image of " + std::to_string(extent.width) + "x" + std::to_string(extent.height));
    VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex =
        findMemoryType(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
    VK_CHECK(vkAllocateMemory(ctx.device, &alloc, nullptr, &img.memory));
    VK_CHECK(vkBindImageMemory(ctx.device, img.image, img.memory, 0));

    VkImageViewCreateInfo view = {VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = img.image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {aspect, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(ctx.device, &view, nullptr, &img.view));
    return img;
}

void destroyImage(const Context& ctx, Image& img) {
    if (img.view) vkDestroyImageView(ctx.device, img.view, nullptr);
    if (img.image) vkDestroyImage(ctx.device, img.image, nullptr);
    if (img.memory) vkFreeMemory(ctx.device, img.memory, nullptr);
    img = Image{};
}

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                  VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 srcStage,
                  VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                  VkAccessFlags2 dstAccess, uint32_t baseLevel, uint32_t levelCount) {
    VkImageMemoryBarrier2 barrier = {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    barrier.srcStageMask = srcStage;
    barrier.srcAccessMask = srcAccess;
    barrier.dstStageMask = dstStage;
    barrier.dstAccessMask = dstAccess;
    barrier.oldLayout = from;
    barrier.newLayout = to;
    barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.image = image;
    barrier.subresourceRange = {aspect, baseLevel, levelCount, 0, 1};
    VkDependencyInfo dep = {VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &barrier;
    vkCmdPipelineBarrier2(cmd, &dep);
}

}  // namespace frond::gpu
