// Culling and level choice (engine/camera/view_choice.h), the CPU twins of shaders/cull.comp;
// and the every-pose sphere (poseReach) they cull with.
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/camera/camera.h"
#include "engine/camera/view_choice.h"
#include "engine/plant/plant.h"
#include "engine/skin/skin.h"

namespace frond {
namespace {

const std::array<float, kViewLevels> kErrors = {0.0f, 0.001f, 0.004f, 0.012f};  // metres

glm::mat4 frontView() {
    Camera c;
    c.target = glm::vec3(0.0f);
    c.distance = 5.0f;
    c.yaw = 0.0f;
    c.pitch = 0.0f;
    return viewProjection(c, 16.0f / 9.0f);
}

TEST(ViewChoice, SpheresInsideStraddlingAndOutside) {
    const glm::mat4 vp = frontView();
    EXPECT_TRUE(sphereInFrustum(vp, glm::vec3(0.0f), 0.1f));
    EXPECT_FALSE(sphereInFrustum(vp, glm::vec3(50.0f, 0.0f, 0.0f), 0.1f));      // far to the side
    EXPECT_TRUE(sphereInFrustum(vp, glm::vec3(50.0f, 0.0f, 0.0f), 60.0f));      // but big enough to reach in
    EXPECT_FALSE(sphereInFrustum(vp, glm::vec3(0.0f, 0.0f, 20.0f), 0.5f));      // behind the camera
    EXPECT_FALSE(sphereInFrustum(vp, glm::vec3(0.0f, 0.0f, -1000.0f), 0.5f));   // past the far plane
}

TEST(ViewChoice, FartherPlantsGetCoarserLevels) {
    const glm::mat4 vp = frontView();
    uint32_t previous = 0;
    for (float d = 0.0f; d < 80.0f; d += 0.5f) {
        const float perMetre = pixelsPerMetre(vp, 360.0f, glm::vec3(0.0f, 0.0f, -d), 0.3f);
        const uint32_t level = chooseLevel(kErrors, perMetre, kNoLevel, 1.0f);
        EXPECT_GE(level, previous) << "at " << d << " m";
        EXPECT_LE(kErrors[level] * perMetre, 1.0f) << "its error covers more than a pixel";
        previous = level;
    }
    EXPECT_EQ(previous, uint32_t(kViewLevels - 1)) << "80 m away should reach the coarsest level";
}

// A camera that drifts back and forth across a level's threshold: without hysteresis the level
// would flip every frame; with it, it changes once and stays.
TEST(ViewChoice, HysteresisKeepsALevelAcrossSmallCameraMoves) {
    const float atThreshold = 1.0f / kErrors[2];  // pixels per metre where level 2 costs one pixel
    uint32_t level = chooseLevel(kErrors, atThreshold * 1.05f, kNoLevel, 1.0f);  // just too close
    EXPECT_EQ(level, 1u);
    int changes = 0;
    for (int f = 0; f < 100; ++f) {
        const float perMetre = atThreshold * (1.0f + 0.05f * std::sin(0.3f * float(f)));
        const uint32_t next = chooseLevel(kErrors, perMetre, level, 1.0f);
        changes += next != level;
        level = next;
    }
    EXPECT_LE(changes, 1) << "the level flickered";
    // A real move away still coarsens, and a real move closer refines again.
    EXPECT_EQ(chooseLevel(kErrors, atThreshold * 0.6f, 1u, 1.0f), 2u);
    EXPECT_EQ(chooseLevel(kErrors, atThreshold * 1.2f, 2u, 1.0f), 1u);
}

TEST(ViewChoice, PoseReachHoldsAChainInEveryPose) {
    // Three segments up +Y from the anchor, 0.1 m each, and a vertex 0.05 m beside the last.
    Skeleton s;
    s.segments.resize(4);
    for (int i = 1; i < 4; ++i) {
        s.segments[size_t(i)].parent = i - 1;
        s.segments[size_t(i)].origin = glm::vec3(0.0f, 0.1f * float(i - 1), 0.0f);
        s.segments[size_t(i)].length = 0.1f;
    }
    const std::vector<glm::vec3> positions = {{0.0f, 0.0f, 0.0f}, {0.05f, 0.25f, 0.0f}};
    const std::vector<uint32_t> tags = {0, 3};
    // Chain to segment 3's origin: 0 + 0.1 + 0.1 = 0.2; then the vertex's offset from it.
    EXPECT_NEAR(poseReach(s, positions, tags), 0.2f + std::sqrt(0.05f * 0.05f + 0.05f * 0.05f), 1e-6f);
}

}  // namespace
}  // namespace frond
