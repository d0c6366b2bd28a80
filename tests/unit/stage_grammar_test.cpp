// A grammar file in a stage (engine/stage/stage.h, issue 19): each variant of a field is its own
// derivation from its own seed, up to field.variants (auto: 16) so that instancing holds; a
// single plant is the grammar derived with --seed; the field moves in wind and comes to rest.
#include <algorithm>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "engine/model/model.h"
#include "engine/stage/stage.h"
#include "model_builder.h"

namespace frond {
namespace {

// Stochastic, so that different seeds give different plants: either a leafy branch pair or a
// pitched branch, at every step.
constexpr const char* kBush = R"(n: 3
delta: 25
height: 0.3
axiom: A
p1: A -> F[+A~leaf(2)][-A~leaf(2)]FA : 0.5
p2: A -> F[&(30)A]/(137.5)FA : 0.5
)";

std::string writeGrammar(const std::string& text) {
    const std::string path = test::testDirectory() + "/bush.lsys";
    std::ofstream(path) << text;
    return path;
}

Scene grammarScene(int plants) {
    Scene scene = defaultScene();
    scene.model.file = writeGrammar(kBush);
    scene.field.plants = plants;
    return scene;
}

// A variant's shape, to tell derivations apart: vertex and part counts.
std::pair<size_t, size_t> shapeOf(const PlantVariant& v) { return {v.mesh.positions.size(), v.mesh.parts.size()}; }

TEST(StageGrammar, AFieldGrowsSixteenVariantsByDefault) {
    Result<Stage> stage = buildStage(grammarScene(40));
    ASSERT_TRUE(stage) << stage.error();
    ASSERT_EQ(stage->variants.size(), 16u);
    for (const PlantInstance& p : stage->plants) EXPECT_LT(p.variant, 16u);
    std::set<std::pair<size_t, size_t>> shapes;
    for (const PlantVariant& v : stage->variants) {
        ASSERT_TRUE(v.model);
        shapes.insert(shapeOf(v));
    }
    EXPECT_GT(shapes.size(), 3u) << "the variants' seeds should give different derivations";
}

TEST(StageGrammar, FieldVariantsCapsTheDerivations) {
    Scene scene = grammarScene(40);
    scene.field.variants = 3;
    Result<Stage> stage = buildStage(scene);
    ASSERT_TRUE(stage) << stage.error();
    EXPECT_EQ(stage->variants.size(), 3u);
    scene.field.variants = 0;
    scene.field.plants = 5;  // fewer plants than variants: one derivation each
    stage = buildStage(scene);
    ASSERT_TRUE(stage) << stage.error();
    EXPECT_EQ(stage->variants.size(), 5u);
}

TEST(StageGrammar, VariantVIsTheSeedPlusV) {
    Scene field = grammarScene(8);
    field.plant.seed = 11;
    Result<Stage> stage = buildStage(field);
    ASSERT_TRUE(stage) << stage.error();
    for (uint32_t v : {0u, 5u}) {
        Scene one = field;
        one.field.plants = 1;
        one.plant.seed = 11 + v;
        Result<Stage> single = buildStage(one);
        ASSERT_TRUE(single) << single.error();
        EXPECT_EQ(single->variants[0].mesh.positions, stage->variants[v].mesh.positions) << "variant " << v;
    }
}

TEST(StageGrammar, TheSameSeedGrowsTheSameField) {
    Result<Stage> a = buildStage(grammarScene(20)), b = buildStage(grammarScene(20));
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->variants.size(), b->variants.size());
    for (size_t v = 0; v < a->variants.size(); ++v)
        EXPECT_EQ(a->variants[v].mesh.positions, b->variants[v].mesh.positions);
    for (size_t i = 0; i < a->plants.size(); ++i) EXPECT_EQ(a->plants[i].variant, b->plants[i].variant);
}

TEST(StageGrammar, ModelPartsAreRefusedForAGrammar) {
    Scene scene = grammarScene(1);
    scene.model.parts.push_back({"stem", PartKind::Static});
    Result<Stage> stage = buildStage(scene);
    ASSERT_FALSE(stage);
    EXPECT_NE(stage.error().find("model.parts"), std::string::npos) << stage.error();
}

TEST(StageGrammar, AGrammarErrorNamesTheFile) {
    Scene scene = defaultScene();
    scene.model.file = writeGrammar("n: 1\naxiom: F\np1: F -> F(\n");
    Result<Stage> stage = buildStage(scene);
    ASSERT_FALSE(stage);
    EXPECT_NE(stage.error().find("bush.lsys:3:"), std::string::npos) << stage.error();
}

// The field in a steady wind moves away from its drooped rest shape; after the wind stops it
// returns near it (restoration, then the damped oscillation).
TEST(StageGrammar, TheFieldMovesInWindAndComesBackToRest) {
    Scene scene = grammarScene(6);
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.0f);
    scene.wind.randomised = false;
    Result<Stage> stage = buildStage(scene);
    ASSERT_TRUE(stage) << stage.error();
    ASSERT_TRUE(startMotion(*stage, scene));
    // Every segment's rest origin where its matrix puts it now (the matrices are what is drawn).
    auto posed = [&] {
        std::vector<glm::vec3> out;
        for (const PlantInstance& p : stage->plants) {
            const Skeleton& skeleton = stage->variants[p.variant].skeleton;
            for (size_t k = 0; k < skeleton.segments.size(); ++k) {
                const SegmentMatrix& m = stage->matrices[p.segmentBase + k];
                const glm::vec4 o(skeleton.segments[k].origin, 1.0f);
                out.push_back({glm::dot(m.rows[0], o), glm::dot(m.rows[1], o), glm::dot(m.rows[2], o)});
            }
        }
        return out;
    };
    const std::vector<glm::vec3> rest = posed();
    auto farthest = [&] {
        const std::vector<glm::vec3> now = posed();
        float d = 0.0f;
        for (size_t s = 0; s < rest.size(); ++s) d = std::max(d, glm::distance(rest[s], now[s]));
        return d;
    };
    for (int i = 0; i < 120; ++i) ASSERT_TRUE(advanceStage(*stage, double(scene.motion.dt), 1));
    const float inWind = farthest();
    EXPECT_GT(inWind, 0.01f) << "a 0.3 m plant in wind 1 should move by more than a centimetre";
    WindDef calm = scene.wind;
    calm.vector = glm::vec3(0.0f);
    setStageWind(*stage, calm);
    for (int i = 0; i < 2400; ++i) ASSERT_TRUE(advanceStage(*stage, double(scene.motion.dt), 1));
    EXPECT_LT(farthest(), 0.1f * inWind) << "20 s after the wind stopped the field should be near rest";
}

}  // namespace
}  // namespace frond
