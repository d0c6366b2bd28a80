// include/frond/renderer.hpp over engine/gpu: the field's stage drawn as `frond render` draws
// it (stageGeometry, GPU skinning by the field's matrices, the stage's lighting), one frame in
// flight, read back after each render. Built into libfrond_renderer, which links
// libfrond_motion for the Field and carries engine/gpu itself; every entry point runs through
// guarded() (engine/api/guard.h), so a failed Vulkan call comes back as ErrorCode::System.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/api/convert.h"
#include "engine/api/field_impl.h"
#include "engine/api/guard.h"
#include "engine/gpu/scenery.h"
#include "engine/gpu/stage_geometry.h"
#include "engine/image/image.h"
#include "engine/stage/scenery.h"
#include "frond/renderer.hpp"

namespace frond::api {

namespace {

Error invalid(std::string message) { return Error{ErrorCode::InvalidArgument, std::move(message)}; }

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string text(Vec3 v) {
    char out[96];
    std::snprintf(out, sizeof out, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
    return out;
}

Status checkDesc(const RendererDesc& d) {
    if (d.width < 1 || d.height < 1)
        return frond::Error{"size: must be at least 1x1, got " + std::to_string(d.width) + "x" + std::to_string(d.height)};
    if (d.samples != 0 && d.samples != 1 && d.samples != 2 && d.samples != 4 && d.samples != 8)
        return frond::Error{"samples: must be 0, 1, 2, 4 or 8, got " + std::to_string(d.samples)};
    return {};
}

// Clip from world for `c` at `aspect`, as viewProjection (engine/camera) makes it: Vulkan's y
// down, depth 0 .. 1, near and far scaled with the distance so that depth keeps its precision.
glm::mat4 cameraViewProjection(const CameraDesc& c, float aspect, float& distance) {
    const glm::vec3 eye = toGlm(c.eye), target = toGlm(c.target);
    distance = glm::length(target - eye);
    const glm::vec3 dir = (target - eye) / distance;
    // lookAt needs an up off the view direction: straight down or up, look with +Z up instead.
    const glm::vec3 up = std::abs(dir.y) > 0.999f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    glm::mat4 proj = glm::perspective(glm::radians(c.fovDegrees), aspect, std::max(0.01f, 0.002f * distance),
                                      std::max(100.0f, 8.0f * distance));
    proj[1][1] *= -1.0f;
    return proj * glm::lookAt(eye, target, up);
}

}  // namespace

struct Renderer::Impl {
    gpu::Context ctx;
    bool hasContext = false;
    gpu::Renderer renderer;
    bool hasRenderer = false;
    const Field::Impl* field = nullptr;  // the field drawn (its stage's meshes in renderer)
    bool rendered = false;

    ~Impl() {
        // Destruction must not throw into the host: a device lost here leaves what it leaves.
        try {
            if (hasRenderer) {
                gpu::finishFrames(ctx, renderer);
                gpu::destroyRenderer(ctx, renderer);
            }
        } catch (...) {
        }
        if (hasContext) gpu::destroyContext(ctx);
    }
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

Expected<Renderer> Renderer::create(const Field& field, const RendererDesc& desc) {
    return guarded([&]() -> Expected<Renderer> {
        if (Status ok = checkDesc(desc); !ok) return invalid(ok.error());
        auto impl = std::make_unique<Impl>();
        gpu::ContextOptions options;
        options.validation = desc.validation;
        options.deviceName = desc.device;
        Result<gpu::Context> ctx = gpu::createContext(options);
        if (!ctx) return Error{ErrorCode::Input, ctx.error()};
        impl->ctx = std::move(*ctx);
        impl->hasContext = true;
        // The largest image the device draws into and copies from (an image past it would be
        // invalid to create, not an error code).
        const VkImageFormatProperties target = gpu::imageFormatProperties(
            impl->ctx, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_TYPE_2D,
            VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
        const uint32_t largest = std::min({target.maxExtent.width, target.maxExtent.height,
                                           impl->ctx.properties.limits.maxImageDimension2D});
        if (desc.width > largest || desc.height > largest)
            return invalid("size: " + std::to_string(desc.width) + "x" + std::to_string(desc.height) + " is past " +
                           impl->ctx.properties.deviceName + "'s largest image, " + std::to_string(largest) +
                           " pixels a side");
        gpu::RendererOptions ro;
        ro.size = {desc.width, desc.height};
        ro.framesInFlight = 1;  // render() waits for its frame: one slot is all a frame uses
        ro.samples = desc.samples;
        ro.cpuPath = false;
        ro.draw.shadows = desc.shadows ? 1 : 0;
        const Stage& stage = field.impl_->stage;
        impl->renderer = gpu::createRenderer(impl->ctx, ro, gpu::stageGeometry(stage));
        impl->hasRenderer = true;
        impl->field = field.impl_.get();
        return Renderer(std::move(impl));
    });
}

uint32_t Renderer::width() const { return impl_->renderer.options.size.width; }
uint32_t Renderer::height() const { return impl_->renderer.options.size.height; }
std::string Renderer::deviceName() const { return impl_->ctx.properties.deviceName; }

Expected<void> Renderer::render(const Field& field, const CameraDesc& camera) {
    if (field.impl_.get() != impl_->field)
        return invalid("render: not the field this renderer was created for (create a renderer for it)");
    if (!finite(camera.eye) || !finite(camera.target))
        return invalid("camera: eye " + text(camera.eye) + " and target " + text(camera.target) + " must be finite");
    if (!(camera.fovDegrees > 0.0f && camera.fovDegrees < 180.0f))
        return invalid("camera.fovDegrees: must be in (0, 180), got " + std::to_string(camera.fovDegrees));
    if (glm::length(toGlm(camera.target) - toGlm(camera.eye)) < 1e-6f)
        return invalid("camera: eye and target are both " + text(camera.eye));
    return guarded([&]() -> Expected<void> {
        Impl& m = *impl_;
        const Stage& stage = field.impl_->stage;
        gpu::FrameSlot& slot = gpu::acquireSlot(m.ctx, m.renderer, 0);
        if (Status ok = gpu::writeSegments(m.renderer, slot, stage.matrices); !ok) return invalid(ok.error());
        gpu::setSceneryCounts(slot, buildScenery(stage, gpu::sceneryTarget(slot)));  // the field's spheres
        float distance = 0.0f;
        const glm::mat4 viewProj = cameraViewProjection(camera, float(width()) / float(height()), distance);
        gpu::submitFrame(m.ctx, m.renderer, slot, gpu::Skinning::Gpu,
                         gpu::makePushConstants(viewProj, gpu::stageLighting(stage, distance)));
        gpu::acquireSlot(m.ctx, m.renderer, 0);  // waits: the readback holds this frame
        m.rendered = true;
        return {};
    });
}

Expected<void> Renderer::readPixels(uint8_t* out, size_t bytes) const {
    if (!impl_->rendered) return invalid("readPixels: nothing rendered yet");
    if (out == nullptr) return invalid("readPixels: the array is null");
    const std::span<const uint8_t> pixels = gpu::readbackPixels(impl_->renderer.slots[0]);
    if (bytes < pixels.size())
        return Error{ErrorCode::BufferTooSmall, "readPixels: the array holds " + std::to_string(bytes) +
                                                    " bytes; the image has " + std::to_string(pixels.size())};
    std::memcpy(out, pixels.data(), pixels.size());
    return {};
}

Expected<Image> Renderer::image() const {
    return guarded([&]() -> Expected<Image> {
        Image image{width(), height(), std::vector<uint8_t>(size_t(width()) * height() * 4)};
        if (Expected<void> ok = readPixels(image.rgba.data(), image.rgba.size()); !ok) return ok.error();
        return image;
    });
}

Expected<void> writePng(const Image& image, const std::string& path) {
    if (image.width == 0 || image.height == 0 || image.rgba.size() != size_t(image.width) * image.height * 4)
        return invalid("writePng: a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                       " image needs " + std::to_string(size_t(image.width) * image.height * 4) + " bytes, got " +
                       std::to_string(image.rgba.size()));
    return guarded([&]() -> Expected<void> {
        if (Status ok = frond::writePng(path, ImageRgba{image.width, image.height, image.rgba}); !ok)
            return Error{ErrorCode::Input, ok.error()};
        return {};
    });
}

int Renderer::validationMessages() const { return gpu::validationMessages(impl_->ctx); }

}  // namespace frond::api
