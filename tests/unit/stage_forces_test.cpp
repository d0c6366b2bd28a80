// A sphere through a field of 100 plants (scenes/sphere_through_field.json's arrangement): it
// parts the plants along its path and leaves the others still, keeps every plant's segments
// within 5 mm of its surface after the step that met them, and the scalar and batched paths of
// the stage agree.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/stage/stage.h"

namespace frond {
namespace {

constexpr float kRadius = 0.08f, kHeight = 0.25f;

// The sphere runs along x at height kHeight and depth z.
Scene fieldWithSphere(SimPath path, float z) {
    Scene scene = defaultScene();
    scene.field.plants = 100;
    scene.wind.vector = glm::vec3(0.0f);
    scene.wind.randomised = false;
    scene.sim = path;
    ColliderDef sphere;
    sphere.radius = kRadius;
    sphere.path = {{0.2, glm::vec3(-3.0f, kHeight, z)}, {3.2, glm::vec3(3.0f, kHeight, z)}};  // 2 m/s
    scene.forces.colliders.push_back(sphere);
    return scene;
}

struct FieldRun {
    std::vector<float> moved;    // per plant: the stem tip's largest distance from rest (model)
    std::vector<glm::vec3> last; // per plant: the stem tip at the end
    float deepest = 0.0f;        // the deepest point inside the sphere over every step and plant
};

// The depth of a plant in the middle of the field: the sphere goes through its stem.
float middleRow() {
    const Stage stage = createStage(fieldWithSphere(SimPath::Batched, 0.0f));
    return stage.plants[45].placement[3].z;
}

FieldRun run(SimPath path, double seconds) {
    const Scene scene = fieldWithSphere(path, middleRow());
    Stage stage = createStage(scene);
    EXPECT_TRUE(startMotion(stage, scene));
    FieldRun out;
    std::vector<glm::vec3> rest;
    for (const SimState& st : stage.motion.sims) rest.push_back(segmentTipPosition(st, st.stemTip));
    out.moved.assign(rest.size(), 0.0f);
    const auto steps = int(seconds / double(scene.motion.dt));
    for (int k = 0; k < steps; ++k) {
        EXPECT_TRUE(stepStage(stage));
        for (const PlantForces& pf : stage.motion.forces.plants) out.deepest = std::max(out.deepest, pf.maxPenetration);
        if (k % 6 != 5) continue;  // the tips every twentieth of a second
        syncPlantStates(stage);
        for (size_t i = 0; i < rest.size(); ++i) {
            const SimState& st = stage.motion.sims[i];
            out.moved[i] = std::max(out.moved[i], glm::length(segmentTipPosition(st, st.stemTip) - rest[i]));
        }
    }
    syncPlantStates(stage);
    for (const SimState& st : stage.motion.sims) out.last.push_back(segmentTipPosition(st, st.stemTip));
    return out;
}

TEST(StageForces, ASphereThroughAFieldPartsThePlantsAlongItsPath) {
    const float z = middleRow();
    const Stage stage = createStage(fieldWithSphere(SimPath::Batched, z));
    const FieldRun batched = run(SimPath::Batched, 3.4);
    int parted = 0, still = 0;
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        const glm::vec3 anchor(stage.plants[i].placement[3]);
        const float scale = glm::length(glm::vec3(stage.plants[i].placement[0]));
        const float reach = stage.variants[stage.plants[i].variant].reach * scale;
        const float off = std::fabs(anchor.z - z);  // from the sphere's line, along x at depth z
        if (off < 0.5f * kRadius) {  // the stem stands in the sphere's way
            EXPECT_GT(batched.moved[i], 0.03f) << "plant " << i << " at z " << anchor.z;
            ++parted;
        } else if (off > kRadius + reach) {  // nothing of it reaches the path
            EXPECT_EQ(batched.moved[i], 0.0f) << "plant " << i << " at z " << anchor.z;
            ++still;
        }
    }
    EXPECT_GE(parted, 1);
    EXPECT_GE(still, 30);
    EXPECT_LE(batched.deepest, 0.005f);

    const FieldRun scalar = run(SimPath::Scalar, 3.4);
    EXPECT_LE(scalar.deepest, 0.005f);
    float worst = 0.0f;
    for (size_t i = 0; i < scalar.last.size(); ++i) worst = std::max(worst, glm::length(scalar.last[i] - batched.last[i]));
    EXPECT_LT(worst, 1e-4f);
}

TEST(StageForces, ComputePathRefusesForcesWithAMessage) {
    Scene scene = fieldWithSphere(SimPath::Compute, 0.0f);
    Stage stage = createStage(scene);
    Result<bool> started = startMotion(stage, scene);
    ASSERT_FALSE(started);
    EXPECT_NE(started.error().find("--sim cpu or scalar"), std::string::npos) << started.error();
}

}  // namespace
}  // namespace frond
