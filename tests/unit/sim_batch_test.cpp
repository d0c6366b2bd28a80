// The batched step (engine/sim/batch.h) against the scalar reference stepSim: the same plants
// under the same winds, step for step, through randomised wind, gusts and a cut.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "engine/model/model.h"
#include "engine/sim/batch.h"
#include "engine/sim/sim.h"
#include "engine/sim/wind.h"
#include "engine/skin/skin.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

constexpr float kAngleTolerance = 1e-5f;  // rad, per segment axis (the bound)
constexpr int kSteps = 10000;
constexpr int kCompareEvery = 7;  // steps; prime to the 120 steps a second of the wind's ticks

// Radians of a chord deflection, as the trace reports them.
float angle(float chord) { return 2.0f * std::asin(std::clamp(0.5f * chord, -1.0f, 1.0f)); }

struct Comparison {
    float worstAngle = 0.0f;   // rad, over every step, lane, segment and axis
    int modeMismatches = 0;
    int stepsWithDrops = 0;
    int64_t compared = 0, differing = 0;  // segment-axes compared, and not bitwise equal
};

// Steps `lanes` plants of one skeleton both ways. Lane l blows with its own randomised wind
// (seed 1 + l), cut at `cutAt`, scaled by a gust of its own phase; every step compares every
// lane's shown deflections and modes.
Comparison compareBatchToScalar(const Skeleton& skeleton, const std::vector<Part>& parts, uint32_t lanes,
                                int steps, double cutAt) {
    const SimDef def = defaultSimDef();
    const SimState prototype = *createSim(skeleton, parts, def);
    const auto variant = std::make_shared<const BatchVariant>(createBatchVariant(prototype, &skeleton));
    SimBatch batch = createBatch(variant, prototype, lanes);
    std::vector<SimState> scalar(lanes, prototype);
    std::vector<Wind> winds;
    for (uint32_t l = 0; l < lanes; ++l) {
        WindDef w = defaultWindDef();
        w.vector = glm::vec3(0.8f, 0.1f * float(l % 3), 0.3f);
        w.randomised = true;
        w.seed = 1 + l;
        w.randomStep = 0.05f;
        w.cutAt = cutAt;
        winds.push_back(createWind(w));
    }
    SimState lane = prototype;
    Comparison c;
    std::vector<glm::vec3> stepWinds(lanes);
    for (int k = 0; k < steps; ++k) {
        const double t = stepStartTime(k, def.dt);
        for (uint32_t l = 0; l < lanes; ++l) {
            const float gust = 1.0f + 0.25f * float(std::sin(2.0 * 3.14159265358979 * (t + 0.37 * l) / 3.0));
            stepWinds[l] = sampleWind(winds[l], t) * gust;
            EXPECT_TRUE(stepSim(scalar[l], stepWinds[l], def.dt));
        }
        EXPECT_EQ(stepBatch(batch, stepWinds, def.dt), -1);
        c.stepsWithDrops += countModes(scalar[0]).restoring > 0 ? 1 : 0;
        // Every kCompareEvery-th step: a difference, once there, persists for many steps.
        if (k % kCompareEvery != 0 && k != steps - 1) continue;
        for (uint32_t l = 0; l < lanes; ++l) {
            storeLane(batch, l, lane);
            for (size_t s = 1; s < lane.shown.size(); ++s) {
                for (int a = 0; a < 3; ++a) {
                    // Equal chords (most are, bitwise) are equal angles: the asin only where not.
                    if (lane.shown[s][a] != scalar[l].shown[s][a]) {
                        ++c.differing;
                        c.worstAngle = std::max(c.worstAngle, std::fabs(angle(lane.shown[s][a]) - angle(scalar[l].shown[s][a])));
                    }
                    ++c.compared;
                    c.modeMismatches += lane.mode[s][size_t(a)] != scalar[l].mode[s][size_t(a)] ? 1 : 0;
                }
            }
        }
    }
    return c;
}

TEST(SimBatch, MatchesTheScalarStepOverTenThousandStepsOfRandomWindGustsAndACut) {
    const auto& plant = test::defaultPlant();
    const Comparison c = compareBatchToScalar(plant.skeleton, plant.mesh.parts, kBatchLanes, kSteps, 40.0);
    EXPECT_LT(c.worstAngle, kAngleTolerance);
    EXPECT_EQ(c.modeMismatches, 0);
    EXPECT_GT(c.stepsWithDrops, 0) << "the run never restored: the cut and the gusts were not exercised";
    std::printf("batched vs scalar (%s): worst %.3g rad over %d steps x %u plants; %.4f%% of %lld segment-axis "
                "values not bitwise equal\n",
                batchTargetName(), double(c.worstAngle), kSteps, kBatchLanes,
                100.0 * double(c.differing) / double(c.compared), (long long)c.compared);
}

TEST(SimBatch, APartlyFilledBatchMatchesToo) {
    const auto& plant = test::defaultPlant();
    for (uint32_t lanes : {1u, 5u}) {
        const Comparison c = compareBatchToScalar(plant.skeleton, plant.mesh.parts, lanes, 1500, 6.0);
        EXPECT_LT(c.worstAngle, kAngleTolerance) << lanes << " lanes";
        EXPECT_EQ(c.modeMismatches, 0) << lanes << " lanes";
    }
}

TEST(SimBatch, AGltfModelOfMoreThan2048SegmentsMatches) {
    Result<ModelMesh> model =
        loadModel(std::string(FROND_EXTERNAL_MODELS_DIR) + "/kenney_grass/grass.glb", defaultModelOptions());
    ASSERT_TRUE(model) << model.error();
    const Skeleton skeleton = segmentPlant(model->plant, 256);
    ASSERT_GT(skeleton.segments.size(), 2048u);
    const Comparison c = compareBatchToScalar(skeleton, model->plant.parts, 3, 600, 3.0);
    EXPECT_LT(c.worstAngle, kAngleTolerance);
    EXPECT_EQ(c.modeMismatches, 0);
}

TEST(SimBatch, MatricesMatchComputeSegmentMatricesOfTheSamePose) {
    const auto& plant = test::defaultPlant();
    const SimDef def = defaultSimDef();
    SimState state = *createSim(plant.skeleton, plant.mesh.parts, def);
    const auto variant = std::make_shared<const BatchVariant>(createBatchVariant(state, &plant.skeleton));
    SimBatch batch = createBatch(variant, state, 2);
    const glm::mat4 placement = glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 0.0f, -0.2f)),
                                                       1.1f, glm::vec3(0, 1, 0)),
                                           glm::vec3(1.2f));
    setLanePlacement(batch, 1, placement);
    const std::vector<glm::vec3> winds(2, glm::vec3(1.0f, 0.2f, 0.4f));
    for (int k = 0; k < 240; ++k) ASSERT_EQ(stepBatch(batch, winds, def.dt), -1);
    const size_t n = plant.skeleton.segments.size();
    std::vector<SegmentMatrix> batched(2 * n);
    float* out[2] = {&batched[0].rows[0].x, &batched[n].rows[0].x};
    batchMatrices(batch, out);
    storeLane(batch, 1, state);
    std::vector<SegmentMatrix> reference(n);
    std::vector<glm::quat> rotation(n);
    std::vector<glm::vec3> origin(n);
    computeSegmentMatrices(plant.skeleton, state.local, placement, reference, rotation, origin);
    float worst = 0.0f;
    for (size_t s = 0; s < n; ++s)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                worst = std::max(worst, std::fabs(batched[n + s].rows[r][c] - reference[s].rows[r][c]));
    EXPECT_LT(worst, 1e-5f);  // metres for the translations, unitless for the rotation
    // The tip moved: the comparison is not of two rest poses.
    const glm::vec3 tip = transformPoint(reference[size_t(state.stemTip)], glm::vec3(0.0f));
    const glm::vec3 restTip = glm::vec3(placement * glm::vec4(plant.skeleton.segments[size_t(state.stemTip)].origin, 1.0f));
    EXPECT_GT(glm::length(tip - restTip), 0.01f);
}

TEST(SimBatch, RefusesANonFiniteWindAndLeavesEveryLaneUntouched) {
    const auto& plant = test::defaultPlant();
    const SimState state = *createSim(plant.skeleton, plant.mesh.parts, defaultSimDef());
    const auto variant = std::make_shared<const BatchVariant>(createBatchVariant(state, &plant.skeleton));
    SimBatch batch = createBatch(variant, state, 3);
    const std::vector<float> before = batch.state;
    std::vector<glm::vec3> winds(3, glm::vec3(1.0f, 0.0f, 0.0f));
    winds[2].y = std::nanf("");
    EXPECT_EQ(stepBatch(batch, winds, 1.0f / 120.0f), 2);
    EXPECT_EQ(std::memcmp(before.data(), batch.state.data(), before.size() * sizeof(float)), 0);
    winds[2].y = 0.0f;
    EXPECT_EQ(stepBatch(batch, winds, 0.5f), 0);  // dt beyond kMaxDt
}

}  // namespace
}  // namespace frond
