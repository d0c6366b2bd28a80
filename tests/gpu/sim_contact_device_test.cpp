// The contact of forces.cpp (swept spheres, capsules, the yield below the touched segment, the
// penetration before and after, a sphere over the anchor) on the compute path, one step at a
// time: the device steps from the scalar path's own state, uploaded, and every segment's frame
// after the step is compared with the scalar path's. This checks the port step by step, apart from what many steps of
// contact do with rounding (sim_compute_test.cpp compares whole scenes).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "engine/gpu/sim_pass.h"
#include "gpu_test.h"

namespace frond::test {
namespace {

// rad: one step's rounding. The paths differ in the last bits of divisions, square roots and
// normalisations (a device may lower a / b to a * (1 / b)); the step composes a few hundred of
// them down the chain (its frames from the anchor, the sweep's turns and the yield's), each of a
// few times float's epsilon (6e-8): a few hundred ulps at most.
constexpr float kStepFrameTolerance = 1e-5f;
constexpr float kDepthTolerance = 1e-6f;  // m: the deepest point before and after, likewise

float rotationAngle(const glm::quat& a, const glm::quat& b) {
    const glm::vec4 u(a.x, a.y, a.z, a.w), v(b.x, b.y, b.z, b.w);
    const float sign = glm::dot(u, v) < 0.0f ? -1.0f : 1.0f;
    return 4.0f * std::asin(std::min(1.0f, 0.5f * glm::length(u - sign * v)));
}

struct StepComparison {
    float worstFrame = 0.0f, worstDepth = 0.0f;
    int worstStep = -1, touchedSteps = 0;
    float deepest = 0.0f;  // m: the scalar path's deepest point before a resolve
};

class ContactOnDevice : public GpuTest {
protected:
    // Steps `scene` on the scalar path to `last`; from `first` on, each step is also taken on
    // the device from the scalar state and compared.
    // `check` sees each compared step's device state and forces (their penetration figures the
    // device's, their spheres the step's).
    using Check = std::function<void(int step, const SimState& device, const PlantForces& forces)>;
    StepComparison compare(Scene scene, int first, int last, const Check& check = {}) {
        scene.pose.kind = PoseKind::Sim;
        scene.sim = SimPath::Scalar;
        Stage stage = createStage(scene);
        StepComparison out;
        if (!startMotion(stage, scene)) {
            ADD_FAILURE() << "the scene does not start";
            return out;
        }
        gpu::Buffer matrices = gpu::createBuffer(ctx, stage.matrices.size() * sizeof(SegmentMatrix),
                                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::Device);
        gpu::SimPass pass = gpu::createSimPass(ctx, stage, {&matrices, 1}, 1);
        for (int k = 0; k < last; ++k) {
            const bool compared = k >= first;
            if (compared) {
                gpu::uploadSimState(ctx, pass, stage);
                EXPECT_TRUE(writePlantWinds(stage, 1, gpu::prepareSimFrame(pass, 0, 1)));
                writePlantForces(stage, 1, gpu::simSteps(pass, 0), gpu::simForceRecords(pass, 0));
                gpu::runSimPass(ctx, pass, 0);
            }
            EXPECT_TRUE(stepStage(stage));
            if (!compared) continue;
            std::vector<SimState> cpu = stage.motion.sims;
            Forces forces = stage.motion.forces;
            gpu::readSimState(ctx, pass, stage);
            bool touched = false;
            for (size_t i = 0; i < cpu.size(); ++i) {
                for (size_t s = 1; s < cpu[i].worldFrame.size(); ++s) {
                    const float turn = rotationAngle(cpu[i].worldFrame[s], stage.motion.sims[i].worldFrame[s]);
                    if (turn > out.worstFrame) out.worstStep = k;
                    out.worstFrame = std::max(out.worstFrame, turn);
                    touched = touched || cpu[i].contact[s] != 0;
                }
                const PlantForces& a = forces.plants[i];
                const PlantForces& b = stage.motion.forces.plants[i];
                out.worstDepth = std::max({out.worstDepth, std::fabs(a.maxPenetration - b.maxPenetration),
                                           std::fabs(a.maxPenetrationAfter - b.maxPenetrationAfter)});
                out.deepest = std::max(out.deepest, a.maxPenetration);
                if (check) check(k, stage.motion.sims[i], b);
            }
            out.touchedSteps += touched ? 1 : 0;
            stage.motion.sims = std::move(cpu);
            stage.motion.forces = std::move(forces);
        }
        gpu::destroySimPass(ctx, pass);
        gpu::destroyBuffer(ctx, matrices);
        return out;
    }

    static void expectMatch(const StepComparison& c, const char* what) {
        EXPECT_LE(c.worstFrame, kStepFrameTolerance) << what << ": step " << c.worstStep;
        EXPECT_LE(c.worstDepth, kDepthTolerance) << what;
        EXPECT_GT(c.touchedSteps, 3) << what << ": the sphere touched nothing, so nothing was compared";
        EXPECT_GT(c.deepest, 0.0f) << what;
        std::printf("%s: worst frame %.3g rad (step %d), depth %.3g m, %d steps with contact\n", what, c.worstFrame,
                    c.worstStep, c.worstDepth, c.touchedSteps);
    }
};

Scene sceneFile(const char* name) {
    const std::filesystem::path file = std::filesystem::path(__FILE__).parent_path() / "../../scenes" / name;
    Result<Scene> loaded = loadScene(file.string());
    EXPECT_TRUE(loaded) << loaded.error();
    return loaded ? *loaded : Scene{};
}

// The 10 cm sphere through the crown at 0.5 m/s: leaves and the stem part around it, every
// step swept from the last resolve's pose, the touched segments' parts yielding below them.
TEST_F(ContactOnDevice, SphereThroughThePlantStepByStep) {
    expectMatch(compare(sceneFile("sphere_through_plant.json"), 80, 200), "sphere_through_plant");
}

// m: as kAnchorBound and kClearBound of tests/unit/sim_contact_test.cpp (the geometric least
// is a distance from the anchor, which no turn moves: what the resolve adds is rounding, unless
// it leaves the first segment pointing into the sphere, which costs millimetres).
constexpr float kAnchorBound = 1e-5f;
constexpr float kClearBound = 1e-4f;

// How deep segment s's capsule reaches into `sphere` (model centre and radius) in the pose of
// `st` (< 0: clear).
float depthIn(const SimState& st, const PlantForces& pf, size_t s, glm::vec4 sphere) {
    const glm::vec3 dir = st.worldFrame[s] * glm::vec3(0, 0, 1), c(sphere);
    const glm::vec3 origin = segmentTipPosition(st, int(s)) - st.length[s] * dir;
    const float along = std::clamp(glm::dot(c - origin, dir), 0.0f, st.length[s]);
    return sphere.w + pf.radius[s] - glm::length(c - (origin + along * dir));
}

// sim_contact_test.cpp's SimContact.ASphereOverTheAnchorLeavesTheFirstSegmentTheLeastInside on
// the device, each step from the scalar path's state: a sphere that comes in at 5 m/s and parks
// over the default plant's anchor (its stem's origin on the pot) in a wind that bends the stem
// into it; after every resolve on the device the first stem segment is left within
// kAnchorBound of its origin's depth, and the segments above it clear.
TEST_F(ContactOnDevice, ASphereOverTheAnchorLeavesTheFirstSegmentTheLeastInside) {
    Scene scene = defaultScene();
    scene.wind.vector = glm::vec3(-1.0f, 0.0f, 0.0f);
    scene.wind.randomised = false;
    scene.pose.kind = PoseKind::Sim;
    Stage probe = createStage(scene);
    ASSERT_TRUE(startMotion(probe, scene));
    ASSERT_EQ(probe.plants.size(), 1u);
    const SimState rest = probe.motion.sims[0];
    ASSERT_EQ(probe.plants[0].placement, glm::mat4(1.0f));
    const size_t first = 1;  // the stem's root: the first segment after the anchor
    ASSERT_GT(rest.length.size(), first + 1);
    const float length = rest.length[first];
    const glm::vec3 anchor = segmentTipPosition(rest, int(first)) - rest.worldFrame[first] * glm::vec3(0, 0, length);
    const glm::vec3 side(1.0f, 0.0f, 0.0f);
    const glm::vec3 centre = anchor + 0.5f * length * glm::normalize(side + glm::vec3(0, 1, 0));
    // About sim_contact_test.cpp's sphere (less the base's radius, not segment 2's a little under
    // it): segment 2 clears when the first points straight away, its origin 1.5 L from the centre.
    const float r = 1.3f * length - scene.plant.stemRadius;
    scene.forces.colliders = {{{{0.0, centre + 0.1f * side}, {0.02, centre}}, r}};
    int checked = 0;
    const StepComparison c = compare(scene, 0, 36, [&](int k, const SimState& st, const PlantForces& pf) {
        if (stepStartTime(k + 1, scene.motion.dt) < 0.02) return;
        const glm::vec4 sphere = pf.spheres[0];
        const float least = sphere.w + pf.radius[first] - glm::length(glm::vec3(sphere) - anchor);
        ASSERT_GT(least, 0.0f);
        EXPECT_LE(depthIn(st, pf, first, sphere), least + kAnchorBound) << "step " << k;
        EXPECT_LE(pf.maxPenetrationAfter, least + kAnchorBound) << "step " << k;
        for (size_t s = first + 1; s < st.parent.size(); ++s)
            EXPECT_LE(depthIn(st, pf, s, sphere), kClearBound) << "step " << k << ", segment " << s;
        ++checked;
    });
    EXPECT_GT(checked, 30);
    expectMatch(c, "a sphere over the anchor");
}

}  // namespace
}  // namespace frond::test
