// Impostors (engine/gpu/impostor.h): a far plant drawn as its baked cards covers nearly the
// pixels its mesh does, sways with it, is chosen beyond its distance and never nearer, on the
// GPU's lists and the CPU's alike, and fades in across the band without a pop; culling and the
// shadow pass still drop nothing that shows. One sample, validation on, as in every GpuTest.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/camera/camera.h"
#include "engine/camera/view_choice.h"
#include "engine/gpu/impostor.h"
#include "engine/gpu/shadow.h"
#include "engine/scene/scene.h"
#include "engine/stage/stage.h"
#include "tests/gpu/gpu_test.h"

namespace frond::test {
namespace {

// Where a frame differs from its clear colour (the default scene has no ground or sky).
std::vector<bool> mask(const ImageRgba& image) {
    const glm::vec3 c = gpu::RendererOptions{}.clearColor;
    const int clear[3] = {int(std::lround(c.r * 255)), int(std::lround(c.g * 255)), int(std::lround(c.b * 255))};
    std::vector<bool> m(image.pixels.size() / 4);
    for (size_t i = 0; i < m.size(); ++i)
        for (int k = 0; k < 3; ++k) m[i] = m[i] || std::abs(int(image.pixels[4 * i + size_t(k)]) - clear[k]) > 2;
    return m;
}

size_t count(const std::vector<bool>& m) { return size_t(std::count(m.begin(), m.end(), true)); }

double intersectionOverUnion(const std::vector<bool>& a, const std::vector<bool>& b) {
    size_t both = 0, either = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        both += a[i] && b[i];
        either += a[i] || b[i];
    }
    return either == 0 ? 0.0 : double(both) / double(either);
}

// The mean column of a mask's pixels.
double centroidX(const std::vector<bool>& m, uint32_t width) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < m.size(); ++i)
        if (m[i]) sum += double(i % width), ++n;
    return n ? sum / double(n) : 0.0;
}

// Pixels whose colour moved by more than 16 in some channel between two frames.
size_t changed(const ImageRgba& a, const ImageRgba& b) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4)
        for (size_t k = 0; k < 3; ++k)
            if (std::abs(int(a.pixels[i + k]) - int(b.pixels[i + k])) > 16) {
                ++n;
                break;
            }
    return n;
}

// Threshold values that force each side: the impostor's error then projects to far more (mesh
// alone) or far less (impostor alone) than the threshold.
constexpr float kMeshAlone = 1e-6f, kImpostorAlone = 1e6f;

class Impostors : public GpuTest {
protected:
    gpu::Renderer make(const Stage& stage, VkExtent2D size, bool gpuLists = true, int shadows = 0,
                       bool impostors = true) {
        gpu::RendererOptions ro;
        ro.size = size;
        ro.samples = 1;
        ro.framesInFlight = 1;
        ro.draw.lod = gpu::kLodAuto;
        ro.draw.gpuLists = gpuLists;
        ro.draw.shadows = shadows;
        ro.draw.impostors = impostors;
        gpu::Renderer r = gpu::createRenderer(ctx, ro, gpu::stageGeometry(stage));
        EXPECT_EQ(r.impostors, impostors);
        EXPECT_TRUE(r.materials.warnings.empty());
        return r;
    }
    ImageRgba frame(gpu::Renderer& r, const Stage& stage, const glm::mat4& viewProj, float impostorPixels,
                    gpu::DrawStats* stats = nullptr) {
        r.options.draw.impostorPixels = impostorPixels;
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, r, 0);
        EXPECT_TRUE(gpu::writeSegments(r, slot, stage.matrices));
        gpu::submitFrame(ctx, r, slot, gpu::Skinning::Gpu, gpu::makePushConstants(viewProj));
        gpu::acquireSlot(ctx, r, 0);
        if (stats) *stats = gpu::drawStats(r, slot);
        const std::span<const uint8_t> pixels = gpu::readbackPixels(slot);
        return {r.options.size.width, r.options.size.height, {pixels.begin(), pixels.end()}};
    }
};

// The default scene's potted plant at rest, its centre in view from `yaw`, `distance` metres
// off, the vertical field of view `fovY`.
glm::mat4 view(const Stage& stage, float yaw, float distance, float fovY, float aspect = 1.0f) {
    Camera c;
    c.target = 0.5f * (stage.bounds.min + stage.bounds.max);
    c.yaw = yaw;
    c.pitch = 0.1f;
    c.distance = distance;
    c.fovY = fovY;
    c.farPlane = 2.0f * distance + 10.0f;
    return viewProjection(c, aspect);
}

// Far off through a narrow lens (nearly orthographic, the plant 150 pixels tall): the cards'
// pixels against the mesh's, from a baked side and from halfway between two. At a baked side
// the card is the mesh's own picture, resampled: only its outline may differ, where a texel
// straddles a leaf's edge (a pixel at each side of every thin leaf: IoU above 0.8). Halfway the
// two crossed cards each show their side's picture squeezed by cos 45: the outline departs by up
// to the plant's depth times sin 45, which for this plant's broad leaves still leaves half the
// union shared (IoU above 0.5), and the area within a quarter of the mesh's.
TEST_F(Impostors, CoverNearlyTheMeshesPixels) {
    Stage stage = createStage(defaultScene());
    updateMatrices(stage);
    gpu::Renderer r = make(stage, {160, 160});
    const float height = stage.bounds.max.y - stage.bounds.min.y, distance = 40.0f;
    const float fovY = 2.0f * std::atan(0.55f * height / distance);
    for (float yaw : {0.0f, 0.5f * float(M_PI), 0.25f * float(M_PI)}) {
        const glm::mat4 vp = view(stage, yaw, distance, fovY);
        gpu::DrawStats meshStats, cardStats;
        const std::vector<bool> mesh = mask(frame(r, stage, vp, kMeshAlone, &meshStats));
        const std::vector<bool> card = mask(frame(r, stage, vp, kImpostorAlone, &cardStats));
        EXPECT_EQ(meshStats.impostors, 0u);
        EXPECT_EQ(cardStats.impostors, 1u);
        EXPECT_EQ(cardStats.triangles, gpu::kImpostorTriangles) << "four faces of four quads";
        const double iou = intersectionOverUnion(mesh, card), area = double(count(card)) / double(count(mesh));
        std::printf("yaw %.2f: mesh %zu pixels, impostor %zu, IoU %.3f\n", yaw, count(mesh), count(card), iou);
        EXPECT_GT(count(mesh), size_t(2000)) << "the plant should fill much of the frame";
        const bool baked = yaw < 0.5f * float(M_PI) + 1e-3f && std::fmod(yaw, 0.5f * float(M_PI)) < 1e-3f;
        EXPECT_GT(iou, baked ? 0.8 : 0.5) << "yaw " << yaw;
        EXPECT_NEAR(area, 1.0, baked ? 0.15 : 0.25) << "yaw " << yaw;
    }
    gpu::destroyRenderer(ctx, r);
}

// In a wind across the view the impostor's pixels move as the mesh's do: its cards are tagged
// to the stem's segments, so the same matrices sway both.
TEST_F(Impostors, SwayWithTheStem) {
    Scene scene = defaultScene();
    Stage stage = createStage(scene);
    updateMatrices(stage);
    gpu::Renderer r = make(stage, {160, 160});
    const float height = stage.bounds.max.y - stage.bounds.min.y, distance = 40.0f;
    const glm::mat4 vp = view(stage, 0.0f, distance, 2.0f * std::atan(0.6f * height / distance));
    const std::vector<bool> meshStill = mask(frame(r, stage, vp, kMeshAlone));
    const std::vector<bool> cardStill = mask(frame(r, stage, vp, kImpostorAlone));
    scene.wind.vector = glm::vec3(1.2f, 0.0f, 0.0f);  // yaw 0 looks along -Z: +X is the frame's right
    scene.wind.randomised = false;
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 1.5, 1 << 20, &pool);
    const std::vector<bool> meshWindy = mask(frame(r, stage, vp, kMeshAlone));
    const std::vector<bool> cardWindy = mask(frame(r, stage, vp, kImpostorAlone));
    const double meshShift = centroidX(meshWindy, 160) - centroidX(meshStill, 160);
    const double cardShift = centroidX(cardWindy, 160) - centroidX(cardStill, 160);
    std::printf("centroid moved downwind: mesh %.2f px, impostor %.2f px; IoU of the impostor still and windy %.3f\n",
                meshShift, cardShift, intersectionOverUnion(cardStill, cardWindy));
    EXPECT_GT(meshShift, 2.0) << "the wind should bend the plant visibly";
    // The cards bend at two joints where the mesh bends at every segment: their shift within
    // half the mesh's either way.
    EXPECT_GT(cardShift, 0.5 * meshShift);
    EXPECT_LT(cardShift, 1.5 * meshShift);
    EXPECT_LT(intersectionOverUnion(cardStill, cardWindy), 0.9) << "the impostor's pixels should move";
    gpu::destroyRenderer(ctx, r);
}

// A camera dollying out from near to far: the impostor never while its error projects to more
// than FROND_IMPOSTOR_BAND times the threshold, only the impostor once it projects to at most the
// threshold, both between; the GPU's choice and the CPU's alike, frame by frame.
TEST_F(Impostors, ChosenBeyondTheirDistanceAndNeverNearer) {
    Stage stage = createStage(defaultScene());
    updateMatrices(stage);
    std::vector<gpu::Renderer> renderers;
    for (bool gpuLists : {true, false}) renderers.push_back(make(stage, {160, 120}, gpuLists));
    const gpu::Instance& plant = renderers[0].geometry.instances[0];
    const float error = renderers[0].geometry.impostors[0].error, threshold = gpu::kDefaultImpostorPixels;
    int alone = 0, fading = 0, mesh = 0;
    for (float distance = 1.0f; distance < 60.0f; distance *= 1.08f) {
        const glm::mat4 vp = view(stage, 0.3f, distance, 0.6f, 160.0f / 120.0f);
        const float s = error * pixelsPerMetre(vp, 120.0f, glm::vec3(plant.sphere), plant.sphere.w) * plant.scale / threshold;
        gpu::DrawStats stats[2];
        for (size_t i = 0; i < 2; ++i) frame(renderers[i], stage, vp, threshold, &stats[i]);
        EXPECT_EQ(stats[0].plants, stats[1].plants) << "at " << distance << " m";
        EXPECT_EQ(stats[0].impostors, stats[1].impostors) << "at " << distance << " m";
        EXPECT_EQ(stats[0].triangles, stats[1].triangles) << "at " << distance << " m";
        const float margin = 0.01f;  // the fade's rounding to 1 / FROND_FADE_STEPS of the band
        if (s > FROND_IMPOSTOR_BAND + margin) {
            EXPECT_EQ(stats[0].impostors, 0u) << "an impostor nearer than its band, at " << distance << " m";
            EXPECT_EQ(stats[0].plants, 1u);
            ++mesh;
        } else if (s < 1.0f - margin) {
            EXPECT_EQ(stats[0].impostors, 1u) << "beyond the band, at " << distance << " m";
            EXPECT_EQ(stats[0].plants, 1u) << "the mesh drawn beyond the band, at " << distance << " m";
            EXPECT_EQ(stats[0].triangles, gpu::kImpostorTriangles);
            ++alone;
        } else if (s > 1.0f + margin && s < FROND_IMPOSTOR_BAND - margin) {
            EXPECT_EQ(stats[0].impostors, 1u) << "in the band, at " << distance << " m";
            EXPECT_EQ(stats[0].plants, 2u) << "in the band both are drawn, at " << distance << " m";
            ++fading;
        }
    }
    EXPECT_GT(mesh, 0);
    EXPECT_GT(fading, 0);
    EXPECT_GT(alone, 0);
    for (gpu::Renderer& r : renderers) gpu::destroyRenderer(ctx, r);
}

// A camera moving slowly out through the band: the frame changes by a small step each time.
// The pop a hard switch would make is the difference between the mesh and the impostor at one
// camera; the dither spreads it over the band's frames, so no frame may change by more than the
// same path without impostors does (the plant shrinking as the camera leaves) plus four times
// the pop's share of one band frame, and the largest step must stay well below the pop itself.
TEST_F(Impostors, FadeAcrossTheBandWithoutAPop) {
    Stage stage = createStage(defaultScene());
    updateMatrices(stage);
    gpu::Renderer r = make(stage, {160, 160});
    const float height = stage.bounds.max.y - stage.bounds.min.y;
    const float fovY = 0.05f, threshold = 12.0f;  // a band where the plant is large: the dither is seen
    // From where the plant's error projects to 1.7 times the threshold to 0.85 times.
    const float near = height / (2.0f * std::tan(0.5f * fovY)) * 0.55f;
    std::vector<ImageRgba> cards, meshes;
    std::vector<gpu::DrawStats> stats;
    float distance = near;  // 1.8 times the plant's height in view: moved out to 1.7 below
    const gpu::Instance& plant = r.geometry.instances[0];
    const float error = r.geometry.impostors[0].error;
    auto ratio = [&](float d) {
        const glm::mat4 vp = view(stage, 0.3f, d, fovY);
        return error * pixelsPerMetre(vp, 160.0f, glm::vec3(plant.sphere), plant.sphere.w) * plant.scale / threshold;
    };
    while (ratio(distance) > 1.7f) distance *= 1.01f;
    size_t bandFrames = 0, pop = 0;
    while (ratio(distance) > 0.85f) {
        const glm::mat4 vp = view(stage, 0.3f, distance, fovY);
        stats.emplace_back();
        cards.push_back(frame(r, stage, vp, threshold, &stats.back()));
        meshes.push_back(frame(r, stage, vp, kMeshAlone));
        if (stats.back().plants == 2) {
            ++bandFrames;
            pop = std::max(pop, changed(meshes.back(), frame(r, stage, vp, kImpostorAlone)));
        }
        distance *= 1.015f;
    }
    size_t worst = 0, baseline = 0;
    for (size_t f = 1; f < cards.size(); ++f) {
        worst = std::max(worst, changed(cards[f - 1], cards[f]));
        baseline = std::max(baseline, changed(meshes[f - 1], meshes[f]));
    }
    std::printf("%zu frames, %zu in the band; largest step %zu pixels (%zu without impostors), pop %zu\n",
                cards.size(), bandFrames, worst, baseline, pop);
    ASSERT_GE(bandFrames, size_t(10)) << "the band should span many frames of this slow camera";
    EXPECT_GT(pop, size_t(100)) << "mesh and impostor should differ, or the test shows nothing";
    EXPECT_LE(worst, baseline + 4 * pop / bandFrames);
    EXPECT_LT(worst, pop / 2) << "a step as large as a pop";
    gpu::destroyRenderer(ctx, r);
}

// A field of 100 plants with the sun's shadow, seen closely from one side so that many are
// outside the frame, under a threshold that puts the median plant in the band: some plants are
// cards, some fading, some meshes. Culling still changes no pixel (a culled plant, card or
// mesh, would have drawn nothing, and a plant outside the view still casts its shadow into
// it), and the device's lists draw what the CPU's do, within the few pixels where two surfaces
// meet at one depth and the lists' order decides (draw_list_test's bound).
TEST_F(Impostors, CullingAndShadowsDropNothingThatShows) {
    Scene scene = defaultScene();
    scene.field.plants = 100;
    scene.render.width = 320;
    scene.render.height = 240;
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.4f);
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 1.0, 1 << 20, &pool);
    glm::mat4 vp = glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 2.0f, 1.0f)) * stageViewProjection(stage, scene);
    glm::mat4 shift(1.0f);
    shift[3][0] = 1.5f;  // an off-axis view: clip x += 1.5 w
    vp = shift * vp;
    std::vector<gpu::Renderer> renderers;
    for (bool gpuLists : {true, false}) renderers.push_back(make(stage, {320, 240}, gpuLists, 1));
    ASSERT_TRUE(renderers[0].shadows);
    std::vector<float> projected;
    for (const gpu::Instance& p : renderers[0].geometry.instances)
        projected.push_back(renderers[0].geometry.impostors[p.mesh].error * p.scale *
                            pixelsPerMetre(vp, 240.0f, glm::vec3(p.sphere), p.sphere.w));
    std::nth_element(projected.begin(), projected.begin() + 50, projected.end());
    const float threshold = projected[50] / 1.25f;
    gpu::DrawStats stats[2];
    ImageRgba culled[2];
    for (size_t i = 0; i < 2; ++i) {
        renderers[i].options.draw.cull = false;
        const ImageRgba all = frame(renderers[i], stage, vp, threshold);
        renderers[i].options.draw.cull = true;
        culled[i] = frame(renderers[i], stage, vp, threshold, &stats[i]);
        EXPECT_EQ(compareImages(all, culled[i], 0).differingFraction, 0.0) << (i == 0 ? "GPU lists" : "CPU lists");
    }
    std::printf("%u plants drawn, %u as impostors\n", stats[0].plants, stats[0].impostors);
    EXPECT_GT(stats[0].impostors, 0u);
    EXPECT_GT(stats[0].plants, stats[0].impostors) << "some meshes should be drawn too";
    EXPECT_LT(stats[0].plants, 200u) << "the view should cull some plants";
    EXPECT_EQ(stats[0].plants, stats[1].plants);
    EXPECT_EQ(stats[0].impostors, stats[1].impostors);
    EXPECT_EQ(stats[0].triangles, stats[1].triangles);
    EXPECT_LE(compareImages(culled[0], culled[1], 8).differingFraction, 1e-4);
    for (gpu::Renderer& r : renderers) gpu::destroyRenderer(ctx, r);
}

// A field of 100 plants on ground in the sun, seen closely from one side, every plant drawn as
// its mesh (the impostor's threshold far below its error): the shadow pass casts a plant the
// view draws at FROND_SHADOW_CARD_LEVEL or coarser as its cards and a nearer one as its mesh,
// on the GPU's lists and the CPU's alike; without impostors every caster is a mesh.
// (shadow_test's CullingAndLevelsKeepTheirBoundsWithShadows bounds the picture they make.)
TEST_F(Impostors, FarPlantsCastTheirCards) {
    const Scene scene = fieldOnGround(100, 320, 240);
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 1.0, 1 << 20, &pool);
    glm::mat4 shift(1.0f);
    shift[3][0] = 0.5f;  // off axis: the near side's plants large, the far side's small
    const glm::mat4 vp = shift * glm::scale(glm::mat4(1.0f), glm::vec3(1.5f, 1.5f, 1.0f)) *
                         stageViewProjection(stage, scene);
    std::vector<gpu::Renderer> renderers;
    for (bool gpuLists : {true, false}) renderers.push_back(make(stage, {320, 240}, gpuLists, 1));
    renderers.push_back(make(stage, {320, 240}, true, 1, false));
    gpu::DrawStats stats[3];
    ImageRgba frames[3];
    for (size_t i = 0; i < 3; ++i) {
        renderers[i].options.draw.cull = false;  // every plant casts
        frames[i] = frame(renderers[i], stage, vp, kMeshAlone, &stats[i]);
    }
    // The CPU's choice of the view's levels: a plant at level 2 or 3 casts as its cards.
    uint32_t coarse = 0;
    for (uint32_t level : renderers[1].lists.cpuDrawn)
        coarse += level != kNoLevel && level >= FROND_SHADOW_CARD_LEVEL;
    std::printf("%u casters, %u as cards (%u by the CPU's levels)\n", stats[0].casters, stats[0].casterImpostors,
                coarse);
    EXPECT_EQ(stats[0].impostors, 0u) << "the view should draw meshes alone";
    EXPECT_EQ(stats[0].casters, 100u);
    EXPECT_EQ(stats[0].casterImpostors, coarse);
    EXPECT_GT(coarse, 0u) << "some plants should be far enough to cast their cards";
    EXPECT_LT(coarse, 100u) << "some plants should be near enough to cast a mesh";
    EXPECT_EQ(stats[1].casters, stats[0].casters);
    EXPECT_EQ(stats[1].casterImpostors, stats[0].casterImpostors);
    EXPECT_EQ(stats[2].casters, 100u);
    EXPECT_EQ(stats[2].casterImpostors, 0u) << "without impostors every caster is a mesh";
    EXPECT_LE(compareImages(frames[0], frames[1], 8).differingFraction, 1e-4) << "GPU lists against CPU lists";
    EXPECT_GT(compareImages(frames[2], frames[0], 0).differingFraction, 0.0) << "the cards should cast";
    for (gpu::Renderer& r : renderers) gpu::destroyRenderer(ctx, r);
}

// The mean display luminance (Rec. 709 weights on the 8-bit values) of a mask's pixels.
double meanLuma(const ImageRgba& image, const std::vector<bool>& m) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < m.size(); ++i)
        if (m[i]) {
            const uint8_t* p = &image.pixels[4 * i];
            sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            ++n;
        }
    return n ? sum / double(n) : 0.0;
}

// A stage of one plant of species `s` of scenes/meadow.json, its first variant at scale 1 and
// unturned (so that the baked sides are the azimuths 0, 90, 180 and 270 degrees), at rest.
Stage meadowPlant(const Scene& meadow, size_t s) {
    Scene scene = meadow;
    scene.ground.present = false;
    scene.field.density.clear();
    scene.field.densityMap.reset();
    scene.field.plants = 1;
    scene.field.yawDegrees = 0.0f;
    scene.field.species = {meadow.field.species[s]};
    scene.field.species[0].variants = 1;
    scene.field.species[0].scaleLo = scene.field.species[0].scaleHi = 1.0f;
    Stage stage = createStage(scene);
    updateMatrices(stage);
    return stage;
}

Result<Scene> meadowScene() {
    return loadScene((std::filesystem::path(__FILE__).parent_path() / "../../scenes/meadow.json").string());
}

// Each species of the meadow in its light (the sun and its shadow), as mesh and as cards at the
// same place and distance: 150 pixels tall (the bake's own size) and 28 (a far plant of the
// meadow, where mips below the atlas's picture are sampled), from the four baked sides and from
// the four halfway between. Over the plant's pixels the cards' mean brightness stays within
// kNear (kFar) of the mesh's. Before faceLight (impostor.cpp) the cards were up to 11.3 percent
// brighter near (wheat halfway; 9.1 grass, 7.2 daisy, 3.8 herb, 9.5 wheat, 0.2 the plant at the
// baked sides); after, within 5.5 either way (grass halfway): what is left is that estimate's,
// which counts every triangle's light with neither occlusion nor the plant's own shadow, over
// the sun's turns about the plant. Far, the daisies and the wheat drew nothing at all from
// halfway (a mip's texel of a head or an ear under the alpha cut) before kAlphaFloor; now their
// cards draw at least half the mesh's pixels (kCovered), and their brightness stays within kFar,
// wider than kNear because one sample hits the mesh's thin stems only here and there while the
// cards draw them whole: from the daisy's baked sides its cards cover 1.9 times the mesh's
// pixels, the extra ones the stem's green, and their mean is 18 percent below the mesh's, whose
// pixels are mostly its white head. (With four samples the mesh's outline blends with the sky
// and the alpha-tested cards' does not, which biases the mean more, the other way.)
TEST_F(Impostors, AsBrightAsTheirMeshes) {
    const Result<Scene> meadow = meadowScene();
    ASSERT_TRUE(meadow) << meadow.error();
    const char* names[] = {"grass", "daisy", "herb", "wheat", "plant"};
    ASSERT_EQ(meadow->field.species.size(), std::size(names));
    constexpr double kNear = 0.10, kFar = 0.20, kCovered = 0.5;
    for (size_t s = 0; s < std::size(names); ++s) {
        Stage stage = meadowPlant(*meadow, s);
        // The meshes are drawn without impostors, so that they cast their own shadows even where
        // their level would cast the cards (FROND_SHADOW_CARD_LEVEL): the bake's light is
        // compared with the mesh's, not with the cards' shadow on it (FarPlantsCastTheirCards).
        gpu::Renderer r = make(stage, {160, 160}, true, 1), meshes = make(stage, {160, 160}, true, 1, false);
        const float height = stage.bounds.max.y - stage.bounds.min.y, distance = 40.0f * height;
        for (float tall : {150.0f, 28.0f}) {
            const float fovY = 2.0f * std::atan(0.5f * height / distance * 160.0f / tall);
            for (float offset : {0.0f, 0.25f * float(M_PI)}) {
                double mesh = 0.0, card = 0.0, cover = 0.0;
                constexpr int kYaws = 4;
                for (int y = 0; y < kYaws; ++y) {
                    const glm::mat4 vp = view(stage, 0.5f * float(M_PI) * float(y) + offset, distance, fovY);
                    const ImageRgba meshImage = frame(meshes, stage, vp, kMeshAlone);
                    const ImageRgba cardImage = frame(r, stage, vp, kImpostorAlone);
                    const std::vector<bool> meshMask = mask(meshImage), cardMask = mask(cardImage);
                    mesh += meanLuma(meshImage, meshMask) / kYaws;
                    card += meanLuma(cardImage, cardMask) / kYaws;
                    cover += double(count(cardMask)) / double(std::max<size_t>(count(meshMask), 1)) / kYaws;
                }
                const char* from = offset > 0.0f ? "halfway" : "baked";
                std::printf("%-6s %3.0f px %-7s mesh luma %.1f, cards %.1f (%+.1f%%), cards' pixels %.2f of the mesh's\n",
                            names[s], tall, from, mesh, card, 100.0 * (card / mesh - 1.0), cover);
                const bool far = tall < 100.0f;
                EXPECT_NEAR(card / mesh, 1.0, far ? kFar : kNear) << names[s] << " " << tall << " px " << from;
                if (far) {
                    EXPECT_GT(cover, kCovered) << names[s] << " " << from;
                }
            }
        }
        gpu::destroyRenderer(ctx, r);
        gpu::destroyRenderer(ctx, meshes);
    }
}

// The viewer makes a new renderer of the same stage when the shadows are turned (U): the bake
// is kept for the same geometry and options, and drawn again for other ones (the shadows change
// the light the tiles are scaled to).
TEST_F(Impostors, BakeKeptForTheSameGeometry) {
    const Result<Scene> meadow = meadowScene();
    ASSERT_TRUE(meadow) << meadow.error();
    Stage stage = meadowPlant(*meadow, 1);
    Stage other = meadowPlant(*meadow, 3);
    const uint64_t before = gpu::impostorBakes();
    gpu::Renderer first = make(stage, {64, 64}, true, 1);
    gpu::Renderer again = make(stage, {64, 64}, true, 1);
    EXPECT_EQ(gpu::impostorBakes(), before + 1) << "the second renderer should reuse the bake";
    EXPECT_EQ(first.geometry.impostorAtlas, again.geometry.impostorAtlas);
    std::printf("bake %.1f ms, kept %.2f ms\n", first.impostorBakeMs, again.impostorBakeMs);
    gpu::Renderer unshadowed = make(stage, {64, 64}, true, 0);
    EXPECT_EQ(gpu::impostorBakes(), before + 2) << "other shadows, another light: baked again";
    EXPECT_NE(first.geometry.impostorAtlas, unshadowed.geometry.impostorAtlas);
    gpu::Renderer wheat = make(other, {64, 64}, true, 1);
    EXPECT_EQ(gpu::impostorBakes(), before + 3) << "another mesh: baked again";
    for (gpu::Renderer* r : {&first, &again, &unshadowed, &wheat}) gpu::destroyRenderer(ctx, *r);
}

}  // namespace
}  // namespace frond::test
