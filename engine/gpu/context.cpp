#include "engine/gpu/context.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "engine/base/failure.h"
#include "engine/base/memory.h"

namespace frond::gpu {

void vkCheckFailed(const char* expr, const char* file, int line, VkResult result) {
    const std::string where = std::string(expr) + " at " + file + ":" + std::to_string(line) + " returned " +
                              vkResultName(result);
    // Memory a user can run out of by asking for a large field or image: the OutOfMemory that
    // the edges already print (engine/base/memory.h).
    if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY)
        throw OutOfMemory(std::string("out of ") + (result == VK_ERROR_OUT_OF_HOST_MEMORY ? "host" : "device") +
                          " memory: " + where);
    // Anything else is the machine's (a lost device, a driver's refusal): thrown, not aborted,
    // so that a host that links the renderer lives on (engine/base/result.h's convention).
    throw SystemFailure("Vulkan call failed: " + where);
}

const char* vkResultName(VkResult result) {
    switch (result) {
#define FROND_CASE(x) \
    case x:           \
        return #x
        FROND_CASE(VK_SUCCESS);
        FROND_CASE(VK_NOT_READY);
        FROND_CASE(VK_TIMEOUT);
        FROND_CASE(VK_INCOMPLETE);
        FROND_CASE(VK_SUBOPTIMAL_KHR);
        FROND_CASE(VK_ERROR_OUT_OF_HOST_MEMORY);
        FROND_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY);
        FROND_CASE(VK_ERROR_INITIALIZATION_FAILED);
        FROND_CASE(VK_ERROR_DEVICE_LOST);
        FROND_CASE(VK_ERROR_MEMORY_MAP_FAILED);
        FROND_CASE(VK_ERROR_LAYER_NOT_PRESENT);
        FROND_CASE(VK_ERROR_EXTENSION_NOT_PRESENT);
        FROND_CASE(VK_ERROR_FEATURE_NOT_PRESENT);
        FROND_CASE(VK_ERROR_INCOMPATIBLE_DRIVER);
        FROND_CASE(VK_ERROR_TOO_MANY_OBJECTS);
        FROND_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED);
        FROND_CASE(VK_ERROR_SURFACE_LOST_KHR);
        FROND_CASE(VK_ERROR_OUT_OF_DATE_KHR);
        FROND_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR);
#undef FROND_CASE
    default:
        return "VK_ERROR_(unknown)";
    }
}

const char* deviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
    }
}

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* log = static_cast<ValidationLog*>(user);
    const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    (error ? log->errors : log->warnings)++;
    std::fprintf(stderr, "frond: validation %s: %s\n", error ? "error" : "warning",
                 data->pMessage);
    return VK_FALSE;
}

bool envFlag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") != 0;
}

bool hasLayer(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    for (const VkLayerProperties& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

bool hasDeviceExtension(VkPhysicalDevice device, const char* name) {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> exts(count);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, exts.data());
    for (const VkExtensionProperties& e : exts)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

int typeRank(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
    }
}

struct Candidate {
    VkPhysicalDevice device = VK_NULL_HANDLE;
    uint32_t queueFamily = 0;
    VkPhysicalDeviceProperties properties{};
};

// Whether the device is usable, or the reason it is not.
Status checkDevice(VkPhysicalDevice device, const ContextOptions& options, const std::string& wanted,
                   Candidate& out) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(device, &props);
    out.device = device;
    out.properties = props;
    if (!wanted.empty() && std::strstr(props.deviceName, wanted.c_str()) == nullptr)
        return Error{"name does not contain \"" + wanted + "\""};
    if (props.apiVersion < VK_API_VERSION_1_3) return Error{"supports Vulkan below 1.3"};
    VkPhysicalDeviceVulkan13Features f13 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 features = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
    vkGetPhysicalDeviceFeatures2(device, &features);
    if (!f13.dynamicRendering || !f13.synchronization2)
        return Error{"lacks dynamicRendering or synchronization2"};
    if (options.swapchain && !hasDeviceExtension(device, VK_KHR_SWAPCHAIN_EXTENSION_NAME))
        return Error{"lacks VK_KHR_swapchain"};
    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &familyCount, families.data());
    for (uint32_t i = 0; i < familyCount; ++i) {
        if (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
            out.queueFamily = i;
            return {};
        }
    }
    return Error{"has no graphics queue"};
}

Result<Candidate> pickDevice(VkInstance instance, const ContextOptions& options) {
    uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    if (count == 0)
        return Error{"no Vulkan device found; install a driver (mesa-vulkan-drivers provides "
                     "lavapipe, a CPU device)"};

    std::string wanted = options.deviceName;
    if (wanted.empty() && std::getenv("FROND_DEVICE")) wanted = std::getenv("FROND_DEVICE");

    Candidate best;
    std::string reasons;
    for (VkPhysicalDevice device : devices) {
        Candidate c;
        if (Status usable = checkDevice(device, options, wanted, c); !usable) {
            reasons += std::string(reasons.empty() ? "" : "; ") + c.properties.deviceName + ": " + usable.error();
            continue;
        }
        if (!best.device || typeRank(c.properties.deviceType) < typeRank(best.properties.deviceType))
            best = c;
    }
    if (!best.device) return Error{"no usable Vulkan device (" + reasons + ")"};
    return best;
}

}  // namespace

Result<Context> createContext(const ContextOptions& options) {
    Context ctx;
    ctx.log = std::make_unique<ValidationLog>();
    ctx.validation = options.validation || envFlag("FROND_VALIDATION");

    std::vector<const char*> extensions = options.instanceExtensions;
    std::vector<const char*> layers;
    if (ctx.validation) {
        if (!hasLayer("VK_LAYER_KHRONOS_validation"))
            return Error{"validation requested but VK_LAYER_KHRONOS_validation is not "
                         "installed (Debian package vulkan-validationlayers)"};
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }

    VkApplicationInfo app = {VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "frond";
    app.apiVersion = VK_API_VERSION_1_3;

    VkDebugUtilsMessengerCreateInfoEXT messengerInfo = {
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messengerInfo.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                    VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messengerInfo.pfnUserCallback = onValidationMessage;
    messengerInfo.pUserData = ctx.log.get();

    // Synchronization validation as well as the core checks: hazards between frames in flight
    // and between the passes of one frame (missing or too narrow barriers) are errors too.
    const VkValidationFeatureEnableEXT enabled[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT validationFeatures = {VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    validationFeatures.enabledValidationFeatureCount = 1;
    validationFeatures.pEnabledValidationFeatures = enabled;
    validationFeatures.pNext = &messengerInfo;  // the messenger also covers instance creation

    VkInstanceCreateInfo info = {VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = ctx.validation ? &validationFeatures : nullptr;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkResult result = vkCreateInstance(&info, nullptr, &ctx.instance);
    if (result != VK_SUCCESS)
        return Error{std::string("cannot create a Vulkan instance (") + vkResultName(result) +
                     "); is a Vulkan driver installed?"};

    if (ctx.validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx.instance, "vkCreateDebugUtilsMessengerEXT"));
        VK_CHECK(create(ctx.instance, &messengerInfo, nullptr, &ctx.messenger));
    }

    Result<Candidate> picked = pickDevice(ctx.instance, options);
    if (!picked) {
        destroyContext(ctx);
        return Error{picked.error()};
    }
    ctx.physicalDevice = picked->device;
    ctx.queueFamily = picked->queueFamily;
    ctx.properties = picked->properties;
    vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice, &ctx.memory);
    ctx.memoryBudget = hasDeviceExtension(ctx.physicalDevice, VK_EXT_MEMORY_BUDGET_EXTENSION_NAME);

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo = {VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = ctx.queueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;

    VkPhysicalDeviceVulkan13Features f13 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = VK_TRUE;
    f13.synchronization2 = VK_TRUE;
    VkPhysicalDeviceFeatures2 features = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};

    std::vector<const char*> deviceExtensions;
    if (options.swapchain) deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);

    VkDeviceCreateInfo deviceInfo = {VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    deviceInfo.queueCreateInfoCount = 1;
    deviceInfo.pQueueCreateInfos = &queueInfo;
    deviceInfo.enabledExtensionCount = uint32_t(deviceExtensions.size());
    deviceInfo.ppEnabledExtensionNames = deviceExtensions.data();
    result = vkCreateDevice(ctx.physicalDevice, &deviceInfo, nullptr, &ctx.device);
    if (result != VK_SUCCESS) {
        std::string name = ctx.properties.deviceName;
        destroyContext(ctx);
        return Error{"cannot create a Vulkan device on " + name + " (" + vkResultName(result) +
                     ")"};
    }
    vkGetDeviceQueue(ctx.device, ctx.queueFamily, 0, &ctx.queue);
    return ctx;
}

void destroyContext(Context& ctx) {
    if (ctx.device) vkDestroyDevice(ctx.device, nullptr);
    if (ctx.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx.instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(ctx.instance, ctx.messenger, nullptr);
    }
    if (ctx.instance) vkDestroyInstance(ctx.instance, nullptr);
    ctx.device = VK_NULL_HANDLE;
    ctx.messenger = VK_NULL_HANDLE;
    ctx.instance = VK_NULL_HANDLE;
}

int validationMessages(const Context& ctx) {
    return ctx.log ? ctx.log->warnings + ctx.log->errors : 0;
}

VkImageFormatProperties imageFormatProperties(const Context& ctx, VkFormat format, VkImageType type,
                                              VkImageUsageFlags usage) {
    VkImageFormatProperties properties{};
    VK_CHECK(vkGetPhysicalDeviceImageFormatProperties(ctx.physicalDevice, format, type, VK_IMAGE_TILING_OPTIMAL,
                                                      usage, 0, &properties));
    return properties;
}

}  // namespace frond::gpu
