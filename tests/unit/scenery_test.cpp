// The scenery (engine/stage/scenery.h): a sphere per collider where its path puts it, rain
// streaks in proportion to the rate, the same for the same seed and time, and nothing for a
// stage without forces.
#include <vector>

#include <gtest/gtest.h>

#include "engine/stage/scenery.h"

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

}  // namespace
}  // namespace frond
