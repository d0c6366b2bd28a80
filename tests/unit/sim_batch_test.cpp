// The batched step (engine/sim/batch.h) against stepSim: the same code (engine/sim/step-inl.h)
// over a lane a plant and over one lane, so the same plants under the same winds and forces
// agree bit for bit, step for step, through randomised wind, gusts, a cut, restoration and
// oscillation, a push and a collider's turn.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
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

constexpr int kSteps = 10000;
constexpr int kCompareEvery = 7;  // steps; prime to the 120 steps a second of the wind's ticks

// Every value the step advances, of every segment of `lane` (storeLane's copy of a batch lane)
// against `scalar`, with EXPECT_EQ's equality: frames, followed and shown deflections, timers,
// forces, modes and the local rotations storeLane rebuilds. Counts what differs and describes
// the first difference in `first`.
struct Comparison {
    int64_t compared = 0, differing = 0;
    std::string first;
    int stepsRestoring = 0, stepsOscillating = 0;  // in the scalar plants: the modes were exercised
};

void compareState(const SimState& lane, const SimState& scalar, int step, uint32_t l, Comparison& c) {
    auto check = [&](float a, float b, size_t s, const char* what, int i) {
        ++c.compared;
        if (a == b) return;
        if (c.differing++ == 0) {
            std::ostringstream out;
            out << "step " << step << " lane " << l << " segment " << s << " " << what << "[" << i << "]: batched " << a
                << ", scalar " << b;
            c.first = out.str();
        }
    };
    for (size_t s = 0; s < scalar.parent.size(); ++s) {
        for (int i = 0; i < 4; ++i) {
            check(lane.worldFrame[s][i], scalar.worldFrame[s][i], s, "worldFrame", i);
            check(lane.local[s][i], scalar.local[s][i], s, "local", i);
            check(lane.chainRotation[s][i], scalar.chainRotation[s][i], s, "chainRotation", i);
        }
        for (int i = 0; i < 3; ++i) {
            check(lane.deflection[s][i], scalar.deflection[s][i], s, "deflection", i);
            check(lane.shown[s][i], scalar.shown[s][i], s, "shown", i);
            check(lane.timer[s][i], scalar.timer[s][i], s, "timer", i);
            check(lane.force[s][i], scalar.force[s][i], s, "force", i);
            check(float(lane.mode[s][size_t(i)]), float(scalar.mode[s][size_t(i)]), s, "mode", i);
        }
        if (scalar.forced) {
            check(lane.heldExternal[s], scalar.heldExternal[s], s, "heldExternal", 0);
            check(float(lane.contact[s]), float(scalar.contact[s]), s, "contact", 0);
        }
    }
    check(lane.heldWind, scalar.heldWind, 0, "heldWind", 0);
}

std::vector<Wind> laneWinds(uint32_t lanes, double cutAt) {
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
    return winds;
}

// Lane l's wind at step k: its own randomised wind (seed 1 + l), cut at `cutAt`, scaled by a gust
// of its own phase.
glm::vec3 laneWind(std::vector<Wind>& winds, uint32_t l, int k, float dt) {
    const double t = stepStartTime(k, dt);
    const float gust = 1.0f + 0.25f * float(std::sin(2.0 * 3.14159265358979 * (t + 0.37 * l) / 3.0));
    return sampleWind(winds[l], t) * gust;
}

void noteModes(const SimState& st, Comparison& c) {
    const ModeCounts m = countModes(st);
    c.stepsRestoring += m.restoring > 0 ? 1 : 0;
    c.stepsOscillating += m.oscillating > 0 ? 1 : 0;
}

// Steps `lanes` plants of one skeleton both ways under laneWind and compares every
// kCompareEvery-th step (a difference, once there, persists for many steps) and the last.
Comparison compareBatchToScalar(const Skeleton& skeleton, const std::vector<Part>& parts, uint32_t lanes,
                                int steps, double cutAt) {
    const SimDef def = defaultSimDef();
    const SimState prototype = *createSim(skeleton, parts, def);
    const auto variant = std::make_shared<const BatchVariant>(createBatchVariant(prototype, &skeleton));
    SimBatch batch = createBatch(variant, prototype, lanes);
    std::vector<SimState> scalar(lanes, prototype);
    std::vector<Wind> winds = laneWinds(lanes, cutAt);
    SimState lane = prototype;
    Comparison c;
    std::vector<glm::vec3> stepWinds(lanes);
    for (int k = 0; k < steps; ++k) {
        for (uint32_t l = 0; l < lanes; ++l) {
            stepWinds[l] = laneWind(winds, l, k, def.dt);
            EXPECT_TRUE(stepSim(scalar[l], stepWinds[l], def.dt));
        }
        EXPECT_EQ(stepBatch(batch, stepWinds, def.dt), -1);
        noteModes(scalar[0], c);
        if (k % kCompareEvery != 0 && k != steps - 1) continue;
        for (uint32_t l = 0; l < lanes; ++l) {
            storeLane(batch, l, lane);
            compareState(lane, scalar[l], k, l, c);
        }
    }
    return c;
}

void expectIdentical(const Comparison& c, const char* what) {
    EXPECT_GT(c.compared, 0) << what;
    EXPECT_EQ(c.differing, 0) << what << ": first difference at " << c.first;
    EXPECT_GT(c.stepsRestoring, 0) << what << ": the run never restored (the cut and gusts were not exercised)";
    EXPECT_GT(c.stepsOscillating, 0) << what << ": the run never oscillated";
}

TEST(SimBatch, EqualsTheScalarStepBitForBitOverTenThousandStepsOfRandomWindGustsAndACut) {
    const auto& plant = test::defaultPlant();
    const Comparison c = compareBatchToScalar(plant.skeleton, plant.mesh.parts, kBatchLanes, kSteps, 40.0);
    expectIdentical(c, "16 lanes");
    std::printf("batched vs scalar (%s): %lld values compared over %d steps x %u plants, %lld differ\n",
                batchTargetName(), (long long)c.compared, kSteps, kBatchLanes, (long long)c.differing);
}

TEST(SimBatch, APartlyFilledBatchAndAOneLaneBatchAreEqualToo) {
    const auto& plant = test::defaultPlant();
    for (uint32_t lanes : {1u, 5u}) {
        const Comparison c = compareBatchToScalar(plant.skeleton, plant.mesh.parts, lanes, 1500, 6.0);
        expectIdentical(c, lanes == 1 ? "1 lane" : "5 lanes");
    }
}

// As the stage fills a batch: made for one plant (here a pushed one), then a second plant
// loaded into a lane beyond its width. Widening moves no bit of lane 0, and the new lane takes
// none of lane 0's forces: it steps as its own plant does under stepSim.
TEST(SimBatch, AOneLaneBatchIsOneLaneWideAndWidensWhenASecondPlantIsLoaded) {
    const auto& plant = test::defaultPlant();
    const float dt = 1.0f / 120.0f;
    const SimState state = *createSim(plant.skeleton, plant.mesh.parts, defaultSimDef());
    SimState pushed = state;
    enableForces(pushed);
    pushed.external[size_t(pushed.stemTip)] = glm::vec3(2.0f, 0.0f, 0.0f);
    const auto variant = std::make_shared<const BatchVariant>(createBatchVariant(state, &plant.skeleton));
    SimBatch batch = createBatch(variant, pushed, 1);
    EXPECT_EQ(batch.width, 1u);
    EXPECT_EQ(batch.state.size(), state.parent.size() * 19);  // sim_layout::kStateFloats a segment
    std::vector<glm::vec3> wind(4, glm::vec3(1.0f, 0.0f, 0.2f));
    for (int k = 0; k < 60; ++k) ASSERT_EQ(stepBatch(batch, std::span(wind).first(1), dt), -1);
    SimState before = pushed, after = pushed;
    storeLane(batch, 0, before);
    loadLane(batch, 3, state);
    batch.lanes = 4;
    EXPECT_EQ(batch.width, kBatchLanes);
    storeLane(batch, 0, after);
    Comparison c;
    compareState(after, before, 60, 0, c);
    EXPECT_EQ(c.differing, 0) << "widening moved lane 0: " << c.first;
    SimState scalar = state, lane = state;
    for (int k = 0; k < 60; ++k) {
        ASSERT_EQ(stepBatch(batch, wind, dt), -1);
        ASSERT_TRUE(stepSim(scalar, wind[3], dt));
    }
    storeLane(batch, 3, lane);
    compareState(lane, scalar, 120, 3, c);
    EXPECT_EQ(c.differing, 0) << "the loaded lane: " << c.first;
    EXPECT_GT(glm::length(segmentTipPosition(lane, lane.stemTip) - segmentTipPosition(state, state.stemTip)), 0.01f);
}

TEST(SimBatch, AGltfModelOfMoreThan2048SegmentsIsEqual) {
    Result<ModelMesh> model =
        loadModel(std::string(FROND_EXTERNAL_MODELS_DIR) + "/kenney_grass/grass.glb", defaultModelOptions());
    ASSERT_TRUE(model) << model.error();
    const Skeleton skeleton = segmentPlant(model->plant, 256);
    ASSERT_GT(skeleton.segments.size(), 2048u);
    const Comparison c = compareBatchToScalar(skeleton, model->plant.parts, 3, 600, 3.0);
    EXPECT_GT(c.compared, 0);
    EXPECT_EQ(c.differing, 0) << "first difference at " << c.first;
}

// Forces as the step reads them (SimState::external, ride, contact, engine/sim/forces.h): a push
// at the stem's middle segment that each lane ramps up, holds and drops at its own times, with
// the segments above it riding; and a collider's turn, a segment's deflection moved and its
// contact flag set between two steps, as resolveColliders leaves a plant, loaded into the lane
// as the stage does. Both plants' states go through the same changes; then every value is equal.
TEST(SimBatch, EqualsTheScalarStepUnderAPushAndACollidersTurn) {
    const auto& plant = test::defaultPlant();
    const SimDef def = defaultSimDef();
    SimState prototype = *createSim(plant.skeleton, plant.mesh.parts, def);
    enableForces(prototype);
    const size_t n = prototype.parent.size();
    const int tip = prototype.stemTip;
    int mid = tip;
    for (int k = 0; k < 10; ++k) mid = prototype.parent[size_t(mid)];
    for (uint32_t lanes : {1u, 5u}) {
        const auto variant = std::make_shared<const BatchVariant>(createBatchVariant(prototype, &plant.skeleton));
        SimBatch batch = createBatch(variant, prototype, lanes);
        std::vector<SimState> scalar(lanes, prototype);
        std::vector<Wind> winds = laneWinds(lanes, 1e9);
        std::vector<glm::vec3> stepWinds(lanes);
        SimState lane = prototype;
        Comparison c;
        int contacts = 0;
        for (int k = 0; k < 1200; ++k) {
            for (uint32_t l = 0; l < lanes; ++l) {
                SimState& st = scalar[l];
                // The push: on from step 60 + 20 l, ramped over 30 steps, cut at step 400 + 30 l.
                const int on = 60 + 20 * int(l), off = 400 + 30 * int(l);
                const float ramp = k < on || k >= off ? 0.0f : std::min(1.0f, float(k - on) / 30.0f);
                std::fill(st.external.begin(), st.external.end(), glm::vec3(0.0f));
                std::fill(st.ride.begin(), st.ride.end(), uint8_t(0));
                st.external[size_t(mid)] = ramp * glm::vec3(1.5f, 0.0f, -0.5f * float(l));
                for (size_t s = size_t(mid) + 1; ramp > 0.0f && s < n; ++s) st.ride[s] = 1;
                loadLaneForces(batch, l, st);
                stepWinds[l] = 0.3f * laneWind(winds, l, k, def.dt);
                EXPECT_TRUE(stepSim(st, stepWinds[l], def.dt));
            }
            ASSERT_EQ(stepBatch(batch, stepWinds, def.dt), -1);
            noteModes(scalar[0], c);
            if (k % kCompareEvery == 0 || k == 1199) {
                for (uint32_t l = 0; l < lanes; ++l) {
                    storeLane(batch, l, lane);
                    compareState(lane, scalar[l], k, l, c);
                }
            }
            // The collider's turn, every 150 steps from 700 (after the push): the tip segment
            // tipped by 0.2 toward +x and flagged, in both states (the next step rebuilds the
            // chain rotations and frames from it).
            if (k >= 700 && k % 150 == 0) {
                for (uint32_t l = 0; l < lanes; ++l) {
                    SimState& st = scalar[l];
                    st.deflection[size_t(tip)].x += 0.2f;
                    st.shown[size_t(tip)] = st.deflection[size_t(tip)];
                    st.local[size_t(tip)] = deflectionRotation(st.shown[size_t(tip)]);
                    st.contact[size_t(tip)] = 1;
                    loadLane(batch, l, st);
                    ++contacts;
                }
            }
        }
        EXPECT_GT(contacts, 0);
        expectIdentical(c, lanes == 1 ? "1 lane with forces" : "5 lanes with forces");
    }
}

// On a one-lane batch (its own code path for the rows) and on a wide one, the last lane placed.
TEST(SimBatch, MatricesMatchComputeSegmentMatricesOfTheSamePose) {
    const auto& plant = test::defaultPlant();
    const SimDef def = defaultSimDef();
    for (uint32_t lanes : {1u, 2u}) {
        SimState state = *createSim(plant.skeleton, plant.mesh.parts, def);
        const auto variant = std::make_shared<const BatchVariant>(createBatchVariant(state, &plant.skeleton));
        SimBatch batch = createBatch(variant, state, lanes);
        const glm::mat4 placement = glm::scale(
            glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 0.0f, -0.2f)), 1.1f, glm::vec3(0, 1, 0)),
            glm::vec3(1.2f));
        const uint32_t last = lanes - 1;
        setLanePlacement(batch, last, placement);
        const std::vector<glm::vec3> winds(lanes, glm::vec3(1.0f, 0.2f, 0.4f));
        for (int k = 0; k < 240; ++k) ASSERT_EQ(stepBatch(batch, winds, def.dt), -1);
        const size_t n = plant.skeleton.segments.size();
        std::vector<SegmentMatrix> batched(lanes * n);
        float* out[2] = {&batched[0].rows[0].x, &batched[last * n].rows[0].x};
        batchMatrices(batch, std::span<float* const>(out, lanes));
        storeLane(batch, last, state);
        std::vector<SegmentMatrix> reference(n);
        std::vector<glm::quat> rotation(n);
        std::vector<glm::vec3> origin(n);
        computeSegmentMatrices(plant.skeleton, state.local, placement, reference, rotation, origin);
        float worst = 0.0f;
        for (size_t s = 0; s < n; ++s)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c)
                    worst = std::max(worst, std::fabs(batched[last * n + s].rows[r][c] - reference[s].rows[r][c]));
        EXPECT_LT(worst, 1e-5f) << lanes << " lanes";  // metres for the translations, unitless for the rotation
        // The tip moved: the comparison is not of two rest poses.
        const glm::vec3 tip = transformPoint(reference[size_t(state.stemTip)], glm::vec3(0.0f));
        const glm::vec3 restTip =
            glm::vec3(placement * glm::vec4(plant.skeleton.segments[size_t(state.stemTip)].origin, 1.0f));
        EXPECT_GT(glm::length(tip - restTip), 0.01f);
    }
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
