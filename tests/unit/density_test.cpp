// A scatter thinned by its limits (engine/stage/placement.h placeFieldOnGround): fewer plants
// where the density map is darker, in proportion; none on ground steeper than the slope limit
// or outside the height range; the same layout from the same seed; a field without limits as
// it always was; the stage standing its plants on the ground they were judged on.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "engine/stage/ground.h"
#include "engine/stage/placement.h"
#include "engine/stage/stage.h"

namespace frond {
namespace {

std::shared_ptr<const ImageGrey16> map(uint32_t width, uint32_t height, uint16_t left, uint16_t right) {
    ImageGrey16 m;
    m.width = width;
    m.height = height;
    m.values.resize(size_t(width) * height);
    for (uint32_t j = 0; j < height; ++j)
        for (uint32_t i = 0; i < width; ++i) m.values[size_t(j) * width + i] = i < width / 2 ? left : right;
    return std::make_shared<const ImageGrey16>(std::move(m));
}

FieldDef scatterDef(int plants, float spacing, uint32_t seed = 7) {
    return FieldDef{.layout = FieldLayout::Scatter, .plants = plants, .spacing = spacing, .seed = seed};
}

// Rolling noise with slopes from level to well over 45 degrees and heights over about 3 m.
GroundDef hills(float size = 0.0f) {
    GroundDef g;
    g.present = true;
    g.size = size;
    g.height = 3.0f;
    g.scale = 4.0f;
    g.octaves = 3;
    g.seed = 5;
    return g;
}

size_t countIn(const std::vector<PlantPlace>& places, float half) {
    return size_t(std::count_if(places.begin(), places.end(), [&](const PlantPlace& p) {
        return std::max(std::abs(p.position.x), std::abs(p.position.y)) < half;
    }));
}

// The slope as the test measures it, by its own central differences of the drawn surface a
// ground cell either way (the width placement.h names), in degrees.
float slopeAt(const Ground& g, glm::vec2 p) {
    const float d = g.size / float(g.cells);
    const float sx = (groundHeight(g, p.x + d, p.y) - groundHeight(g, p.x - d, p.y)) / (2.0f * d);
    const float sz = (groundHeight(g, p.x, p.y + d) - groundHeight(g, p.x, p.y - d)) / (2.0f * d);
    return std::atan(std::hypot(sx, sz)) * 180.0f / std::numbers::pi_v<float>;
}

// Float rounding of a slope computed twice from the same heights, in degrees.
constexpr float kSlopeRounding = 1e-3f;

// Black on the left half, white on the right. The map is bilinear between pixel centres, so
// the density rises from 0 to 1 across the middle pixel of 64: the left half's share of the
// density's mass is (1/2)^2 / (2 * 63) / (1/2), about 0.4%, so of 2,000 plants about 8 stand
// left of the middle (binomial spread about 3). The bound, a fiftieth (40 plants), is five
// times that expectation and over ten spreads above it: a thinning that lets dark ground hold
// even a tenth of its full density fails it.
TEST(Density, ADarkLeftHalfHoldsAlmostNoPlants) {
    FieldDef f = scatterDef(2000, 1.0f);
    f.densityMap = map(64, 8, 0, 65535);
    const std::vector<PlantPlace> places = placeFieldOnGround(f, GroundDef{}, 1.0f, 8, 0.5f).places;
    ASSERT_EQ(places.size(), 2000u);
    const auto left = std::count_if(places.begin(), places.end(), [](const PlantPlace& p) { return p.position.x < 0.0f; });
    EXPECT_LE(left, 2000 / 50);
}

// A 50% grey map keeps each candidate of the same Poisson-disk scatter with probability 1/2,
// so a window that holds N plants of the white field holds a binomial(N, 1/2) count of the
// grey one: about N/2, with spread sqrt(N)/2. The window is the middle of the white field
// (within 0.9 of its extent each way, inside both fields' squares); the tolerance is
// four spreads of the ratio, 2 / sqrt(N) (about 0.05 for N ~ 1,600).
TEST(Density, HalfGreyGivesHalfTheDensityOfWhite) {
    FieldDef white = scatterDef(2000, 1.0f), grey = scatterDef(2000, 1.0f);
    white.densityMap = map(8, 8, 65535, 65535);
    grey.densityMap = map(8, 8, 32768, 32768);
    const std::vector<PlantPlace> w = placeFieldOnGround(white, GroundDef{}, 1.0f, 8, 0.5f).places;
    const std::vector<PlantPlace> g = placeFieldOnGround(grey, GroundDef{}, 1.0f, 8, 0.5f).places;
    ASSERT_EQ(g.size(), 2000u);
    float extent = 0.0f;
    for (const PlantPlace& p : w) extent = std::max({extent, std::abs(p.position.x), std::abs(p.position.y)});
    const float half = 0.9f * extent;
    const double nw = double(countIn(w, half)), ng = double(countIn(g, half));
    ASSERT_GT(nw, 1000.0);
    const double tolerance = 2.0 / std::sqrt(nw);
    EXPECT_NEAR(ng / nw, 32768.0 / 65535.0, tolerance) << nw << " white, " << ng << " grey";
}

TEST(Density, NoPlantStandsOnSteepGroundOrOutsideTheHeightRange) {
    FieldDef f = scatterDef(400, 0.5f);
    f.slopeMaxDegrees = 25.0f;
    f.heightLo = -0.6f;
    f.heightHi = 0.9f;
    const FieldPlaces laid = placeFieldOnGround(f, hills(), 0.5f, 8, 0.3f);
    ASSERT_TRUE(laid.ground.present);
    ASSERT_EQ(laid.places.size(), 400u);
    for (const PlantPlace& p : laid.places) {
        const float h = groundHeight(laid.ground, p.position.x, p.position.y);
        EXPECT_GE(h, f.heightLo);
        EXPECT_LE(h, f.heightHi);
        EXPECT_LE(slopeAt(laid.ground, p.position), f.slopeMaxDegrees + kSlopeRounding);
    }
    // The limits do something: the same scatter unlimited on the same ground breaks them often.
    const std::vector<PlantPlace> free = placeField(scatterDef(400, 0.5f), 0.5f, 8);
    const auto broken = std::count_if(free.begin(), free.end(), [&](const PlantPlace& p) {
        const float h = groundHeight(laid.ground, p.position.x, p.position.y);
        return h < f.heightLo || h > f.heightHi || slopeAt(laid.ground, p.position) > f.slopeMaxDegrees;
    });
    EXPECT_GT(broken, 40);
}

// With ground.size the ground is built once, at its size, and every plant stands on it.
TEST(Density, AGroundOfGivenSizeHoldsEveryPlant) {
    FieldDef f = scatterDef(300, 0.5f);
    f.slopeMaxDegrees = 30.0f;
    const FieldPlaces laid = placeFieldOnGround(f, hills(20.0f), 0.5f, 8, 0.3f);
    ASSERT_EQ(laid.ground.size, 20.0f);
    ASSERT_EQ(laid.places.size(), 300u);
    for (const PlantPlace& p : laid.places) {
        EXPECT_LE(std::max(std::abs(p.position.x), std::abs(p.position.y)), 10.0f);
        EXPECT_LE(slopeAt(laid.ground, p.position), f.slopeMaxDegrees + kSlopeRounding);
    }
}

TEST(Density, TheSameSeedGivesTheSameLayout) {
    auto layout = [](uint32_t seed) {
        FieldDef f = scatterDef(300, 0.5f, seed);
        f.densityMap = map(16, 16, 20000, 65535);
        f.slopeMaxDegrees = 30.0f;
        return placeFieldOnGround(f, hills(), 0.5f, 8, 0.3f).places;
    };
    const std::vector<PlantPlace> a = layout(3), b = layout(3), c = layout(4);
    ASSERT_EQ(a.size(), b.size());
    bool differs = false;
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].position, b[i].position);
        EXPECT_EQ(a[i].yaw, b[i].yaw);
        EXPECT_EQ(a[i].variant, b[i].variant);
        differs = differs || a[i].position != c[i].position;
    }
    EXPECT_TRUE(differs);
}

// No limits: the scatter and the grid exactly as placeField lays them, and no ground built.
TEST(Density, AFieldWithoutLimitsIsLaidOutAsBefore) {
    for (FieldLayout layout : {FieldLayout::Scatter, FieldLayout::Grid}) {
        FieldDef f = scatterDef(200, 0.7f);
        f.layout = layout;
        const FieldPlaces laid = placeFieldOnGround(f, hills(), 0.7f, 8, 0.3f);
        const std::vector<PlantPlace> before = placeField(f, 0.7f, 8);
        EXPECT_FALSE(laid.ground.present);
        ASSERT_EQ(laid.places.size(), before.size());
        for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(laid.places[i].position, before[i].position);
    }
}

// The stage keeps the ground its field was judged on: each root stands on it within the
// height range.
TEST(Density, TheStageStandsLimitedPlantsOnTheGroundTheyWereJudgedOn) {
    Scene scene = defaultScene();
    scene.field = scatterDef(60, 0.0f);
    scene.field.spacing = 0.0f;
    scene.field.heightLo = -0.5f;
    scene.field.heightHi = 0.5f;
    scene.ground = hills();
    const Stage stage = createStage(scene);
    ASSERT_TRUE(stage.ground.present);
    ASSERT_EQ(stage.plants.size(), 60u);
    const glm::vec4 foot(meshFootprint(stage.variants[0].mesh), 1.0f);
    for (const PlantInstance& p : stage.plants) {
        const glm::vec3 root(p.placement * foot);
        EXPECT_NEAR(root.y, groundHeight(stage.ground, root.x, root.z), 0.01f);  // the 1 cm
        EXPECT_GE(root.y, -0.5f - 0.01f);
        EXPECT_LE(root.y, 0.5f + 0.01f);
    }
}

// scenes/hillside.json keeps to its own limits with room to spare: none of its 450 plants
// stands where the path is black, on the bank steeper than its limit or above its summit line
// (a field that ran short would put the rest there: at 520 plants it does).
TEST(Density, TheHillsideKeepsItsPathAndBankBare) {
    Result<Scene> scene = loadScene(std::string(FROND_PLANTS_DIR) + "/../scenes/hillside.json");
    ASSERT_TRUE(scene) << scene.error();
    ASSERT_TRUE(scene->field.densityMap);
    const Stage stage = createStage(*scene);
    ASSERT_EQ(stage.plants.size(), size_t(scene->field.plants));
    const float half = 0.5f * stage.ground.size;
    for (const PlantInstance& p : stage.plants) {
        const glm::vec2 at(p.placement[3].x, p.placement[3].z);  // the generated plant's footprint is its origin
        EXPECT_GT(mapValue(*scene->field.densityMap, 0.5f + 0.5f * at.x / half, 0.5f + 0.5f * at.y / half), 0.0f);
        EXPECT_LE(slopeAt(stage.ground, at), scene->field.slopeMaxDegrees + kSlopeRounding);
        EXPECT_LE(groundHeight(stage.ground, at.x, at.y), scene->field.heightHi);
    }
}

}  // namespace
}  // namespace frond
