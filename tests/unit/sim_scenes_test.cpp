// The paper's figure scenes (scenes/figure*.json) held to what their figures show, from their
// traces: Figure 11's stem tip goes further along +x as the x wind rises, Figure 12's leaf tips
// rise as the y wind grows, Figure 13's stem tip swings past rest after the cut, and Figure
// 14's randomised wind differs by seed and repeats for one, across processes.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "engine/sim/trace.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(__FILE__).parent_path() / "../../scenes";

Scene figureScene(const std::string& name) {
    Result<Scene> scene = loadScene((kScenes / name).string());
    EXPECT_TRUE(scene) << scene.error();
    return scene ? *scene : defaultScene();
}

double sceneSeconds(const Scene& scene) { return double(scene.render.frames) / double(scene.render.fps); }

struct SceneRun {
    PlantMesh mesh;
    Skeleton skeleton;
    std::vector<TraceRow> rows;
};

SceneRun traceScene(const Scene& scene) {
    SceneRun run;
    run.mesh = generatePlant(scene.plant);
    run.skeleton = segmentPlant(run.mesh, scene.segments);
    Result<std::vector<TraceRow>> rows = traceSim(run.skeleton, run.mesh.parts, scene.motion, scene.wind,
                                                  sceneSeconds(scene), -1, test::currentPath());
    EXPECT_TRUE(rows) << rows.error();
    if (rows) run.rows = std::move(*rows);
    return run;
}

// The row at time t (the last row at or before it).
const TraceRow& rowAt(const std::vector<TraceRow>& rows, double t) {
    size_t i = 0;
    while (i + 1 < rows.size() && rows[i + 1].t <= t) ++i;
    return rows[i];
}

class FigureScenes : public test::OnEveryCpuPath {};

TEST_P(FigureScenes, Figure11TipGoesFurtherAlongXAsTheRampRises) {
    const Scene scene = figureScene("figure11_x_wind.json");
    ASSERT_GT(scene.wind.rampSeconds, 1.0);
    const SceneRun run = traceScene(scene);
    const float rest = run.rows.front().stemTip.x;
    float previous = 0.0f;
    // After the first response time, every half second of the ramp bends it further.
    for (double t = 0.5; t <= scene.wind.rampSeconds + 1e-9; t += 0.5) {
        const float x = rowAt(run.rows, t).stemTip.x - rest;
        EXPECT_GT(x, previous) << "t " << t;
        previous = x;
    }
    EXPECT_GT(previous, 0.01f);  // m: a visible bend, not rounding
}

TEST_P(FigureScenes, Figure12LeafTipsRiseAsYGrows) {
    const Scene scene = figureScene("figure12_y_wind.json");
    ASSERT_GT(scene.wind.rampTo.y, scene.wind.vector.y);
    ASSERT_EQ(scene.wind.rampTo.x, scene.wind.vector.x);
    // Every leaf's mean height rises with the scene as it is, flutter included; leaf 0 alone
    // rises at every sample under the paper's law, without flutter, whose jitter of a few mm
    // about that rise (docs/motion-model.md, "Flutter") is larger than one half-second's rise.
    Scene still = scene;
    still.motion.flutter = 0.0f;
    const SceneRun run = traceScene(still);
    // Every leaf: step the same scene and average the leaf tips' heights.
    SimState st = *createSim(run.skeleton, run.mesh.parts, scene.motion);
    PlantStepper stepper = test::stepper(st);
    Wind wind = createWind(scene.wind);
    std::vector<int> tips;
    for (size_t p = 0; p < run.mesh.parts.size(); ++p)
        if (run.mesh.parts[p].kind == PartKind::Leaf)
            tips.push_back(run.skeleton.partFirstSegment[p] + run.skeleton.segmentsPerPart - 1);
    ASSERT_FALSE(tips.empty());
    auto meanHeight = [&] {
        double sum = 0.0;
        for (int s : tips) sum += double(segmentTipPosition(st, s).y);
        return sum / double(tips.size());
    };
    double previousMean = -1e9;
    float previousLeaf0 = -1e9f;
    int64_t step = 0;
    for (double t = 0.5; t <= scene.wind.rampSeconds + 1e-9; t += 0.5) {
        for (; stepStartTime(step, scene.motion.dt) < t - 1e-9; ++step)
            ASSERT_TRUE(stepper.step(sampleWind(wind, stepStartTime(step, scene.motion.dt)), scene.motion.dt));
        const double mean = meanHeight();
        EXPECT_GT(mean, previousMean) << "t " << t;
        previousMean = mean;
        const float leaf0 = rowAt(run.rows, t).leafTip.y;
        EXPECT_GT(leaf0, previousLeaf0) << "t " << t;
        previousLeaf0 = leaf0;
    }
}

TEST_P(FigureScenes, Figure13CrossesRestAfterTheCut) {
    const Scene scene = figureScene("figure13_restoration.json");
    ASSERT_GT(scene.wind.cutAt, 0.0);
    const SceneRun run = traceScene(scene);
    const float rest = run.rows.front().stemTip.x;
    const float atCut = rowAt(run.rows, scene.wind.cutAt).stemTip.x - rest;
    EXPECT_GT(atCut, 0.01f);  // bent downwind by the wind
    float furthestBack = 0.0f;
    for (const TraceRow& r : run.rows)
        if (r.t > scene.wind.cutAt) furthestBack = std::min(furthestBack, r.stemTip.x - rest);
    EXPECT_LT(furthestBack, -0.01f * atCut) << "the stem tip never swung past its rest";
}

// FNV-1a of Figure 14's trace with the given seed.
uint64_t figure14Hash(uint64_t seed) {
    Scene scene = figureScene("figure14_random_wind.json");
    scene.wind.seed = seed;
    return test::hashRows(traceScene(scene).rows);
}

// Run twice: here, and by itself in a fresh process (its own address layout, heap and
// statics) of this test binary, which only prints its hash (FROND_FIGURE14_CHILD set).
TEST_P(FigureScenes, Figure14RepeatsForASeedAcrossProcessesAndDiffersByIt) {
    const Scene scene = figureScene("figure14_random_wind.json");
    ASSERT_TRUE(scene.wind.randomised);
    const uint64_t here = figure14Hash(scene.wind.seed);
    if (std::getenv("FROND_FIGURE14_CHILD")) {
        std::printf("figure14-hash %llu\n", static_cast<unsigned long long>(here));
        return;
    }
    const ::testing::TestInfo* self = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string command = "FROND_FIGURE14_CHILD=1 " + std::filesystem::canonical("/proc/self/exe").string() +
                                " --gtest_filter=" + self->test_suite_name() + "." + self->name() + " 2>&1";
    FILE* child = popen(command.c_str(), "r");
    ASSERT_NE(child, nullptr);
    char line[512];
    unsigned long long there = 0;
    bool found = false;
    while (std::fgets(line, sizeof line, child))
        if (std::sscanf(line, "figure14-hash %llu", &there) == 1) found = true;
    EXPECT_EQ(pclose(child), 0);
    ASSERT_TRUE(found) << "the child printed no hash";
    EXPECT_EQ(here, uint64_t(there));
    EXPECT_NE(here, figure14Hash(scene.wind.seed + 1));
}

FROND_ON_EVERY_CPU_PATH(FigureScenes);

}  // namespace
}  // namespace frond
