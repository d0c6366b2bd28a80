// The motion model over time: restoration and oscillation after a cut (paper section 4 and
// Figure 13), randomised wind (5.1.1, Figure 14), determinism and independence of the timestep.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/sim.h"
#include "engine/sim/trace.h"
#include "engine/sim/wind.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

using test::defaultPlant;

constexpr double kCutAt = 2.0;                // s of wind 1 along +x before the window closes
constexpr float kPastRestTolerance = 1e-3f;   // m the stem tip must pass beyond its rest
constexpr float kPeakNoise = 1e-4f;           // m: smaller extremes are not counted as peaks
constexpr float kRestTolerance = 1e-4f;       // m from the rest tips, once settled
constexpr float kUnitTolerance = 1e-5f;       // |q| - 1
constexpr float kDtRelativeTolerance = 0.05f; // of the largest tip displacement
constexpr float kMinTipHeightFraction = 0.5f; // of the stem's length: the stem never folds over

std::vector<TraceRow> cutTrace(float dt, double seconds) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    def.dt = dt;
    WindDef wind = defaultWindDef();
    wind.vector = glm::vec3(1.0f, 0.0f, 0.0f);
    wind.cutAt = kCutAt;
    return *traceSim(plant.skeleton, plant.mesh.parts, def, wind, seconds, -1, test::currentPath());
}

// Displacement of the stem tip along x from its rest, after the cut.
std::vector<float> displacementAfterCut(const std::vector<TraceRow>& rows) {
    std::vector<float> d;
    for (const TraceRow& row : rows) {
        if (row.t >= kCutAt) d.push_back(row.stemTip.x - rows.front().stemTip.x);
    }
    return d;
}

// The local extremes of d, in order, ignoring ones within the noise of zero.
std::vector<float> peaks(const std::vector<float>& d) {
    std::vector<float> result;
    for (size_t i = 1; i + 1 < d.size(); ++i) {
        bool max = d[i] > d[i - 1] && d[i] >= d[i + 1];
        bool min = d[i] < d[i - 1] && d[i] <= d[i + 1];
        if ((max || min) && std::fabs(d[i]) > kPeakNoise) result.push_back(d[i]);
    }
    return result;
}

class MotionRestoration : public test::OnEveryCpuPath {};
class MotionRandomWind : public test::OnEveryCpuPath {};
class MotionDeterminism : public test::OnEveryCpuPath {};

TEST_P(MotionRestoration, CutStartsRestorationThenOscillation) {
    std::vector<TraceRow> rows = cutTrace(defaultSimDef().dt, kCutAt + 1.0);
    int restoringBefore = 0, restoringAfter = 0, oscillatingAfter = 0;
    for (const TraceRow& row : rows) {
        if (row.t < kCutAt) restoringBefore += row.restoring + row.oscillating;
        else {
            restoringAfter = std::max(restoringAfter, row.restoring);
            oscillatingAfter = std::max(oscillatingAfter, row.oscillating);
        }
    }
    EXPECT_EQ(restoringBefore, 0);  // a steady wind is followed, not restored from
    EXPECT_GT(restoringAfter, 0);
    EXPECT_GT(oscillatingAfter, 0);
}

TEST_P(MotionRestoration, TipReturnsPastRestAndPeaksShrink) {
    std::vector<float> d = displacementAfterCut(cutTrace(defaultSimDef().dt, kCutAt + 4.0));
    ASSERT_GT(d.front(), 0.0f);  // bent toward +x by the wind
    std::vector<float> p = peaks(d);
    ASSERT_GE(p.size(), 3u);
    EXPECT_LT(p[0], -kPastRestTolerance);  // the first swing carries it past its rest
    for (size_t i = 1; i < p.size(); ++i) {
        EXPECT_LT(p[i] * p[i - 1], 0.0f) << "peak " << i << " on the same side";
        EXPECT_LT(std::fabs(p[i]), std::fabs(p[i - 1])) << "peak " << i;
    }
}

// The bound is computed here from the laws with the definition's numbers, not by settleTime:
// per part-axis, restoration reaches rest when start t + growth t^2 / 2 = 1 (growth =
// restorationGrowth * rigidity), oscillation lasts cycles * 2 pi * oscillationSpeed /
// sqrt(rigidity), and the followed deflections then close their gaps within 10 response times.
double settleBound(const SimDef& def) {
    double worst = 0.0;
    for (const RigidityDef* part : {&def.stem, &def.leaf}) {
        const int axes = part == &def.stem ? 2 : 3;  // stems do not roll
        for (int a = 0; a < axes; ++a) {
            const double k = part->rigidity[a], start = def.restorationStart;
            const double growth = def.restorationGrowth * k;
            const double restore = (-start + std::sqrt(start * start + 2.0 * growth)) / growth;
            const double oscillate = def.oscillationCycles * 2.0 * 3.14159265358979 * def.oscillationSpeed / std::sqrt(k);
            worst = std::max(worst, restore + oscillate);
        }
    }
    return worst + 10.0 * def.windResponseTime;
}

TEST_P(MotionRestoration, BackAtRestWithNoModesWithinTheLawsSettleBound) {
    SimDef def = defaultSimDef();
    std::vector<TraceRow> rows = cutTrace(def.dt, kCutAt + settleBound(def));
    const TraceRow& rest = rows.front();
    const TraceRow& last = rows.back();
    EXPECT_EQ(last.restoring, 0);
    EXPECT_EQ(last.oscillating, 0);
    EXPECT_NEAR(glm::length(last.stemTip - rest.stemTip), 0.0f, kRestTolerance);
    EXPECT_NEAR(glm::length(last.leafTip - rest.leafTip), 0.0f, kRestTolerance);
    // And the bound is not loose by a whole mode: half a second earlier something still moves.
    std::vector<TraceRow> early = cutTrace(def.dt, kCutAt + settleBound(def) - 10.0 * def.windResponseTime - 0.5);
    EXPECT_GT(early.back().restoring + early.back().oscillating, 0);
}

TEST_P(MotionRandomWind, HundredThousandStepsStayFiniteUnitAndBounded) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    SimState state = *createSim(plant.skeleton, plant.mesh.parts, def);
    WindDef windDef = defaultWindDef();
    windDef.vector = glm::vec3(0.6f, 0.1f, 0.2f);
    windDef.randomised = true;
    windDef.seed = 42;
    Wind wind = createWind(windDef);
    const Part& stem = plant.mesh.parts[static_cast<size_t>(plant.skeleton.segments[static_cast<size_t>(state.stemTip)].part)];
    float stemLength = glm::length(stem.axisEnd - stem.axisStart);
    float lowestTip = 1e9f;
    bool finite = true, unit = true;
    PlantStepper step = test::stepper(state);
    for (int i = 1; i <= test::kLongRunSteps; ++i) {
        ASSERT_TRUE(step.step(sampleWind(wind, i * static_cast<double>(def.dt)), def.dt));
        if (i % 100 != 0) continue;
        for (const glm::quat& q : state.local) {
            finite = finite && std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
            unit = unit && std::fabs(glm::length(q) - 1.0f) <= kUnitTolerance;
        }
        lowestTip = std::min(lowestTip, segmentTipPosition(state, state.stemTip).y - stem.axisStart.y);
    }
    EXPECT_TRUE(finite);
    EXPECT_TRUE(unit);
    EXPECT_GT(lowestTip, kMinTipHeightFraction * stemLength);
}

TEST_P(MotionDeterminism, DifferentDtGivesTheSameMotion) {
    // Reference at the smallest documented dt; every other documented dt is compared with it
    // at the times the coarsest one samples.
    const double seconds = kCutAt + 3.0;
    std::vector<TraceRow> reference = cutTrace(kMinTestedDt, seconds);
    float largest = 0.0f;
    for (const TraceRow& row : reference) {
        largest = std::max(largest, glm::length(row.stemTip - reference.front().stemTip));
        largest = std::max(largest, glm::length(row.leafTip - reference.front().leafTip));
    }
    for (float dt : {1.0f / 120.0f, 1.0f / 60.0f, kMaxDt}) {
        std::vector<TraceRow> rows = cutTrace(dt, seconds);
        int ratio = static_cast<int>(std::lround(dt / kMinTestedDt));
        float worst = 0.0f;
        for (size_t i = 0; i < rows.size() && i * ratio < reference.size(); ++i) {
            const TraceRow& ref = reference[i * static_cast<size_t>(ratio)];
            worst = std::max(worst, glm::length(rows[i].stemTip - ref.stemTip));
            worst = std::max(worst, glm::length(rows[i].leafTip - ref.leafTip));
        }
        EXPECT_NEAR(worst, 0.0f, kDtRelativeTolerance * largest) << "dt 1/" << std::lround(1.0f / dt);
    }
}

FROND_ON_EVERY_CPU_PATH(MotionRestoration);
FROND_ON_EVERY_CPU_PATH(MotionRandomWind);
FROND_ON_EVERY_CPU_PATH(MotionDeterminism);

}  // namespace
}  // namespace frond
