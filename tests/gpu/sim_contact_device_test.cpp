// The contact of forces.cpp (swept spheres, capsules, the yield below the touched segment, the
// penetration before and after) on the compute path, one step at a time: the device steps from
// the scalar path's own state, uploaded, and every segment's frame after the step is compared
// with the scalar path's. This checks the port step by step, apart from what many steps of
// contact do with rounding (sim_compute_test.cpp compares whole scenes).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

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
    StepComparison compare(Scene scene, int first, int last) {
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

}  // namespace
}  // namespace frond::test
