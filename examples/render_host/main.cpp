// A host that renders frond's plant offscreen with frond::renderer: the default plant grown, its
// field stepped 1 s in a steady wind, one frame drawn from the host's camera and read back as
// RGBA8; it fails unless the plant covers a plausible share of the frame (see kMinShare), and
// with FROND_VALIDATION=1 unless the validation layer stayed silent.
//   render_host [OUT.png]
// Exit 0, 1 on a frame that fails its check, or 2 with frond's one-line error on stderr.
#include <cstdio>
#include <cstdlib>

#include <frond/renderer.hpp>

namespace {

// Share of the 320x240 frame the plant covers from the camera below, measured on lavapipe:
// 0.086 at rest, 0.090 after 1 s in this wind; the pot and stem alone (no leaves) 0.045. The
// bounds keep a fifth of the measure either way for another rasteriser's edges and fail a frame
// whose leaves are missing, or one drawn somewhere else.
constexpr double kMinShare = 0.07, kMaxShare = 0.11;

int fail(const frond::api::Error& e) {
    std::fprintf(stderr, "render_host: %s\n", e.message.c_str());
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    namespace api = frond::api;
    api::FieldDesc desc = api::defaultFieldDesc();
    desc.wind = {0.9f, 0.0f, 0.3f};
    api::Expected<api::Field> field = api::Field::create(desc);
    if (!field) return fail(field.error());
    if (api::Expected<void> ok = field->step(int(1.0 / double(field->dt()) + 0.5)); !ok) return fail(ok.error());

    api::RendererDesc rd;
    rd.width = 320;
    rd.height = 240;
    api::Expected<api::Renderer> renderer = api::Renderer::create(*field, rd);
    if (!renderer) return fail(renderer.error());
    const api::CameraDesc camera{{0.3f, 0.3f, 0.75f}, {0.0f, 0.2f, 0.0f}, 35.0f};
    if (api::Expected<void> ok = renderer->render(*field, camera); !ok) return fail(ok.error());
    api::Expected<api::Image> image = renderer->image();
    if (!image) return fail(image.error());

    // The plant's pixels: any channel off the clear colour (the top left corner) by 3 levels or more.
    const unsigned char* bg = image->rgba.data();
    size_t plant = 0;
    for (size_t i = 0; i < image->rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c)
            if (std::abs(int(image->rgba[i + c]) - int(bg[c])) > 2) { ++plant; break; }
    const double share = double(plant) / (double(image->width) * image->height);
    std::printf("render_host: %ux%u on %s, the plant covers %.3f of the frame\n", image->width, image->height,
                renderer->deviceName().c_str(), share);
    if (argc > 1)
        if (api::Expected<void> ok = api::writePng(*image, argv[1]); !ok) return fail(ok.error());
    if (share < kMinShare || share > kMaxShare) {
        std::fprintf(stderr, "render_host: the plant covers %.3f of the frame, outside [%.2f, %.2f]\n", share,
                     kMinShare, kMaxShare);
        return 1;
    }
    if (int messages = renderer->validationMessages(); messages != 0) {
        std::fprintf(stderr, "render_host: %d validation message(s), printed above\n", messages);
        return 1;
    }
    return 0;
}
