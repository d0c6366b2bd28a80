// frond trace --plant K (issue 20 part 8): plant K of a field traced at its place moves exactly as
// it does in the running field, on the scalar and batched paths, and a cut of the wind reaches
// a plant farther downwind later by its distance along the wind over the gust front's speed.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/app/trace_files.h"
#include "engine/sim/trace.h"
#include "engine/stage/stage.h"

namespace frond {
namespace {

Scene gustyField(SimPath path) {
    Scene scene = defaultScene();
    scene.field.plants = 9;
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.3f);
    scene.wind.randomised = true;
    scene.wind.cutAt = 1.5;
    scene.sim = path;
    ColliderDef sphere;  // crosses the field's middle row, so that some plants meet it
    sphere.radius = 0.05f;
    sphere.path = {{0.5, glm::vec3(-1.5f, 0.25f, 0.0f)}, {2.0, glm::vec3(1.5f, 0.25f, 0.0f)}};
    scene.forces.colliders.push_back(sphere);
    return scene;
}

class TracePlant : public ::testing::TestWithParam<SimPath> {};

TEST_P(TracePlant, PlantKTracedAloneMovesAsItDoesInTheRunningField) {
    const Scene scene = gustyField(GetParam());
    constexpr double kSeconds = 2.5;
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    const auto steps = int64_t(std::ceil(kSeconds / double(stage.motion.def.dt) * (1.0 - 1e-7) - 1e-9));
    std::vector<std::vector<TraceRow>> field(stage.plants.size());
    syncPlantStates(stage);
    for (size_t k = 0; k < stage.plants.size(); ++k) field[k].push_back(traceRow(stage.motion.sims[k], glm::vec3(0.0f)));
    for (int64_t s = 0; s < steps; ++s) {
        ASSERT_TRUE(stepStage(stage));
        syncPlantStates(stage);
        for (size_t k = 0; k < stage.plants.size(); ++k) field[k].push_back(traceRow(stage.motion.sims[k], glm::vec3(0.0f)));
    }
    bool touched = false;
    for (int k : {0, 4, 8}) {
        Result<app::SceneTrace> trace = app::traceFieldPlant(scene, kSeconds, k);
        ASSERT_TRUE(trace) << trace.error();
        ASSERT_EQ(trace->rows.size(), field[size_t(k)].size());
        for (size_t r = 0; r < trace->rows.size(); ++r) {
            EXPECT_EQ(trace->rows[r].stemTip, field[size_t(k)][r].stemTip) << "plant " << k << " row " << r;
            EXPECT_EQ(trace->rows[r].leafTip, field[size_t(k)][r].leafTip) << "plant " << k << " row " << r;
            touched |= trace->rows[r].maxPenetration > 0.0f;
        }
    }
    EXPECT_TRUE(touched) << "the sphere met none of the traced plants: the forces were not exercised";
}

INSTANTIATE_TEST_SUITE_P(Paths, TracePlant, ::testing::Values(SimPath::Scalar, SimPath::Batched),
                         [](const auto& param) { return std::string(param.param == SimPath::Scalar ? "Scalar" : "Batched"); });

// The wind's cut travels with the gust front: each plant's wind column falls to zero at the cut
// plus its distance downwind of the most upwind plant over the front's speed, to within a step.
TEST(TracePlant, ACutReachesAPlantFartherDownwindLaterByItsDistanceOverTheFrontsSpeed) {
    Scene scene = gustyField(SimPath::Batched);
    scene.forces.colliders.clear();
    scene.wind.randomised = false;
    const Stage stage = createStage(scene);
    const glm::vec2 dir = glm::normalize(glm::vec2(scene.wind.vector.x, scene.wind.vector.z));
    float upwind = 1e9f;
    std::vector<float> along;
    for (const PlantInstance& p : stage.plants) {
        along.push_back(glm::dot(glm::vec2(p.placement[3].x, p.placement[3].z), dir));
        upwind = std::min(upwind, along.back());
    }
    const double dt = double(scene.motion.dt);
    for (int k : {0, 2, 6, 8}) {
        Result<app::SceneTrace> trace = app::traceFieldPlant(scene, 3.0, k);
        ASSERT_TRUE(trace) << trace.error();
        double calm = -1.0;
        for (size_t r = 1; r < trace->rows.size() && calm < 0.0; ++r)
            if (trace->rows[r].wind == glm::vec3(0.0f)) calm = trace->rows[r].t - dt;  // the step that started then
        const double expected = scene.wind.cutAt + double(along[size_t(k)] - upwind) / double(scene.gust.speed);
        EXPECT_NEAR(calm, expected, dt) << "plant " << k;
    }
}

TEST(TracePlant, APlantBeyondTheFieldIsRefusedByName) {
    Result<app::SceneTrace> trace = app::traceFieldPlant(gustyField(SimPath::Batched), 1.0, 9);
    ASSERT_FALSE(trace);
    EXPECT_NE(trace.error().find("--plant: the field has 9 plant(s), 0 to 8; got 9"), std::string::npos) << trace.error();
}

}  // namespace
}  // namespace frond
