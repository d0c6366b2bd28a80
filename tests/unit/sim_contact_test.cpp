// The contact of issue 18 as behaviour, on every CPU path: a sphere at up to 5 m/s neither
// passes through the stem nor throws it to the far side at dt 1/30; segments are capsules (a
// stem's radius, a blade's half-width), so a sphere at a blade's edge turns the blade; a touch
// bends the chain below it too; a sphere over the anchor leaves the first segment no deeper
// than its origin and the segments above it clear; max_penetration is measured before the
// resolve and max_penetration_after after it. And the timing of forces between steps: drops
// are caught by the leaves where they are, and a drop's pulse gives the same impulse at every
// dt (a cut or a push's end off the step grid: sim_split_test.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/forces.h"
#include "engine/sim/sim.h"
#include "engine/sim/trace.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

using test::defaultPlant;

constexpr float kSideBound = 0.001f;  // m a stem tip may stand behind rest while a sphere
                                      // pushes it forward (the old far-side throw: 25 mm)

WindDef still() {
    WindDef w = defaultWindDef();
    w.vector = glm::vec3(0.0f);
    w.randomised = false;
    return w;
}

glm::vec3 stemMidTip() {
    const auto& plant = defaultPlant();
    const int segment = *resolveProbe(plant.skeleton, plant.mesh.parts, "stem-mid");
    const SimState rest = *createSim(plant.skeleton, plant.mesh.parts, defaultSimDef());
    return segmentTipPosition(rest, segment);
}

std::vector<TraceRow> trace(const ForcesDef& forces, double seconds, float dt, const WindDef& wind = still()) {
    const auto& plant = defaultPlant();
    SimDef def = defaultSimDef();
    def.dt = dt;
    return *traceSim(plant.skeleton, plant.mesh.parts, def, wind, seconds, -1, test::currentPath(), forces);
}

// One still step of the default plant's state `st` against a sphere resting at `centre`, which
// must turn a segment; returns the forces (their penetration figures).
Forces stepAgainst(SimState& st, glm::vec3 centre, float radius) {
    const auto& plant = defaultPlant();
    const SimDef def = defaultSimDef();
    ForcesDef forces;
    forces.colliders = {{{{0.0, centre}}, radius}};
    const glm::mat4 placement(1.0f);
    const Skeleton* shape = &plant.skeleton;
    Forces f = createForces(forces, {&st, 1}, {&placement, 1}, def, false, {&shape, 1});
    PlantStepper stepper(st, test::currentPath());
    applyForces(f, 0, st, 0, def.dt);
    EXPECT_TRUE(stepper.step(glm::vec3(0.0f), def.dt));
    st.time = stepStartTime(1, def.dt);
    EXPECT_TRUE(resolveColliders(f, 0, st, st.time, def.dt));
    return f;
}

class SimContact : public test::OnEveryCpuPath {};

TEST(SegmentRadius, StemsHaveTheirTubesRadiusAndBladesTheirHalfWidth) {
    const auto& plant = defaultPlant();
    const PlantDef def = defaultPlantDef();
    const int stem = plant.skeleton.partFirstSegment[0];
    ASSERT_EQ(plant.mesh.parts[0].kind, PartKind::Stem);
    // The tube tapers from stemRadius to a third of it; 15%: the rings' sides lie off the chord.
    EXPECT_NEAR(plant.skeleton.segments[size_t(stem)].radius, def.stemRadius, 0.15f * def.stemRadius);
    EXPECT_LT(plant.skeleton.segments[size_t(stem + 19)].radius, 0.5f * def.stemRadius);
    float widest = 0.0f;
    for (const Segment& s : plant.skeleton.segments)
        if (s.part >= 0 && plant.mesh.parts[size_t(s.part)].kind == PartKind::Leaf) widest = std::max(widest, s.radius);
    EXPECT_NEAR(widest, 0.5f * def.leafWidth, 0.15f * def.leafWidth);
}

// A sphere along +x through the middle of the stem (1 cm and 2 cm across) at 4 and 5 m/s at
// dt 1/120 and 1/30, and at 2 m/s at dt 1/30: the stem tip is pushed forward by at least the
// sphere's radius, never stands behind rest while the sphere goes by, and no capsule is left
// inside it after any step. Before the swept contact the 1 cm sphere at 4 m/s and dt 1/30 went
// through untouched, the 2 cm one at 2 m/s and dt 1/30 threw the tip 25 mm back.
TEST_P(SimContact, FastSpheresNeitherPassThroughNorThrowTheStemToTheFarSide) {
    struct Case { float speed, dt, radius; };
    for (Case c : {Case{4.0f, 1.0f / 120.0f, 0.005f}, Case{4.0f, 1.0f / 30.0f, 0.005f}, Case{5.0f, 1.0f / 30.0f, 0.005f},
                   Case{2.0f, 1.0f / 30.0f, 0.01f}, Case{4.0f, 1.0f / 120.0f, 0.01f}}) {
        const glm::vec3 mid = stemMidTip();
        ColliderDef sphere;
        sphere.radius = c.radius;
        const double across = 0.5 + 0.2 / double(c.speed);
        sphere.path = {{0.5, mid - glm::vec3(0.2f, 0, 0)}, {0.5 + 0.4 / double(c.speed), mid + glm::vec3(0.2f, 0, 0)}};
        ForcesDef forces;
        forces.colliders = {sphere};
        const std::vector<TraceRow> rows = trace(forces, across + 0.05, c.dt);
        float forward = 0.0f, back = 0.0f, after = 0.0f;
        for (const TraceRow& r : rows) {
            const float dx = r.stemTip.x - rows.front().stemTip.x;
            forward = std::max(forward, dx);
            back = std::min(back, dx);
            after = std::max(after, r.maxPenetrationAfter);
        }
        const std::string at = std::to_string(c.speed) + " m/s, dt " + std::to_string(c.dt) + ", r " + std::to_string(c.radius);
        EXPECT_GT(forward, c.radius) << at;
        EXPECT_GT(back, -kSideBound) << at;
        EXPECT_LE(after, 1e-4f) << at;  // m: rounding only
    }
}

// A sphere beside a leaf blade, off its midrib by less than the blade's half-width but more
// than its own radius: the centre line alone would not meet it; the blade's capsule does, and
// the blade turns away until its edge clears the sphere.
TEST_P(SimContact, ASphereAtABladesEdgeTurnsTheBlade) {
    const auto& plant = defaultPlant();
    const SimDef def = defaultSimDef();
    SimState st = *createSim(plant.skeleton, plant.mesh.parts, def);
    const int leaf = st.leafTip - 10;  // the middle of leaf 0's blade
    const float half = plant.skeleton.segments[size_t(leaf)].radius;
    ASSERT_GT(half, 0.01f);
    const glm::vec3 root = segmentTipPosition(st, int(st.parent[size_t(leaf)]));
    const glm::vec3 tip = segmentTipPosition(st, leaf);
    const glm::vec3 side = st.worldFrame[size_t(leaf)] * glm::vec3(1, 0, 0);  // across the blade
    const float r = 0.01f;
    const glm::vec3 centre = 0.5f * (root + tip) + side * (r + 0.5f * half);
    Forces f = stepAgainst(st, centre, r);
    EXPECT_GT(f.plants[0].maxPenetration, 0.25f * half);  // the edge reached into it
    EXPECT_LE(f.plants[0].maxPenetrationAfter, 1e-4f);
    EXPECT_GT(glm::length(segmentTipPosition(st, leaf) - tip), 0.2f * half);
}

// A sphere standing against the middle of the stem: the segments below the touched one, down to
// the root, turn too (each by its compliance's share), not only the touched one.
TEST_P(SimContact, ATouchBendsTheChainBelowItDownToTheRoot) {
    const auto& plant = defaultPlant();
    const SimDef def = defaultSimDef();
    SimState st = *createSim(plant.skeleton, plant.mesh.parts, def);
    const int mid = *resolveProbe(plant.skeleton, plant.mesh.parts, "stem-mid");
    const float r = 0.02f;
    Forces f = stepAgainst(st, stemMidTip() + glm::vec3(r, 0, 0), r);  // its surface at the tip
    // One still step moves no segment by 1e-6 (rounding); the yield moves the stiff root's by
    // about 1e-4 and the rest more (the touched one itself may ride out on them).
    for (int s = plant.skeleton.partFirstSegment[0]; s < mid; ++s)
        EXPECT_GT(glm::length(st.shown[size_t(s)] - st.restDeflection[size_t(s)]), 1e-5f) << "segment " << s;
    EXPECT_GT(glm::length(segmentTipPosition(st, mid) - stemMidTip()), 0.5f * plant.skeleton.segments[size_t(mid)].radius);
    EXPECT_LE(f.plants[0].maxPenetrationAfter, 1e-4f);
}

// m: how far past the geometric least the first segment may be left inside a sphere over the
// anchor. The least is a distance from the anchor, which no turn moves; what the resolve adds is
// float rounding of distances of a few centimetres (about 1e-9 m) unless it leaves the segment
// pointing into the sphere, which costs millimetres. 1e-5 m is a six-hundredth of the stem's
// 6 mm radius (the field sphere's excess over every segment of every plant measures 1.7e-8 m).
constexpr float kAnchorBound = 1e-5f;
constexpr float kClearBound = 1e-4f;  // m: a segment that can clear is left inside by rounding only

// How deep segment s's capsule reaches into the sphere (c, r) in the state's pose (< 0: clear).
float depthIn(const SimState& st, size_t s, glm::vec3 c, float r) {
    const glm::vec3 dir = st.worldFrame[s] * glm::vec3(0, 0, 1);
    const glm::vec3 origin = segmentTipPosition(st, int(s)) - st.length[s] * dir;
    const float along = std::clamp(glm::dot(c - origin, dir), 0.0f, st.length[s]);
    return r + defaultPlant().skeleton.segments[s].radius - glm::length(c - (origin + along * dir));
}

// A sphere that comes in at 5 m/s and parks over the plant's anchor (the stem's origin on the
// pot, which nothing moves), in a wind that bends the stem into it, at dt 1/120 and 1/30. The
// first stem segment cannot leave it; the least it can be left inside is the depth of its
// origin (r + its radius - the origin's distance from the centre), reached when it points away
// from the centre at least a right angle, its origin then its capsule's nearest point. After
// every resolve it is left within kAnchorBound of that least, and the segments above it, which
// the sphere is sized to let clear when the first points straight away, clear.
TEST_P(SimContact, ASphereOverTheAnchorLeavesTheFirstSegmentTheLeastInside) {
    const auto& plant = defaultPlant();
    const auto first = size_t(plant.skeleton.partFirstSegment[0]);
    const SimState rest = *createSim(plant.skeleton, plant.mesh.parts, defaultSimDef());
    const float length = rest.length[first];
    const glm::vec3 up = rest.worldFrame[first] * glm::vec3(0, 0, 1);
    const glm::vec3 anchor = segmentTipPosition(rest, int(first)) - length * up;
    const float r = 1.3f * length - plant.skeleton.segments[first + 1].radius;  // 1.5 L clears it
    for (float dt : {1.0f / 120.0f, 1.0f / 30.0f}) {
        for (glm::vec3 side : {glm::vec3(1, 0, 0), glm::vec3(0, 0, -1), glm::normalize(glm::vec3(-1, 0, 1))}) {
            SimDef def = defaultSimDef();
            def.dt = dt;
            SimState st = *createSim(plant.skeleton, plant.mesh.parts, def);
            const glm::vec3 centre = anchor + 0.5f * length * glm::normalize(side + glm::vec3(0, 1, 0));
            const float least = r + plant.skeleton.segments[first].radius - glm::length(centre - anchor);
            ASSERT_GT(least, 0.0f);
            ForcesDef forces;  // 0.1 m in 0.02 s, then parked
            forces.colliders = {{{{0.0, centre + 0.1f * side}, {0.02, centre}}, r}};
            const glm::mat4 placement(1.0f);
            const Skeleton* shape = &plant.skeleton;
            Forces f = createForces(forces, {&st, 1}, {&placement, 1}, def, false, {&shape, 1});
            PlantStepper stepper(st, test::currentPath());
            const std::string at = "dt " + std::to_string(dt) + ", side " + std::to_string(side.x) + "," +
                                   std::to_string(side.z);
            const int steps = int(std::ceil(0.3 / double(dt)));
            for (int k = 0; k < steps; ++k) {
                applyForces(f, 0, st, k, dt);
                ASSERT_TRUE(stepper.step(-1.0f * side, dt)) << at;
                st.time = stepStartTime(k + 1, dt);
                resolveColliders(f, 0, st, st.time, dt);
                if (st.time < 0.02) continue;
                EXPECT_LE(depthIn(st, first, centre, r), least + kAnchorBound) << at << ", step " << k;
                EXPECT_LE(f.plants[0].maxPenetrationAfter, least + kAnchorBound) << at << ", step " << k;
                for (size_t s = first + 1; s < st.parent.size(); ++s)
                    ASSERT_LE(depthIn(st, s, centre, r), kClearBound) << at << ", step " << k << ", segment " << s;
            }
        }
    }
}

// The angle between two unit quaternions' rotations, accurate for small angles.
float rotationAngle(const glm::quat& a, const glm::quat& b) {
    const glm::vec4 u(a.x, a.y, a.z, a.w), v(b.x, b.y, b.z, b.w);
    const float sign = glm::dot(u, v) < 0.0f ? -1.0f : 1.0f;
    return 4.0f * std::asin(std::min(1.0f, 0.5f * glm::length(u - sign * v)));
}

// Two copies of the default plant, one with every segment's pitch 1e-7 rad off (about a step's
// rounding between two paths), through scenes/sphere_through_plant.json's sphere: every
// segment's frame and tip stay close, a difference is not blown up by the contact that holds
// both. Before the contact's two radii and its yield by displacement (docs/motion-model.md,
// "The compute path") the pass took them 4.5e-4 rad and 1.4e-5 m apart (a child's origin on
// the contact radius turned as the square root of its rounding, and an angle shared down the
// stem's long levers moved the touched point several times the turn's own displacement). A
// frame still differs by more than the perturbation: a turned segment's direction follows its
// origin over its own length (a few mm).
TEST_P(SimContact, TheResolveDoesNotBlowUpADifference) {
    // Measured since: 1.8e-5 rad and 1.1e-6 m. The bounds lie between, about three times under
    // the old figures and eight and four and a half times over the new.
    constexpr float kPerturbation = 1e-7f;     // rad
    constexpr float kFrameBound = 1.5e-4f;     // rad
    constexpr float kTipBound = 5e-6f;         // m
    const auto& plant = defaultPlant();
    const SimDef def = defaultSimDef();
    ForcesDef forces;
    forces.colliders = {{{{0.3, glm::vec3(-0.35f, 0.33f, 0.05f)}, {1.7, glm::vec3(0.35f, 0.33f, 0.05f)}}, 0.05f}};
    const glm::mat4 placement(1.0f);
    const Skeleton* shape = &plant.skeleton;
    SimState a = *createSim(plant.skeleton, plant.mesh.parts, def), b = a;
    Forces fa = createForces(forces, {&a, 1}, {&placement, 1}, def, false, {&shape, 1});
    Forces fb = createForces(forces, {&b, 1}, {&placement, 1}, def, false, {&shape, 1});
    const auto first = int64_t(0.5 / double(def.dt)), last = int64_t(2.0 / double(def.dt));
    for (int64_t k = 0; k < first; ++k) {  // to just before the sphere arrives, both alike
        for (auto [st, f] : {std::pair{&a, &fa}, std::pair{&b, &fb}}) {
            PlantStepper stepper(*st, test::currentPath());
            applyForces(*f, 0, *st, k, def.dt);
            ASSERT_TRUE(stepper.step(glm::vec3(0.0f), def.dt));
            st->time = stepStartTime(k + 1, def.dt);
            resolveColliders(*f, 0, *st, st->time, def.dt);
        }
    }
    for (size_t s = 1; s < b.shown.size(); ++s) {
        b.shown[s].x += kPerturbation;
        b.deflection[s].x += kPerturbation;
    }
    float frame = 0.0f, tip = 0.0f;
    int touched = 0;
    PlantStepper sa(a, test::currentPath()), sb(b, test::currentPath());
    for (int64_t k = first; k < last; ++k) {
        for (auto [st, f, stepper] : {std::tuple{&a, &fa, &sa}, std::tuple{&b, &fb, &sb}}) {
            applyForces(*f, 0, *st, k, def.dt);
            ASSERT_TRUE(stepper->step(glm::vec3(0.0f), def.dt));
            st->time = stepStartTime(k + 1, def.dt);
            if (resolveColliders(*f, 0, *st, st->time, def.dt)) stepper->reload();
        }
        for (size_t s = 1; s < a.worldFrame.size(); ++s) {
            frame = std::max(frame, rotationAngle(a.worldFrame[s], b.worldFrame[s]));
            tip = std::max(tip, glm::length(segmentTipPosition(a, int(s)) - segmentTipPosition(b, int(s))));
            touched += a.contact[s];
        }
    }
    EXPECT_GT(touched, 100);  // segment-steps in contact: the sphere went through the crown
    EXPECT_LE(frame, kFrameBound);
    EXPECT_LE(tip, kTipBound);
    std::printf("a 1e-7 rad difference through contact: frames %.3g rad, tips %.3g m apart at most\n", frame, tip);
}

// A leaf standing straight up covers almost no ground: it catches far fewer drops than the same
// leaf lying flat, although its rest pose is flat (drops are caught by the pose, not the rest).
TEST(RainCatch, DropsAreCaughtByTheLeafWhereItIs) {
    test::Chain chain = test::makeChain(PartKind::Leaf, glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), 10, 0.2f);
    const SimDef def = defaultSimDef();
    SimState flat = *createSim(chain.skeleton, chain.parts, def);
    SimState up = flat;
    // Posed straight, along +x and along +y (z along the segment, y the blade's normal).
    const glm::quat along = glm::quat_cast(glm::mat3(glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)));
    const glm::quat upright = glm::quat_cast(glm::mat3(glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)));
    for (size_t s = 1; s < up.worldFrame.size(); ++s) {
        flat.worldFrame[s] = along;
        up.worldFrame[s] = upright;
    }
    ForcesDef forces;
    forces.rain = {2000.0f, 0.1f, 4};
    int64_t hits[2] = {};
    const SimState* states[2] = {&flat, &up};
    for (int i = 0; i < 2; ++i) {
        SimState st = *states[i];
        const glm::mat4 placement(1.0f);
        Forces f = createForces(forces, {&st, 1}, {&placement, 1}, def);
        st.worldFrame = states[i]->worldFrame;  // createForces reads the rest; the pose is this
        for (int64_t k = 0; k < 1200; ++k) applyForces(f, 0, st, k, def.dt);
        hits[i] = f.plants[0].rainHits;
    }
    EXPECT_GT(hits[0], 50);
    EXPECT_LT(hits[1], hits[0] / 4);  // a 12 mm disc against a 0.2 m strip 24 mm wide
}

// Every drop's pulse, summed over the steps it pushes in, gives impulse / kRainPulse times
// kRainPulse whatever dt: at dt 1/30 (0.05 s is a step and a half) it gave 4/3 of it.
TEST(RainPulse, ADropGivesTheSameImpulseAtEveryDt) {
    const auto& plant = defaultPlant();
    for (float dt : {1.0f / 30.0f, 1.0f / 50.0f, 1.0f / 120.0f}) {
        SimDef def = defaultSimDef();
        def.dt = dt;
        SimState st = *createSim(plant.skeleton, plant.mesh.parts, def);
        ForcesDef forces;
        forces.rain = {300.0f, 0.1f, 6};
        const glm::mat4 placement(1.0f);
        Forces f = createForces(forces, {&st, 1}, {&placement, 1}, def);
        std::vector<ForceRecord> records(kMaxForceRecords);
        // Per drop (its segment and its pulse's end; drops alike in both are counted together):
        // the impulse summed, and how many drops share the key.
        std::map<std::pair<int32_t, double>, std::pair<double, int>> impulse;
        const auto steps = int64_t(2.0 / double(dt));
        for (int64_t k = 0; k < steps; ++k) {
            const uint32_t n = forceRecords(f, 0, st, k, dt, records);
            const std::vector<RainHit>& hits = f.plants[0].hits;
            ASSERT_EQ(n, hits.size());
            std::map<std::pair<int32_t, double>, int> now;
            for (uint32_t i = 0; i < n; ++i) {
                auto& [sum, count] = impulse[{hits[i].segment, hits[i].until}];
                sum -= double(records[i].force.y) * double(dt);
                count = std::max(count, ++now[{hits[i].segment, hits[i].until}]);
            }
        }
        int complete = 0;
        for (const auto& [drop, total] : impulse) {
            if (drop.second > stepStartTime(steps - 1, dt)) continue;  // its pulse runs past the end
            EXPECT_NEAR(total.first / total.second, 0.1, 1e-5) << "dt " << dt;  // float force times dt, summed
            ++complete;
        }
        EXPECT_GT(complete, 5) << "dt " << dt;
    }
}

FROND_ON_EVERY_CPU_PATH(SimContact);

}  // namespace
}  // namespace frond
