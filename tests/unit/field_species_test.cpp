// A field of several species (field.species; engine/stage/placement.h placeSpecies): the share
// of each species, the spacing within a species and across two, the holes, the seed, the
// limits, and the stage built from them (each species' variants, the unpotted plant on the
// ground).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "engine/stage/ground.h"
#include "engine/stage/placement.h"
#include "engine/stage/stage.h"

namespace frond {
namespace {

// Positions of a few metres compared in float by the scatter (as placement_test.cpp).
constexpr float kRounding = 1e-5f;

FieldDef speciesField(int plants, uint32_t seed = 7) {
    return FieldDef{.layout = FieldLayout::Scatter, .plants = plants, .seed = seed};
}

// A meadow's mix: a dense grass, two sparser flowers, one rare tall plant (weights 6, 2, 1.5,
// 0.5; spacings 0.12 to 0.4 m).
std::vector<SpeciesPlacing> meadowMix() {
    return {{.weight = 6.0f, .spacing = 0.12f, .scaleLo = 0.8f, .scaleHi = 1.2f, .firstVariant = 0, .variants = 4},
            {.weight = 2.0f, .spacing = 0.22f, .scaleLo = 1.0f, .scaleHi = 1.0f, .firstVariant = 4, .variants = 2},
            {.weight = 1.5f, .spacing = 0.25f, .scaleLo = 0.5f, .scaleHi = 0.7f, .firstVariant = 6, .variants = 3},
            {.weight = 0.5f, .spacing = 0.4f, .scaleLo = 0.9f, .scaleHi = 1.1f, .firstVariant = 9, .variants = 1}};
}

float chebyshev(glm::vec2 p) { return std::max(std::abs(p.x), std::abs(p.y)); }

std::vector<glm::vec2> ofSpecies(const std::vector<PlantPlace>& places, uint32_t s) {
    std::vector<glm::vec2> out;
    for (const PlantPlace& p : places)
        if (p.species == s) out.push_back(p.position);
    return out;
}

TEST(FieldSpecies, CountsAreTheWeightsSharesByLargestRemainder) {
    const std::vector<SpeciesPlacing> mix = meadowMix();
    for (int plants : {1, 7, 100, 2001}) {
        const std::vector<int> counts = speciesCounts(mix, plants);
        int total = 0;
        for (size_t s = 0; s < mix.size(); ++s) {
            EXPECT_LT(std::abs(double(counts[s]) - plants * double(mix[s].weight) / 10.0), 1.0) << plants << " " << s;
            total += counts[s];
        }
        EXPECT_EQ(total, plants);
    }
    std::vector<SpeciesPlacing> zero = mix;
    zero[1].weight = 0.0f;  // a species of weight 0 takes no plant
    EXPECT_EQ(speciesCounts(zero, 500)[1], 0);
}

// Each species takes its share of the field everywhere, not only in total: in the middle
// quarter of the field's square each species' share of the plants there is within four
// binomial spreads, sqrt(p (1 - p) / m) for m plants there, of weight / sum. The binomial is
// what independent draws of each plant's species by weight would give; a blue-noise species is
// more regular than independent draws, so the spread is an upper bound, and four of it fail an
// honest mix less than once in 10,000 per species. The second mix gives every species the
// grass's spacing: scattered each at its own spacing, the rare species would fill a square a
// third as wide as the grass's, at the centre, and hold twice its share there (measured: 0.108
// of the middle for a weight of 0.05, and the grass 0.33 for 0.6).
TEST(FieldSpecies, EachSpeciesTakesItsShareOfTheMiddleOfTheField) {
    for (float sameSpacing : {0.0f, 0.12f}) {
        std::vector<SpeciesPlacing> mix = meadowMix();
        if (sameSpacing > 0.0f)
            for (SpeciesPlacing& s : mix) s.spacing = sameSpacing;
        const FieldPlaces laid = placeSpecies(speciesField(4000), {}, mix, 0.3f);
        ASSERT_EQ(laid.places.size(), 4000u);
        float t = 0.0f;
        for (const PlantPlace& p : laid.places) t = std::max(t, chebyshev(p.position));
        std::vector<int> inside(mix.size(), 0);
        int m = 0;
        for (const PlantPlace& p : laid.places)
            if (chebyshev(p.position) < 0.5f * t) {
                ++inside[p.species];
                ++m;
            }
        ASSERT_GT(m, 500);
        for (size_t s = 0; s < mix.size(); ++s) {
            const double p = double(mix[s].weight) / 10.0;
            EXPECT_NEAR(double(inside[s]) / m, p, 4.0 * std::sqrt(p * (1.0 - p) / m)) << "species " << s;
        }
    }
}

TEST(FieldSpecies, NoTwoOfASpeciesAreCloserThanItsSpacingNorOfTwoThanTheCrossFraction) {
    const std::vector<SpeciesPlacing> mix = meadowMix();
    const FieldPlaces laid = placeSpecies(speciesField(2000, 3), {}, mix, 0.3f);
    float worstOwn = std::numeric_limits<float>::infinity(), worstCross = worstOwn;
    for (size_t i = 0; i < laid.places.size(); ++i)
        for (size_t j = i + 1; j < laid.places.size(); ++j) {
            const PlantPlace &a = laid.places[i], &b = laid.places[j];
            const float d = glm::distance(a.position, b.position);
            if (a.species == b.species)
                worstOwn = std::min(worstOwn, d / mix[a.species].spacing);
            else
                worstCross = std::min(worstCross, d / std::min(mix[a.species].spacing, mix[b.species].spacing));
        }
    EXPECT_GE(worstOwn, 1.0f - kRounding);
    EXPECT_GE(worstCross, kSpeciesCross * (1.0f - kRounding));
    EXPECT_LT(worstCross, 1.0f);  // two species do come closer than a spacing: they interleave
}

// The sparsest species is scattered first, with nothing in its way, so the sweep's guarantee
// (kScatterCover of its spacing; placement_test.cpp) holds for it alone, at the spacing it
// spreads at (the densest species' square over its count), and so for the whole field.
TEST(FieldSpecies, TheSparsestSpeciesLeavesNoHoleWiderThanTheCoverBound) {
    const std::vector<SpeciesPlacing> mix = meadowMix();
    const int plants = 3000;
    const FieldPlaces laid = placeSpecies(speciesField(plants), {}, mix, 0.3f);
    const std::vector<int> counts = speciesCounts(mix, plants);
    float first = 0.0f;
    for (size_t s = 0; s < mix.size(); ++s) first = std::max(first, scatterSide(counts[s], mix[s].spacing));
    size_t sparsest = 0;
    float spread = 0.0f;
    for (size_t s = 0; s < mix.size(); ++s) {
        const float own = std::max(mix[s].spacing, first * std::sqrt(kScatterDensity / float(counts[s])));
        if (own > spread) {
            spread = own;
            sparsest = s;
        }
    }
    const std::vector<glm::vec2> points = ofSpecies(laid.places, uint32_t(sparsest));
    float t = 0.0f;
    for (glm::vec2 p : points) t = std::max(t, chebyshev(p));
    const float bound = kScatterCover * spread * (1.0f + kRounding);
    const float inner = t - bound;
    ASSERT_GT(inner, 3.0f * spread);
    const float pitch = 0.2f * spread;
    float worst = 0.0f;
    for (float z = -inner; z <= inner; z += pitch)
        for (float x = -inner; x <= inner; x += pitch) {
            float nearest = std::numeric_limits<float>::infinity();
            for (glm::vec2 p : points) nearest = std::min(nearest, glm::distance(p, glm::vec2(x, z)));
            worst = std::max(worst, nearest);
        }
    EXPECT_LE(worst, bound);
    EXPECT_GT(worst, 0.5f * spread);  // a real scatter
}

TEST(FieldSpecies, TurnsScalesAndVariantsStayInTheirSpeciesRanges) {
    const std::vector<SpeciesPlacing> mix = meadowMix();
    FieldDef field = speciesField(600);
    field.yawDegrees = 90.0f;
    const FieldPlaces laid = placeSpecies(field, {}, mix, 0.3f);
    for (const PlantPlace& p : laid.places) {
        const SpeciesPlacing& s = mix[p.species];
        EXPECT_GE(p.scale, s.scaleLo);
        EXPECT_LE(p.scale, s.scaleHi);
        EXPECT_GE(p.variant, s.firstVariant);
        EXPECT_LT(p.variant, s.firstVariant + s.variants);
        EXPECT_GE(p.yaw, 0.0f);
        EXPECT_LE(p.yaw, 0.5f * 3.14159274f);
    }
}

TEST(FieldSpecies, TheSameSeedGivesTheSameFieldAndAnotherSeedAnother) {
    const std::vector<SpeciesPlacing> mix = meadowMix();
    const FieldPlaces a = placeSpecies(speciesField(500, 11), {}, mix, 0.3f);
    const FieldPlaces b = placeSpecies(speciesField(500, 11), {}, mix, 0.3f);
    const FieldPlaces c = placeSpecies(speciesField(500, 12), {}, mix, 0.3f);
    ASSERT_EQ(a.places.size(), b.places.size());
    size_t same = 0;
    for (size_t i = 0; i < a.places.size(); ++i) {
        EXPECT_EQ(a.places[i].position, b.places[i].position);
        EXPECT_EQ(a.places[i].species, b.places[i].species);
        EXPECT_EQ(a.places[i].variant, b.places[i].variant);
        EXPECT_EQ(a.places[i].scale, b.places[i].scale);
        EXPECT_EQ(a.places[i].yaw, b.places[i].yaw);
        same += a.places[i].position == c.places[i].position ? 1 : 0;
    }
    EXPECT_LT(same, 10u);
}

TEST(FieldSpecies, OnePlantIsTheHeaviestSpeciesAtTheOrigin) {
    const FieldPlaces one = placeSpecies(speciesField(1), {}, meadowMix(), 0.3f);
    ASSERT_EQ(one.places.size(), 1u);
    EXPECT_EQ(one.places[0].species, 0u);
    EXPECT_EQ(one.places[0].position, glm::vec2(0.0f));
    EXPECT_EQ(one.places[0].scale, 1.0f);
}

// The density map thins every species: a map black on its left half leaves at most a fiftieth
// of the plants there (density_test.cpp's bound for one species), and each species still has
// its count.
TEST(FieldSpecies, TheDensityMapThinsEverySpecies) {
    ImageGrey16 half;
    half.width = half.height = 64;
    half.values.resize(64 * 64);
    for (uint32_t j = 0; j < 64; ++j)
        for (uint32_t i = 0; i < 64; ++i) half.values[j * 64 + i] = i < 32 ? 0 : 65535;
    FieldDef field = speciesField(1500);
    field.densityMap = std::make_shared<const ImageGrey16>(std::move(half));
    const std::vector<SpeciesPlacing> mix = meadowMix();
    const FieldPlaces laid = placeSpecies(field, {}, mix, 0.3f);
    ASSERT_EQ(laid.places.size(), 1500u);
    const std::vector<int> counts = speciesCounts(mix, 1500);
    for (uint32_t s = 0; s < mix.size(); ++s) {
        const std::vector<glm::vec2> points = ofSpecies(laid.places, s);
        EXPECT_EQ(int(points.size()), counts[s]);
        const auto left = std::count_if(points.begin(), points.end(), [](glm::vec2 p) { return p.x < 0.0f; });
        EXPECT_LE(double(left), double(points.size()) / 50.0 + 1.0) << "species " << s;
    }
}

// A stage of three species: the generated plant potted and unpotted and a second generated
// species, each with its run of variants; the unpotted one has no pot or soil, and every
// root (the variant's footprint placed) stands within 1 cm of the ground.
TEST(FieldSpecies, TheStageBuildsEachSpeciesVariantsAndStandsThemOnTheGround) {
    Scene scene = defaultScene();
    scene.segments = 4;
    scene.field = speciesField(90, 5);
    SpeciesDef potted, bare, small;
    potted.weight = 1.0f;
    potted.variants = 2;
    bare.weight = 1.0f;
    bare.pot = false;
    bare.variants = 3;
    small.weight = 1.0f;
    small.plant.stemHeight = 0.2f;
    small.variants = 1;
    scene.field.species = {potted, bare, small};
    scene.ground.present = true;
    scene.ground.height = 0.3f;
    Result<Stage> built = buildStage(scene);
    ASSERT_TRUE(built) << built.error();
    const Stage& stage = *built;
    ASSERT_EQ(stage.species.size(), 3u);
    ASSERT_EQ(stage.variants.size(), 6u);
    const uint32_t expected[] = {0, 0, 1, 1, 1, 2};
    for (size_t v = 0; v < 6; ++v) {
        EXPECT_EQ(stage.variants[v].species, expected[v]);
        bool pot = false;
        for (const Part& part : stage.variants[v].mesh.parts) pot = pot || part.name == "pot" || part.name == "soil";
        EXPECT_EQ(pot, expected[v] != 1) << "variant " << v;
    }
    ASSERT_EQ(stage.plants.size(), 90u);
    std::vector<int> counts(3, 0);
    for (const PlantInstance& p : stage.plants) {
        ++counts[stage.variants[p.variant].species];
        const glm::vec3 root(p.placement * glm::vec4(meshFootprint(stage.variants[p.variant].mesh), 1.0f));
        EXPECT_NEAR(root.y, groundHeight(stage.ground, root.x, root.z), 0.01f);
    }
    EXPECT_EQ(counts, (std::vector<int>{30, 30, 30}));
    // The stage's model rebuilds the same stage (the viewer's and bench's path).
    const Stage again = createModelStage(scene, stageModelOf(stage));
    ASSERT_EQ(again.plants.size(), stage.plants.size());
    for (size_t i = 0; i < stage.plants.size(); ++i) EXPECT_EQ(again.plants[i].placement, stage.plants[i].placement);
}

}  // namespace
}  // namespace frond
