// Events between steps take effect at their time (issue 18 part 3): the step holding a wind's cut
// or a push's start or end is split there (stepInParts, forces.h), on every CPU path. Until then
// each took effect at the step edge nearest its time, so a plant's response was a step function
// of the event's time: moving a cut by an eighth of a step at dt 1/30 changed nothing, until it
// jumped by a whole step's worth (6.3 mm of the stem tip 0.5 s later). These tests replace
// StepEdges.ACutAndAPushEndOffTheGridTakeEffectAtTheNearestStepEdge, which pinned that edge.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/forces.h"
#include "engine/sim/sim.h"
#include "engine/sim/trace.h"
#include "engine/stage/stage.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

using test::defaultPlant;

// frond trace's --dt 0.0333333 and --dt 0.00416667 (docs/motion-model.md quotes those commands).
constexpr float kCoarse = 0.0333333f, kFine = 0.00416667f;
// The step edge nearest 1 s on the coarse grid, and the row 0.5 s after it.
constexpr double kEdge = 30.0 * double(kCoarse);
constexpr size_t kLaterRow = 45;
// An eighth of a step moves the tip by between a half and 1.5 of an eighth of what a whole step
// moves it. Measured since a restoring axis follows a target carried away (docs/motion-model.md,
// "A target carried away"): 0.77 to 1.26 for the cut, 0.81 to 1.17 for the push's end; at the
// nearest edge seven eighths moved it by 0 and one by the whole step, 8 eighths. Before that rule the
// cut's third eighth moved it by 0.32: a restoring segment stood all but still while its parents
// carried its target past it, so its switch to oscillation lagged by a phase of the step grid
// that jumped once per step of event time; the band was 0.25 to 1.75 then, and would fail now.
constexpr double kEighthLow = 0.5, kEighthHigh = 1.5;

WindDef blowing(double cut) {
    WindDef w = defaultWindDef();
    w.vector = glm::vec3(1, 0, 0);
    w.randomised = false;
    w.cutAt = cut;
    return w;
}

ForcesDef pushUntil(double end) {
    ForcesDef f;
    f.pushes = {{0.2, end, glm::vec3(0.0f, 0.2f, 0.0f), glm::vec3(2, 0, 0)}};  // mid-stem, 2 wind units
    return f;
}

std::vector<TraceRow> trace(const WindDef& wind, const ForcesDef& forces, float dt, double seconds = 1.6) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    def.dt = dt;
    Result<std::vector<TraceRow>> rows =
        traceSim(plant.skeleton, plant.mesh.parts, def, wind, seconds, -1, test::currentPath(), forces);
    EXPECT_TRUE(rows) << rows.error();
    return rows ? *rows : std::vector<TraceRow>{};
}

// The stem tip's x at 1.5 s for events at kEdge + e dt / 8, e = 0..8.
template <class Trace>
std::vector<double> sweepEighths(Trace&& run) {
    std::vector<double> x;
    for (int e = 0; e <= 8; ++e) x.push_back(double(run(kEdge + e * double(kCoarse) / 8.0)[kLaterRow].stemTip.x));
    return x;
}

void expectSmooth(const std::vector<double>& x, const char* what) {
    const double whole = x[8] - x[0];
    ASSERT_GT(std::abs(whole), 1e-3) << what << ": a whole step moves the tip by " << whole << " m";
    for (int e = 0; e < 8; ++e) {
        const double share = (x[size_t(e) + 1] - x[size_t(e)]) / (whole / 8.0);
        EXPECT_GE(share, kEighthLow) << what << ", eighth " << e;
        EXPECT_LE(share, kEighthHigh) << what << ", eighth " << e;
    }
}

class StepSplit : public test::OnEveryCpuPath {};

TEST_P(StepSplit, ACutMovedByEighthsOfAStepMovesTheTipByEighthsOfAStep) {
    expectSmooth(sweepEighths([](double cut) { return trace(blowing(cut), {}, kCoarse); }), "cut");
}

TEST_P(StepSplit, APushEndMovedByEighthsOfAStepMovesTheTipByEighthsOfAStep) {
    expectSmooth(sweepEighths([](double end) { return trace(blowing(-1.0), pushUntil(end), kCoarse, 1.6); }),
                 "push end");
}

// An event within a thousandth of a step of an edge is on it; just past that, the split's part
// of a few thousandths of a step changes the motion by about that share of a step, at either end.
TEST_P(StepSplit, APartOfAFewThousandthsOfAStepIsContinuousWithTheEdge) {
    const auto tipAt = [](double cut) { return double(trace(blowing(cut), {}, kCoarse)[kLaterRow].stemTip.x); };
    const double whole = tipAt(kEdge + double(kCoarse)) - tipAt(kEdge);
    const double step = double(kCoarse);
    for (double edge : {kEdge, kEdge + step}) {
        for (double off : {-0.003, 0.003}) {
            if ((edge == kEdge && off < 0.0) || (edge != kEdge && off > 0.0)) continue;
            // 0.003 of a step moves the tip by about 0.003 of a whole step; 0.02 allows the law's
            // own rate at the edge to be 6.7 times the step's mean (kEighthHigh allows 1.5).
            EXPECT_LE(std::abs(tipAt(edge + off * step) - tipAt(edge)), 0.02 * std::abs(whole))
                << "edge " << edge << ", off " << off;
        }
    }
}

// The largest stem tip difference after the cut between dt 1/30 and dt 1/240 (where 1.0125 s and
// 1.0167 s lie on or within a hundredth of a step of the grid): split, it is below the nearest
// edge's, measured here by cutting at the coarse edge nearest the cut (what the old rule did).
TEST_P(StepSplit, ACutOffTheGridFollowsTheFineStepCloserThanTheNearestEdge) {
    const auto difference = [](double coarseCut, double fineCut) {
        const std::vector<TraceRow> coarse = trace(blowing(coarseCut), {}, kCoarse);
        const std::vector<TraceRow> fine = trace(blowing(fineCut), {}, kFine);
        double worst = 0.0;
        for (size_t k = 0; k < coarse.size() && 8 * k < fine.size(); ++k)
            if (coarse[k].t >= fineCut - 1e-6)
                worst = std::max(worst, double(glm::length(coarse[k].stemTip - fine[8 * k].stemTip)));
        return worst;
    };
    for (double cut : {1.0125, 1.0167}) {
        const double nearest = std::round(cut / double(kCoarse)) * double(kCoarse);
        const double split = difference(cut, cut), edge = difference(nearest, cut);
        // Measured 2.4 and 2.3 mm split against 4.3 and 9.3 mm at the nearest edge (an on-grid cut
        // at 1 s: 2.1 mm); before a restoring axis followed a target carried away, 3.0 and 2.6
        // against 4.8 and 8.8 (on the grid 1.0). A third below the edge's leaves room for the
        // dt error that following a moving target has (docs/motion-model.md).
        EXPECT_LT(split, 0.67 * edge) << "cut " << cut << ": split " << split << " m, nearest edge " << edge;
    }
}

// The wind of each part: the step's start sample before the cut, zero from it on; the share is
// the cut's place in the step, and an edge within a thousandth of a step falls on it.
TEST(StepSplitTimes, TheShareIsTheEventsPlaceInTheStepAndTheWindIsCutInTheSecondPart) {
    const float dt = 1.0f / 30.0f;
    const double t = stepStartTime(30, dt);
    EXPECT_FLOAT_EQ(eventShare(t, dt, t + 0.375 * double(dt)), 0.375f);
    EXPECT_EQ(eventShare(t, dt, t + 0.0005 * double(dt)), 1.0f);  // on the step's start
    EXPECT_EQ(eventShare(t, dt, t + 0.9995 * double(dt)), 1.0f);  // on its end
    EXPECT_EQ(eventShare(t, dt, t - 0.5 * double(dt)), 1.0f);
    Wind wind = createWind(blowing(t + 0.375 * double(dt)));
    EXPECT_EQ(cutShare(wind, t, dt), 0.375f);
    EXPECT_EQ(stepWind(wind, t, dt).x, 1.0f);
    EXPECT_EQ(stepWind(wind, t, dt, 0.375f).x, 0.0f);
    Wind edge = createWind(blowing(t + 0.0005 * double(dt)));
    EXPECT_EQ(stepWind(edge, t, dt).x, 0.0f);  // cut from the step's start
    ForcesDef forces = pushUntil(t + 0.375 * double(dt));
    EXPECT_EQ(pushSum(forces, t, dt).x, 2.0f);
    EXPECT_EQ(pushSum(forces, t + double(dt), dt).x, 0.0f);
}

// On the stage each plant's cut comes at its gust delay, so in one step some lanes of a batch
// split and others do not: the batched path takes the split lanes out to their states and back,
// and moves every plant as the scalar path does, bit for bit (the same one-lane kernel).
TEST(StepSplitStage, ABatchedFieldWithCutsAndPushesOffTheGridMovesAsTheScalarOne) {
    Scene scene = test::fieldScene(11, glm::vec3(0.9f, 0.0f, 0.3f));
    scene.wind.cutAt = 0.5125;
    Stage probe = createStage(scene);
    const glm::vec3 anchor(probe.plants[3].placement[3]);
    scene.forces.pushes = {{0.1042, 0.3021, anchor + glm::vec3(0, 0.26f, 0), glm::vec3(0, 0, 2.5f)}};
    Stage scalar = createStage(scene), batched = createStage(scene);
    scene.sim = SimPath::Scalar;
    ASSERT_TRUE(startMotion(scalar, scene));
    scene.sim = SimPath::Batched;
    ASSERT_TRUE(startMotion(batched, scene));
    int splits = 0;
    for (int64_t k = 0; k < 120; ++k)
        for (size_t i = 0; i < scalar.plants.size(); ++i) splits += plantStepShare(scalar, i, k) < 1.0f ? 1 : 0;
    EXPECT_GE(splits, 12) << "every plant's cut and the push's start and end should split a step";
    for (int frame = 0; frame < 60; ++frame) {
        ASSERT_TRUE(advanceStage(scalar, 1.0 / 60.0));
        ASSERT_TRUE(advanceStage(batched, 1.0 / 60.0));
    }
    syncPlantStates(batched);
    for (size_t i = 0; i < scalar.plants.size(); ++i) {
        const SimState& a = scalar.motion.sims[i];
        const SimState& b = batched.motion.sims[i];
        for (size_t s = 1; s < a.shown.size(); ++s) {
            ASSERT_EQ(a.shown[s], b.shown[s]) << "plant " << i << ", segment " << s;
            ASSERT_EQ(a.mode[s], b.mode[s]) << "plant " << i << ", segment " << s;
        }
    }
}

FROND_ON_EVERY_CPU_PATH(StepSplit);

}  // namespace
}  // namespace frond
