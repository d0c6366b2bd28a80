// Motion that stays alive (issue 18, part 4), as behaviour on every CPU path: a stem takes some
// of the wind its leaves catch (leaf load), and restoration and oscillation grow continuously
// with the size of a drop rather than switching on at a threshold.
#include <algorithm>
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
        if (st.isLeaf[s]) EXPECT_EQ(st.windGain[s], 1.0f);
        else if (st.parent[s] > 0) EXPECT_LE(st.windGain[s], st.windGain[size_t(st.parent[s])]);
    }
    EXPECT_LT(st.windGain[size_t(st.stemTip)], st.windGain[1]);
}

FROND_ON_EVERY_CPU_PATH(SimAlive);

}  // namespace
}  // namespace frond
