// The scenery (engine/stage/scenery.h): a sphere per collider where its path puts it, rain
// streaks in proportion to the rate, the same for the same seed and time, and nothing for a
// stage without forces; the wind's arrows only when asked for, each along the wind the field's
// law gives at its place, longer where the wind is stronger.
#include <algorithm>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "engine/stage/scenery.h"
#include "engine/stage/wind_field.h"

namespace frond {
namespace {

Stage stageWith(const ForcesDef& forces) {
    Scene scene = defaultScene();
    scene.wind.vector = glm::vec3(0.0f);
    scene.forces = forces;
    Stage stage = createStage(scene);
    EXPECT_TRUE(startMotion(stage, scene));
    return stage;
}

TEST(Scenery, NothingWithoutForces) {
    Stage stage = stageWith({});
    std::vector<SceneryVertex> out(kSceneryVertices);
    const SceneryCounts counts = buildScenery(stage, out);
    EXPECT_EQ(counts.triangleVertices + counts.lineVertices, 0u);
}

TEST(Scenery, ASphereWhereItsPathPutsIt) {
    ForcesDef forces;
    forces.colliders.push_back({{{0.0, glm::vec3(-1, 0.2f, 0)}, {2.0, glm::vec3(1, 0.2f, 0)}}, 0.1f});
    Stage stage = stageWith(forces);
    for (int i = 0; i < 120; ++i) ASSERT_TRUE(stepStage(stage));  // t = 1 s: the path's middle
    std::vector<SceneryVertex> out(kSceneryVertices);
    const SceneryCounts counts = buildScenery(stage, out);
    ASSERT_EQ(counts.triangleVertices, kSphereVertices);
    EXPECT_EQ(counts.lineVertices, 0u);
    for (uint32_t v = 0; v < counts.triangleVertices; ++v)
        EXPECT_NEAR(glm::length(out[v].position - glm::vec3(0, 0.2f, 0)), 0.1f, 1e-5f);
}

TEST(Scenery, StreaksGrowWithTheRateAndRepeatForTheSeed) {
    auto streaks = [](float rate, uint32_t seed) {
        ForcesDef forces;
        forces.rain = {rate, 0.1f, seed};
        Stage stage = stageWith(forces);
        for (int i = 0; i < 30; ++i) EXPECT_TRUE(stepStage(stage));
        std::vector<SceneryVertex> out(kSceneryVertices);
        const SceneryCounts counts = buildScenery(stage, out);
        out.resize(counts.lineVertices);
        for (const SceneryVertex& v : out) {
            EXPECT_GE(v.position.y, 0.0f);
            EXPECT_LE(v.position.y, stage.bounds.max.y + kStreakTop + kStreakLength);
        }
        return out;
    };
    const std::vector<SceneryVertex> light = streaks(200.0f, 1), heavy = streaks(2000.0f, 1);
    EXPECT_GT(light.size(), 0u);
    EXPECT_GT(heavy.size(), 5 * light.size());
    const std::vector<SceneryVertex> again = streaks(200.0f, 1), other = streaks(200.0f, 2);
    ASSERT_EQ(again.size(), light.size());
    bool same = true, differs = false;
    for (size_t i = 0; i < light.size(); ++i) {
        same = same && again[i].position == light[i].position;
        differs = differs || other[i].position != light[i].position;
    }
    EXPECT_TRUE(same);
    EXPECT_TRUE(differs);
}

// A field of 16 plants (about 1.2 m across) in a wind of 1 along +x, stepped to t seconds, under
// a wind field fine enough to vary across it (cells of 0.3 m, fronts 1 m apart) or none.
Stage windyField(double t, bool field = true) {
    Scene scene = defaultScene();
    scene.field.plants = 16;
    scene.wind.vector = glm::vec3(1, 0, 0);
    scene.wind.randomised = false;
    scene.windField.present = field;
    scene.windField.scale = 0.3f;
    scene.windField.gustSpacing = 1.0f;
    scene.windField.gustWidth = 0.5f;
    Stage stage = createStage(scene);
    EXPECT_TRUE(startMotion(stage, scene));
    for (int i = 0; i < int(t / double(stage.motion.def.dt)); ++i) EXPECT_TRUE(stepStage(stage));
    return stage;
}

TEST(Scenery, WindArrowsOnlyWhenAskedAndAlongTheFieldsWind) {
    Stage stage = windyField(1.0);
    std::vector<SceneryVertex> out(kSceneryVertices);
    EXPECT_EQ(buildScenery(stage, out).lineVertices, 0u);
    const SceneryCounts counts = buildScenery(stage, out, true);
    EXPECT_EQ(counts.triangleVertices, 0u);
    ASSERT_EQ(counts.lineVertices, uint32_t(kWindArrows * kWindArrows) * kWindArrowVertices);
    const StageMotion& m = stage.motion;
    const glm::vec2 scroll = windFieldScroll(m.field, m.time);
    float shortest = 1e9f, longest = 0.0f, ratioLo = 1e9f, ratioHi = 0.0f;
    for (uint32_t a = 0; a < counts.lineVertices; a += kWindArrowVertices) {
        const glm::vec3 tail = out[a].position, shaft = out[a + 1].position - tail;
        const glm::vec3 wind = sampleWindField(m.fieldLaw, glm::vec2(tail.x, tail.z), scroll, m.wind);
        // Along the wind at its place (rounding of the float products only), in proportion to it.
        EXPECT_GT(glm::dot(glm::normalize(shaft), glm::normalize(wind)), 1.0f - 1e-5f) << "arrow " << a;
        ratioLo = std::min(ratioLo, glm::length(shaft) / glm::length(wind));
        ratioHi = std::max(ratioHi, glm::length(shaft) / glm::length(wind));
        EXPECT_NEAR(tail.y, stage.bounds.min.y + kWindArrowLift, 1e-6f);  // no ground: the bounds' floor
        shortest = std::min(shortest, glm::length(shaft));
        longest = std::max(longest, glm::length(shaft));
    }
    EXPECT_LT(ratioHi / ratioLo - 1.0f, 1e-4f);  // one scale for every arrow
    // The field's turbulence (0.3 of the mean) and fronts (up to 1.5 times it) vary the wind
    // over the field: a uniform wind gives one length.
    EXPECT_GT(longest, 1.2f * shortest);
    std::printf("arrows: shafts %.4f to %.4f m\n", shortest, longest);
}

TEST(Scenery, WindArrowsMoveWithTheFieldAndStayStillWithoutOne) {
    // How far the arrows' heads move from t = 1 s to 2 s, as a share of the longest shaft.
    auto moved = [](bool field) {
        std::vector<SceneryVertex> before(kSceneryVertices), after(kSceneryVertices);
        const uint32_t n = buildScenery(windyField(1.0, field), before, true).lineVertices;
        EXPECT_EQ(buildScenery(windyField(2.0, field), after, true).lineVertices, n);
        float most = 0.0f, longest = 0.0f;
        for (uint32_t v = 1; v < n; v += kWindArrowVertices) {
            most = std::max(most, glm::length(after[v].position - before[v].position));
            longest = std::max(longest, glm::length(before[v].position - before[v - 1].position));
        }
        return most / longest;
    };
    // In that second the turbulence scrolls 5 cells and the fronts 3 spacings past every arrow.
    const float withField = moved(true), without = moved(false);
    std::printf("arrows: heads move %.3f of the longest shaft with the field, %.3f without\n", withField, without);
    EXPECT_GT(withField, 0.2f);
    EXPECT_EQ(without, 0.0f);  // a steady uniform wind: the same arrows
}

}  // namespace
}  // namespace frond
