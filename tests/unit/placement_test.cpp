// Where a field's plants stand (engine/stage/placement.h): the scatter's spacing and holes,
// its determinism and count, the grid as it always was, and each plant set down by its
// footprint rather than its model's origin.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/camera/camera.h"
#include "engine/model/model.h"
#include "engine/plant/random.h"
#include "engine/stage/placement.h"
#include "engine/stage/stage.h"
#include "tests/unit/offset_model.h"

namespace frond {
namespace {

// Positions are floats of a few tens of metres (float's step there is about 4e-6 m) and the
// scatter compares squared distances in float: a relative 1e-5 of the spacing covers both.
constexpr float kRounding = 1e-5f;

FieldDef scatterDef(int plants, float spacing, uint32_t seed = 7) {
    FieldDef f;
    f.layout = FieldLayout::Scatter;
    f.plants = plants;
    f.spacing = spacing;
    f.seed = seed;
    return f;
}

float closestPair(const std::vector<PlantPlace>& places) {
    float best = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i < places.size(); ++i)
        for (size_t j = i + 1; j < places.size(); ++j)
            best = std::min(best, glm::distance(places[i].position, places[j].position));
    return best;
}

float chebyshev(glm::vec2 p) { return std::max(std::abs(p.x), std::abs(p.y)); }

TEST(Placement, ScatteredPlantsAreNoCloserThanTheSpacing) {
    for (float spacing : {0.3f, 1.0f, 2.5f}) {
        const std::vector<PlantPlace> places = placeField(scatterDef(2000, spacing), spacing, 8);
        EXPECT_GE(closestPair(places), spacing * (1.0f - kRounding)) << "spacing " << spacing;
    }
}

// The bound is the sweep's guarantee, kScatterCover = 1 + 1 / (2 sqrt 2) ~ 1.354 spacings (the
// brief's "a few spacings" asked for 2): a point inside the field's square is within that of a
// plant. The field is cut to the plants nearest the centre by the square's norm, out to the
// last plant's norm t, so a point at least the bound inside t has its covering plant in the cut.
TEST(Placement, AScatterLeavesNoHoleWiderThanItsCoverBound) {
    const float spacing = 0.5f;
    const std::vector<PlantPlace> places = placeField(scatterDef(2000, spacing), spacing, 1);
    float t = 0.0f;
    for (const PlantPlace& p : places) t = std::max(t, chebyshev(p.position));
    const float bound = kScatterCover * spacing * (1.0f + kRounding);
    const float inner = t - bound;
    ASSERT_GT(inner, 10.0f * spacing);  // 2,000 plants: a square of about 28 m
    // The probe's pitch only makes the measured worst hole smaller than the true one by at most
    // half its diagonal, so it cannot fail a layout that meets the bound.
    const float pitch = 0.2f * spacing;
    float worst = 0.0f;
    for (float z = -inner; z <= inner; z += pitch)
        for (float x = -inner; x <= inner; x += pitch) {
            float nearest = std::numeric_limits<float>::infinity();
            for (const PlantPlace& p : places) nearest = std::min(nearest, glm::distance(p.position, glm::vec2(x, z)));
            worst = std::max(worst, nearest);
        }
    EXPECT_LE(worst, bound);
    EXPECT_GT(worst, 0.5f * spacing);  // a real scatter, not a lattice under the bound
}

TEST(Placement, ScatterSquareCoversEveryPointWithinItsBound) {
    const float side = 8.0f, spacing = 1.0f;
    std::vector<glm::vec2> points;
    scatterSquare(side, spacing, 3, points);
    float worst = 0.0f;
    for (float z = -0.5f * side; z <= 0.5f * side; z += 0.05f)
        for (float x = -0.5f * side; x <= 0.5f * side; x += 0.05f) {
            float nearest = std::numeric_limits<float>::infinity();
            for (glm::vec2 p : points) nearest = std::min(nearest, glm::distance(p, glm::vec2(x, z)));
            worst = std::max(worst, nearest);
        }
    EXPECT_LE(worst, kScatterCover * spacing * (1.0f + kRounding));
    for (glm::vec2 p : points) EXPECT_LE(chebyshev(p), 0.5f * side);
}

TEST(Placement, TheSameSeedGivesTheSameScatterAndAnotherSeedAnother) {
    const std::vector<PlantPlace> a = placeField(scatterDef(300, 1.0f, 11), 1.0f, 8);
    const std::vector<PlantPlace> b = placeField(scatterDef(300, 1.0f, 11), 1.0f, 8);
    const std::vector<PlantPlace> c = placeField(scatterDef(300, 1.0f, 12), 1.0f, 8);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), c.size());
    size_t same = 0, moved = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        same += a[i].position == b[i].position && a[i].yaw == b[i].yaw && a[i].scale == b[i].scale &&
                a[i].variant == b[i].variant;
        moved += a[i].position != c[i].position;
    }
    EXPECT_EQ(same, a.size());
    EXPECT_GT(moved, a.size() * 9 / 10);  // plant 0 stays at the centre; the rest move
}

TEST(Placement, AFieldHasExactlyItsPlants) {
    for (int n : {1, 2, 3, 100, 2000})
        for (FieldLayout layout : {FieldLayout::Grid, FieldLayout::Scatter}) {
            FieldDef f = scatterDef(n, 0.8f);
            f.layout = layout;
            EXPECT_EQ(placeField(f, 0.8f, 8).size(), size_t(n)) << n << " plants";
        }
}

// A square too small for the plants at their spacing is grown until they fit: never fewer.
TEST(Placement, AScatterGrowsItsSquareUntilThePlantsFit) {
    std::vector<glm::vec2> points;
    scatterSquare(scatterSide(500, 1.0f), 1.0f, 7, points);
    ASSERT_GE(points.size(), 500u);  // the starting square already holds them...
    scatterSquare(0.5f * scatterSide(500, 1.0f), 1.0f, 7, points);
    ASSERT_LT(points.size(), 500u);  // ...half its side does not
    const std::vector<PlantPlace> places = placeField(scatterDef(500, 1.0f), 1.0f, 8);
    EXPECT_EQ(places.size(), 500u);
    EXPECT_GE(closestPair(places), 1.0f - kRounding);
}

TEST(Placement, TurnsAndScalesStayInTheirRanges) {
    FieldDef f = scatterDef(400, 1.0f);
    f.yawDegrees = 30.0f;
    f.scaleJitter = 0.2f;
    float maxYaw = 0.0f;
    uint32_t seen = 0;
    for (const PlantPlace& p : placeField(f, 1.0f, 5)) {
        EXPECT_GE(p.yaw, 0.0f);
        EXPECT_LE(p.yaw, glm::radians(30.0f) * (1.0f + kRounding));
        EXPECT_GE(p.scale, 0.8f);
        EXPECT_LE(p.scale, 1.2f);
        EXPECT_LT(p.variant, 5u);
        maxYaw = std::max(maxYaw, p.yaw);
        seen |= 1u << p.variant;
    }
    EXPECT_GT(maxYaw, glm::radians(25.0f));
    EXPECT_EQ(seen, 31u);  // every variant drawn
}

TEST(Placement, OnePlantStandsAtTheOriginUnturnedWhateverTheLayout) {
    for (FieldLayout layout : {FieldLayout::Grid, FieldLayout::Scatter}) {
        FieldDef f = scatterDef(1, 1.0f);
        f.layout = layout;
        const std::vector<PlantPlace> places = placeField(f, 1.0f, 8);
        ASSERT_EQ(places.size(), 1u);
        EXPECT_EQ(places[0].position, glm::vec2(0.0f));
        EXPECT_EQ(places[0].yaw, 0.0f);
        EXPECT_EQ(places[0].scale, 1.0f);
    }
}

// The generated plant's footprint is its pot's centre at the origin, exactly, for each of a
// default field's 8 variants (seeds 1 to 8) and another: its fields and the paper's scenes
// stand where they always did (the golden images and traces check the rest).
TEST(Placement, TheGeneratedPlantsFootprintIsTheOrigin) {
    for (uint32_t seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 41u}) {
        PlantDef def = defaultPlantDef();
        def.seed = seed;
        EXPECT_EQ(meshFootprint(generatePlant(def)), glm::vec3(0.0f)) << "seed " << seed;
    }
}

// A plant stands on the bottom of the parts that hang from its anchor and are not leaves (its
// stems' root rings, here two stems'), though a leaf lies lower: a leaning stem's lean and a
// basal leaf curling to the ground do not move it in x and z; the leaf sets y.
TEST(Placement, AFootprintIsTheBottomOfTheRootParts) {
    PlantMesh mesh;
    mesh.positions = {{9.0f, -0.5f, 9.0f}, {8.0f, 0.5f, 8.0f},                  // a basal leaf, lowest
                      {-1.0f, 0.0f, 3.0f}, {-3.0f, 0.0f, 5.0f}, {4.0f, 1.0f, 9.0f},  // a stem's root, its lean
                      {1.0f, 0.05f, 4.0f}, {1.0f, 0.5f, 4.0f},                  // a second stem's root
                      {-7.0f, -0.2f, 0.0f}};                                    // a leaf on the stem
    Part basal, stem, second, leaf;
    basal.kind = PartKind::Leaf;
    basal.firstVertex = 0;
    basal.vertexCount = 2;
    stem.firstVertex = 2;
    stem.vertexCount = 3;
    second.firstVertex = 5;
    second.vertexCount = 2;
    leaf.kind = PartKind::Leaf;
    leaf.parent = 1;
    leaf.firstVertex = 7;
    leaf.vertexCount = 1;
    mesh.parts = {basal, stem, second, leaf};
    // The slab: 5% of the plant's 1.5 m above the stems' lowest point, 0.075 m.
    EXPECT_EQ(meshFootprint(mesh), glm::vec3(-1.0f, -0.5f, 4.0f));
    mesh.parts.clear();  // no parts: the bottom of the whole mesh
    EXPECT_EQ(meshFootprint(mesh), glm::vec3(9.0f, -0.5f, 9.0f));
}

Stage offsetStage(FieldLayout layout, int plants, glm::vec3 offset) {
    Scene scene = defaultScene();
    scene.field.plants = plants;
    scene.field.layout = layout;
    scene.field.spacing = 0.5f;
    return createModelStage(scene, test::offsetPlantModel(scene.plant, offset));
}

// A model exported from a larger scene, its plant 50 m off its origin and 3 m up, stands where
// the same plant at its origin stands: each plant's vertices land in the same world places
// (to the float rounding of coordinates near 50 m), its lowest point at y = 0.
TEST(Placement, AnOffsetModelLandsWhereTheCentredOneDoes) {
    const glm::vec3 offset(50.0f, 3.0f, -20.0f);
    // m: ten float steps at 50 m (3.8e-6 each): the offset's sum, the footprint's centre and
    // the two matrix products each round by one or two.
    constexpr float kOffsetRounding = 4e-5f;
    for (FieldLayout layout : {FieldLayout::Grid, FieldLayout::Scatter})
        for (int plants : {1, 12}) {
            const Stage centred = offsetStage(layout, plants, glm::vec3(0.0f));
            const Stage moved = offsetStage(layout, plants, offset);
            ASSERT_EQ(moved.plants.size(), size_t(plants));
            const std::vector<glm::vec3>& a = centred.variants[0].mesh.positions;
            const std::vector<glm::vec3>& b = moved.variants[0].mesh.positions;
            for (size_t i = 0; i < moved.plants.size(); ++i) {
                float worst = 0.0f, lowest = std::numeric_limits<float>::infinity();
                for (size_t v = 0; v < a.size(); ++v) {
                    const glm::vec3 wa(centred.plants[i].placement * glm::vec4(a[v], 1.0f));
                    const glm::vec3 wb(moved.plants[i].placement * glm::vec4(b[v], 1.0f));
                    worst = std::max(worst, glm::distance(wa, wb));
                    lowest = std::min(lowest, wb.y);
                }
                EXPECT_LE(worst, kOffsetRounding) << "plant " << i;
                EXPECT_NEAR(lowest, 0.0f, kOffsetRounding) << "plant " << i;
            }
            if (plants == 1) {
                EXPECT_EQ(centred.plants[0].placement, glm::mat4(1.0f));
            }
        }
}

// Today's grid, unchanged: the first plants of a 3-plant field where the jittered grid has
// always put them (values from the layout before the scatter existed).
TEST(Placement, TheGridIsTheJitteredGridItWas) {
    FieldDef f;
    f.plants = 3;
    const std::vector<PlantPlace> places = placeField(f, 1.0f, 8);
    Rng rng(f.seed);
    for (int i = 0; i < 3; ++i) {
        const float jx = rng.uniform(-f.jitter, f.jitter), jz = rng.uniform(-f.jitter, f.jitter);
        const float turn = rng.uniform(0.0f, 2.0f * std::numbers::pi_v<float>);
        const float scale = rng.uniform(1.0f - f.scaleJitter, 1.0f + f.scaleJitter);
        const uint32_t variant = rng.nextU32() % 8u;
        const glm::vec2 grid(float(i % 2) - 0.5f, float(i / 2) - 0.5f);
        EXPECT_EQ(places[size_t(i)].position, grid + glm::vec2(jx, jz));
        EXPECT_EQ(places[size_t(i)].yaw, turn);
        EXPECT_EQ(places[size_t(i)].scale, scale);
        EXPECT_EQ(places[size_t(i)].variant, variant);
    }
}

TEST(Placement, SceneReadsLayoutAndYaw) {
    Result<Scene> s = parseScene(R"({"field": {"layout": "scatter", "plants": 40, "spacing": 0.4, "yaw_degrees": 90}})", "s.json");
    ASSERT_TRUE(s) << s.error();
    EXPECT_EQ(s->field.layout, FieldLayout::Scatter);
    EXPECT_EQ(s->field.spacing, 0.4f);
    EXPECT_EQ(s->field.yawDegrees, 90.0f);
    Result<Scene> grid = parseScene(R"({"field": {"plants": 4, "spacing": 0}})", "g.json");
    ASSERT_TRUE(grid) << grid.error();  // a grid's 0 is "from the plant's size", as it was
    EXPECT_EQ(grid->field.layout, FieldLayout::Grid);
}

TEST(Placement, BadLayoutOrSpacingIsOneLineNamingTheField) {
    struct Case {
        const char* json;
        const char* field;
        const char* value;
    };
    for (const Case& c : {Case{R"({"field": {"layout": "hexagonal"}})", "field.layout", "\"hexagonal\""},
                          Case{R"({"field": {"layout": 3}})", "field.layout", "3"},
                          Case{R"({"field": {"layout": "scatter", "spacing": 0}})", "field.spacing", "0"},
                          Case{R"({"field": {"spacing": 0, "layout": "scatter"}})", "field.spacing", "0"},
                          Case{R"({"field": {"layout": "scatter", "spacing": -0.5}})", "field.spacing", "-0.5"},
                          Case{R"({"field": {"layout": "scatter", "spacing": 1e-60}})", "field.spacing", "1e-60"},
                          Case{R"({"field": {"yaw_degrees": 400}})", "field.yaw_degrees", "400"}}) {
        Result<Scene> s = parseScene(c.json, "bad.json");
        ASSERT_FALSE(s) << c.json;
        const std::string& e = s.error();
        EXPECT_NE(e.find(std::string("bad.json: ") + c.field), std::string::npos) << e;
        EXPECT_NE(e.find(c.value), std::string::npos) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
}

}  // namespace
}  // namespace frond
