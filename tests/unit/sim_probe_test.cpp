// The probe of `frond trace --probe`: which segment each name picks, the bad names refused with
// the flag and value, and what a row carries (the shown deflection in radians and the modes).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/trace.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

using test::defaultPlant;

TEST(TraceProbe, NamesPickTheFirstStemsAndLeafsSegments) {
    const auto& plant = defaultPlant();
    const SimState st = *createSim(plant.skeleton, plant.mesh.parts, defaultSimDef());
    const int n = plant.skeleton.segmentsPerPart;
    EXPECT_EQ(*resolveProbe(plant.skeleton, plant.mesh.parts, "stem-tip"), st.stemTip);
    EXPECT_EQ(*resolveProbe(plant.skeleton, plant.mesh.parts, "leaf-tip"), st.leafTip);
    const int mid = *resolveProbe(plant.skeleton, plant.mesh.parts, "stem-mid");
    EXPECT_EQ(mid, st.stemTip - (n - 1) + n / 2);
    const Segment& seg = plant.skeleton.segments[size_t(mid)];
    EXPECT_EQ(plant.mesh.parts[size_t(seg.part)].kind, PartKind::Stem);
    EXPECT_EQ(seg.indexInPart, n / 2);
    EXPECT_EQ(*resolveProbe(plant.skeleton, plant.mesh.parts, "7"), 7);
}

TEST(TraceProbe, BadNamesAreRefusedWithTheFlagAndValue) {
    const auto& plant = defaultPlant();
    const int count = int(plant.skeleton.segments.size());
    for (const std::string& bad : std::vector<std::string>{"0", "-3", std::to_string(count), "leaf-tip9", "", "3x", "stem"}) {
        Result<int> r = resolveProbe(plant.skeleton, plant.mesh.parts, bad);
        ASSERT_FALSE(r) << bad;
        EXPECT_NE(r.error().find("--probe"), std::string::npos) << r.error();
        EXPECT_NE(r.error().find("\"" + bad + "\""), std::string::npos) << r.error();
    }
    test::Chain stemOnly = test::makeChain(PartKind::Stem, glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), 4);
    Result<int> noLeaf = resolveProbe(stemOnly.skeleton, stemOnly.parts, "leaf-tip");
    ASSERT_FALSE(noLeaf);
    EXPECT_NE(noLeaf.error().find("no leaf"), std::string::npos) << noLeaf.error();
    WindDef wind = defaultWindDef();
    EXPECT_FALSE(traceSim(plant.skeleton, plant.mesh.parts, defaultSimDef(), wind, 0.1, count));
}

TEST(TraceProbe, RowsCarryTheShownDeflectionInRadiansAndTheModes) {
    // A horizontal single-segment leaf under gravity alone: its droop is a pitch about x of
    // atan(f g / k_y) from Algorithm 2 (f = 1, half of the effective force for a part's first
    // segment), which the probe shows as -that about y, in radians.
    test::Chain leaf = test::makeChain(PartKind::Leaf, glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), 1);
    SimDef def = defaultSimDef();
    def.leaf.profile = RigidityProfile::Constant;
    const double effective = 0.5 * double(def.gravity) / double(def.leaf.rigidity.y);
    const std::vector<TraceRow> rows = *traceSim(leaf.skeleton, leaf.parts, def, defaultWindDef(), 0.1, 1);
    for (const TraceRow& r : rows) {
        EXPECT_NEAR(r.probe.y, -std::atan(effective), 1e-5) << "t " << r.t;
        EXPECT_NEAR(r.probe.x, 0.0f, 1e-6f);
        EXPECT_EQ(r.probeMode[1], AxisMode::None);
    }
    char line[128];
    TraceRow row;
    row.probe = glm::vec3(0.25f, -0.5f, 0.0f);
    row.probeMode = {AxisMode::Restoration, AxisMode::Oscillation, AxisMode::None};
    ASSERT_GT(formatProbeCsv(line, sizeof line, row), 0);
    EXPECT_STREQ(line, ",0.25,-0.5,0,1,2,0");
}

}  // namespace
}  // namespace frond
