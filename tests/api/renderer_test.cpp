// The public renderer (include/frond/renderer.hpp) as a host sees it, through frond::renderer
// alone: it draws the field the host stepped, where the host's camera looks, and every bad
// call is an Error, never a throw or an abort. Run with FROND_VALIDATION=1 (tests.cmake): any
// validation message fails.
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include <frond/renderer.hpp>

namespace {

using namespace frond::api;

// Levels (of 255) a channel may differ from the clear colour and still be background: the clear
// colour is written exactly, so anything past rounding is the plant.
constexpr int kBackgroundLevels = 2;

struct Coverage {
    double share = 0.0;     // of all pixels, the plant's
    double centreX = 0.0;   // mean column of the plant's pixels, 0 .. 1 left to right
};

// The plant's pixels: those not the colour of the top left corner, which no plant reaches.
Coverage coverage(const Image& image) {
    const uint8_t* bg = image.rgba.data();
    size_t count = 0;
    double sumX = 0.0;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const uint8_t* p = &image.rgba[(size_t(y) * image.width + x) * 4];
            bool plant = false;
            for (int c = 0; c < 3; ++c) plant = plant || std::abs(int(p[c]) - int(bg[c])) > kBackgroundLevels;
            if (plant) {
                ++count;
                sumX += (x + 0.5) / image.width;
            }
        }
    return {double(count) / (double(image.width) * image.height), count ? sumX / double(count) : 0.0};
}

Field oneField(Vec3 wind) {
    FieldDesc d = defaultFieldDesc();
    d.wind = wind;
    Expected<Field> field = Field::create(d);
    EXPECT_TRUE(field) << field.error().message;
    return std::move(*field);
}

RendererDesc small() {
    RendererDesc d;
    d.width = 96;
    d.height = 96;
    d.samples = 1;
    return d;
}

TEST(Renderer, DrawsThePlantWhereTheCameraLooksAndItsLeanInTheWind) {
    Field field = oneField({1.2f, 0.0f, 0.0f});
    Expected<Renderer> renderer = Renderer::create(field, small());
    ASSERT_TRUE(renderer) << renderer.error().message;
    const CameraDesc camera;  // from +Z: world +X is to the right
    ASSERT_TRUE(renderer->render(field, camera));
    Expected<Image> rest = renderer->image();
    ASSERT_TRUE(rest);
    ASSERT_EQ(rest->rgba.size(), size_t(96) * 96 * 4);
    const Coverage atRest = coverage(*rest);
    // The potted plant from 1 m: 0.074 of the frame on lavapipe; a third either way for another
    // rasteriser's edges, far from an empty frame or the pot alone.
    EXPECT_GT(atRest.share, 0.05);
    EXPECT_LT(atRest.share, 0.10);
    // Looking away from it: nothing of the plant.
    ASSERT_TRUE(renderer->render(field, CameraDesc{{0.0f, 0.3f, 1.0f}, {0.0f, 0.3f, 2.0f}, 35.0f}));
    EXPECT_EQ(coverage(*renderer->image()).share, 0.0);

    ASSERT_TRUE(field.step(int(std::lround(1.0 / field.dt()))));  // 1 s in the wind along +X
    ASSERT_TRUE(renderer->render(field, camera));
    const Coverage blown = coverage(*renderer->image());
    // The lean moves the plant's pixels right: 5.2 pixels of the 96 on lavapipe; more than two
    // is no rounding of a still plant.
    EXPECT_GT(blown.centreX - atRest.centreX, 2.0 / 96.0) << atRest.centreX << " -> " << blown.centreX;
    EXPECT_EQ(renderer->validationMessages(), 0);
}

TEST(Renderer, BadDescriptionsAreErrors) {
    Field field = oneField({0.5f, 0.0f, 0.0f});
    RendererDesc d = small();
    d.width = 0;
    Expected<Renderer> zero = Renderer::create(field, d);
    ASSERT_FALSE(zero);
    EXPECT_EQ(zero.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(zero.error().message.find("size"), std::string::npos) << zero.error().message;
    d = small();
    d.samples = 3;
    Expected<Renderer> three = Renderer::create(field, d);
    ASSERT_FALSE(three);
    EXPECT_NE(three.error().message.find("samples"), std::string::npos) << three.error().message;
    d = small();
    d.width = 1u << 24;  // past any device's largest image
    Expected<Renderer> huge = Renderer::create(field, d);
    ASSERT_FALSE(huge);
    EXPECT_EQ(huge.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(huge.error().message.find("largest image"), std::string::npos) << huge.error().message;
    d = small();
    d.device = "no such device anywhere";
    Expected<Renderer> none = Renderer::create(field, d);
    ASSERT_FALSE(none);
    EXPECT_EQ(none.error().code, ErrorCode::Input);
}

TEST(Renderer, BadCallsAreErrorsAndDrawNothing) {
    Field field = oneField({0.5f, 0.0f, 0.0f});
    Field other = oneField({0.5f, 0.0f, 0.0f});
    Expected<Renderer> renderer = Renderer::create(field, small());
    ASSERT_TRUE(renderer) << renderer.error().message;
    std::vector<uint8_t> pixels(size_t(96) * 96 * 4);
    Expected<void> early = renderer->readPixels(pixels.data(), pixels.size());
    ASSERT_FALSE(early);
    EXPECT_EQ(early.error().code, ErrorCode::InvalidArgument);

    CameraDesc nan;
    nan.eye.x = std::nanf("");
    EXPECT_EQ(renderer->render(field, nan).error().code, ErrorCode::InvalidArgument);
    CameraDesc same;
    same.target = same.eye;
    EXPECT_EQ(renderer->render(field, same).error().code, ErrorCode::InvalidArgument);
    CameraDesc wide;
    wide.fovDegrees = 180.0f;
    EXPECT_EQ(renderer->render(field, wide).error().code, ErrorCode::InvalidArgument);
    Expected<void> wrong = renderer->render(other, CameraDesc{});
    ASSERT_FALSE(wrong);
    EXPECT_NE(wrong.error().message.find("not the field"), std::string::npos) << wrong.error().message;
    EXPECT_FALSE(renderer->readPixels(pixels.data(), pixels.size())) << "a refused render drew";

    ASSERT_TRUE(renderer->render(field, CameraDesc{}));
    Expected<void> shortArray = renderer->readPixels(pixels.data(), pixels.size() - 1);
    ASSERT_FALSE(shortArray);
    EXPECT_EQ(shortArray.error().code, ErrorCode::BufferTooSmall);
    EXPECT_EQ(renderer->readPixels(nullptr, pixels.size()).error().code, ErrorCode::InvalidArgument);
    EXPECT_TRUE(renderer->readPixels(pixels.data(), pixels.size()));
    EXPECT_EQ(renderer->validationMessages(), 0);
}

}  // namespace
