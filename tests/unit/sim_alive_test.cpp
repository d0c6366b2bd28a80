// Motion that stays alive (issue 18, part 4), as behaviour on every CPU path: leaves flutter in
// a steady wind (seeded per plant, and off exactly with motion.flutter 0), a stem takes some of
// the wind its leaves catch (leaf load), and restoration and oscillation grow continuously with
// the size of a drop rather than switching on at a threshold.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "engine/plant/plant.h"
#include "engine/sim/sim.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

class SimAlive : public test::OnEveryCpuPath {};

struct Grown {
    PlantMesh mesh;
    Skeleton skeleton;
};

Grown grow(int leaves) {
    PlantDef def = defaultPlantDef();
    def.leafCount = leaves;
    Grown g;
    g.mesh = generatePlant(def);
    g.skeleton = segmentPlant(g.mesh, 20);
    return g;
}

// The stem tip's displacement from rest after `seconds` under a steady wind along +x.
float stemTipMoved(const Grown& g, const SimDef& def, float seconds) {
    SimState st = *createSim(g.skeleton, g.mesh.parts, def);
    const glm::vec3 rest = segmentTipPosition(st, st.stemTip);
    PlantStepper step = test::stepper(st);
    for (int i = 0; i < int(seconds / def.dt); ++i) EXPECT_TRUE(step.step(glm::vec3(1, 0, 0), def.dt));
    return glm::length(segmentTipPosition(st, st.stemTip) - rest);
}

// Leaf load: the default plant's twenty leaves (2.4 m of leaf) load its stem, so its tip moves
// further than a bare stem's under the same wind; with leaf_load 0 the leaves add nothing, and
// the stem moves exactly as the bare one (a bare stem carries no leaf, so its gain is 1 either
// way). kLeafLoadMargin: the default leaf load gives 15% (0.0764 against 0.0661 m); a tenth of
// that is well clear of any rounding and fails if the load is lost.
constexpr float kLeafLoadMargin = 0.015f;

TEST_P(SimAlive, ALeafyStemBendsFurtherThanABareOne) {
    const Grown bare = grow(0), leafy = grow(20);
    const SimDef def = defaultSimDef();
    const float bareMoved = stemTipMoved(bare, def, 3.0f);
    EXPECT_GT(bareMoved, 0.03f);
    EXPECT_GT(stemTipMoved(leafy, def, 3.0f), bareMoved * (1.0f + kLeafLoadMargin));
    SimDef none = def;
    none.leafLoad = 0.0f;
    EXPECT_EQ(stemTipMoved(leafy, none, 3.0f), bareMoved);
    EXPECT_EQ(stemTipMoved(bare, none, 3.0f), bareMoved);
}

// The load grows with the leaf a segment carries: the stem's root segment carries every leaf,
// its tip segment only the leaves above it, a leaf none of its own (gain 1).
TEST(SimAliveLaw, TheLoadIsTheLeafLengthCarried) {
    const Grown g = grow(20);
    const SimDef def = defaultSimDef();
    const SimState st = *createSim(g.skeleton, g.mesh.parts, def);
    float leafLength = 0.0f;
    for (size_t s = 1; s < st.parent.size(); ++s)
        if (st.isLeaf[s]) leafLength += st.length[s];
    constexpr float kSumTolerance = 1e-4f;  // a float sum of 400 lengths
    EXPECT_NEAR(st.windGain[1], 1.0f + def.leafLoad * leafLength, kSumTolerance);
    for (size_t s = 1; s < st.parent.size(); ++s) {
        if (st.isLeaf[s]) {
            EXPECT_EQ(st.windGain[s], 1.0f);
        } else if (st.parent[s] > 0) {
            EXPECT_LE(st.windGain[s], st.windGain[size_t(st.parent[s])]);
        }
    }
    EXPECT_LT(st.windGain[size_t(st.stemTip)], st.windGain[1]);
}

// The leaf 0 tip's largest distance from where it ends, over the last `window` seconds of
// `seconds` of a steady wind.
float leafTipMotion(SimState& st, const SimDef& def, glm::vec3 wind, float seconds, float window) {
    PlantStepper step = test::stepper(st);
    const int steps = int(seconds / def.dt), late = int((seconds - window) / def.dt);
    std::vector<glm::vec3> tips;
    for (int i = 0; i < steps; ++i) {
        EXPECT_TRUE(step.step(wind, def.dt));
        if (i >= late) tips.push_back(segmentTipPosition(st, st.leafTip));
    }
    float most = 0.0f;
    for (const glm::vec3& p : tips) most = std::max(most, glm::length(p - tips.back()));
    return most;
}

constexpr glm::vec3 kSteadyWind{0.5f, 0.0f, 0.2f};
// A flutter a viewer sees: the default flutter moves leaf 0's tip by up to 5.8 mm (from its end);
// a millimetre is far above rounding and fails if flutter is lost.
constexpr float kVisibleFlutter = 1e-3f;

// Flutter: in a steady wind the leaves keep moving (the paper's freeze: 0.0 m over the last 10 s
// of 60 s); with motion.flutter 0 they freeze again, exactly.
TEST_P(SimAlive, LeavesFlutterInSteadyWindAndFreezeWithoutIt) {
    const auto& plant = test::defaultPlant();
    SimDef def = defaultSimDef();
    SimState on = *createSim(plant.skeleton, plant.mesh.parts, def);
    EXPECT_GT(leafTipMotion(on, def, kSteadyWind, 20.0f, 5.0f), kVisibleFlutter);
    def.flutter = 0.0f;
    SimState off = *createSim(plant.skeleton, plant.mesh.parts, def);
    EXPECT_EQ(leafTipMotion(off, def, kSteadyWind, 60.0f, 10.0f), 0.0f);
}

bool sameBits(const SimState& a, const SimState& b) {
    return a.deflection.size() == b.deflection.size() &&
           std::memcmp(a.deflection.data(), b.deflection.data(), a.deflection.size() * sizeof(glm::vec3)) == 0 &&
           std::memcmp(a.worldFrame.data(), b.worldFrame.data(), a.worldFrame.size() * sizeof(glm::quat)) == 0;
}

SimState steppedFor(const SimDef& def, uint32_t plant, float seconds) {
    const auto& p = test::defaultPlant();
    SimState st = *createSim(p.skeleton, p.mesh.parts, def);
    setFlutterClock(st, plant);
    PlantStepper step = test::stepper(st);
    for (int i = 0; i < int(seconds / def.dt); ++i) EXPECT_TRUE(step.step(kSteadyWind, def.dt));
    return st;
}

// Seeded: the same plant of a field flutters to the same bytes every run; two plants of one
// variant (two clocks) flutter differently; without flutter the clock changes no bit.
TEST_P(SimAlive, FlutterIsSeededPerPlant) {
    SimDef def = defaultSimDef();
    EXPECT_TRUE(sameBits(steppedFor(def, 3, 2.0f), steppedFor(def, 3, 2.0f)));
    EXPECT_FALSE(sameBits(steppedFor(def, 3, 2.0f), steppedFor(def, 4, 2.0f)));
    def.flutter = 0.0f;
    EXPECT_TRUE(sameBits(steppedFor(def, 3, 2.0f), steppedFor(def, 4, 2.0f)));
}

// Restoration and oscillation grow continuously with the drop (4.1, 4.2): cutting a steady wind
// of w along +x, the stem tip swings past rest by a share of its deflection that is the same law
// at every w, so the overshoot grows with w with no jump between neighbours. Before issue 18 a
// cut of 0.05, 0.1 or 0.105 gave none and 0.12 gave 26%.
// kLeastShare: the measured share is 40-42% from 0.05 to 1.0 (docs/motion-model.md); a third
// fails for any cut that does not oscillate. kShareStep: neighbours differ by under 1.3 points;
// 5 points fails a switch (the old one jumped 26 points between 0.105 and 0.12).
constexpr double kLeastShare = 1.0 / 3.0;
constexpr double kShareStep = 0.05;

TEST_P(SimAlive, OvershootGrowsContinuouslyWithTheDrop) {
    const auto& plant = test::defaultPlant();
    const SimDef def = defaultSimDef();
    double previousShare = -1.0, previousOvershoot = 0.0;
    for (float w : {0.05f, 0.1f, 0.105f, 0.12f, 0.2f, 0.5f, 1.0f}) {
        SimState st = *createSim(plant.skeleton, plant.mesh.parts, def);
        const float rest = segmentTipPosition(st, st.stemTip).x;
        PlantStepper step = test::stepper(st);
        float atCut = rest, least = rest;
        for (int i = 0; i < int(6.0f / def.dt); ++i) {
            const bool blowing = i < int(3.0f / def.dt);
            EXPECT_TRUE(step.step(blowing ? glm::vec3(w, 0, 0) : glm::vec3(0.0f), def.dt));
            const float x = segmentTipPosition(st, st.stemTip).x;
            if (blowing) atCut = x;
            else least = std::min(least, x);
        }
        const double overshoot = double(rest - least), share = overshoot / double(atCut - rest);
        EXPECT_GT(share, kLeastShare) << "cut of " << w;
        EXPECT_GT(overshoot, previousOvershoot) << "cut of " << w;
        if (previousShare >= 0.0) {
            EXPECT_LT(std::abs(share - previousShare), kShareStep) << "cut of " << w;
        }
        previousShare = share;
        previousOvershoot = overshoot;
    }
}

FROND_ON_EVERY_CPU_PATH(SimAlive);

}  // namespace
}  // namespace frond
