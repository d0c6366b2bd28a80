// The motion model under gravity and steady wind: rest shape, droop, bending, rigidity per
// axis, roll, and the rejection of bad parameters.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/sim.h"
#include "engine/sim/wind.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

using test::defaultPlant;
using test::makeChain;
using test::settleUnder;

constexpr float kStillTolerance = 1e-6f;   // quaternion components and metres over 10,000 steps
constexpr float kMirrorTolerance = 1e-5f;  // metres between a bend and its mirror image
constexpr int kSettleSteps = 600;          // 5 s at the default dt: 50 response times

const glm::vec3 kUp{0.0f, 1.0f, 0.0f};
const glm::vec3 kOut{1.0f, 0.0f, 0.0f};

class SimRest : public test::OnEveryCpuPath {};
class SimDroop : public test::OnEveryCpuPath {};
class SimWind : public test::OnEveryCpuPath {};
class SimRigidity : public test::OnEveryCpuPath {};
class SimRoll : public test::OnEveryCpuPath {};

TEST_P(SimRest, NoWindRestShapeIsStillFor10000Steps) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    SimState state = *createSim(plant.skeleton, plant.mesh.parts, def);
    std::vector<glm::quat> rest = state.local;
    glm::vec3 stemTip = segmentTipPosition(state, state.stemTip);
    glm::vec3 leafTip = segmentTipPosition(state, state.leafTip);
    float worst = 0.0f;
    PlantStepper step = test::stepper(state);
    for (int i = 0; i < 10000; ++i) {
        ASSERT_TRUE(step.step(glm::vec3(0.0f), def.dt));
        for (size_t s = 0; s < rest.size(); ++s) {
            for (int c = 0; c < 4; ++c) worst = std::max(worst, std::fabs(state.local[s][c] - rest[s][c]));
        }
    }
    EXPECT_NEAR(worst, 0.0f, kStillTolerance);
    EXPECT_NEAR(glm::length(segmentTipPosition(state, state.stemTip) - stemTip), 0.0f, kStillTolerance);
    EXPECT_NEAR(glm::length(segmentTipPosition(state, state.leafTip) - leafTip), 0.0f, kStillTolerance);
    EXPECT_EQ(countModes(state).restoring + countModes(state).oscillating, 0);
}

TEST_P(SimDroop, LeafTipFallsFurtherAsRigidityFalls) {
    // A horizontal leaf, face up: gravity pulls along -normal, so it droops by pitch alone.
    test::Chain leaf = makeChain(PartKind::Leaf, kOut, kUp);
    float previousTipY = 0.0f;  // the unbent tip is at height 0
    for (float rigidityY : {4.0f, 2.0f, 1.0f, 0.5f, 0.25f, 0.125f}) {
        SimDef def = defaultSimDef();
        def.leaf.rigidity.y = rigidityY;
        SimState state = *createSim(leaf.skeleton, leaf.parts, def);
        float tipY = segmentTipPosition(state, state.leafTip).y;
        EXPECT_LT(tipY, previousTipY) << "leaf rigidity y " << rigidityY;
        previousTipY = tipY;
    }
}

TEST_P(SimDroop, DefaultPlantLeavesHangBelowTheirUnbentTips) {
    const auto& plant = defaultPlant();
    SimState state = *createSim(plant.skeleton, plant.mesh.parts, defaultSimDef());
    int leaves = 0;
    for (size_t p = 0; p < plant.mesh.parts.size(); ++p) {
        const Part& part = plant.mesh.parts[p];
        if (part.kind != PartKind::Leaf) continue;
        int tip = plant.skeleton.partFirstSegment[p] + plant.skeleton.segmentsPerPart - 1;
        EXPECT_LT(segmentTipPosition(state, tip).y, part.axisEnd.y) << part.name;
        ++leaves;
    }
    EXPECT_EQ(leaves, defaultPlantDef().leafCount);
}

TEST_P(SimWind, PositiveXWindMovesStemTipTowardPositiveX) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    SimState rest = *createSim(plant.skeleton, plant.mesh.parts, def);
    SimState bent = settleUnder(plant.skeleton, plant.mesh.parts, def, glm::vec3(1, 0, 0), kSettleSteps);
    float restX = segmentTipPosition(rest, rest.stemTip).x;
    EXPECT_GT(segmentTipPosition(bent, bent.stemTip).x, restX);
    SimState back = settleUnder(plant.skeleton, plant.mesh.parts, def, glm::vec3(-1, 0, 0), kSettleSteps);
    EXPECT_LT(segmentTipPosition(back, back.stemTip).x, restX);
}

TEST_P(SimWind, NegativeXWindMirrorsPositiveX) {
    // A bare vertical stem is symmetric under x -> -x, so the bends must mirror exactly.
    test::Chain stem = makeChain(PartKind::Stem, kUp, kOut);
    SimDef def = defaultSimDef();
    SimState plus = settleUnder(stem.skeleton, stem.parts, def, glm::vec3(0.8f, 0, 0), kSettleSteps);
    SimState minus = settleUnder(stem.skeleton, stem.parts, def, glm::vec3(-0.8f, 0, 0), kSettleSteps);
    glm::vec3 a = segmentTipPosition(plus, plus.stemTip), b = segmentTipPosition(minus, minus.stemTip);
    EXPECT_GT(a.x, 0.0f);
    EXPECT_NEAR(a.x, -b.x, kMirrorTolerance);
    EXPECT_NEAR(a.y, b.y, kMirrorTolerance);
    EXPECT_NEAR(a.z, b.z, kMirrorTolerance);
}

TEST_P(SimWind, StrongerWindBendsFurther) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    SimState rest = *createSim(plant.skeleton, plant.mesh.parts, def);
    float previous = segmentTipPosition(rest, rest.stemTip).x;
    for (float wind : {0.25f, 0.5f, 0.8f, 1.2f, 2.0f}) {
        SimState state = settleUnder(plant.skeleton, plant.mesh.parts, def, glm::vec3(wind, 0, 0), kSettleSteps);
        float x = segmentTipPosition(state, state.stemTip).x;
        EXPECT_GT(x, previous) << "wind " << wind;
        previous = x;
    }
}

TEST_P(SimRigidity, StifferInXBendsLessUnderXWindThanUnderYWind) {
    // A stem along +z with its local axes on the world axes; no gravity, so only the wind bends it.
    test::Chain stem = makeChain(PartKind::Stem, glm::vec3(0, 0, 1), kUp);
    SimDef def = defaultSimDef();
    def.gravity = 0.0f;
    def.stem.rigidity = glm::vec3(2.0f, 0.5f, 8.0f);
    SimState underX = settleUnder(stem.skeleton, stem.parts, def, glm::vec3(1, 0, 0), kSettleSteps);
    SimState underY = settleUnder(stem.skeleton, stem.parts, def, glm::vec3(0, 1, 0), kSettleSteps);
    float bendX = segmentTipPosition(underX, underX.stemTip).x;
    float bendY = segmentTipPosition(underY, underY.stemTip).y;
    EXPECT_GT(bendX, 0.0f);
    EXPECT_LT(bendX, bendY);
}

// Issue 9: the default stem bends alike for wind from any side across it (its rigidity is
// round and its axes are the model's), within 10% over +x, -x, +z, -z.
constexpr float kAcrossTolerance = 0.10f;

TEST_P(SimRigidity, DefaultStemBendsAlikeFromEverySideAcrossIt) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    SimState rest = *createSim(plant.skeleton, plant.mesh.parts, def);
    const glm::vec3 restTip = segmentTipPosition(rest, rest.stemTip);
    std::vector<float> moves;
    for (glm::vec3 wind : {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0), glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)}) {
        SimState st = settleUnder(plant.skeleton, plant.mesh.parts, def, wind, 360);  // 3 s
        const glm::vec3 move = segmentTipPosition(st, st.stemTip) - restTip;
        EXPECT_GT(glm::dot(move, wind), 0.9f * glm::length(move)) << "bends downwind";
        moves.push_back(glm::length(move));
    }
    const float largest = *std::max_element(moves.begin(), moves.end());
    const float smallest = *std::min_element(moves.begin(), moves.end());
    EXPECT_GT(smallest, 0.01f);
    EXPECT_LE(largest - smallest, kAcrossTolerance * largest);
}

TEST_P(SimRigidity, StemRigidityIsGivenInTheModelAxes) {
    // x resists wind along model X, y wind along model Z: a stem stiff in x bends less under X.
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    def.stem.rigidity = glm::vec3(2.0f, 0.5f, 8.0f);
    SimState rest = *createSim(plant.skeleton, plant.mesh.parts, def);
    const glm::vec3 restTip = segmentTipPosition(rest, rest.stemTip);
    SimState underX = settleUnder(plant.skeleton, plant.mesh.parts, def, glm::vec3(1, 0, 0), 360);
    SimState underZ = settleUnder(plant.skeleton, plant.mesh.parts, def, glm::vec3(0, 0, 1), 360);
    const float moveX = glm::length(segmentTipPosition(underX, underX.stemTip) - restTip);
    const float moveZ = glm::length(segmentTipPosition(underZ, underZ.stemTip) - restTip);
    EXPECT_LT(moveX, 0.5f * moveZ);
}

TEST_P(SimRigidity, DefaultPlantLeavesRespondMoreToYWind) {
    // Figure 12: the low y rigidity makes the y component the effective one. Leaf 0's tip moves
    // further under an upward wind than under the same wind along x.
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    SimState rest = *createSim(plant.skeleton, plant.mesh.parts, def);
    glm::vec3 restTip = segmentTipPosition(rest, rest.leafTip);
    SimState underX = settleUnder(plant.skeleton, plant.mesh.parts, def, glm::vec3(0.5f, 0, 0), kSettleSteps);
    SimState underY = settleUnder(plant.skeleton, plant.mesh.parts, def, glm::vec3(0, 0.5f, 0), kSettleSteps);
    float moveX = glm::length(segmentTipPosition(underX, underX.leafTip) - restTip);
    float moveY = glm::length(segmentTipPosition(underY, underY.leafTip) - restTip);
    EXPECT_GT(moveY, moveX);
}

// A horizontal leaf of `segments` segments, face up, in a wind across it (world +z, the leaf's
// local -x), without gravity. The face turning toward the wind is measured in the tip segment's
// cross-section, since a segment bent downwind cannot have its normal along the wind itself:
// |normal . (wind across the segment)|, 0 at rest.
SimState rollUnder(PartKind kind, int segments, float wind) {
    test::Chain chain = makeChain(kind, kOut, kUp, segments);
    SimDef def = defaultSimDef();
    def.gravity = 0.0f;
    return settleUnder(chain.skeleton, chain.parts, def, glm::vec3(0, 0, wind), kSettleSteps);
}

float normalAlignment(const SimState& state) {
    int tip = static_cast<int>(state.worldFrame.size()) - 1;
    glm::vec3 axis = state.worldFrame[static_cast<size_t>(tip)] * glm::vec3(0, 0, 1);
    glm::vec3 across = glm::vec3(0, 0, 1) - glm::dot(glm::vec3(0, 0, 1), axis) * axis;
    return std::fabs(glm::dot(segmentNormal(state, tip), glm::normalize(across)));
}

TEST_P(SimRoll, SingleSegmentLeafTurnsItsFaceFurtherInStrongerWind) {
    // Algorithm 3 alone: one segment, its tracker the rest frame.
    float previous = normalAlignment(rollUnder(PartKind::Leaf, 1, 0.0f));
    EXPECT_NEAR(previous, 0.0f, kStillTolerance);
    for (float wind : {0.2f, 0.5f, 1.0f, 2.0f}) {
        float alignment = normalAlignment(rollUnder(PartKind::Leaf, 1, wind));
        EXPECT_GT(alignment, previous) << "wind " << wind;
        previous = alignment;
    }
}

TEST_P(SimRoll, LeafNormalTurnsTowardTheWind) {
    // A 20-segment leaf: once rolled, part of the wind acts along its soft normal axis and pitches
    // it, which tilts the tip's cross-section, so the tip's alignment need not grow with every
    // gust; the face turns toward the wind at every strength, and the leaf rolls further.
    float previousRoll = 0.0f;
    for (float wind : {0.2f, 0.5f, 1.0f, 2.0f}) {
        SimState state = rollUnder(PartKind::Leaf, 20, wind);
        EXPECT_GT(normalAlignment(state), kStillTolerance) << "wind " << wind;
        float roll = 0.0f;
        for (const glm::vec3& d : state.deflection) roll += std::fabs(d.z);
        EXPECT_GT(roll, previousRoll) << "wind " << wind;
        previousRoll = roll;
    }
}

TEST_P(SimRoll, StemsDoNotRoll) {
    // The same chain as a stem bends sideways (yaw, about its normal) but its normal stays put.
    EXPECT_NEAR(normalAlignment(rollUnder(PartKind::Stem, 20, 1.0f)), 0.0f, kStillTolerance);
}

TEST_P(SimRoll, QuaternionsStayUnitUnderStrongWind) {
    const auto& plant = defaultPlant();
    SimState state = settleUnder(plant.skeleton, plant.mesh.parts, defaultSimDef(), glm::vec3(3, -2, 1), 240);
    for (const glm::quat& q : state.local) EXPECT_NEAR(glm::length(q), 1.0f, 1e-5f);
}

TEST(SimValidation, DefaultsAreValid) {
    EXPECT_TRUE(validateSimDef(defaultSimDef()));
    EXPECT_TRUE(validateWindDef(defaultWindDef()));
}

TEST(SimValidation, NegativeRigidityIsRejected) {
    SimDef def = defaultSimDef();
    def.leaf.rigidity.y = -1.0f;
    Status error = validateSimDef(def);
    ASSERT_FALSE(error);
    EXPECT_NE(error.error().find("sim.leaf.rigidity.y"), std::string::npos) << error.error();
    EXPECT_NE(error.error().find("-1"), std::string::npos) << error.error();
}

TEST(SimValidation, ZeroRigidityIsRejected) {
    SimDef def = defaultSimDef();
    def.stem.rigidity.x = 0.0f;
    Status error = validateSimDef(def);
    ASSERT_FALSE(error);
    EXPECT_NE(error.error().find("sim.stem.rigidity.x"), std::string::npos) << error.error();
}

TEST(SimValidation, NonPositiveDtIsRejected) {
    for (float dt : {0.0f, -0.01f, std::numeric_limits<float>::quiet_NaN(), 0.5f}) {
        SimDef def = defaultSimDef();
        def.dt = dt;
        Status error = validateSimDef(def);
        ASSERT_FALSE(error) << dt;
        EXPECT_NE(error.error().find("sim.dt"), std::string::npos) << error.error();
    }
}

TEST(SimValidation, NanWindIsRejected) {
    WindDef wind = defaultWindDef();
    wind.vector.y = std::numeric_limits<float>::quiet_NaN();
    Status error = validateWindDef(wind);
    ASSERT_FALSE(error);
    EXPECT_NE(error.error().find("wind.vector.y"), std::string::npos) << error.error();
}

TEST(SimValidation, StepRefusesNanWindAndBadDtLeavingStateUntouched) {
    const auto& plant = defaultPlant();
    SimState state = *createSim(plant.skeleton, plant.mesh.parts, defaultSimDef());
    std::vector<glm::quat> before = state.local;
    EXPECT_FALSE(stepSim(state, glm::vec3(std::numeric_limits<float>::quiet_NaN(), 0, 0), 1.0f / 120.0f));
    EXPECT_FALSE(stepSim(state, glm::vec3(1, 0, 0), 0.0f));
    EXPECT_FALSE(stepSim(state, glm::vec3(1, 0, 0), -1.0f));
    EXPECT_EQ(state.local, before);
    EXPECT_EQ(state.time, 0.0);
}

TEST(SimValidation, CreateAndTraceReportTheBadField) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    def.leaf.rigidity.z = -2.0f;
    Result<SimState> created = createSim(plant.skeleton, plant.mesh.parts, def);
    ASSERT_FALSE(created);
    EXPECT_NE(created.error().find("sim.leaf.rigidity.z"), std::string::npos) << created.error();
    WindDef wind = defaultWindDef();
    wind.vector.x = std::numeric_limits<float>::infinity();
    auto traced = traceSim(plant.skeleton, plant.mesh.parts, defaultSimDef(), wind, 1.0);
    ASSERT_FALSE(traced);
    EXPECT_NE(traced.error().find("wind.vector.x"), std::string::npos) << traced.error();
}

FROND_ON_EVERY_CPU_PATH(SimRest);
FROND_ON_EVERY_CPU_PATH(SimDroop);
FROND_ON_EVERY_CPU_PATH(SimWind);
FROND_ON_EVERY_CPU_PATH(SimRigidity);
FROND_ON_EVERY_CPU_PATH(SimRoll);

}  // namespace
}  // namespace frond
