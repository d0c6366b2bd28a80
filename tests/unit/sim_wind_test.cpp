// Wind sources (paper 5.1, 5.1.1) and rigidity profiles (2.2, Figure 2).
#include <cmath>

#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "engine/sim/rigidity.h"
#include "engine/sim/wind.h"

namespace frond {
namespace {

constexpr float kExact = 0.0f;

TEST(WindSource, ConstantWindIsTheUserVector) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(0.5f, 0.3f, -0.2f);
    Wind wind = createWind(def);
    for (double t : {0.0, 0.4, 10.0}) EXPECT_EQ(sampleWind(wind, t), def.vector);
}

TEST(WindSource, CutWindIsZeroFromTheCutTime) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(1.0f, 0.0f, 0.0f);
    def.randomised = true;
    def.cutAt = 1.5;
    Wind wind = createWind(def);
    EXPECT_GT(glm::length(sampleWind(wind, 1.49)), 0.0f);
    EXPECT_EQ(sampleWind(wind, 1.5), glm::vec3(0.0f));
    EXPECT_EQ(sampleWind(wind, 30.0), glm::vec3(0.0f));
}

TEST(WindSource, RandomWindTakesSmallStepsWithinItsRange) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(0.5f, 0.0f, 0.2f);
    def.randomised = true;
    Wind wind = createWind(def);
    glm::vec3 previous = sampleWind(wind, 0.0);
    float spread = 0.0f;
    for (int tick = 1; tick <= 20000; ++tick) {
        glm::vec3 w = sampleWind(wind, tick / static_cast<double>(def.tickRate));
        for (int i = 0; i < 3; ++i) {
            EXPECT_LE(std::fabs(w[i] - previous[i]), def.randomStep + 1e-6f);
            EXPECT_LE(std::fabs(w[i] - def.vector[i]), def.randomRange + 1e-6f);
        }
        spread = std::max(spread, glm::length(w - def.vector));
        previous = w;
    }
    EXPECT_GT(spread, def.randomStep);  // it does wander
}

TEST(WindSource, RandomWindIsTheSameForEverySampleRate) {
    WindDef def = defaultWindDef();
    def.randomised = true;
    def.seed = 3;
    Wind fine = createWind(def), coarse = createWind(def);
    for (int i = 0; i <= 2400; ++i) {
        glm::vec3 f = sampleWind(fine, i / 240.0);
        if (i % 8 == 0) {
            glm::vec3 c = sampleWind(coarse, i / 240.0);
            EXPECT_NEAR(glm::length(f - c), 0.0f, kExact);
        }
    }
}

TEST(WindSource, SeedSelectsTheSequence) {
    WindDef def = defaultWindDef();
    def.randomised = true;
    Wind a = createWind(def), b = createWind(def);
    def.seed = 2;
    Wind c = createWind(def);
    glm::vec3 wa = sampleWind(a, 5.0), wb = sampleWind(b, 5.0), wc = sampleWind(c, 5.0);
    EXPECT_EQ(wa, wb);
    EXPECT_NE(wa, wc);
}

TEST(WindSource, ValidationNamesTheField) {
    WindDef def = defaultWindDef();
    def.randomStep = -0.1f;
    Status error = validateWindDef(def);
    ASSERT_FALSE(error);
    EXPECT_NE(error.error().find("wind.randomStep"), std::string::npos) << error.error();
}

constexpr float kRampTolerance = 1e-6f;

TEST(WindRamp, MovesLinearlyFromVectorToRampToThenHolds) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(0.5f, 0.0f, 0.0f);  // the paper's Figure 11: x from 0.5 to 1.2
    def.rampTo = glm::vec3(1.2f, 0.0f, 0.0f);
    def.rampSeconds = 4.0;
    Wind wind = createWind(def);
    EXPECT_EQ(sampleWind(wind, 0.0), def.vector);
    EXPECT_NEAR(sampleWind(wind, 1.0).x, 0.675f, kRampTolerance);
    EXPECT_NEAR(sampleWind(wind, 2.0).x, 0.85f, kRampTolerance);
    EXPECT_EQ(sampleWind(wind, 4.0), def.rampTo);
    EXPECT_EQ(sampleWind(wind, 100.0), def.rampTo);
}

TEST(WindRamp, KeepsTheOtherComponentsConstant) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(0.4f, 0.3f, 0.1f);  // the paper's Figure 12: y from 0.3 to 0.6
    def.rampTo = glm::vec3(0.4f, 0.6f, 0.1f);
    def.rampSeconds = 3.0;
    Wind wind = createWind(def);
    float previousY = 0.0f;
    for (int i = 0; i <= 40; ++i) {
        glm::vec3 w = sampleWind(wind, i * 0.1);
        EXPECT_NEAR(w.x, 0.4f, kRampTolerance);
        EXPECT_NEAR(w.z, 0.1f, kRampTolerance);
        EXPECT_GE(w.y, previousY);
        previousY = w.y;
    }
    EXPECT_EQ(previousY, 0.6f);
}

TEST(WindRamp, ZeroRampSecondsIgnoresRampTo) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(0.7f, 0.0f, 0.0f);
    def.rampTo = glm::vec3(5.0f, 5.0f, 5.0f);
    Wind wind = createWind(def);
    EXPECT_EQ(sampleWind(wind, 10.0), def.vector);
}

TEST(WindRamp, CutStillZeroesARampedWind) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(0.5f, 0.0f, 0.0f);
    def.rampTo = glm::vec3(1.2f, 0.0f, 0.0f);
    def.rampSeconds = 4.0;
    def.cutAt = 2.0;
    Wind wind = createWind(def);
    EXPECT_GT(sampleWind(wind, 1.9).x, 0.5f);
    EXPECT_EQ(sampleWind(wind, 2.0), glm::vec3(0.0f));
}

TEST(WindRamp, RandomWalkRidesOnTheRampedBase) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(0.5f, 0.0f, 0.0f);
    def.rampTo = glm::vec3(1.5f, 0.0f, 0.0f);
    def.rampSeconds = 10.0;
    def.randomised = true;
    WindDef flat = def;
    flat.rampSeconds = 0.0;
    Wind ramped = createWind(def), walk = createWind(flat);
    for (int i = 0; i <= 200; ++i) {
        double t = i * 0.05;
        glm::vec3 offset = sampleWind(ramped, t) - sampleWind(walk, t);
        EXPECT_NEAR(offset.x, float(t / 10.0), kRampTolerance) << "t = " << t;
        EXPECT_NEAR(offset.y, 0.0f, kRampTolerance);
    }
}

TEST(WindRamp, ValidationRejectsABadRamp) {
    WindDef def = defaultWindDef();
    def.rampSeconds = -1.0;
    Status error = validateWindDef(def);
    ASSERT_FALSE(error);
    EXPECT_NE(error.error().find("wind.rampSeconds"), std::string::npos) << error.error();
    def = defaultWindDef();
    def.rampTo.y = std::nanf("");
    error = validateWindDef(def);
    ASSERT_FALSE(error);
    EXPECT_NE(error.error().find("wind.rampTo.y"), std::string::npos) << error.error();
}

TEST(WindRamp, SceneFileSetsTheRamp) {
    Result<Scene> scene = parseScene(
        R"({"wind": {"vector": [0.5, 0, 0], "ramp_to": [1.2, 0, 0], "ramp_seconds": 4}})", "inline");
    ASSERT_TRUE(scene) << scene.error();
    EXPECT_EQ(scene->wind.rampTo, glm::vec3(1.2f, 0.0f, 0.0f));
    EXPECT_EQ(scene->wind.rampSeconds, 4.0);
    Result<Scene> bad = parseScene(R"({"wind": {"ramp_seconds": -1}})", "inline");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().find("wind.ramp_seconds"), std::string::npos) << bad.error();
}

TEST(SimRigidityProfile, InverseDistanceIsOneOverDistance) {
    RigidityDef def;
    def.rigidity = glm::vec3(1.0f, 2.0f, 3.0f);
    def.profile = RigidityProfile::InverseDistance;
    EXPECT_NEAR(rigidityAt(def, 0.25f).y, 8.0f, 1e-5f);
    EXPECT_NEAR(rigidityAt(def, 1.0f).x, 1.0f, 1e-6f);
}

TEST(SimRigidityProfile, EveryProfileFallsOrStaysAlongThePart) {
    for (RigidityProfile profile : {RigidityProfile::InverseDistance, RigidityProfile::Linear, RigidityProfile::Constant}) {
        RigidityDef def;
        def.profile = profile;
        float previous = rigidityAt(def, 0.05f).x;
        for (float u = 0.1f; u <= 1.0f; u += 0.1f) {
            float r = rigidityAt(def, u).x;
            EXPECT_LE(r, previous) << rigidityProfileName(profile) << " at " << u;
            previous = r;
        }
        EXPECT_NEAR(rigidityAt(def, 1.0f).x, def.rigidity.x, 1e-6f) << rigidityProfileName(profile);
    }
}

TEST(SimRigidityProfile, StemsAreStifferThanLeavesRoundAndLeavesSoftestAlongTheNormal) {
    RigidityDef stem = defaultRigidityDef(PartKind::Stem), leaf = defaultRigidityDef(PartKind::Leaf);
    for (int i = 0; i < 3; ++i) EXPECT_GT(stem.rigidity[i], leaf.rigidity[i]);
    EXPECT_EQ(stem.rigidity.y, stem.rigidity.x);  // a round stem: alike across model X and Z
    EXPECT_LT(leaf.rigidity.y, leaf.rigidity.x);
}

}  // namespace
}  // namespace frond

namespace frond {
TEST(WindSource, WindCreatedLaterStartsItsWalkAtItsVector) {
    WindDef def = defaultWindDef();
    def.vector = glm::vec3(0.5f, 0.0f, 0.2f);
    def.randomised = true;
    def.randomStep = 0.05f;
    const double start = 100.0;  // 3000 ticks in
    Wind late = createWindAt(def, start);
    // At its start the wind is its vector, not wherever a walk from t = 0 would have drifted.
    const glm::vec3 first = sampleWind(late, start);
    EXPECT_NEAR(glm::length(first - def.vector), 0.0f, 1e-6f);
    // Then it walks by small steps: one tick later it has moved at most one step per component.
    const glm::vec3 next = sampleWind(late, start + 1.0 / double(def.tickRate));
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(next[i] - def.vector[i]), def.randomStep + 1e-6f);
    // And it is deterministic for the seed and the start time.
    Wind again = createWindAt(def, start);
    EXPECT_EQ(sampleWind(again, start + 0.5), sampleWind(late, start + 0.5));
}
}  // namespace frond
