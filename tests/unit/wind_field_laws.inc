// The wind field (wind.field, shaders/wind_field.h) on every path: included by
// tests/unit/sim_laws_test.cpp (scalar and batched) and tests/gpu/sim_laws_device_test.cpp (the
// compute path, where shaders/sim.comp samples the field on the device), after sim_laws.inc,
// whose SimLawsPaths fixture sets the path. The expectations come from the field's definition
// (a front's speed, its place), not from the code under test's helpers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "engine/stage/stage.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

class WindFieldLaws : public SimLawsPaths {};

// A started stage on the test's path of identical plants (one variant, unturned, unscaled, no
// flutter, whose per-plant clock would tell them apart) standing at `places` (world x, z).
Stage identicalPlantsAt(Scene scene, std::span<const glm::vec2> places) {
    scene.field.plants = int(places.size());
    scene.field.variants = 1;
    scene.field.jitter = 0.0f;
    scene.field.scaleJitter = 0.0f;
    scene.field.yawDegrees = 0.0f;
    scene.motion.flutter = 0.0f;
    scene.sim = test::currentPath();
    Stage stage = createStage(scene);
    for (size_t i = 0; i < places.size(); ++i)
        stage.plants[i].placement = glm::translate(glm::mat4(1.0f), glm::vec3(places[i].x, 0.0f, places[i].y));
    EXPECT_TRUE(startMotion(stage, scene));
    return stage;
}

// The first time (s, linear between steps) plant i's stem tip has moved downwind (+x) half way
// from its place at `from` seconds to the most it moves after.
double halfRise(const std::vector<std::vector<float>>& tipX, size_t i, double dt, double from) {
    const size_t first = size_t(from / dt);
    const float before = tipX[first][i];
    float peak = before;
    for (size_t k = first; k < tipX.size(); ++k) peak = std::max(peak, tipX[k][i]);
    const float half = before + 0.5f * (peak - before);
    for (size_t k = first + 1; k < tipX.size(); ++k) {
        if (tipX[k][i] < half) continue;
        const double share = double(half - tipX[k - 1][i]) / double(tipX[k][i] - tipX[k - 1][i]);
        return (double(k - 1) + share) * dt;
    }
    return -1.0;
}

// One gust front (strength 1.5, 3 m wide, 6 m/s) over a still field without turbulence: two
// identical plants 3 m apart along the wind, both settled in the mean wind before it comes,
// move with it 3 m / 6 m/s = 0.5 s apart. The fronts are 40 m apart, so the one at x = -20 at
// t = 0 is the only one to reach plants at x = -8 and -5 (at 2 s and 2.5 s; the plants settle
// in the mean wind within 1.5 s); the next one starts downwind of them.
TEST_P(WindFieldLaws, AGustFrontReachesAPlantDownwindLaterByDistanceOverItsSpeed) {
    Scene scene = defaultScene();
    scene.wind.vector = glm::vec3(0.4f, 0.0f, 0.0f);
    WindFieldDef& f = scene.windField;
    f.present = true;
    f.turbulence = 0.0f;
    f.gustStrength = 1.5f;
    f.gustSpeed = 6.0f;
    f.gustSpacing = 40.0f;
    f.gustWidth = 3.0f;
    const glm::vec2 places[] = {{-8.0f, 0.0f}, {-5.0f, 0.0f}};
    Stage stage = identicalPlantsAt(scene, places);
    const double dt = double(scene.motion.dt);
    std::vector<std::vector<float>> tipX;
    test::StageStepper steps(stage);
    while (stage.motion.time < 3.5) {
        ASSERT_TRUE(steps.step());
        std::vector<float> row;
        for (const SimState& sim : stage.motion.sims) row.push_back(segmentTipPosition(sim, sim.stemTip).x);
        tipX.push_back(row);
    }
    const double settled = 1.5;  // s: before the front reaches either plant, after the start
    const double arrival0 = halfRise(tipX, 0, dt, settled), arrival1 = halfRise(tipX, 1, dt, settled);
    // The front is what moved them, not the start: its leading edge reaches the first plant at
    // (-8 - 1.5 + 20) m / 6 m/s = 1.75 s.
    const double leadingEdge = (double(places[0].x) - 0.5 * double(f.gustWidth) + 0.5 * double(f.gustSpacing)) /
                               double(f.gustSpeed);
    ASSERT_GT(arrival0, leadingEdge);
    ASSERT_GT(arrival1, arrival0);
    const double expected = double(places[1].x - places[0].x) / double(f.gustSpeed);
    constexpr double kArrivalTolerance = 0.1;  // of the expected delay: issue 20's 10%
    EXPECT_NEAR(arrival1 - arrival0, expected, kArrivalTolerance * expected) << arrival0 << " and " << arrival1 << " s";
    std::printf("gust front: at the plants %.4f and %.4f s, %.4f s apart (%.4f expected)\n", arrival0, arrival1,
                arrival1 - arrival0, expected);
}

// The field on this path moves a field of plants (turbulence, gusts, a randomised mean that is
// cut) as on the scalar path: every stem and leaf tip within the compute path's tolerance
// (docs/motion-model.md, "The compute path"; the CPU paths equal it bit for bit).
TEST_P(WindFieldLaws, FieldPlantsMoveAsOnTheScalarPath) {
    constexpr float kTipTolerance = 1e-4f;  // m: as tests/gpu/sim_compute_test.cpp
    Scene scene = defaultScene();
    scene.field.plants = 6;
    scene.field.variants = 2;
    scene.wind.vector = glm::vec3(0.7f, 0.0f, 0.4f);
    scene.wind.randomised = true;
    scene.wind.cutAt = 1.5;
    scene.windField.present = true;
    scene.windField.scale = 0.4f;  // a cell about the field's spacing: each plant its own wind
    scene.windField.turbulence = 0.8f;
    scene.windField.gustSpacing = 1.5f;
    scene.windField.gustWidth = 1.0f;
    scene.sim = test::currentPath();
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    scene.sim = SimPath::Scalar;
    Stage reference = createStage(scene);
    ASSERT_TRUE(startMotion(reference, scene));
    scene.windField.present = false;  // the same field under the gust front: what the field changed
    Stage plain = createStage(scene);
    ASSERT_TRUE(startMotion(plain, scene));
    test::StageStepper steps(stage);
    float worst = 0.0f, changed = 0.0f;
    auto tips = [](const SimState& s) { return std::pair(segmentTipPosition(s, s.stemTip), segmentTipPosition(s, s.leafTip)); };
    for (int k = 0; k < 240; ++k) {
        ASSERT_TRUE(steps.step());
        ASSERT_TRUE(stepStage(reference));
        ASSERT_TRUE(stepStage(plain));
        for (size_t i = 0; i < stage.motion.sims.size(); ++i) {
            const auto [stem, leaf] = tips(stage.motion.sims[i]);
            const auto [stemRef, leafRef] = tips(reference.motion.sims[i]);
            const auto [stemPlain, leafPlain] = tips(plain.motion.sims[i]);
            worst = std::max({worst, glm::length(stem - stemRef), glm::length(leaf - leafRef)});
            changed = std::max({changed, glm::length(stemRef - stemPlain), glm::length(leafRef - leafPlain)});
        }
    }
    EXPECT_LE(worst, kTipTolerance);
    constexpr float kFieldActs = 100.0f * kTipTolerance;  // m: the field moves them far more than the paths part
    EXPECT_GT(changed, kFieldActs);
}

}  // namespace
}  // namespace frond
