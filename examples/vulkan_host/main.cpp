// A Vulkan host that draws frond's plants with its own pipeline: frond::motion steps a field of
// 3 plants for 1 s, and this program uploads their rest meshes once and the segment matrices
// frond wrote, skins them in its vertex shader (skin.vert: the contract of docs/embedding.md)
// and draws one frame headless into out.ppm, framed on the plants as the CPU skins them.
// It then checks its own picture: the drawn pixels' bounding box must be the CPU-skinned
// vertices' to within kEdgePixels, which an unskinned or wrongly skinned mesh misses.
//   vulkan_host [OUT.ppm]       FROND_VALIDATION=1: with the validation layer; any message fails
// Exit 0; 1 a failure (printed); 3 validation messages.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include <vulkan/vulkan.h>

#include <frond/frond.hpp>

#define CHECK(call)                                                                                    \
    do {                                                                                               \
        if (VkResult result_ = (call); result_ != VK_SUCCESS) {                                        \
            std::fprintf(stderr, "vulkan_host: %s: VkResult %d (%s:%d)\n", #call, int(result_), __FILE__, \
                         __LINE__);                                                                    \
            std::exit(1);                                                                              \
        }                                                                                              \
    } while (0)

namespace {

constexpr uint32_t kSize = 512;       // pixels a side
constexpr int kEdgePixels = 2;        // a triangle covers a pixel by its centre: an edge may fall
                                      // up to a pixel inside its vertices' extent, each side
constexpr uint32_t kClear = 0xff202020u;

struct Vertex {
    float position[3], normal[3];
    uint32_t segment, color;
};

int validationMessages = 0;

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                         const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    std::fprintf(stderr, "validation: %s\n", data->pMessage);
    ++validationMessages;
    return VK_FALSE;
}

int fail(const frond::api::Error& e) {
    std::fprintf(stderr, "vulkan_host: %s\n", e.message.c_str());
    return 1;
}

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
};

struct Gpu {
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t family = 0;
};

uint32_t memoryType(const Gpu& gpu, uint32_t bits, VkMemoryPropertyFlags want) {
    VkPhysicalDeviceMemoryProperties props;
    vkGetPhysicalDeviceMemoryProperties(gpu.physical, &props);
    for (uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) return i;
    std::fprintf(stderr, "vulkan_host: no memory type for %#x\n", unsigned(want));
    std::exit(1);
}

// A host-visible, coherent buffer holding `bytes` (copied in when given), mapped.
Buffer createBuffer(const Gpu& gpu, VkDeviceSize size, VkBufferUsageFlags usage, const void* bytes) {
    Buffer b;
    VkBufferCreateInfo info = {VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage;
    CHECK(vkCreateBuffer(gpu.device, &info, nullptr, &b.buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(gpu.device, b.buffer, &req);
    VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex =
        memoryType(gpu, req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    CHECK(vkAllocateMemory(gpu.device, &alloc, nullptr, &b.memory));
    CHECK(vkBindBufferMemory(gpu.device, b.buffer, b.memory, 0));
    CHECK(vkMapMemory(gpu.device, b.memory, 0, size, 0, &b.mapped));
    if (bytes) std::memcpy(b.mapped, bytes, size_t(size));
    return b;
}

void destroyBuffer(const Gpu& gpu, Buffer& b) {
    vkDestroyBuffer(gpu.device, b.buffer, nullptr);
    vkFreeMemory(gpu.device, b.memory, nullptr);
}

struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
};

Image createImage(const Gpu& gpu, VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect) {
    Image im;
    VkImageCreateInfo info = {VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {kSize, kSize, 1};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.usage = usage;
    CHECK(vkCreateImage(gpu.device, &info, nullptr, &im.image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(gpu.device, im.image, &req);
    VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = memoryType(gpu, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    CHECK(vkAllocateMemory(gpu.device, &alloc, nullptr, &im.memory));
    CHECK(vkBindImageMemory(gpu.device, im.image, im.memory, 0));
    VkImageViewCreateInfo view = {VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = im.image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {aspect, 0, 1, 0, 1};
    CHECK(vkCreateImageView(gpu.device, &view, nullptr, &im.view));
    return im;
}

void destroyImage(const Gpu& gpu, Image& im) {
    vkDestroyImageView(gpu.device, im.view, nullptr);
    vkDestroyImage(gpu.device, im.image, nullptr);
    vkFreeMemory(gpu.device, im.memory, nullptr);
}

VkShaderModule loadShader(const Gpu& gpu, const char* path) {
    std::ifstream file(path, std::ios::binary);
    std::vector<char> code((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    if (code.empty() || code.size() % 4 != 0) {
        std::fprintf(stderr, "vulkan_host: %s: not SPIR-V\n", path);
        std::exit(1);
    }
    VkShaderModuleCreateInfo info = {VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = code.size();
    info.pCode = reinterpret_cast<const uint32_t*>(code.data());
    VkShaderModule module;
    CHECK(vkCreateShaderModule(gpu.device, &info, nullptr, &module));
    return module;
}

VkPipeline createPipeline(const Gpu& gpu, VkPipelineLayout layout, VkFormat color, VkFormat depth) {
    VkShaderModule vert = loadShader(gpu, SHADER_DIR "/skin.vert.spv");
    VkShaderModule frag = loadShader(gpu, SHADER_DIR "/flat.frag.spv");
    VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                 {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vert;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = frag;
    stages[1].pName = "main";
    const VkVertexInputBindingDescription binding = {0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    const VkVertexInputAttributeDescription attributes[4] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
        {2, 0, VK_FORMAT_R32_UINT, offsetof(Vertex, segment)},
        {3, 0, VK_FORMAT_R8G8B8A8_UNORM, offsetof(Vertex, color)}};
    VkPipelineVertexInputStateCreateInfo input = {VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    input.vertexBindingDescriptionCount = 1;
    input.pVertexBindingDescriptions = &binding;
    input.vertexAttributeDescriptionCount = 4;
    input.pVertexAttributeDescriptions = attributes;
    VkPipelineInputAssemblyStateCreateInfo assembly = {VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    const VkViewport viewport = {0.0f, 0.0f, float(kSize), float(kSize), 0.0f, 1.0f};
    const VkRect2D scissor = {{0, 0}, {kSize, kSize}};
    VkPipelineViewportStateCreateInfo viewportState = {VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewportState.viewportCount = 1;
    viewportState.pViewports = &viewport;
    viewportState.scissorCount = 1;
    viewportState.pScissors = &scissor;
    VkPipelineRasterizationStateCreateInfo raster = {VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.cullMode = VK_CULL_MODE_NONE;  // leaves are seen from both sides
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample = {VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depthState = {VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depthState.depthTestEnable = VK_TRUE;
    depthState.depthWriteEnable = VK_TRUE;
    depthState.depthCompareOp = VK_COMPARE_OP_LESS;
    VkPipelineColorBlendAttachmentState blendAttachment = {};
    blendAttachment.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo blend = {VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = 1;
    blend.pAttachments = &blendAttachment;
    VkPipelineRenderingCreateInfo rendering = {VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachmentFormats = &color;
    rendering.depthAttachmentFormat = depth;
    VkGraphicsPipelineCreateInfo info = {VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.pNext = &rendering;
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewportState;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depthState;
    info.pColorBlendState = &blend;
    info.layout = layout;
    VkPipeline pipeline;
    CHECK(vkCreateGraphicsPipelines(gpu.device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
    vkDestroyShaderModule(gpu.device, vert, nullptr);
    vkDestroyShaderModule(gpu.device, frag, nullptr);
    return pipeline;
}

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                  VkAccessFlags srcAccess, VkAccessFlags dstAccess, VkPipelineStageFlags srcStage,
                  VkPipelineStageFlags dstStage) {
    VkImageMemoryBarrier b = {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

// The frond side: the field stepped, every plant's mesh with its segments offset to its own run
// of matrices, and the matrices.
struct Plants {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    std::vector<frond::api::SegmentMatrix> matrices;
};

frond::api::Expected<Plants> stepPlants() {
    frond::api::FieldDesc desc = frond::api::defaultFieldDesc();
    desc.plants = 3;
    desc.wind = {1.0f, 0.0f, 0.4f};
    frond::api::Expected<frond::api::Field> field = frond::api::Field::create(desc);
    if (!field) return field.error();
    if (frond::api::Expected<void> ok = field->step(120); !ok) return ok.error();
    Plants out;
    for (size_t p = 0; p < field->plantCount(); ++p) {
        frond::api::Expected<frond::api::Mesh> mesh = field->mesh(p);
        if (!mesh) return mesh.error();
        const uint32_t first = uint32_t(out.vertices.size()), base = uint32_t(*field->segmentBase(p));
        for (size_t v = 0; v < mesh->segments.size(); ++v) {
            Vertex x;
            std::memcpy(x.position, &mesh->positions[3 * v], sizeof x.position);
            std::memcpy(x.normal, &mesh->normals[3 * v], sizeof x.normal);
            x.segment = base + mesh->segments[v];
            x.color = mesh->colors[v];
            out.vertices.push_back(x);
        }
        for (uint32_t i : mesh->indices) out.indices.push_back(first + i);
    }
    out.matrices.resize(field->segmentCount());
    if (frond::api::Expected<void> ok = field->readMatrices(out.matrices.data(), out.matrices.size()); !ok)
        return ok.error();
    return out;
}

// What the vertex shader computes, on the CPU: each vertex's world position.
void skinOnCpu(const Plants& plants, std::vector<float>& world) {
    world.resize(plants.vertices.size() * 3);
    for (size_t v = 0; v < plants.vertices.size(); ++v) {
        const Vertex& x = plants.vertices[v];
        const frond::api::SegmentMatrix& m = plants.matrices[x.segment];
        for (int r = 0; r < 3; ++r)
            world[3 * v + size_t(r)] = m.rows[r][0] * x.position[0] + m.rows[r][1] * x.position[1] +
                                       m.rows[r][2] * x.position[2] + m.rows[r][3];
    }
}

// An orthographic view along -Z framing the skinned vertices (column-major, Vulkan's clip space:
// y down, depth 0..1), and the pixel box those vertices project to.
void frame(const std::vector<float>& world, float viewProj[16], int box[4]) {
    float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
    for (size_t i = 0; i < world.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], world[i]);
        hi[i % 3] = std::max(hi[i % 3], world[i]);
    }
    const float cx = 0.5f * (lo[0] + hi[0]), cy = 0.5f * (lo[1] + hi[1]);
    const float half = 0.55f * std::max(hi[0] - lo[0], hi[1] - lo[1]), s = 1.0f / half;
    const float dz = (hi[2] - lo[2]) * 1.2f + 1e-3f, zfar = hi[2] + 0.1f * dz;
    std::memset(viewProj, 0, 16 * sizeof(float));
    viewProj[0] = s;
    viewProj[5] = -s;
    viewProj[10] = -1.0f / dz;
    viewProj[12] = -s * cx;
    viewProj[13] = s * cy;
    viewProj[14] = zfar / dz;
    viewProj[15] = 1.0f;
    auto pixel = [](float ndc) { return int(std::floor((ndc + 1.0f) * 0.5f * float(kSize))); };
    box[0] = pixel(s * (lo[0] - cx));
    box[2] = pixel(s * (hi[0] - cx));
    box[1] = pixel(-s * (hi[1] - cy));
    box[3] = pixel(-s * (lo[1] - cy));
}

struct Vulkan {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    Gpu gpu;
    VkQueue queue = VK_NULL_HANDLE;
};

Vulkan createVulkan() {
    Vulkan vk;
    const char* validation = std::getenv("FROND_VALIDATION");
    const bool validate = validation && std::strcmp(validation, "1") == 0;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkApplicationInfo app = {VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "frond vulkan_host";
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo info = {VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    if (validate) {
        info.enabledLayerCount = 1;
        info.ppEnabledLayerNames = &layer;
        info.enabledExtensionCount = 1;
        info.ppEnabledExtensionNames = &extension;
    }
    CHECK(vkCreateInstance(&info, nullptr, &vk.instance));
    if (validate) {
        VkDebugUtilsMessengerCreateInfoEXT m = {VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        m.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        m.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        m.pfnUserCallback = onMessage;
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(vk.instance, "vkCreateDebugUtilsMessengerEXT"));
        CHECK(create(vk.instance, &m, nullptr, &vk.messenger));
    }
    uint32_t count = 0;
    CHECK(vkEnumeratePhysicalDevices(vk.instance, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    CHECK(vkEnumeratePhysicalDevices(vk.instance, &count, devices.data()));
    for (VkPhysicalDevice d : devices) {  // the first Vulkan 1.3 device with a graphics queue
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(d, &props);
        if (props.apiVersion < VK_API_VERSION_1_3) continue;
        uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(d, &families, nullptr);
        std::vector<VkQueueFamilyProperties> fp(families);
        vkGetPhysicalDeviceQueueFamilyProperties(d, &families, fp.data());
        for (uint32_t f = 0; f < families && !vk.gpu.physical; ++f)
            if (fp[f].queueFlags & VK_QUEUE_GRAPHICS_BIT) vk.gpu = {d, VK_NULL_HANDLE, f};
        if (vk.gpu.physical) break;
    }
    if (!vk.gpu.physical) {
        std::fprintf(stderr, "vulkan_host: no Vulkan 1.3 device with a graphics queue\n");
        std::exit(1);
    }
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue = {VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = vk.gpu.family;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    VkPhysicalDeviceVulkan13Features features13 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    features13.dynamicRendering = VK_TRUE;
    VkDeviceCreateInfo device = {VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device.pNext = &features13;
    device.queueCreateInfoCount = 1;
    device.pQueueCreateInfos = &queue;
    CHECK(vkCreateDevice(vk.gpu.physical, &device, nullptr, &vk.gpu.device));
    vkGetDeviceQueue(vk.gpu.device, vk.gpu.family, 0, &vk.queue);
    return vk;
}

void destroyVulkan(Vulkan& vk) {
    vkDestroyDevice(vk.gpu.device, nullptr);
    if (vk.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(vk.instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(vk.instance, vk.messenger, nullptr);
    }
    vkDestroyInstance(vk.instance, nullptr);
}

// Draws the plants skinned by the matrices, returns the frame's pixels (RGBA8, rows top down).
std::vector<uint32_t> draw(Vulkan& vk, const Plants& plants, const float viewProj[16]) {
    const Gpu& gpu = vk.gpu;
    const VkFormat colorFormat = VK_FORMAT_R8G8B8A8_UNORM, depthFormat = VK_FORMAT_D32_SFLOAT;
    Buffer vertices = createBuffer(gpu, plants.vertices.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                                   plants.vertices.data());
    Buffer indices = createBuffer(gpu, plants.indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                                  plants.indices.data());
    Buffer segments = createBuffer(gpu, plants.matrices.size() * sizeof(frond::api::SegmentMatrix),
                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, plants.matrices.data());
    Buffer readback = createBuffer(gpu, VkDeviceSize(kSize) * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, nullptr);
    Image color = createImage(gpu, colorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              VK_IMAGE_ASPECT_COLOR_BIT);
    Image depth = createImage(gpu, depthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);

    const VkDescriptorSetLayoutBinding binding = {0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT,
                                                  nullptr};
    VkDescriptorSetLayoutCreateInfo setInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    setInfo.bindingCount = 1;
    setInfo.pBindings = &binding;
    VkDescriptorSetLayout setLayout;
    CHECK(vkCreateDescriptorSetLayout(gpu.device, &setInfo, nullptr, &setLayout));
    const VkPushConstantRange push = {VK_SHADER_STAGE_VERTEX_BIT, 0, 64};
    VkPipelineLayoutCreateInfo layoutInfo = {VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.setLayoutCount = 1;
    layoutInfo.pSetLayouts = &setLayout;
    layoutInfo.pushConstantRangeCount = 1;
    layoutInfo.pPushConstantRanges = &push;
    VkPipelineLayout layout;
    CHECK(vkCreatePipelineLayout(gpu.device, &layoutInfo, nullptr, &layout));
    VkPipeline pipeline = createPipeline(gpu, layout, colorFormat, depthFormat);
    const VkDescriptorPoolSize poolSize = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
    VkDescriptorPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = 1;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &poolSize;
    VkDescriptorPool pool;
    CHECK(vkCreateDescriptorPool(gpu.device, &poolInfo, nullptr, &pool));
    VkDescriptorSetAllocateInfo setAlloc = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    setAlloc.descriptorPool = pool;
    setAlloc.descriptorSetCount = 1;
    setAlloc.pSetLayouts = &setLayout;
    VkDescriptorSet set;
    CHECK(vkAllocateDescriptorSets(gpu.device, &setAlloc, &set));
    const VkDescriptorBufferInfo bufferInfo = {segments.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet write = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    write.pBufferInfo = &bufferInfo;
    vkUpdateDescriptorSets(gpu.device, 1, &write, 0, nullptr);

    VkCommandPoolCreateInfo cmdPoolInfo = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cmdPoolInfo.queueFamilyIndex = gpu.family;
    VkCommandPool cmdPool;
    CHECK(vkCreateCommandPool(gpu.device, &cmdPoolInfo, nullptr, &cmdPool));
    VkCommandBufferAllocateInfo cmdAlloc = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cmdAlloc.commandPool = cmdPool;
    cmdAlloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cmdAlloc.commandBufferCount = 1;
    VkCommandBuffer cmd;
    CHECK(vkAllocateCommandBuffers(gpu.device, &cmdAlloc, &cmd));
    VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    CHECK(vkBeginCommandBuffer(cmd, &begin));
    imageBarrier(cmd, color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, 0, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT);
    imageBarrier(cmd, depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, 0, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
                 VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT);
    VkRenderingAttachmentInfo colorAttachment = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    colorAttachment.imageView = color.view;
    colorAttachment.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    colorAttachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    colorAttachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    colorAttachment.clearValue.color = {{0x20 / 255.0f, 0x20 / 255.0f, 0x20 / 255.0f, 1.0f}};
    VkRenderingAttachmentInfo depthAttachment = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depthAttachment.imageView = depth.view;
    depthAttachment.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depthAttachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depthAttachment.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    depthAttachment.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo rendering = {VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, {kSize, kSize}};
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachments = &colorAttachment;
    rendering.pDepthAttachment = &depthAttachment;
    vkCmdBeginRendering(cmd, &rendering);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
    vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_VERTEX_BIT, 0, 64, viewProj);
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &vertices.buffer, &offset);
    vkCmdBindIndexBuffer(cmd, indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, uint32_t(plants.indices.size()), 1, 0, 0, 0);
    vkCmdEndRendering(cmd);
    imageBarrier(cmd, color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkBufferImageCopy copy = {};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {kSize, kSize, 1};
    vkCmdCopyImageToBuffer(cmd, color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, 1, &copy);
    VkBufferMemoryBarrier toHost = {VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
    toHost.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    toHost.srcQueueFamilyIndex = toHost.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    toHost.buffer = readback.buffer;
    toHost.size = VK_WHOLE_SIZE;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &toHost, 0,
                         nullptr);
    CHECK(vkEndCommandBuffer(cmd));
    VkFenceCreateInfo fenceInfo = {VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence;
    CHECK(vkCreateFence(gpu.device, &fenceInfo, nullptr, &fence));
    VkSubmitInfo submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    CHECK(vkQueueSubmit(vk.queue, 1, &submit, fence));
    CHECK(vkWaitForFences(gpu.device, 1, &fence, VK_TRUE, UINT64_MAX));

    std::vector<uint32_t> pixels(size_t(kSize) * kSize);
    std::memcpy(pixels.data(), readback.mapped, pixels.size() * 4);
    vkDestroyFence(gpu.device, fence, nullptr);
    vkDestroyCommandPool(gpu.device, cmdPool, nullptr);
    vkDestroyDescriptorPool(gpu.device, pool, nullptr);
    vkDestroyPipeline(gpu.device, pipeline, nullptr);
    vkDestroyPipelineLayout(gpu.device, layout, nullptr);
    vkDestroyDescriptorSetLayout(gpu.device, setLayout, nullptr);
    destroyImage(gpu, color);
    destroyImage(gpu, depth);
    for (Buffer* b : {&vertices, &indices, &segments, &readback}) destroyBuffer(gpu, *b);
    return pixels;
}

void writePpm(const char* path, const std::vector<uint32_t>& pixels) {
    std::FILE* f = std::fopen(path, "wb");
    if (!f) {
        std::fprintf(stderr, "vulkan_host: %s: cannot write\n", path);
        std::exit(1);
    }
    std::fprintf(f, "P6\n%u %u\n255\n", kSize, kSize);
    for (uint32_t p : pixels) {
        const unsigned char rgb[3] = {static_cast<unsigned char>(p & 0xff), static_cast<unsigned char>((p >> 8) & 0xff),
                                      static_cast<unsigned char>((p >> 16) & 0xff)};
        std::fwrite(rgb, 1, 3, f);
    }
    std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
    frond::api::Expected<Plants> plants = stepPlants();
    if (!plants) return fail(plants.error());
    std::vector<float> world;
    skinOnCpu(*plants, world);
    float viewProj[16];
    int expected[4];
    frame(world, viewProj, expected);

    Vulkan vk = createVulkan();
    const std::vector<uint32_t> pixels = draw(vk, *plants, viewProj);
    destroyVulkan(vk);
    writePpm(argc > 1 ? argv[1] : "out.ppm", pixels);

    int drawn[4] = {int(kSize), int(kSize), -1, -1};
    size_t covered = 0;
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
            if (pixels[y * kSize + x] == kClear) continue;
            ++covered;
            drawn[0] = std::min(drawn[0], int(x));
            drawn[1] = std::min(drawn[1], int(y));
            drawn[2] = std::max(drawn[2], int(x));
            drawn[3] = std::max(drawn[3], int(y));
        }
    std::printf("vulkan_host: %zu vertices of %zu segments drawn, %zu pixels; box %d %d %d %d, skinned on the CPU "
                "%d %d %d %d\n",
                plants->vertices.size(), plants->matrices.size(), covered, drawn[0], drawn[1], drawn[2], drawn[3],
                expected[0], expected[1], expected[2], expected[3]);
    for (int i = 0; i < 4; ++i)
        if (std::abs(drawn[i] - expected[i]) > kEdgePixels) {
            std::fprintf(stderr, "vulkan_host: the drawn box is not the skinned vertices' (edge %d: %d against %d)\n",
                         i, drawn[i], expected[i]);
            return 1;
        }
    if (validationMessages > 0) {
        std::fprintf(stderr, "vulkan_host: %d validation messages\n", validationMessages);
        return 3;
    }
    return 0;
}
