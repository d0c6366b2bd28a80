// The wind field (wind.field; shaders/wind_field.h's law, engine/stage/wind_field.h): its keys,
// its continuity, its seed, and neighbours swaying alike while far plants sway apart. The gust
// front's arrival on every path is tests/unit/wind_field_laws.inc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "engine/stage/stage.h"
#include "engine/stage/wind_field.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

constexpr float kDt = 1.0f / 120.0f;  // s, the default step

WindFieldDef turbulentField() {
    WindFieldDef f;
    f.present = true;
    f.scale = 1.0f;
    f.turbulence = 1.0f;
    f.gustStrength = 0.0f;
    return f;
}

// The field's wind at `place` over a mean of 1 along +x, every step of `seconds`.
std::vector<glm::vec3> windSeries(const WindFieldDef& def, glm::vec2 place, double seconds, float dt = kDt) {
    const glm::vec3 mean(1.0f, 0.0f, 0.0f);
    const WindFieldLaw law = windFieldLaw(def, mean);
    std::vector<glm::vec3> out;
    for (int64_t k = 0; double(k) * double(dt) < seconds; ++k)
        out.push_back(sampleWindField(law, place, windFieldScroll(def, stepStartTime(k, dt)), mean));
    return out;
}

double correlation(std::span<const float> a, std::span<const float> b) {
    double ma = 0.0, mb = 0.0;
    for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
    ma /= double(a.size());
    mb /= double(b.size());
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        ab += (a[i] - ma) * (b[i] - mb);
        aa += (a[i] - ma) * (a[i] - ma);
        bb += (b[i] - mb) * (b[i] - mb);
    }
    return ab / std::sqrt(aa * bb);
}

std::vector<float> component(const std::vector<glm::vec3>& v, int c) {
    std::vector<float> out;
    for (const glm::vec3& x : v) out.push_back(x[c]);
    return out;
}

// A plant that stands still meets the pattern scrolling past: no jump from step to step. Halving
// the step halves the largest change of a continuous wind (a jump would stay as large).
TEST(WindField, ChangesContinuouslyInTime) {
    WindFieldDef def = turbulentField();
    def.gustStrength = 1.0f;
    def.gustSpacing = 3.0f;
    def.gustWidth = 1.0f;
    auto largestStep = [&](float dt) {
        const std::vector<glm::vec3> w = windSeries(def, glm::vec2(0.3f, -1.7f), 60.0, dt);
        float most = 0.0f;
        for (size_t k = 1; k < w.size(); ++k) most = std::max(most, glm::length(w[k] - w[k - 1]));
        return most;
    };
    const float coarse = largestStep(kDt), fine = largestStep(kDt / 2.0f);
    ASSERT_GT(coarse, 0.0f);
    constexpr float kContinuous = 0.6f;  // 0.5 for a smooth wind, about 1 for a jump
    EXPECT_LT(fine / coarse, kContinuous);
}

// Plants side by side along a row across the wind: the same halving law in space.
TEST(WindField, ChangesContinuouslyInSpace) {
    const WindFieldDef def = turbulentField();
    const WindFieldLaw law = windFieldLaw(def, glm::vec3(1, 0, 0));
    auto largestStep = [&](float dz) {
        float most = 0.0f;
        glm::vec3 last = sampleWindField(law, glm::vec2(0.0f, 0.0f), glm::vec2(0.0f), glm::vec3(1, 0, 0));
        for (float z = dz; z < 40.0f; z += dz) {
            const glm::vec3 w = sampleWindField(law, glm::vec2(0.0f, z), glm::vec2(0.0f), glm::vec3(1, 0, 0));
            most = std::max(most, glm::length(w - last));
            last = w;
        }
        return most;
    };
    constexpr float kContinuous = 0.6f;  // as in time
    EXPECT_LT(largestStep(0.005f) / largestStep(0.01f), kContinuous);
}

// Each horizontal component of the turbulence within turbulence x the mean's speed, nothing
// vertical; a front adds at most gusts.strength; both cover most of their range over a minute.
TEST(WindField, StaysWithinItsStatedRanges) {
    WindFieldDef def = turbulentField();
    def.turbulence = 0.4f;
    def.gustStrength = 0.8f;
    def.gustSpacing = 4.0f;
    def.gustWidth = 2.0f;
    const WindFieldLaw law = windFieldLaw(def, glm::vec3(2, 0, 0));
    float across = 0.0f, gust = 0.0f;
    for (int k = 0; k < 7200; ++k) {
        const glm::vec2 scroll = windFieldScroll(def, stepStartTime(k, kDt));
        def.gustStrength = 0.0f;  // the turbulence alone
        const glm::vec3 still = sampleWindField(windFieldLaw(def, glm::vec3(2, 0, 0)), glm::vec2(1, 2), scroll, glm::vec3(2, 0, 0));
        def.gustStrength = 0.8f;
        const glm::vec3 w = sampleWindField(law, glm::vec2(1, 2), scroll, glm::vec3(2, 0, 0));
        EXPECT_EQ(still.y, 0.0f);
        EXPECT_LE(std::abs(still.x - 2.0f), 0.4f * 2.0f);
        EXPECT_LE(std::abs(still.z), 0.4f * 2.0f);
        const float factor = w.x / still.x;  // 1 + the front
        EXPECT_GE(factor, 1.0f - 1e-6f);
        EXPECT_LE(factor, 1.0f + 0.8f + 1e-6f);
        across = std::max(across, std::abs(still.z) / 0.8f);
        gust = std::max(gust, (factor - 1.0f) / 0.8f);
    }
    EXPECT_GT(across, 0.3f);  // value noise rarely reaches its bound; a third of it in a minute
    EXPECT_GT(gust, 0.5f);    // each front's strength is at least half of gusts.strength
}

TEST(WindField, SameSeedSameWindAnotherSeedAnother) {
    WindFieldDef a = turbulentField(), b = a, c = a;
    c.seed = a.seed + 1;
    const std::vector<glm::vec3> wa = windSeries(a, glm::vec2(2, 3), 10.0), wb = windSeries(b, glm::vec2(2, 3), 10.0),
                                 wc = windSeries(c, glm::vec2(2, 3), 10.0);
    EXPECT_EQ(wa, wb);
    float apart = 0.0f;
    for (size_t k = 0; k < wa.size(); ++k) apart = std::max(apart, glm::length(wa[k] - wc[k]));
    EXPECT_GT(apart, 0.1f);  // of a mean of 1 at turbulence 1
}

// Frozen turbulence: a plant d metres downwind meets the same wind d / speed later.
TEST(WindField, APlantDownwindMeetsTheSameTurbulenceLaterByDistanceOverSpeed) {
    WindFieldDef def = turbulentField();
    def.speed = 2.0f;
    const float d = 3.0f;
    const std::vector<glm::vec3> up = windSeries(def, glm::vec2(0.0f, 0.5f), 20.0),
                                 down = windSeries(def, glm::vec2(d, 0.5f), 20.0);
    const size_t lag = size_t(std::lround(d / def.speed / kDt));  // 180 steps exactly
    float worst = 0.0f;
    for (size_t k = 0; k + lag < up.size(); ++k) worst = std::max(worst, glm::length(down[k + lag] - up[k]));
    constexpr float kScrollRounding = 1e-4f;  // the scrolls are floats of up to FROND_WIND_TILE cells
    EXPECT_LT(worst, kScrollRounding);
}

// Across the wind, the winds of two places agree the more the nearer they are: nearly the same
// a tenth of a cell apart, unrelated four cells apart (value noise shares no lattice point
// beyond two cells). Ten minutes at 1.5 m/s scroll 900 cells past: a correlation of unrelated
// winds over that many independent cells has a spread of about 1 / sqrt(900) = 0.033.
TEST(WindField, WindsCorrelateLessWithDistanceAcrossTheWind) {
    const WindFieldDef def = turbulentField();
    const std::vector<glm::vec3> at0 = windSeries(def, glm::vec2(0.0f), 600.0);
    double last = 1.0;
    for (float apart : {0.1f, 0.5f, 1.0f, 4.0f}) {
        const std::vector<glm::vec3> w = windSeries(def, glm::vec2(0.0f, apart), 600.0);
        const double r = correlation(component(at0, 0), component(w, 0));
        std::printf("wind correlation at %.1f cells: %.3f\n", double(apart), r);
        EXPECT_LT(r, last) << apart << " cells";
        last = r;
        if (apart == 0.1f) {
            EXPECT_GT(r, 0.9);
        }
        if (apart == 4.0f) {
            EXPECT_LT(std::abs(r), 5.0 * 0.033) << "five spreads of unrelated winds";
        }
    }
}

class WindFieldTips : public test::OnEveryCpuPath {};

// The stem tips of identical plants in a row across the turbulent wind, over a minute: the
// neighbour 0.1 cells away sways with the first plant, the one half a cell away less, the one
// four cells away not at all. 60 s at 1.5 m/s scroll 90 cells past, so unrelated tips
// correlate within a spread of about 1 / sqrt(90).
TEST_P(WindFieldTips, CorrelateLessWithDistance) {
    Scene scene = defaultScene();
    scene.wind.vector = glm::vec3(0.6f, 0.0f, 0.0f);
    scene.windField = turbulentField();
    scene.field.plants = 4;
    scene.field.variants = 1;
    scene.field.jitter = scene.field.scaleJitter = scene.field.yawDegrees = 0.0f;
    scene.motion.flutter = 0.0f;  // its per-plant clock would part the neighbours
    scene.sim = test::currentPath();
    Stage stage = createStage(scene);
    const float across[] = {0.0f, 0.1f, 0.5f, 4.0f};
    for (size_t i = 0; i < 4; ++i)
        stage.plants[i].placement = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, across[i]));
    ASSERT_TRUE(startMotion(stage, scene));
    std::vector<std::vector<float>> tipX(4);
    for (int k = 0; k < 7800; ++k) {
        ASSERT_TRUE(stepStage(stage));
        if (k < 600) continue;  // the first 5 s: the start, the same for all
        syncPlantStates(stage);
        for (size_t i = 0; i < 4; ++i) tipX[i].push_back(segmentTipPosition(stage.motion.sims[i], stage.motion.sims[i].stemTip).x);
    }
    const double near = correlation(tipX[0], tipX[1]), middle = correlation(tipX[0], tipX[2]),
                 far = correlation(tipX[0], tipX[3]);
    EXPECT_GT(near, 0.9);
    EXPECT_LT(middle, near);
    EXPECT_LT(std::abs(far), middle);
    EXPECT_LT(std::abs(far), 3.0 / std::sqrt(90.0)) << "three spreads of unrelated tips";
    std::printf("tip correlation: 0.1 cells %.3f, 0.5 cells %.3f, 4 cells %.3f\n", near, middle, far);
}

FROND_ON_EVERY_CPU_PATH(WindFieldTips);

// The present gust front is the field's special case: a field of no turbulence and no gusts at
// the front's speed gives every plant the wind a front of no strength gives it, bit for bit.
TEST(WindField, WithoutTurbulenceOrGustsIsTheStillFrontBitForBit) {
    Scene scene = test::fieldScene(5, glm::vec3(0.5f, 0.0f, 0.3f), true);
    scene.gust.strength = 0.0f;
    Stage front = createStage(scene);
    ASSERT_TRUE(startMotion(front, scene));
    scene.windField.present = true;
    scene.windField.turbulence = 0.0f;
    scene.windField.gustStrength = 0.0f;
    scene.windField.speed = scene.gust.speed;
    Stage field = createStage(scene);
    ASSERT_TRUE(startMotion(field, scene));
    for (int64_t k = 0; k < 600; ++k)
        for (size_t i = 0; i < 5; ++i) ASSERT_EQ(plantWind(front, i, k), plantWind(field, i, k)) << i << " " << k;
}

// The keys as the scene format gives them, and what replaces what.
TEST(WindField, ReadsItsKeys) {
    Result<Scene> s = parseScene(R"({"wind": {"field": {"scale": 3, "speed": 2, "turbulence": 0.5, "seed": 9,
                                       "gusts": {"strength": 0.7, "speed": 5, "spacing": 10, "width": 4}}}})",
                                 "t.json");
    ASSERT_TRUE(s) << s.error();
    const WindFieldDef& f = s->windField;
    EXPECT_TRUE(f.present);
    EXPECT_EQ(f.scale, 3.0f);
    EXPECT_EQ(f.speed, 2.0f);
    EXPECT_EQ(f.turbulence, 0.5f);
    EXPECT_EQ(f.seed, 9u);
    EXPECT_EQ(f.gustStrength, 0.7f);
    EXPECT_EQ(f.gustSpeed, 5.0f);
    EXPECT_EQ(f.gustSpacing, 10.0f);
    EXPECT_EQ(f.gustWidth, 4.0f);
    Result<Scene> none = parseScene(R"({"wind": {"vector": [1, 0, 0]}})", "t.json");
    ASSERT_TRUE(none);
    EXPECT_FALSE(none->windField.present);
    Result<Scene> narrow = parseScene(R"({"wind": {"field": {"gusts": {"spacing": 1}}}})", "t.json");
    ASSERT_TRUE(narrow) << narrow.error();
    EXPECT_EQ(narrow->windField.gustWidth, 1.0f);  // the default width shrinks to fit
}

TEST(WindField, RefusesBadKeysNamingThem) {
    const std::pair<const char*, const char*> cases[] = {
        {R"({"wind": {"field": {"scale": 0}}})", "wind.field.scale"},
        {R"({"wind": {"field": {"speed": -1}}})", "wind.field.speed"},
        {R"({"wind": {"field": {"turbulence": 1.5}}})", "wind.field.turbulence"},
        {R"({"wind": {"field": {"gusts": {"spacing": 0}}}})", "wind.field.gusts.spacing"},
        {R"({"wind": {"field": {"gusts": {"spacing": 2, "width": 3}}}})", "wind.field.gusts.width"},
        {R"({"wind": {"field": {"gusts": {"strength": "big"}}}})", "wind.field.gusts.strength"},
        {R"({"wind": {"field": {"scael": 1}}})", "wind.field.scael"},
        {R"({"wind": {"gust": {"strength": 0.2}, "field": {}}})", "wind.gust"},
    };
    for (const auto& [text, key] : cases) {
        Result<Scene> s = parseScene(text, "t.json");
        ASSERT_FALSE(s) << text;
        EXPECT_NE(s.error().find(std::string("t.json: ") + key), std::string::npos) << s.error();
    }
}

}  // namespace
}  // namespace frond
