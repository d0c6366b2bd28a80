// Wind sources (paper 5.1, 5.1.1) and rigidity profiles (2.2, Figure 2).
#include <cmath>

#include <gtest/gtest.h>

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
    auto error = validateWindDef(def);
    ASSERT_TRUE(error.has_value());
    EXPECT_NE(error->message.find("wind.randomStep"), std::string::npos) << error->message;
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

TEST(SimRigidityProfile, StemsAreStifferThanLeavesAndSoftestAlongTheNormal) {
    RigidityDef stem = defaultRigidityDef(PartKind::Stem), leaf = defaultRigidityDef(PartKind::Leaf);
    for (int i = 0; i < 3; ++i) EXPECT_GT(stem.rigidity[i], leaf.rigidity[i]);
    EXPECT_LT(stem.rigidity.y, stem.rigidity.x);
    EXPECT_LT(leaf.rigidity.y, leaf.rigidity.x);
}

}  // namespace
}  // namespace frond
