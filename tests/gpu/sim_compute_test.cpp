// The compute pass (--sim gpu, shaders/sim.comp) against the scalar reference stepSim: the
// same scene stepped frame by frame through the frame player on both paths, the device state
// read back, the stem's and leaf's tips compared. The fixture fails on any validation message,
// synchronization validation included (engine/gpu/context.cpp turns it on).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "engine/app/bake_device.h"
#include "engine/app/trace_device.h"
#include "gpu_test.h"

namespace frond::test {
namespace {

constexpr float kTipTolerance = 1e-4f;  // m: docs/motion-model.md, "The compute path"
// Where a sphere touches the plant: every segment's tip within the other scenes' bound, and its
// frame within 3e-3 rad per frame. Measured on lavapipe since issue 18's contact fix (docs/
// motion-model.md, "The compute path"): 1.1e-6 m and 1.5e-5 rad over sphere_through_plant,
// 1.0e-5 m and 5.9e-4 rad over sphere_through_field (before it 3.2e-4 m and 7.6e-3 rad, held
// to 1 mm and 0.03 rad; and 0.045 rad before a restoring axis followed a target carried away). The field's frames part most where a segment a few millimetres long
// is turned with its tip on a sphere 0.3 m across: its direction follows its origin's rounding
// over its own length; 3e-3 rad is about five times that worst (a 1 cm segment's end 30 um).
constexpr float kContactTipTolerance = kTipTolerance;
constexpr float kContactFrameTolerance = 3e-3f;  // rad

Scene computeScene(int plants) {
    Scene scene = defaultScene();
    scene.field.plants = plants;
    scene.wind.vector = glm::vec3(0.9f, 0.0f, 0.35f);
    scene.wind.randomised = true;
    scene.wind.seed = 7;
    scene.wind.randomRange = 0.5f;
    scene.wind.cutAt = 6.0;  // restoration and oscillation after the cut
    scene.pose.kind = PoseKind::Sim;
    return scene;
}

// Both paths of one scene: the reference stepped by advanceStage with stepSim, and the compute
// path through app::advanceFrame and the renderer's frames.
class SimCompute : public GpuTest {
protected:
    void start(const Scene& base) {
        Scene scene = base;
        scene.sim = SimPath::Scalar;
        reference = createStage(scene);
        ASSERT_TRUE(startMotion(reference, scene));
        scene.sim = SimPath::Compute;
        Result<app::Player> created = app::createPlayer(scene, gpu::Skinning::Gpu);
        ASSERT_TRUE(created) << created.error();
        player = std::move(*created);
        gpu::RendererOptions options;
        options.size = {32, 24};
        options.readback = false;
        renderer = app::createPlayerRenderer(ctx, player, options);
        ASSERT_NE(renderer.sim.pipeline, VK_NULL_HANDLE);
        constants = gpu::makePushConstants(stageViewProjection(player.stage, scene));
    }
    void TearDown() override {
        gpu::destroyRenderer(ctx, renderer);
        GpuTest::TearDown();
    }
    // One frame of `seconds` on both paths.
    void frame(double seconds, int maxSteps) {
        player.maxSteps = maxSteps;
        gpu::FrameSlot& slot = gpu::acquireSlot(ctx, renderer, uint32_t(frames));
        app::advanceFrame(player, renderer, slot, seconds, nullptr);
        gpu::submitFrame(ctx, renderer, slot, gpu::Skinning::Gpu, constants);
        ASSERT_TRUE(advanceStage(reference, seconds, maxSteps));
        ++frames;
    }
    // Largest tip distance between the paths over every plant, after reading the device back.
    float tipDifference() {
        gpu::readSimState(ctx, renderer.sim, player.stage);
        float worst = 0.0f;
        for (size_t i = 0; i < reference.motion.sims.size(); ++i) {
            const SimState& a = reference.motion.sims[i];
            const SimState& b = player.stage.motion.sims[i];
            for (int tip : {a.stemTip, a.leafTip})
                if (tip > 0) worst = std::max(worst, glm::length(segmentTipPosition(a, tip) - segmentTipPosition(b, tip)));
        }
        return worst;
    }

    Stage reference;
    app::Player player;
    gpu::Renderer renderer;
    gpu::PushConstants constants{};
    int frames = 0;
};

TEST_F(SimCompute, DefaultPlantTipsMatchCpuThroughRandomisedWindAndCut) {
    start(computeScene(1));
    const SimState& sim = player.stage.motion.sims[0];
    ASSERT_GT(sim.stemTip, 0);
    const glm::vec3 rest = segmentTipPosition(sim, sim.stemTip);
    float worst = 0.0f, swing = 0.0f;
    for (int f = 0; f < 300; ++f) {  // 10 s at 30 frames per second
        frame(1.0 / 30.0, 1 << 20);
        if (f % 15 == 0) {
            worst = std::max(worst, tipDifference());
            swing = std::max(swing, glm::length(segmentTipPosition(sim, sim.stemTip) - rest));
        }
    }
    worst = std::max(worst, tipDifference());
    EXPECT_LE(worst, kTipTolerance);
    EXPECT_EQ(player.stage.motion.steps, reference.motion.steps);
    EXPECT_EQ(player.stage.motion.error, "");
    EXPECT_GT(swing, 0.01f) << "the wind did not move the stem's tip, so nothing was compared";
}

TEST_F(SimCompute, FieldWithGustsTipsMatchCpu) {
    Scene scene = computeScene(6);
    scene.field.variants = 3;
    start(scene);
    float worst = 0.0f;
    for (int f = 0; f < 300; ++f) {
        frame(1.0 / 30.0, 1 << 20);
        if (f % 30 == 0) worst = std::max(worst, tipDifference());
    }
    worst = std::max(worst, tipDifference());
    EXPECT_LE(worst, kTipTolerance);
}

// A cut and a push's start and end between steps (issue 18 part 3): the step holding each is
// split there on the device as on the CPU (the plants' gust delays put each plant's cut at its
// own place in its step), every segment's tip within the scenes' bound.
TEST_F(SimCompute, ACutAndAPushOffTheStepGridMatchCpuOnEverySegment) {
    Scene scene = computeScene(3);
    scene.wind.randomised = false;
    scene.wind.cutAt = 1.0125;  // half way through a step of 1/120
    Stage probe = createStage(scene);
    const glm::vec3 anchor(probe.plants[1].placement[3]);
    scene.forces.pushes.push_back({0.3042, 0.8021, anchor + glm::vec3(0, 0.26f, 0), glm::vec3(0, 0, 2.5f)});
    start(scene);
    int splits = 0;
    for (int64_t k = 0; k < 240; ++k)
        for (size_t i = 0; i < 3; ++i) splits += plantStepShare(reference, i, k) < 1.0f ? 1 : 0;
    EXPECT_GE(splits, 5) << "the events fell on step edges, so no split was compared";
    float worst = 0.0f;
    for (int f = 0; f < 60; ++f) {  // 2 s at 30 frames per second, 4 steps a frame
        frame(1.0 / 30.0, 1 << 20);
        gpu::readSimState(ctx, renderer.sim, player.stage);
        for (size_t i = 0; i < reference.motion.sims.size(); ++i) {
            const SimState& a = reference.motion.sims[i];
            const SimState& b = player.stage.motion.sims[i];
            for (size_t s = 1; s < a.worldFrame.size(); ++s)
                worst = std::max(worst, glm::length(segmentTipPosition(a, int(s)) - segmentTipPosition(b, int(s))));
        }
    }
    EXPECT_LE(worst, kTipTolerance);
    std::printf("off-grid cut and push: worst segment tip %.3g m over %d splits\n", worst, splits);
}

// Pushes and rain through the frame player, several steps a frame, on a field: the device takes
// each plant's force records and its tips stay with the scalar reference's.
TEST_F(SimCompute, FieldWithPushesAndRainTipsMatchCpu) {
    Scene scene = computeScene(6);
    scene.field.variants = 3;
    scene.wind.vector = glm::vec3(0.2f, 0.0f, 0.1f);
    scene.wind.cutAt = -1.0;
    Stage probe = createStage(scene);  // where the plants stand: push two of them mid-stem
    for (size_t i : {size_t(0), size_t(4)}) {
        const glm::vec3 anchor(probe.plants[i].placement[3]);
        scene.forces.pushes.push_back({0.5 + 0.5 * double(i), 3.0, anchor + glm::vec3(0, 0.26f, 0), glm::vec3(0, 0, 2.5f)});
    }
    scene.forces.rain = {600.0f, 0.1f, 5};
    start(scene);
    float worst = 0.0f;
    for (int f = 0; f < 180; ++f) {  // 6 s at 30 frames per second, 4 steps a frame
        frame(1.0 / 30.0, 1 << 20);
        if (f % 30 == 0) worst = std::max(worst, tipDifference());
    }
    worst = std::max(worst, tipDifference());
    EXPECT_LE(worst, kTipTolerance);
    for (size_t i = 0; i < reference.motion.forces.plants.size(); ++i)
        EXPECT_EQ(player.stage.motion.forces.plants[i].rainHits, reference.motion.forces.plants[i].rainHits);
    EXPECT_GT(reference.motion.forces.plants[0].rainHits, 0);
}

// A sphere through a field of 100 plants at 2 m/s on the device (scenes/sphere_through_field.json
// made smaller): the plants in its way are pushed aside, the far ones stay still, and after
// every sampled frame no point of a segment is more than 5 mm inside it.
TEST_F(SimCompute, SphereThroughAFieldOfAHundredPlants) {
    Scene scene = defaultScene();
    scene.field.plants = 100;
    scene.wind.vector = glm::vec3(0.0f);
    scene.pose.kind = PoseKind::Sim;
    // 8 segments a part, quicker on lavapipe than 20 (before the contact's fix of issue 18 the
    // resolve left up to 8.3 mm inside there, on both paths: docs/motion-model.md).
    scene.segments = 8;
    const Stage layout = createStage(scene);
    const float z = layout.plants[45].placement[3].z;  // through that plant's stem
    ColliderDef sphere;
    sphere.radius = 0.08f;
    sphere.path = {{0.2, glm::vec3(-3.0f, 0.25f, z)}, {3.2, glm::vec3(3.0f, 0.25f, z)}};
    scene.forces.colliders = {sphere};
    start(scene);
    std::vector<glm::vec3> rest;
    for (const SimState& st : player.stage.motion.sims) rest.push_back(segmentTipPosition(st, st.stemTip));
    std::vector<float> moved(rest.size(), 0.0f);
    float deepest = 0.0f, cpuDeepest = 0.0f;
    for (int f = 0; f < 102; ++f) {  // 3.4 s at 30 frames per second
        frame(1.0 / 30.0, 1 << 20);
        if (f % 3 != 0) continue;
        gpu::readSimState(ctx, renderer.sim, player.stage);
        for (size_t i = 0; i < rest.size(); ++i) {
            const SimState& st = player.stage.motion.sims[i];
            moved[i] = std::max(moved[i], glm::length(segmentTipPosition(st, st.stemTip) - rest[i]));
            deepest = std::max(deepest, player.stage.motion.forces.plants[i].maxPenetrationAfter);
            cpuDeepest = std::max(cpuDeepest, reference.motion.forces.plants[i].maxPenetrationAfter);
        }
    }
    EXPECT_NEAR(deepest, cpuDeepest, kContactTipTolerance);
    EXPECT_LE(deepest, 0.005f);
    int parted = 0, still = 0;
    for (size_t i = 0; i < rest.size(); ++i) {
        const float off = std::fabs(player.stage.plants[i].placement[3].z - z);
        const float reach = player.stage.variants[player.stage.plants[i].variant].reach *
                            glm::length(glm::vec3(player.stage.plants[i].placement[0]));
        if (off < 0.5f * sphere.radius) {
            EXPECT_GT(moved[i], 0.03f) << "plant " << i;
            ++parted;
        } else if (off > sphere.radius + reach) {
            EXPECT_EQ(moved[i], 0.0f) << "plant " << i;
            ++still;
        }
    }
    EXPECT_GE(parted, 1);
    EXPECT_GE(still, 30);
}

TEST_F(SimCompute, NoDriftOverSixHundredSeconds) {
    Scene scene = computeScene(1);
    scene.wind.cutAt = 400.0;
    scene.segments = 6;  // a shorter chain keeps 72,000 steps on both paths quick
    start(scene);
    float worst = 0.0f;
    // Frames of 2 s, 240 steps at the default dt (239 when the accumulator falls short): a frame
    // of many steps is as many dispatches (shaders/sim.comp), compared every 50 s.
    for (int f = 0; player.stage.motion.time < 600.0; ++f) {
        frame(2.0, 240);
        if (f % 25 == 0) worst = std::max(worst, tipDifference());
    }
    worst = std::max(worst, tipDifference());
    EXPECT_EQ(player.stage.motion.steps, reference.motion.steps);
    EXPECT_LE(worst, kTipTolerance);
}

TEST_F(SimCompute, SameSeedGivesTheSameBytes) {
    const Scene scene = computeScene(4);
    start(scene);
    for (int f = 0; f < 60; ++f) frame(1.0 / 30.0, 1 << 20);
    gpu::readSimState(ctx, renderer.sim, player.stage);
    const std::vector<SimState> first = player.stage.motion.sims;
    gpu::destroyRenderer(ctx, renderer);
    frames = 0;
    start(scene);
    for (int f = 0; f < 60; ++f) frame(1.0 / 30.0, 1 << 20);
    gpu::readSimState(ctx, renderer.sim, player.stage);
    for (size_t i = 0; i < first.size(); ++i) {
        const SimState& a = first[i];
        const SimState& b = player.stage.motion.sims[i];
        ASSERT_EQ(a.worldFrame.size(), b.worldFrame.size());
        EXPECT_EQ(std::memcmp(a.worldFrame.data(), b.worldFrame.data(), a.worldFrame.size() * sizeof(glm::quat)), 0);
        EXPECT_EQ(std::memcmp(a.deflection.data(), b.deflection.data(), a.deflection.size() * sizeof(glm::vec3)), 0);
        EXPECT_EQ(a.heldWind, b.heldWind);
    }
}

// The matrices skin.vert reads are the compute pass's: the frame drawn on the compute path
// looks as the same pose drawn from the CPU's matrices.
TEST_F(SimCompute, ComputedMatricesMatchCpuMatrices) {
    start(computeScene(3));
    for (int f = 0; f < 45; ++f) frame(1.0 / 30.0, 1 << 20);
    gpu::finishFrames(ctx, renderer);
    const uint32_t last = uint32_t(frames - 1) % uint32_t(renderer.slots.size());
    const auto* gpuMatrices = static_cast<const SegmentMatrix*>(renderer.slots[last].segments.mapped);
    float worst = 0.0f;
    for (size_t s = 0; s < reference.matrices.size(); ++s)
        for (int r = 0; r < 3; ++r) worst = std::max(worst, glm::length(gpuMatrices[s].rows[r] - reference.matrices[s].rows[r]));
    EXPECT_LE(worst, kTipTolerance);
}

// frond trace --sim gpu: the same rows as the CPU trace, tips within the tolerance.
TEST_F(GpuTest, TraceOnDeviceMatchesCpuTrace) {
    Scene scene = computeScene(1);
    scene.wind.cutAt = 1.5;
    Result<app::SceneTrace> cpu = app::traceScene(scene, 3.0, "stem-mid");
    ASSERT_TRUE(cpu) << cpu.error();
    Result<app::SceneTrace> device = app::traceSceneOnDevice(ctx, scene, 3.0, "stem-mid");
    ASSERT_TRUE(device) << device.error();
    ASSERT_EQ(device->rows.size(), cpu->rows.size());
    EXPECT_EQ(device->probe, cpu->probe);
    float worst = 0.0f;
    for (size_t r = 0; r < cpu->rows.size(); ++r) {
        EXPECT_EQ(device->rows[r].t, cpu->rows[r].t);
        EXPECT_EQ(device->rows[r].wind, cpu->rows[r].wind);
        worst = std::max({worst, glm::length(device->rows[r].stemTip - cpu->rows[r].stemTip),
                          glm::length(device->rows[r].leafTip - cpu->rows[r].leafTip)});
    }
    EXPECT_LE(worst, kTipTolerance);
}

// The collider laws of tests/unit/sim_forces_test.cpp on the device: a sphere through the
// stem's middle at 0.5 and 2 m/s leaves no point of a segment more than 5 mm inside it after
// the step that met it, pushes the stem aside, and the plant is at rest a settle time after.
// (Where a sphere goes through the stem, the side each segment is turned to and the contact's
// restoration are discrete choices that rounding can flip: the device's tips then differ from
// the CPU's for a while, docs/motion-model.md, so this compares behaviour, not tips.)
TEST_F(GpuTest, SpheresOnDeviceLeaveNoSegmentMoreThan5mmInsideAndThePlantSettles) {
    Scene scene = defaultScene();
    scene.wind.vector = glm::vec3(0.0f);
    scene.wind.randomised = false;
    const PlantMesh mesh = generatePlant(scene.plant);
    const Skeleton skeleton = segmentPlant(mesh, scene.segments);
    const SimState rest = *createSim(skeleton, mesh.parts, scene.motion);
    const glm::vec3 mid = segmentTipPosition(rest, *resolveProbe(skeleton, mesh.parts, "stem-mid"));
    for (float speed : {0.5f, 2.0f}) {
        ColliderDef sphere;
        sphere.radius = 0.04f;
        // To 0.3 m past the stem, where the blades (capsules of their half-width) no longer reach it.
        sphere.path = {{0.5, mid - glm::vec3(0.2f, 0, 0)}, {0.5 + 0.5 / double(speed), mid + glm::vec3(0.3f, 0, 0)}};
        scene.forces.colliders = {sphere};
        const double seconds = sphere.path.back().t + double(settleTime(scene.motion));
        Result<app::SceneTrace> device = app::traceSceneOnDevice(ctx, scene, seconds, "");
        ASSERT_TRUE(device) << device.error();
        const std::vector<TraceRow>& rows = device->rows;
        float deepest = 0.0f, moved = 0.0f;
        for (size_t r = 1; r < rows.size(); ++r) {
            deepest = std::max(deepest, rows[r].maxPenetrationAfter);
            moved = std::max(moved, glm::length(rows[r].stemTip - rows[0].stemTip));
        }
        EXPECT_LE(deepest, 0.005f) << speed << " m/s";
        EXPECT_GT(moved, 0.05f) << speed << " m/s";
        EXPECT_LT(glm::length(rows.back().stemTip - rows[0].stemTip), 1e-3f) << speed << " m/s";
        EXPECT_EQ(rows.back().restoring + rows.back().oscillating, 0) << speed << " m/s";
    }
}

// The paper's figure scenes, each traced on the device and on the scalar path for its whole
// length: the tips agree within the tolerance at every step, and the modes the figure shows
// (restoration after a cut, oscillation) happen on the device when they happen on the CPU. With
// the equivalence above, the behaviour suites' laws (run on the CPU paths in frond_unit_tests)
// hold on the compute path.
class FigureScenesOnDevice : public GpuTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(FigureScenesOnDevice, TraceMatchesTheScalarTrace) {
    const std::filesystem::path file = std::filesystem::path(__FILE__).parent_path() / "../../scenes" / GetParam();
    Result<Scene> loaded = loadScene(file.string());
    ASSERT_TRUE(loaded) << loaded.error();
    Scene scene = *loaded;
    scene.sim = SimPath::Scalar;
    const double seconds = double(scene.render.frames) / double(scene.render.fps);
    Result<app::SceneTrace> cpu = app::traceScene(scene, seconds);
    ASSERT_TRUE(cpu) << cpu.error();
    Result<app::SceneTrace> device = app::traceSceneOnDevice(ctx, scene, seconds, "");
    ASSERT_TRUE(device) << device.error();
    ASSERT_EQ(device->rows.size(), cpu->rows.size());
    float worst = 0.0f, moved = 0.0f;  // m
    bool restoredCpu = false, restoredDevice = false, oscillatedCpu = false, oscillatedDevice = false;
    for (size_t r = 0; r < cpu->rows.size(); ++r) {
        worst = std::max({worst, glm::length(device->rows[r].stemTip - cpu->rows[r].stemTip),
                          glm::length(device->rows[r].leafTip - cpu->rows[r].leafTip)});
        restoredCpu = restoredCpu || cpu->rows[r].restoring > 0;
        restoredDevice = restoredDevice || device->rows[r].restoring > 0;
        oscillatedCpu = oscillatedCpu || cpu->rows[r].oscillating > 0;
        oscillatedDevice = oscillatedDevice || device->rows[r].oscillating > 0;
        moved = std::max({moved, glm::length(cpu->rows[r].stemTip - cpu->rows[0].stemTip),
                          glm::length(cpu->rows[r].leafTip - cpu->rows[0].leafTip)});
    }
    EXPECT_LE(worst, kTipTolerance) << GetParam();
    EXPECT_EQ(restoredDevice, restoredCpu);
    EXPECT_EQ(oscillatedDevice, oscillatedCpu);
    // In wind the plant moved (a trace that stayed at rest would match trivially); in still air
    // (Figure 2) it holds its drooped rest shape on both, which `worst` checks.
    if (glm::length(scene.wind.vector) > 0.0f || scene.wind.randomised || !scene.forces.empty()) {
        EXPECT_GT(moved, 1e-3f);
    }
    EXPECT_EQ(device->rows.back().rainHits, cpu->rows.back().rainHits);
    for (size_t r = 1; r < cpu->rows.size(); ++r) EXPECT_LE(device->rows[r].maxPenetrationAfter, 0.005f);
    for (size_t r = 0; r < cpu->rows.size(); ++r) EXPECT_EQ(device->rows[r].push, cpu->rows[r].push);
}

INSTANTIATE_TEST_SUITE_P(Scenes, FigureScenesOnDevice,
                         ::testing::Values("default.json", "figure02_droop.json", "figure11_x_wind.json",
                                           "figure12_y_wind.json", "figure13_restoration.json",
                                           "figure14_random_wind.json", "push_mid_stem.json", "rain.json",
                                           "sphere_through_plant.json"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                             std::string name = p.param;
                             name = name.substr(0, name.find('.'));
                             name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
                             return name;
                         });

// Every segment of every plant on the compute path against the scalar reference, through each
// figure and force scene for its whole length at the scene's frame rate, read back every frame:
// not only the two tips the trace shows. The tips' bound holds for every segment's tip
// (kTipTolerance, a tenth of a millimetre: under a pixel for a plant that fills a 4K frame),
// and every segment's frame points within kFrameTolerance of the reference's (docs/
// motion-model.md, "The compute path", says where both come from).
constexpr float kFrameTolerance = 1e-4f;  // rad

// The angle between two unit quaternions' rotations, accurate for small angles.
float rotationAngle(const glm::quat& a, const glm::quat& b) {
    const glm::vec4 u(a.x, a.y, a.z, a.w), v(b.x, b.y, b.z, b.w);
    const float sign = glm::dot(u, v) < 0.0f ? -1.0f : 1.0f;
    return 4.0f * std::asin(std::min(1.0f, 0.5f * glm::length(u - sign * v)));
}

class EverySegmentOnDevice : public SimCompute, public ::testing::WithParamInterface<const char*> {};

TEST_P(EverySegmentOnDevice, EverySegmentMatchesTheScalarPath) {
    const std::filesystem::path file = std::filesystem::path(__FILE__).parent_path() / "../../scenes" / GetParam();
    Result<Scene> loaded = loadScene(file.string());
    ASSERT_TRUE(loaded) << loaded.error();
    Scene scene = *loaded;
    scene.pose.kind = PoseKind::Sim;
    start(scene);
    float worstTip = 0.0f, worstFrame = 0.0f, moved = 0.0f;
    int worstSegment = -1;
    double worstTime = 0.0;
    std::vector<std::vector<glm::vec3>> rest;
    for (const SimState& st : reference.motion.sims) {
        rest.emplace_back();
        for (size_t s = 0; s < st.worldFrame.size(); ++s) rest.back().push_back(segmentTipPosition(st, int(s)));
    }
    for (int f = 0; f < std::max(scene.render.frames, 2); ++f) {
        frame(1.0 / double(scene.render.fps), 1 << 20);
        gpu::readSimState(ctx, renderer.sim, player.stage);
        for (size_t i = 0; i < reference.motion.sims.size(); ++i) {
            const SimState& a = reference.motion.sims[i];
            const SimState& b = player.stage.motion.sims[i];
            for (size_t s = 1; s < a.worldFrame.size(); ++s) {
                const glm::vec3 tip = segmentTipPosition(a, int(s));
                const float off = glm::length(tip - segmentTipPosition(b, int(s)));
                const float turn = rotationAngle(a.worldFrame[s], b.worldFrame[s]);
                moved = std::max(moved, glm::length(tip - rest[i][s]));
                if (off > worstTip || turn > worstFrame) {
                    worstSegment = int(s);
                    worstTime = reference.motion.time;
                }
                worstTip = std::max(worstTip, off);
                worstFrame = std::max(worstFrame, turn);
            }
        }
    }
    const bool contact = !scene.forces.colliders.empty();
    EXPECT_LE(worstTip, contact ? kContactTipTolerance : kTipTolerance)
        << GetParam() << ": segment " << worstSegment << " at " << worstTime << " s";
    EXPECT_LE(worstFrame, contact ? kContactFrameTolerance : kFrameTolerance)
        << GetParam() << ": segment " << worstSegment << " at " << worstTime << " s";
    std::printf("%s: worst segment tip %.3g m, frame %.3g rad (segment %d at %.3f s), moved %.3g m\n", GetParam(),
                worstTip, worstFrame, worstSegment, worstTime, moved);
    if (glm::length(scene.wind.vector) > 0.0f || scene.wind.randomised || !scene.forces.empty()) {
        EXPECT_GT(moved, 1e-3f) << "nothing moved, so nothing was compared";
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, EverySegmentOnDevice,
                         ::testing::Values("default.json", "figure02_droop.json", "figure11_x_wind.json",
                                           "figure12_y_wind.json", "figure13_restoration.json",
                                           "figure14_random_wind.json", "push_mid_stem.json", "rain.json",
                                           "sphere_through_plant.json", "sphere_through_field.json"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                             std::string name = p.param;
                             name = name.substr(0, name.find('.'));
                             name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
                             return name;
                         });

// frond export --bake --sim gpu: the same frames as the CPU's bake, every joint's rotation
// within the tolerance (a quaternion's components, so about radians / 2).
TEST_F(GpuTest, BakeOnDeviceMatchesCpuBake) {
    constexpr float kRotationTolerance = 1e-4f;
    Scene wind = computeScene(1);
    wind.wind.cutAt = 1.0;
    Scene forces = computeScene(1);  // a push on the stem and rain, in a light wind
    forces.wind.cutAt = -1.0;
    forces.forces.pushes.push_back({0.3, 1.2, glm::vec3(0.0f, 0.26f, 0.0f), glm::vec3(0.0f, 0.0f, 2.0f)});
    forces.forces.rain = {800.0f, 0.1f, 9};
    for (const Scene& scene : {wind, forces}) {
        Stage cpuStage = createStage(scene), deviceStage = createStage(scene);
        ASSERT_TRUE(startMotion(cpuStage, scene));
        ASSERT_TRUE(startMotion(deviceStage, scene));
        Result<BakedClip> cpu = app::bakeMotion(cpuStage, 2.0, 24.0);
        ASSERT_TRUE(cpu) << cpu.error();
        Result<BakedClip> device = app::bakeMotionOnDevice(ctx, deviceStage, 2.0, 24.0);
        ASSERT_TRUE(device) << device.error();
        ASSERT_EQ(device->frames, cpu->frames);
        ASSERT_EQ(device->local.size(), cpu->local.size());
        EXPECT_EQ(deviceStage.motion.steps, cpuStage.motion.steps);
        float worst = 0.0f;
        for (size_t i = 0; i < cpu->local.size(); ++i) {
            const glm::quat d = device->local[i], c = cpu->local[i];
            worst = std::max(worst, glm::length(glm::vec4(d.x - c.x, d.y - c.y, d.z - c.z, d.w - c.w)));
        }
        EXPECT_LE(worst, kRotationTolerance) << (scene.forces.empty() ? "wind" : "push and rain");
    }
}

}  // namespace
}  // namespace frond::test
