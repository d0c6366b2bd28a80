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
        for (const PlantForces& pf : stage.motion.forces.plants) out.deepest = std::max(out.deepest, pf.maxPenetrationAfter);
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


}  // namespace
}  // namespace frond

namespace frond {
namespace {

// The viewer's live forces: a ray from the side through the stem's middle picks a stem segment
// there, a push added at that point as the motion runs bends the stem toward the force, and
// ending it lets the stem spring back; a sphere added live is resolved from the next step.
TEST(StageForces, LivePushFromAPickedPointAndALiveSphere) {
    Scene scene = defaultScene();
    scene.wind.vector = glm::vec3(0.0f);
    scene.wind.randomised = false;
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    Forces* forces = liveForces(stage);
    ASSERT_NE(forces, nullptr);
    const SegmentPick pick = pickSegment(*forces, glm::vec3(-1.0f, 0.265f, 0.0f), glm::vec3(1, 0, 0), 0.02f);
    ASSERT_EQ(pick.plant, 0);  // the first segment along the ray: a leaf on the plant's left
    EXPECT_NEAR(pick.point.y, 0.265f, 0.02f);
    EXPECT_NEAR(pick.point.z, 0.0f, 0.02f);
    EXPECT_LT(pick.point.x, 0.0f);
    const int seg = pick.segment;
    const SegmentPick miss = pickSegment(*forces, glm::vec3(-1.0f, 2.0f, 0.0f), glm::vec3(1, 0, 0), 0.02f);
    EXPECT_EQ(miss.plant, -1);

    syncPlantStates(stage);
    const SimState& st = stage.motion.sims[0];
    const glm::vec3 rest = segmentTipPosition(st, seg);
    const size_t push = addPush(*forces, {stage.motion.time, kMaxForceTime, pick.point, glm::vec3(0, 0, 2)});
    for (int i = 0; i < 120; ++i) ASSERT_TRUE(stepStage(stage));
    syncPlantStates(stage);
    EXPECT_GT(segmentTipPosition(stage.motion.sims[0], seg).z - rest.z, 0.01f);
    forces->def.pushes[push].t1 = stage.motion.time;
    for (int i = 0; i < int(settleTime(scene.motion) / scene.motion.dt) + 120; ++i) ASSERT_TRUE(stepStage(stage));
    syncPlantStates(stage);
    EXPECT_LT(glm::length(segmentTipPosition(stage.motion.sims[0], seg) - rest), 1e-3f);

    ColliderDef sphere;
    sphere.radius = 0.05f;
    sphere.path = {{0.0, pick.point + glm::vec3(0.0f, 0.0f, 0.03f)}};  // on the picked leaf
    addCollider(*forces, sphere);
    ASSERT_TRUE(stepStage(stage));
    EXPECT_LE(forces->plants[0].maxPenetrationAfter, 0.005f);
    EXPECT_GT(forces->plants[0].maxPenetration, 0.005f);  // it was placed 1 cm into the leaf
    syncPlantStates(stage);
    EXPECT_GT(glm::length(segmentTipPosition(stage.motion.sims[0], seg) - rest), 0.01f);
}

}  // namespace
}  // namespace frond
