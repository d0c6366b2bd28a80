// The Vulkan instance, the chosen device and its one graphics queue. Creation can fail for
// reasons a user can fix (no driver, no device matching --device, validation layer missing);
// they come back as an Error listing why each device was rejected.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "engine/base/result.h"

namespace frond::gpu {

// Throws SystemFailure (engine/base/failure.h) naming the expression, file:line and the
// VkResult, in every build type: for results a user cannot cause (a lost device, a driver's
// refusal); swapchain results are handled by their callers. Out of host or device memory, which
// a user can cause, throws OutOfMemory (engine/base/memory.h) instead. Never aborts.
#define VK_CHECK(call)                                                              \
    do {                                                                            \
        VkResult vkCheckResult_ = (call);                                           \
        if (vkCheckResult_ != VK_SUCCESS)                                           \
            ::frond::gpu::vkCheckFailed(#call, __FILE__, __LINE__, vkCheckResult_); \
    } while (0)

[[noreturn]] void vkCheckFailed(const char* expr, const char* file, int line, VkResult result);
const char* vkResultName(VkResult result);

struct ContextOptions {
    bool validation = false;        // VK_LAYER_KHRONOS_validation; also on if FROND_VALIDATION=1
    std::string deviceName;         // substring of the device name; empty: FROND_DEVICE or best
    std::vector<const char*> instanceExtensions;  // e.g. what GLFW needs for a surface
    bool swapchain = false;         // require VK_KHR_swapchain on the device
};

// Counts validation messages of severity warning or error; each is printed on stderr as it
// arrives.
struct ValidationLog {
    int warnings = 0;
    int errors = 0;
};

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queueFamily = 0;
    VkQueue queue = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory{};
    bool memoryBudget = false;  // VK_EXT_memory_budget: heaps' budgets (availableDeviceMemory)
    bool validation = false;
    std::unique_ptr<ValidationLog> log;  // stable address: the messenger's user data
};

Result<Context> createContext(const ContextOptions& options);
void destroyContext(Context& context);

// Warnings plus errors reported by the validation layer so far.
int validationMessages(const Context& context);

const char* deviceTypeName(VkPhysicalDeviceType type);

// What the device allows for an image of `format`, `type` and `usage`, optimal tiling (its
// largest extent, its sample counts). A combination it cannot make throws SystemFailure
// (VK_ERROR_FORMAT_NOT_SUPPORTED): asked for the images frond draws into, the machine's failure.
VkImageFormatProperties imageFormatProperties(const Context& ctx, VkFormat format, VkImageType type,
                                              VkImageUsageFlags usage);

}  // namespace frond::gpu
