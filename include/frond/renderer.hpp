// frond's offscreen renderer for a host program (frond::renderer, over frond::motion): draws a
// frond::api::Field as frond render does (its plants skinned on the GPU by the field's segment
// matrices, the one sun, optionally the sun's shadow) into an image the host reads back as
// RGBA8. The host steps the field (Field::step), then renders a frame from its camera.
// No Vulkan, GLM or frond internals in this header; the renderer makes its own Vulkan instance
// and device (a GPU, or lavapipe on a machine without one). Nothing here throws or aborts: a
// failure is an Error (a Vulkan call that failed or a lost device is ErrorCode::System), and
// the process lives on. docs/embedding.md walks through it; examples/render_host uses it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "frond/frond.hpp"

namespace frond::api {

// What a renderer is made with. Start from these defaults.
struct RendererDesc {
    uint32_t width = 640, height = 480;  // pixels, 1 .. the device's largest 2D image
    uint32_t samples = 0;  // per pixel: 1, 2, 4 or 8 (clamped to what the device has); 0: 4 on a
                           // GPU, 1 on a CPU device, which rasterises every sample itself
    bool shadows = false;  // the sun's shadow map: the plants shade each other
    std::string device;    // a substring of the Vulkan device's name; empty: FROND_DEVICE or the best
    bool validation = false;  // the Khronos validation layer (also on with FROND_VALIDATION=1)
};

// Where the frame is seen from: world metres, +Y up.
struct CameraDesc {
    Vec3 eye{0.0f, 0.3f, 1.0f};
    Vec3 target{0.0f, 0.15f, 0.0f};  // not equal to eye
    float fovDegrees = 35.0f;        // vertical field of view, (0, 180)
};

// RGBA8 pixels, rows top to bottom, tightly packed (width * 4 bytes a row), gamma-encoded
// (sRGB), alpha 255.
struct Image {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba;
};

// `image` as a PNG file at `path`, whole or not at all (a temporary file moved into place). An
// image whose size does not match its pixels: InvalidArgument; a path that cannot be
// written: Input, naming it.
FROND_API Expected<void> writePng(const Image& image, const std::string& path);

// An offscreen renderer for one field: the field's plants as they were when it was created
// (create it again after making another field), which must outlive it. Move-only (a moved-from
// renderer may only be assigned or destroyed); one thread at a time.
class FROND_API Renderer {
public:
    // The device, the image and the field's meshes uploaded. An Error for a size or sample count
    // out of range (InvalidArgument), no Vulkan device (Input, with each device's reason), a
    // field too large for the device (OutOfMemory) or a failed Vulkan call (System).
    static Expected<Renderer> create(const Field& field, const RendererDesc& desc = {});

    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;
    ~Renderer();

    uint32_t width() const;
    uint32_t height() const;
    std::string deviceName() const;

    // Draws `field` (the one it was created for) with its current matrices (as its last step
    // left them) from `camera` and waits for the frame. A camera not finite, eye at target or a
    // field not this renderer's: InvalidArgument, nothing drawn.
    Expected<void> render(const Field& field, const CameraDesc& camera);

    // The last frame's pixels into out[0 .. bytes): width() * height() * 4 bytes (shorter:
    // BufferTooSmall). Before the first render: InvalidArgument.
    Expected<void> readPixels(uint8_t* out, size_t bytes) const;
    Expected<Image> image() const;

    // Warnings and errors the validation layer reported so far (0 without it).
    int validationMessages() const;

private:
    struct Impl;
    explicit Renderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace frond::api
