// The sun's shadow (engine/gpu/shadow.h, issue 20 part 4) on the device: a plant's shadow
// darkens the ground on its side away from the sun and nowhere else, nothing is shadowed with
// shadows off, and culling and levels of detail still remove no visible pixel with shadows on,
// a plant outside the view casting into it included. Validation on, as in every GpuTest.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/stage/stage.h"
#include "tests/gpu/gpu_test.h"

namespace frond::test {
namespace {

// One plant at the origin on flat ground (a ground's relief of 0), standing still at rest.
Scene plantOnFlatGround() {
    Scene scene = defaultScene();
    scene.field.plants = 1;
    scene.ground.present = true;
    scene.ground.height = 0.0f;
    scene.ground.size = 4.0f;
    scene.pose.kind = PoseKind::Rest;
    return scene;
}

// Looking straight down at `centre` (flat ground at y = 0), `half` metres from the centre to
// each edge: world x across the frame, world z down it, depth over [-1, 3] m of height.
glm::mat4 topDown(glm::vec3 centre, float half) {
    glm::mat4 m(0.0f);
    m[0][0] = 1.0f / half;   // x_ndc = (x - cx) / half
    m[2][1] = 1.0f / half;   // y_ndc = (z - cz) / half
    m[1][2] = -0.25f;        // depth = (3 - y) / 4
    m[3][0] = -centre.x / half;
    m[3][1] = -centre.z / half;
    m[3][2] = 0.75f;
    m[3][3] = 1.0f;
    return m;
}

// A sun low in +x, so that a shadow runs out along -x for three times the caster's height.
gpu::Lighting lowSun() {
    gpu::Lighting l;
    l.sunDirection = glm::vec3(1.0f, 0.3f, 0.0f);
    return l;
}

class Shadows : public GpuTest {
protected:
    // One frame of `geometry` with the stage's matrices drawn with `d` from `viewProj` under
    // `lighting`, one sample; `stats` receives what the view drew.
    ImageRgba frame(const Stage& stage, gpu::Geometry geometry, gpu::Skinning skinning, const gpu::DrawOptions& d,
                    const glm::mat4& viewProj, const gpu::Lighting& lighting, gpu::DrawStats* stats = nullptr,
                    VkExtent2D size = {kSide, kSide}) {
        return renderGeometry(stage, std::move(geometry), size, skinning, 1, d, viewProj, lighting, stats);
    }

    static constexpr uint32_t kSide = 256;
};

gpu::DrawOptions shadows(bool on, int lod = 0, bool cull = true) {
    gpu::DrawOptions d;
    d.lod = lod;
    d.cull = cull;
    d.shadows = on ? 1 : 0;
    return d;
}

// The stage with its plants carried 50 m along +x: out of every view here and out of the shadow
// map (fitted to the plants' spheres where they stand), so its frame is the bare ground's.
Stage plantsAway(const Stage& stage) {
    Stage away = stage;
    for (SegmentMatrix& m : away.matrices) m.rows[0].w += 50.0f;
    return away;
}

// The world x-z box the plant's vertices cover, as skinned by the stage's matrices.
struct Footprint {
    glm::vec2 lo{INFINITY}, hi{-INFINITY};
    float height = 0.0f;
};
Footprint footprint(const Stage& stage) {
    const gpu::Geometry g = gpu::stageGeometry(stage);
    Footprint f;
    for (const gpu::Instance& inst : g.instances) {
        const gpu::MeshData& mesh = g.meshes[inst.mesh];
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            const SegmentMatrix& m = stage.matrices[inst.segmentBase + mesh.tags[v]];
            const glm::vec4 p(mesh.positions[v], 1.0f);
            const glm::vec3 w(glm::dot(m.rows[0], p), glm::dot(m.rows[1], p), glm::dot(m.rows[2], p));
            f.lo = glm::min(f.lo, glm::vec2(w.x, w.z));
            f.hi = glm::max(f.hi, glm::vec2(w.x, w.z));
            f.height = std::max(f.height, w.y);
        }
    }
    return f;
}

// Mean luminance (0..255) of the pixels over ground x in [x0, x1], z in [z0, z1], seen by topDown.
double groundMean(const ImageRgba& image, glm::vec3 centre, float half, float x0, float x1, float z0, float z1) {
    double sum = 0.0;
    size_t n = 0;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            const float wx = centre.x + ((float(x) + 0.5f) / float(image.width) * 2.0f - 1.0f) * half;
            const float wz = centre.z + ((float(y) + 0.5f) / float(image.height) * 2.0f - 1.0f) * half;
            if (wx < x0 || wx > x1 || wz < z0 || wz > z1) continue;
            const uint8_t* p = &image.pixels[(size_t(y) * image.width + x) * 4];
            sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            ++n;
        }
    EXPECT_GT(n, 50u) << "too few ground pixels in [" << x0 << ", " << x1 << "]";
    return n ? sum / double(n) : 0.0;
}

// The ground beside the plant, on its two sides along the sun's azimuth (+x toward the sun)
// beyond the plant's own footprint: with shadows the side away from the sun is darker than the
// same ground with no plant at all, by a margin far past rounding; the sun's side is unchanged
// (within the one level the shadow's shading may round to). With shadows off both sides equal
// the bare ground drawn without shadows exactly: nothing is shadowed. On every skinning path.
TEST_F(Shadows, APlantsShadowDarkensTheGroundAwayFromTheSun) {
    const Scene scene = plantOnFlatGround();
    Stage stage = createStage(scene);
    poseStage(stage, scene.pose, 0.0);
    const Footprint f = footprint(stage);
    ASSERT_GT(f.height, 0.05f);
    const float reach = f.height / 0.3f;  // the low sun's shadow length of the plant's top
    const float half = 0.5f * (reach + (f.hi.x - f.lo.x)) + 0.1f;
    const glm::vec3 centre(0.5f * (f.lo.x - reach + f.hi.x), 0.0f, 0.0f);
    const glm::mat4 viewProj = topDown(centre, half);
    const float z0 = f.lo.y, z1 = f.hi.y;  // the band the plant's shadow lies across
    // Ground bands a plant's length long on either side, a centimetre clear of its footprint.
    const float band = std::min(f.height, 0.5f * reach);
    const float awayHi = f.lo.x - 0.01f, sunLo = f.hi.x + 0.01f;
    const Stage away = plantsAway(stage);
    const ImageRgba bare = frame(away, gpu::stageGeometry(stage), gpu::Skinning::Gpu, shadows(true), viewProj, lowSun());
    const double bareAway = groundMean(bare, centre, half, awayHi - band, awayHi, z0, z1);
    const double bareSun = groundMean(bare, centre, half, sunLo, sunLo + band, z0, z1);
    const ImageRgba bareOff = frame(away, gpu::stageGeometry(stage), gpu::Skinning::Gpu, shadows(false), viewProj, lowSun());
    for (gpu::Skinning skinning : {gpu::Skinning::Gpu, gpu::Skinning::Cpu, gpu::Skinning::Static}) {
        SCOPED_TRACE(gpu::skinningName(skinning));
        const gpu::Geometry g = gpu::stageGeometry(stage);
        const ImageRgba on = frame(stage, g, skinning, shadows(true), viewProj, lowSun());
        const ImageRgba off = frame(stage, g, skinning, shadows(false), viewProj, lowSun());
        const double onAway = groundMean(on, centre, half, awayHi - band, awayHi, z0, z1);
        const double onSun = groundMean(on, centre, half, sunLo, sunLo + band, z0, z1);
        std::printf("%s: ground away from the sun %.1f (bare %.1f), toward it %.1f (bare %.1f)\n",
                    gpu::skinningName(skinning), onAway, bareAway, onSun, bareSun);
        // A shadow takes the sun's share of the ground's light; across a band the stem and
        // leaves cover only part of, 5% of the mean is far beyond any rounding (1 level is 0.4%).
        EXPECT_LT(onAway, 0.95 * bareAway) << "no shadow on the side away from the sun";
        EXPECT_NEAR(onSun, bareSun, 1.0) << "the sun's side was shaded";
        EXPECT_EQ(groundMean(off, centre, half, awayHi - band, awayHi, z0, z1),
                  groundMean(bareOff, centre, half, awayHi - band, awayHi, z0, z1))
            << "shadows off shaded the ground";
        EXPECT_EQ(groundMean(off, centre, half, sunLo, sunLo + band, z0, z1),
                  groundMean(bareOff, centre, half, sunLo, sunLo + band, z0, z1));
    }
}

// The view sees only ground where the plant's shadow falls, the plant itself outside it: the
// view culls the plant, the shadow pass keeps it (its sphere swept along the sun's rays), so
// the culled frame is the unculled one pixel for pixel, and both show the shadow.
TEST_F(Shadows, APlantOutsideTheViewStillCastsIntoIt) {
    const Scene scene = plantOnFlatGround();
    Stage stage = createStage(scene);
    poseStage(stage, scene.pose, 0.0);
    const Footprint f = footprint(stage);
    const gpu::Geometry g = gpu::stageGeometry(stage);
    const glm::vec4 sphere = g.instances[0].sphere;
    // Centred on the shadow's far half, where its distance from the sphere passes the sphere's
    // radius and the view's own half-width.
    const float reach = f.height / 0.3f, half = 0.15f * reach;
    const glm::vec3 centre(f.lo.x - 0.75f * reach, 0.0f, 0.0f);
    ASSERT_GT(std::abs(centre.x - sphere.x), sphere.w + 1.5f * half) << "the plant's sphere reaches into the view";
    const glm::mat4 viewProj = topDown(centre, half);
    for (gpu::Skinning skinning : {gpu::Skinning::Gpu, gpu::Skinning::Cpu}) {
        SCOPED_TRACE(gpu::skinningName(skinning));
        gpu::DrawStats culledStats;
        const ImageRgba culled = frame(stage, g, skinning, shadows(true), viewProj, lowSun(), &culledStats);
        const ImageRgba all = frame(stage, g, skinning, shadows(true, 0, false), viewProj, lowSun());
        const ImageRgba bare = frame(plantsAway(stage), g, skinning, shadows(true), viewProj, lowSun());
        EXPECT_EQ(culledStats.plants, 0u) << "the view should cull the plant";
        EXPECT_EQ(compareImages(all, culled, 0).differingFraction, 0.0) << "culling removed the shadow's pixels";
        const double shaded = groundMean(culled, centre, half, centre.x - half, centre.x + half, -half, half);
        const double plain = groundMean(bare, centre, half, centre.x - half, centre.x + half, -half, half);
        EXPECT_LT(shaded, 0.99 * plain) << "no shadow in the view";
    }
}

// A field on hills, with shadows: culling leaves every pixel of draw_list_test's close
// off-axis view as it was; and in its LOD test's frame (100 plants after 1.5 s of wind at
// 640x360) LOD auto stays within the bound fixed there for the meshes as made, 2% of pixels
// by more than 8, with its casters a level coarser still, and on the GPU path with impostors
// too, the plants the view draws at FROND_SHADOW_CARD_LEVEL or coarser casting their cards.
TEST_F(Shadows, CullingAndLevelsKeepTheirBoundsWithShadows) {
    const Scene scene = fieldOnGround(100, 640, 360);
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 1.5, 1 << 20, &pool);
    const gpu::Lighting light;  // the default sun
    const glm::mat4 wide = stageViewProjection(stage, scene);
    glm::mat4 shift(1.0f);
    shift[3][0] = 3.0f;  // an off-axis view of one side of the field
    const glm::mat4 close = shift * glm::scale(glm::mat4(1.0f), glm::vec3(4.0f, 4.0f, 1.0f)) * wide;
    const gpu::Geometry g = gpu::stageGeometry(stage);
    const VkExtent2D size = {640, 360};
    for (gpu::Skinning skinning : {gpu::Skinning::Gpu, gpu::Skinning::Cpu}) {
        SCOPED_TRACE(gpu::skinningName(skinning));
        gpu::DrawStats culledStats;
        const ImageRgba all = frame(stage, g, skinning, shadows(true, 0, false), close, light);
        const ImageRgba culled = frame(stage, g, skinning, shadows(true, 0, true), close, light, &culledStats);
        EXPECT_LT(culledStats.plants, 70u) << "the view should leave many plants out";
        EXPECT_EQ(compareImages(all, culled, 0).differingFraction, 0.0) << "culling with shadows changed pixels";
        const ImageRgba off = frame(stage, g, skinning, shadows(true, 0), wide, light, nullptr, size);
        const ImageRgba automatic = frame(stage, g, skinning, shadows(true, gpu::kLodAuto), wide, light, nullptr, size);
        const ImageDiff diff = compareImages(off, automatic, 8);
        EXPECT_LE(diff.differingFraction, 0.02) << diff.differingFraction * 100 << "% of pixels differ";
        std::printf("%s: LOD auto against off with shadows: %.3f%% of pixels differ by more than 8\n",
                    gpu::skinningName(skinning), diff.differingFraction * 100);
        if (skinning != gpu::Skinning::Gpu) continue;  // impostors are the GPU path's
        gpu::DrawOptions cards = shadows(true, gpu::kLodAuto);
        cards.impostors = true;
        cards.impostorPixels = 1e-6f;  // the view draws every plant as its mesh
        gpu::DrawStats cardStats;
        const ImageDiff cardDiff =
            compareImages(off, frame(stage, g, skinning, cards, wide, light, &cardStats, size), 8);
        EXPECT_EQ(cardStats.impostors, 0u);
        EXPECT_GT(cardStats.casterImpostors, 0u) << "some plants should cast their cards";
        EXPECT_LE(cardDiff.differingFraction, 0.02) << cardDiff.differingFraction * 100 << "% of pixels differ";
        std::printf("%s with impostors, %u of %u casters cards: %.3f%% of pixels differ by more than 8\n",
                    gpu::skinningName(skinning), cardStats.casterImpostors, cardStats.casters,
                    cardDiff.differingFraction * 100);
    }
}

}  // namespace
}  // namespace frond::test
