// The paper's laws held to numbers, on every path: included by tests/unit/sim_laws_test.cpp
// (the scalar and batched paths) and tests/gpu/sim_laws_device_test.cpp (the compute path on
// the device), each of which declares SimLawsPaths, the fixture that sets the path, before
// including it and instantiates SimLaws after. Every expectation is computed here from the
// paper's formula (or frond's documented reading of it, docs/motion-model.md) with the test's
// own parameters, never by calling the code under test's helpers: Algorithm 2's target-axis
// rotation, Algorithm 3's roll, the tracker, restoration's speed law and time, oscillation's
// damped cosine, partial wind drops, the segment count, and the gust front's delay across a
// field. The same expectations and tolerances hold on every path.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/sim.h"
#include "engine/sim/trace.h"
#include "engine/sim/wind.h"
#include "engine/stage/stage.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

using test::makeChain;
using test::settleUnder;

constexpr float kAngleTolerance = 1e-4f;  // rad, a settled single segment against its closed form
constexpr double kLawTolerance = 0.02;    // of the law's scale: restoration and oscillation
constexpr int kSettleSteps = 600;         // 5 s at the default dt: 50 response times
constexpr double kPi = std::numbers::pi;
// A part's first segment takes half the effective force (it stands for the half cell inside the
// part; docs/motion-model.md, "Where a segment samples it"); every other segment all of it.
constexpr double kFirstShare = 0.5;

// One segment along +z with its local axes on the world axes (x = +X, y = +Y normal), no
// gravity, rigidity the same along the part (Constant profile), so the tracker is the rest frame
// and the effective wind is the wind divided by the rigidity, per axis.
SimDef singleSegmentDef(PartKind kind, glm::vec3 rigidity) {
    SimDef def = defaultSimDef();
    def.gravity = 0.0f;
    def.flutter = 0.0f;  // the paper's laws: flutter (frond's) is held to its own in sim_alive_test
    RigidityDef& r = kind == PartKind::Stem ? def.stem : def.leaf;
    r.profile = RigidityProfile::Constant;
    r.rigidity = rigidity;
    return def;
}

test::Chain singleSegment(PartKind kind, int count = 1) {
    return makeChain(kind, glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), count, 0.1f);
}

// Angle between two directions, from the dot product as Algorithm 2 has it.
double angleBetween(glm::dvec3 a, glm::dvec3 b) {
    return std::acos(std::clamp(glm::dot(a, b) / (glm::length(a) * glm::length(b)), -1.0, 1.0));
}

glm::vec3 segmentAxis(const SimState& st, int s) { return st.worldFrame[size_t(s)] * glm::vec3(0, 0, 1); }

class SimLaws : public SimLawsPaths {};

// Algorithm 2: the target axis T = (0, 0, L/2) and the rotated target T + (L/2) f e, with e the
// effective wind (wind / rigidity per axis, times kFirstShare for a part's first segment) and
// f = 1 / segments per part (frond's scaling, docs/motion-model.md; f = 1 for one segment); the
// bend is acos(T . T' / |T||T'|).
TEST_P(SimLaws, Algorithm2SingleSegmentBendsByTheTargetAxisAngle) {
    const glm::vec3 rigidity(1.5f, 0.5f, 4.0f);
    const SimDef def = singleSegmentDef(PartKind::Stem, rigidity);
    test::Chain chain = singleSegment(PartKind::Stem);
    for (glm::vec3 wind : {glm::vec3(0.6f, 0, 0), glm::vec3(0, 0.3f, 0), glm::vec3(0.6f, 0, 0.8f),
                           glm::vec3(-0.9f, 0.4f, -1.2f)}) {
        const glm::dvec3 e = kFirstShare * glm::dvec3(wind) / glm::dvec3(rigidity);
        const double halfLength = 0.05;  // L / 2
        const glm::dvec3 target(0, 0, halfLength), rotated = target + halfLength * e;
        const double expected = angleBetween(target, rotated);
        SimState st = settleUnder(chain.skeleton, chain.parts, def, wind, kSettleSteps);
        const glm::vec3 axis = segmentAxis(st, 1);
        EXPECT_NEAR(angleBetween(glm::dvec3(0, 0, 1), glm::dvec3(axis)), expected, kAngleTolerance)
            << "wind " << wind.x << "," << wind.y << "," << wind.z;
        // The rotation is about cross(target axis, effective wind): the axis tips toward e's x, y.
        EXPECT_NEAR(std::atan2(axis.y, axis.x), std::atan2(e.y, e.x), kAngleTolerance);
    }
}

// Algorithm 3: drop e's z; the target axis is the normal +y for e.y > 0, else -y; the roll is
// the rotation about z from it toward target + e. frond's local rotation is pitch/yaw times
// roll (3.1.3), so the roll is 2 atan2(q.z, q.w) of the local quaternion.
double expectedRoll(glm::dvec3 e) {
    const glm::dvec2 normal(0.0, e.y > 0.0 ? 1.0 : -1.0);
    const glm::dvec2 rotated = normal + glm::dvec2(e.x, e.y);
    const double angle = std::acos(glm::dot(normal, rotated) / glm::length(rotated));
    // Positive about +z takes +x toward +y: the sign of cross(normal, rotated).z.
    return (normal.x * rotated.y - normal.y * rotated.x) >= 0.0 ? angle : -angle;
}

double rollOf(const SimState& st, int s) {
    const glm::quat q = st.local[size_t(s)];
    return 2.0 * std::atan2(double(q.z), double(q.w));
}

TEST_P(SimLaws, Algorithm3RollsTowardTheWindBySignOfY) {
    const glm::vec3 rigidity(0.8f, 0.3f, 4.0f);
    const SimDef def = singleSegmentDef(PartKind::Leaf, rigidity);
    test::Chain chain = singleSegment(PartKind::Leaf);
    for (glm::vec3 wind : {glm::vec3(0.4f, 0.09f, 0), glm::vec3(0.4f, -0.09f, 0)}) {
        const glm::dvec3 e = kFirstShare * glm::dvec3(wind) / glm::dvec3(rigidity);
        SimState st = settleUnder(chain.skeleton, chain.parts, def, wind, kSettleSteps);
        EXPECT_NEAR(rollOf(st, 1), expectedRoll(e), kAngleTolerance) << "wind y " << wind.y;
    }
    // The two signs of y roll opposite ways.
    SimState up = settleUnder(chain.skeleton, chain.parts, def, glm::vec3(0.4f, 0.09f, 0), kSettleSteps);
    SimState down = settleUnder(chain.skeleton, chain.parts, def, glm::vec3(0.4f, -0.09f, 0), kSettleSteps);
    EXPECT_LT(rollOf(up, 1) * rollOf(down, 1), 0.0);
}

TEST_P(SimLaws, Algorithm3DropsTheWindsZ) {
    const glm::vec3 rigidity(0.8f, 0.3f, 4.0f);
    const SimDef def = singleSegmentDef(PartKind::Leaf, rigidity);
    test::Chain chain = singleSegment(PartKind::Leaf);
    const glm::vec3 flat(0.4f, 0.09f, 0.0f), withZ(0.4f, 0.09f, 1.5f);
    SimState a = settleUnder(chain.skeleton, chain.parts, def, flat, kSettleSteps);
    SimState b = settleUnder(chain.skeleton, chain.parts, def, withZ, kSettleSteps);
    const double expected = expectedRoll(kFirstShare * glm::dvec3(flat) / glm::dvec3(rigidity));
    EXPECT_NEAR(rollOf(a, 1), expected, kAngleTolerance);
    EXPECT_NEAR(rollOf(b, 1), expected, kAngleTolerance);  // z changes the pitch, not the roll
    EXPECT_GT(std::fabs(rollOf(a, 1)), 0.05);             // and there is a roll to drop z from
}

// The tracker (3.2): the child's wind is the global wind taken into the frame its parent's
// rotation carried it to. Two segments along +z, wind (a, 0, 0): the parent (the part's first
// segment) bends by rho1 = angle of (0, 0, 1) + f kFirstShare e, and the child, in the parent's frame, feels
// (a cos rho1, 0, a sin rho1) / rigidity, so it bends by atan2(f a cos rho1 / kx,
// 1 + f a sin rho1 / kz) relative to its parent, not by the parent's rho1.
TEST_P(SimLaws, TrackerTurnsTheWindIntoTheRotatedParentsFrame) {
    const glm::vec3 rigidity(1.0f, 1.0f, 0.5f);
    const SimDef def = singleSegmentDef(PartKind::Stem, rigidity);
    test::Chain chain = singleSegment(PartKind::Stem, 2);
    const double a = 1.0, f = 0.5;
    const double rho1 = std::atan2(f * kFirstShare * a / rigidity.x, 1.0);
    const double rho2 = std::atan2(f * a * std::cos(rho1) / rigidity.x, 1.0 + f * a * std::sin(rho1) / rigidity.z);
    SimState st = settleUnder(chain.skeleton, chain.parts, def, glm::vec3(float(a), 0, 0), kSettleSteps);
    const glm::dvec3 parent(segmentAxis(st, 1)), child(segmentAxis(st, 2));
    EXPECT_NEAR(angleBetween(glm::dvec3(0, 0, 1), parent), rho1, kAngleTolerance);
    EXPECT_NEAR(angleBetween(parent, child), rho2, kAngleTolerance);
    // The wind in an unrotated frame would bend the child by atan(f a / kx) instead.
    EXPECT_GT(std::fabs(rho2 - std::atan2(f * a / rigidity.x, 1.0)), 0.05);
}

// A single stem segment, wind (0.5, 0.5, 0) for 2 s, then cut: both bending axes restore and
// oscillate, each with its own rigidity.
struct CutRun {
    SimDef def;
    glm::vec3 rigidity{1.0f, 0.4f, 8.0f};
    std::vector<TraceRow> rows;
    double cutStep = 0.0;  // s: the start of the first step without wind
};

CutRun cutRun() {
    CutRun run;
    run.def = singleSegmentDef(PartKind::Stem, run.rigidity);
    WindDef wind = defaultWindDef();
    wind.vector = glm::vec3(0.5f, 0.5f, 0.0f);
    wind.cutAt = 2.0;
    test::Chain chain = singleSegment(PartKind::Stem);
    run.rows = test::tracePath(chain.skeleton, chain.parts, run.def, wind, 6.0, 1);
    for (const TraceRow& r : run.rows)  // the row of a step holds the wind it blew with
        if (r.t > 0.0 && glm::length(r.wind) == 0.0f) {
            run.cutStep = r.t - double(run.def.dt);
            break;
        }
    return run;
}

double chord(double radians) { return 2.0 * std::sin(0.5 * radians); }

// Restoration (4.1) in frond's reading: speed(t) = |d0| (start + growth t), growth =
// restorationGrowth * rigidity, so the deflection left is d0 (1 - start t - growth t^2 / 2) and
// it reaches rest when start t + growth t^2 / 2 = 1.
struct AxisLaw {
    double d0, growth, restoreTime, rF, speed, totalTime;
};

AxisLaw axisLaw(const CutRun& run, int axis) {
    AxisLaw law;
    const double k = run.rigidity[axis], start = run.def.restorationStart;
    law.d0 = chord(run.rows.front().probe[axis]);
    for (const TraceRow& r : run.rows)
        if (r.t <= run.cutStep) law.d0 = chord(r.probe[axis]);
    law.growth = run.def.restorationGrowth * k;
    law.restoreTime = (-start + std::sqrt(start * start + 2.0 * law.growth)) / law.growth;
    law.rF = law.d0 * (start + law.growth * law.restoreTime);  // the speed on reaching rest
    law.speed = run.def.oscillationSpeed / std::sqrt(k);
    law.totalTime = run.def.oscillationCycles * 2.0 * kPi * law.speed;
    return law;
}

TEST_P(SimLaws, RestorationFollowsTheSpeedLawAndReachesRestInItsTime) {
    const CutRun run = cutRun();
    ASSERT_GT(run.cutStep, 0.0);
    for (int axis = 0; axis < 2; ++axis) {
        const AxisLaw law = axisLaw(run, axis);
        ASSERT_GT(law.d0, 0.1) << "axis " << axis;
        double switched = -1.0;
        for (const TraceRow& r : run.rows) {
            const double t = r.t - run.cutStep;
            if (t <= 0.0) continue;
            if (r.probeMode[size_t(axis)] != AxisMode::Restoration) {
                switched = t;
                break;
            }
            const double left = law.d0 * (1.0 - run.def.restorationStart * t - 0.5 * law.growth * t * t);
            EXPECT_NEAR(chord(r.probe[axis]), left, kLawTolerance * law.d0) << "axis " << axis << " t " << t;
        }
        // The first row out of restoration is the step in which it reached rest.
        EXPECT_GE(switched, law.restoreTime) << "axis " << axis;
        EXPECT_LT(switched, law.restoreTime + double(run.def.dt)) << "axis " << axis;
    }
    // A stiffer axis restores faster (4.1): x (rigidity 1) before y (0.4).
    EXPECT_LT(axisLaw(run, 0).restoreTime, axisLaw(run, 1).restoreTime);
}

// Oscillation (4.2): the velocity is oF = (rF - t rF / T) cos(t / speed): its period is
// 2 pi speed, its peaks fall linearly to zero at T, and it is zero at the end.
TEST_P(SimLaws, OscillationIsTheDampedCosine) {
    const CutRun run = cutRun();
    const double dt = double(run.def.dt);
    for (int axis = 0; axis < 2; ++axis) {
        const AxisLaw law = axisLaw(run, axis);
        const double begin = run.cutStep + law.restoreTime;
        // Velocity by central differences, at the rows' midpoints.
        std::vector<double> t, v;
        for (size_t i = 1; i < run.rows.size(); ++i) {
            const double mid = 0.5 * (run.rows[i].t + run.rows[i - 1].t) - begin;
            if (mid < dt || mid > law.totalTime + 0.5) continue;
            t.push_back(mid);
            v.push_back((chord(run.rows[i].probe[axis]) - chord(run.rows[i - 1].probe[axis])) / dt);
        }
        // Velocity extremes: |v| peaks where cos(t / speed) = +-1, at t = n pi speed.
        std::vector<double> peakT, peakV, zeroT;
        for (size_t i = 1; i + 1 < v.size(); ++i) {
            if (t[i] > law.totalTime) break;
            const bool extreme = (std::fabs(v[i]) > std::fabs(v[i - 1]) && std::fabs(v[i]) >= std::fabs(v[i + 1]));
            if (extreme && std::fabs(v[i]) > 0.05 * law.rF) {
                peakT.push_back(t[i]);
                peakV.push_back(v[i]);
            }
            if (v[i] * v[i + 1] < 0.0)  // a deflection peak: linear interpolation of the zero
                zeroT.push_back(t[i] + (t[i + 1] - t[i]) * v[i] / (v[i] - v[i + 1]));
        }
        ASSERT_GE(zeroT.size(), 4u) << "axis " << axis;
        const double period = (zeroT.back() - zeroT.front()) / (0.5 * double(zeroT.size() - 1));
        EXPECT_NEAR(period, 2.0 * kPi * law.speed, kLawTolerance * 2.0 * kPi * law.speed) << "axis " << axis;
        ASSERT_GE(peakV.size(), 4u) << "axis " << axis;
        for (size_t i = 0; i < peakV.size(); ++i) {
            const double expected = law.rF * (1.0 - peakT[i] / law.totalTime);  // the linear envelope
            EXPECT_NEAR(std::fabs(peakV[i]), expected, kLawTolerance * law.rF) << "axis " << axis << " peak " << i;
        }
        // At totalTime the axis leaves oscillation mode at rest with zero velocity.
        for (size_t i = 0; i < t.size(); ++i)
            if (t[i] > law.totalTime + 2.0 * dt) {
                EXPECT_NEAR(v[i], 0.0, kLawTolerance * law.rF) << "axis " << axis;
                break;
            }
        for (const TraceRow& r : run.rows)
            if (r.t - begin > law.totalTime + dt) {
                EXPECT_EQ(r.probeMode[size_t(axis)], AxisMode::None) << "axis " << axis;
                EXPECT_NEAR(chord(r.probe[axis]), 0.0, kLawTolerance * law.rF * law.speed);
                break;
            }
    }
}

// Partial drops (4.1, "reduced"): a wind that falls by less than restorationWindDrop is
// followed; by more, the plant restores.
int restoringAfterDrop(float drop) {
    const auto& plant = test::defaultPlant();
    const SimDef def = defaultSimDef();
    SimState st = *createSim(plant.skeleton, plant.mesh.parts, def);
    int most = 0;
    test::PathStepper step(st, plant.skeleton, def);
    for (int i = 0; i < 480; ++i) {
        const float strength = i < 240 ? 1.0f : 1.0f - drop;
        EXPECT_TRUE(step.step(glm::vec3(strength, 0, 0), def.dt));
        const ModeCounts c = countModes(st);
        most = std::max(most, c.restoring + c.oscillating);
    }
    return most;
}

TEST_P(SimLaws, ADropBelowTheThresholdIsFollowedAndAboveItRestores) {
    const float threshold = defaultSimDef().restorationWindDrop;
    EXPECT_EQ(restoringAfterDrop(0.5f * threshold), 0);
    EXPECT_GT(restoringAfterDrop(2.0f * threshold), 0);
}

// The segment count sets only the detail (2.1): the same wind moves the stem and leaf tips
// alike at 10, 20 and 40 segments per part.
constexpr double kSegmentCountTolerance = 0.05;

struct TipMoves {
    float stem = 0.0f, leaf = 0.0f;
};

TipMoves tipMoves(int segments) {
    const PlantMesh mesh = generatePlant(defaultPlantDef());
    const Skeleton skeleton = segmentPlant(mesh, segments);
    WindDef wind = defaultWindDef();
    wind.vector = glm::vec3(1.0f, 0.0f, 0.0f);
    const std::vector<TraceRow> rows = test::tracePath(skeleton, mesh.parts, defaultSimDef(), wind, 3.0);
    return {glm::length(rows.back().stemTip - rows.front().stemTip),
            glm::length(rows.back().leafTip - rows.front().leafTip)};
}

TEST_P(SimLaws, SegmentCountKeepsTheTipDisplacement) {
    const TipMoves reference = tipMoves(20);
    ASSERT_GT(reference.stem, 0.01f);
    ASSERT_GT(reference.leaf, 0.01f);
    for (int n : {10, 40}) {
        const TipMoves m = tipMoves(n);
        EXPECT_NEAR(m.stem, reference.stem, kSegmentCountTolerance * reference.stem) << n << " segments";
        EXPECT_NEAR(m.leaf, reference.leaf, kSegmentCountTolerance * reference.leaf) << n << " segments";
    }
}

// The gust front: a plant d metres downwind feels the wind d / gust.speed later. Two plants
// on a row along the wind (no jitter), the wind rising at once from almost nothing.
TEST_P(SimLaws, APlantDownwindStartsToMoveLaterByDistanceOverGustSpeed) {
    Scene scene = defaultScene();
    scene.field.plants = 2;
    scene.field.jitter = 0.0f;
    scene.field.spacing = 0.6f;
    scene.wind.vector = glm::vec3(1e-3f, 0.0f, 0.0f);
    scene.wind.rampTo = glm::vec3(1.2f, 0.0f, 0.0f);
    scene.wind.rampSeconds = double(scene.motion.dt);
    scene.sim = test::currentPath();
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    const double d = double(stage.plants[1].placement[3].x - stage.plants[0].placement[3].x);
    ASSERT_GT(d, 0.5);
    const double expectedDelay = d / double(scene.gust.speed);
    std::vector<glm::vec3> rest;
    for (const SimState& sim : stage.motion.sims) rest.push_back(segmentTipPosition(sim, sim.stemTip));
    double started[2] = {-1.0, -1.0};
    constexpr float kMoved = 1e-3f;  // m
    test::StageStepper steps(stage);
    while (stage.motion.time < expectedDelay + 1.0 && (started[0] < 0.0 || started[1] < 0.0)) {
        ASSERT_TRUE(steps.step());
        for (size_t i = 0; i < 2; ++i) {
            const SimState& sim = stage.motion.sims[i];
            if (started[i] < 0.0 && glm::length(segmentTipPosition(sim, sim.stemTip) - rest[i]) > kMoved)
                started[i] = stage.motion.time;
        }
    }
    ASSERT_GE(started[0], 0.0);
    ASSERT_GE(started[1], 0.0);
    EXPECT_NEAR(started[1] - started[0], expectedDelay, 2.0 * double(scene.motion.dt));
}

}  // namespace
}  // namespace frond
