#include <cmath>

#include <gtest/gtest.h>

#include "engine/stage/stage.h"

namespace frond {
namespace {

Scene smallField() {
    Scene scene = defaultScene();
    scene.field.plants = 3;
    scene.wind.vector = glm::vec3(0.9f, 0.0f, 0.3f);
    scene.wind.randomised = true;
    return scene;
}

bool allFinite(const Stage& s) {
    for (const SegmentMatrix& m : s.matrices)
        for (const glm::vec4& row : m.rows)
            for (int i = 0; i < 4; ++i)
                if (!std::isfinite(row[i])) return false;
    return true;
}

TEST(Stage, ResegmentingARunningFieldRestartsItsMotionOnTheNewSkeletons) {
    const Scene scene = smallField();
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 0.5);
    const double before = stage.motion.time;
    resegmentStage(stage, 40);
    ASSERT_TRUE(stage.motion.active);
    for (size_t i = 0; i < stage.plants.size(); ++i)
        EXPECT_EQ(stage.motion.sims[i].local.size(),
                  stage.variants[stage.plants[i].variant].skeleton.segments.size());
    EXPECT_EQ(stage.motion.time, before);  // the clock and the wind carry on
    advanceStage(stage, 0.5);
    EXPECT_TRUE(allFinite(stage));
    EXPECT_GT(stage.motion.time, before);
}

TEST(Stage, ChangingTheWindMidRunContinuesFromTheNewVector) {
    Scene scene = smallField();
    scene.wind.randomised = false;
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 1.0);
    WindDef calm = scene.wind;
    calm.vector = glm::vec3(0.0f);
    setStageWind(stage, calm);
    advanceStage(stage, 1.0 / 60.0);
    EXPECT_NEAR(glm::length(stage.motion.wind), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace frond
