// Pushes, colliders and rain (engine/sim/forces.h) as behaviour, on every CPU path: a push bends
// the chain below its point along the force while the segments above keep their rest angle to
// their parent, and on release the tip crosses rest with shrinking swings and settles; a sphere
// passing through the plant at 0.5 and 2 m/s leaves no point of a segment's capsule more than
// 5 mm inside it after the step that met it, and the plant settles after it; rain bobs still
// leaves, more when heavier, the same seed the same bytes, and a long downpour stays finite.
// The contact of issue 18 is in tests/unit/sim_contact_test.cpp, the field test in
// tests/unit/stage_forces_test.cpp.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "engine/sim/forces.h"
#include "engine/sim/sim.h"
#include "engine/sim/trace.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

using test::defaultPlant;

constexpr double kPushStart = 0.5, kPushEnd = 2.5;
constexpr float kContactBound = 0.005f;  // m, the issue's bound on any point inside a sphere
constexpr float kAfterBound = 1e-4f;     // m: after the resolve only rounding and what the
                                         // chain's yield moves back in are left (0 measured)

WindDef still() {
    WindDef w = defaultWindDef();
    w.vector = glm::vec3(0.0f);
    w.randomised = false;
    return w;
}

// The stem's middle segment and where its tip is at rest.
struct StemMid {
    int segment;
    glm::vec3 point;
};

StemMid stemMid() {
    const auto& plant = defaultPlant();
    const int segment = *resolveProbe(plant.skeleton, plant.mesh.parts, "stem-mid");
    const SimState rest = *createSim(plant.skeleton, plant.mesh.parts, defaultSimDef());
    return {segment, segmentTipPosition(rest, segment)};
}

std::vector<TraceRow> trace(const ForcesDef& forces, double seconds, int probe = -1) {
    const auto& plant = defaultPlant();
    return *traceSim(plant.skeleton, plant.mesh.parts, defaultSimDef(), still(), seconds, probe,
                     test::currentPath(), forces);
}

ForcesDef pushAtStemMid(glm::vec3 force) {
    ForcesDef f;
    f.pushes.push_back({kPushStart, kPushEnd, stemMid().point, force});
    return f;
}

// Runs the default plant under `forces` with no wind to time t (the one clock's steps) and
// returns its state.
SimState runTo(const ForcesDef& forces, double t) {
    const auto& plant = defaultPlant();
    const SimDef def = defaultSimDef();
    SimState st = *createSim(plant.skeleton, plant.mesh.parts, def);
    const glm::mat4 placement(1.0f);
    const Skeleton* shape = &plant.skeleton;
    Forces f = createForces(forces, {&st, 1}, {&placement, 1}, def, false, {&shape, 1});
    PlantStepper stepper(st, test::currentPath());
    const auto steps = int64_t(std::llround(t / double(def.dt)));
    for (int64_t k = 0; k < steps; ++k) {
        applyForces(f, 0, st, k, def.dt);
        EXPECT_TRUE(stepper.step(glm::vec3(0.0f), def.dt));
        st.time = stepStartTime(k + 1, def.dt);
        if (resolveColliders(f, 0, st, st.time, def.dt)) stepper.reload();
    }
    return st;
}

class SimForces : public test::OnEveryCpuPath {};

TEST_P(SimForces, PushMovesTheStemTipAlongTheForce) {
    for (glm::vec3 force : {glm::vec3(1, 0, 0), glm::vec3(0, 0, -1), glm::vec3(-0.7f, 0, 0.7f)}) {
        const std::vector<TraceRow> rows = trace(pushAtStemMid(force), kPushEnd);
        const glm::vec3 moved = rows.back().stemTip - rows.front().stemTip;
        const glm::vec3 along = glm::normalize(force);
        EXPECT_GT(glm::dot(moved, along), 0.01f) << "force " << force.x << "," << force.z;
        EXPECT_GT(glm::dot(moved, along), 0.95f * glm::length(moved)) << "force " << force.x << "," << force.z;
        EXPECT_EQ(rows.back().push, force);
        EXPECT_EQ(rows.front().push, glm::vec3(0.0f));
    }
}

// The pushed segment and those below it leave their rest deflection; every segment above it
// (the rest of the stem, the leaves hanging from it there) keeps its rest angle to its parent.
TEST_P(SimForces, PushBendsTheChainBelowAndTheSegmentsAboveKeepTheirRestAngle) {
    const StemMid mid = stemMid();
    const SimState st = runTo(pushAtStemMid(glm::vec3(1, 0, 0)), kPushEnd - 0.1);
    std::vector<uint8_t> above(st.parent.size(), 0), below(st.parent.size(), 0);
    for (int k = mid.segment; k > 0; k = st.parent[size_t(k)]) below[size_t(k)] = 1;
    int riders = 0;
    for (size_t s = size_t(mid.segment) + 1; s < st.parent.size(); ++s) {
        const int up = st.parent[s];
        above[s] = up == mid.segment || above[size_t(up)];
        riders += above[s];
    }
    ASSERT_GT(riders, 20);  // the upper stem and its leaves
    for (size_t s = 1; s < st.parent.size(); ++s) {
        const float moved = glm::length(st.shown[s] - st.restDeflection[s]);
        // The first segment stands at the stiff root (it moves about 3e-5 here), those above it
        // 3e-3 and more, up to 3e-2 at the pushed one; rounding alone moves none by 1e-6.
        if (below[s]) {
            EXPECT_GT(moved, s == 1 ? 1e-5f : 1e-3f) << "segment " << s << " below the push";
        }
        if (above[s]) {
            EXPECT_LT(moved, 1e-5f) << "segment " << s << " above the push";
        }
    }
}

// The tip's displacement along the force after release: it crosses rest, each swing past it
// smaller than the one before, and it is at rest within the settle time.
TEST_P(SimForces, ReleaseCrossesRestWithShrinkingPeaksAndSettles) {
    const glm::vec3 force(1, 0, 0);
    const double settle = double(settleTime(defaultSimDef()));
    const std::vector<TraceRow> rows = trace(pushAtStemMid(force), kPushEnd + settle);
    std::vector<float> after;
    for (const TraceRow& r : rows)
        if (r.t > kPushEnd) after.push_back(glm::dot(r.stemTip - rows.front().stemTip, force));
    std::vector<float> peaks;  // the largest |displacement| between successive crossings
    float peak = 0.0f;
    for (size_t i = 1; i < after.size(); ++i) {
        if ((after[i] < 0.0f) != (after[i - 1] < 0.0f)) {
            peaks.push_back(peak);
            peak = 0.0f;
        }
        peak = std::max(peak, std::fabs(after[i]));
    }
    ASSERT_GE(peaks.size(), 4u) << "the tip must swing past rest and back";
    for (size_t i = 2; i < peaks.size(); ++i)
        if (peaks[i - 1] > 1e-4f) {
            EXPECT_LT(peaks[i], peaks[i - 1]) << "swing " << i;
        }
    const TraceRow& last = rows.back();
    EXPECT_LT(glm::length(last.stemTip - rows.front().stemTip), 1e-4f);
    EXPECT_EQ(last.restoring, 0);
    EXPECT_EQ(last.oscillating, 0);
}

// From 0.2 m before the stem to 0.3 m past it: the sphere rests at its last key, and there the
// leaves' blades (capsules of their half-width, 17 mm) would still reach it at 0.2 m.
ForcesDef sphereThroughStem(float speed) {
    const StemMid mid = stemMid();
    ColliderDef c;
    c.radius = 0.04f;
    const glm::vec3 from = mid.point + glm::vec3(-0.2f, 0, 0), to = mid.point + glm::vec3(0.3f, 0, 0);
    c.path = {{0.5, from}, {0.5 + double(glm::length(to - from) / speed), to}};
    ForcesDef f;
    f.colliders.push_back(c);
    return f;
}

TEST_P(SimForces, SpheresLeaveNoSegmentMoreThan5mmInsideAndThePlantSettlesAfter) {
    const double settle = double(settleTime(defaultSimDef()));
    for (float speed : {0.5f, 2.0f}) {
        const ForcesDef forces = sphereThroughStem(speed);
        const double end = forces.colliders[0].path.back().t;
        const std::vector<TraceRow> rows = trace(forces, end + settle);
        float deepest = 0.0f, before = 0.0f, moved = 0.0f;
        for (size_t i = 1; i < rows.size(); ++i) {
            deepest = std::max(deepest, rows[i].maxPenetrationAfter);
            before = std::max(before, rows[i].maxPenetration);
            moved = std::max(moved, glm::length(rows[i].stemTip - rows[0].stemTip));
        }
        EXPECT_LE(deepest, kContactBound) << speed << " m/s";
        // The stepped pose reaches into the sphere before the resolve (a millimetre and more at
        // these speeds) and the resolve takes it out: the columns measure different things.
        EXPECT_GT(before, 1e-3f) << speed << " m/s";
        EXPECT_LE(deepest, kAfterBound) << speed << " m/s";
        EXPECT_GT(moved, 0.05f) << speed << " m/s: the sphere must push the stem aside";
        const TraceRow& last = rows.back();
        EXPECT_LT(glm::length(last.stemTip - rows[0].stemTip), 1e-3f) << speed << " m/s";
        EXPECT_EQ(last.restoring + last.oscillating, 0) << speed << " m/s";
    }
}

// Without turning the segments out, the same sphere goes deep into the stem: the bound above is
// the contact's doing, not the path's.
TEST_P(SimForces, WithoutContactTheSphereWouldPassThroughTheStem) {
    const ForcesDef forces = sphereThroughStem(2.0f);
    const StemMid mid = stemMid();
    const SimState rest = *createSim(defaultPlant().skeleton, defaultPlant().mesh.parts, defaultSimDef());
    const glm::vec3 tip = segmentTipPosition(rest, mid.segment);
    const double across = forces.colliders[0].path.front().t + 0.2 / 2.0;  // 0.2 m at 2 m/s
    EXPECT_GT(forces.colliders[0].radius - glm::length(colliderCentre(forces.colliders[0], across) - tip), 0.03f);
}

// Every leaf's tip segment: the last segment of each leaf part.
std::vector<int> leafTips() {
    const auto& plant = defaultPlant();
    std::vector<int> tips;
    for (size_t p = 0; p < plant.mesh.parts.size(); ++p)
        if (plant.mesh.parts[p].kind == PartKind::Leaf && plant.skeleton.partFirstSegment[p] >= 0)
            tips.push_back(plant.skeleton.partFirstSegment[p] + plant.skeleton.segmentsPerPart - 1);
    return tips;
}

// Root mean square of every leaf tip's distance from rest, sampled each step for `seconds`.
double leafBob(float rate, uint32_t seed, double seconds) {
    const auto& plant = defaultPlant();
    const SimDef def = defaultSimDef();
    SimState st = *createSim(plant.skeleton, plant.mesh.parts, def);
    const std::vector<int> tips = leafTips();
    std::vector<glm::vec3> rest;
    for (int t : tips) rest.push_back(segmentTipPosition(st, t));
    ForcesDef forces;
    forces.rain = {rate, 0.1f, seed};
    const glm::mat4 placement(1.0f);
    const Skeleton* shape = &plant.skeleton;
    Forces f = createForces(forces, {&st, 1}, {&placement, 1}, def, false, {&shape, 1});
    PlantStepper stepper(st, test::currentPath());
    double sum = 0.0;
    int count = 0;
    for (int64_t k = 0; k < int64_t(seconds / double(def.dt)); ++k) {
        applyForces(f, 0, st, k, def.dt);
        stepper.step(glm::vec3(0.0f), def.dt);
        for (size_t i = 0; i < tips.size(); ++i) {
            sum += double(glm::dot(segmentTipPosition(st, tips[i]) - rest[i], segmentTipPosition(st, tips[i]) - rest[i]));
            ++count;
        }
    }
    return std::sqrt(sum / count);
}

TEST_P(SimForces, RainBobsStillLeavesAndHeavierRainBobsMore) {
    const double none = leafBob(0.0f, 1, 4.0), light = leafBob(100.0f, 1, 4.0), heavy = leafBob(800.0f, 1, 4.0);
    EXPECT_EQ(none, 0.0);
    EXPECT_GT(light, 1e-4);  // m
    EXPECT_GT(heavy, 1.5 * light);
}

TEST_P(SimForces, RainIsTheSameForTheSameSeed) {
    ForcesDef forces;
    forces.rain = {400.0f, 0.1f, 7};
    const std::vector<TraceRow> a = trace(forces, 3.0), b = trace(forces, 3.0);
    EXPECT_EQ(test::hashRows(a), test::hashRows(b));
    EXPECT_GT(a.back().rainHits, 0);
    forces.rain.seed = 8;
    const std::vector<TraceRow> c = trace(forces, 3.0);
    EXPECT_NE(test::hashRows(a), test::hashRows(c));
}

TEST_P(SimForces, HundredThousandStepsOfHeavyRainStayFiniteAndBounded) {
    ForcesDef forces;
    forces.rain = {5000.0f, 0.5f, 3};
    const SimState st = runTo(forces, test::kLongRunSteps * double(defaultSimDef().dt));
    for (size_t s = 1; s < st.parent.size(); ++s) {
        for (int a = 0; a < 3; ++a) ASSERT_TRUE(std::isfinite(st.shown[s][a])) << "segment " << s;
        ASSERT_LE(glm::length(segmentTipPosition(st, int(s))), 1.0f) << "segment " << s;  // the plant is 0.4 m tall
    }
}

FROND_ON_EVERY_CPU_PATH(SimForces);

// The batched step with forces against the scalar reference, lane for lane.
TEST(SimForcesPaths, BatchedMatchesScalarUnderPushSphereAndRain) {
    ForcesDef forces = sphereThroughStem(1.0f);
    forces.pushes = pushAtStemMid(glm::vec3(0, 0, 0.8f)).pushes;
    forces.rain = {300.0f, 0.1f, 2};
    const auto& plant = defaultPlant();
    std::vector<TraceRow> rows[2];
    for (SimPath path : {SimPath::Scalar, SimPath::Batched})
        rows[int(path)] = *traceSim(plant.skeleton, plant.mesh.parts, defaultSimDef(), still(), 5.0, -1, path, forces);
    ASSERT_EQ(rows[0].size(), rows[1].size());
    float worst = 0.0f;
    for (size_t i = 0; i < rows[0].size(); ++i) {
        worst = std::max(worst, glm::length(rows[0][i].stemTip - rows[1][i].stemTip));
        worst = std::max(worst, glm::length(rows[0][i].leafTip - rows[1][i].leafTip));
        EXPECT_EQ(rows[0][i].rainHits, rows[1][i].rainHits);
    }
    EXPECT_LT(worst, 1e-4f);
}

TEST(ForcesDef, BadValuesNameTheFieldAndValue) {
    const glm::vec3 p(0.0f), f(1.0f, 0.0f, 0.0f);
    auto message = [](const ForcesDef& d) { return validateForcesDef(d).error(); };
    ForcesDef d;
    EXPECT_EQ(message(d), "");
    d.pushes = {{2.0, 1.0, p, f}};
    EXPECT_EQ(message(d), "pushes[0].t1: must be after t0 (2), got 1");
    d.pushes = {{0.0, 1.0, p, glm::vec3(NAN, 0, 0)}};
    EXPECT_EQ(message(d), "pushes[0].force[0]: must be a finite number within 1000, got nan");
    d.pushes.clear();
    d.colliders = {{{{0.0, p}, {1.0, p}}, 0.0f}};
    EXPECT_EQ(message(d), "colliders[0].radius: must be a number of metres in (0, 1000], got 0");
    d.colliders = {{{{1.0, p}, {0.5, p}}, 0.1f}};
    EXPECT_EQ(message(d), "colliders[0].path[1].t: must be after the previous key's t (1), got 0.5");
    d.colliders.clear();
    d.rain.rate = -1.0f;
    EXPECT_EQ(message(d), "rain.rate: must be drops per second per square metre in 0..100000, got -1");
}

TEST(ForcesDef, SceneFilesNameTheFileFieldAndValue) {
    auto error = [](const std::string& text) {
        Result<Scene> s = parseScene(text, "s.json");
        return s ? std::string() : s.error();
    };
    EXPECT_EQ(error(R"({"pushes": [{"t0": 2, "t1": 1, "point": [0, 0.2, 0], "force": [1, 0, 0]}]})"),
              "s.json: pushes[0].t1: must be after t0 (2), got 1");
    EXPECT_EQ(error(R"({"pushes": [{"t0": 0, "point": [0, 0.2, 0], "force": [1, 0, 0]}]})"),
              "s.json: pushes[0].t1: missing (a push needs t0, t1, point and force)");
    EXPECT_EQ(error(R"({"colliders": [{"radius": -1, "path": [{"t": 0, "centre": [0, 0, 0]}]}]})"),
              "s.json: colliders[0].radius: expected a number in [0, 1000], got -1");
    EXPECT_EQ(error(R"({"rain": {"rate": -5}})"), "s.json: rain.rate: expected a number in [0, 100000], got -5");
    EXPECT_EQ(error(R"({"rain": {"rate": 10, "drops": 3}})"),
              "s.json: rain.drops: unknown key (expected one of: rate, impulse, seed)");
    Result<Scene> ok = parseScene(R"({"pushes": [{"t0": 0.5, "t1": 1, "point": [0, 0.2, 0], "force": [1, 0, 0]}],
        "colliders": [{"radius": 0.05, "path": [{"t": 0, "centre": [-1, 0.2, 0]}, {"t": 1, "centre": [1, 0.2, 0]}]}],
        "rain": {"rate": 200, "impulse": 0.2, "seed": 4}})", "s.json");
    ASSERT_TRUE(ok) << ok.error();
    EXPECT_EQ(ok->forces.pushes.size(), 1u);
    EXPECT_EQ(ok->forces.colliders[0].path.size(), 2u);
    EXPECT_EQ(ok->forces.rain.seed, 4u);
    EXPECT_EQ(colliderCentre(ok->forces.colliders[0], 0.5), glm::vec3(0.0f, 0.2f, 0.0f));
}

}  // namespace
}  // namespace frond
