// A camera path (scene key camera.path, issue 20 part 6): the camera passes through every key
// at its time, holds the ends, moves without a jump, and a path the renderer cannot follow is
// refused by name when the scene is read.
#include <gtest/gtest.h>

#include "engine/camera/camera.h"
#include "engine/scene/scene.h"

namespace frond {
namespace {

const std::vector<CameraKey> kPath = {{0.0, {4, 1, 0}, {0, 0, 0}}, {1.0, {0, 2, 4}, {0, 0.2f, 0}},
                                      {3.0, {-4, 1, 0}, {1, 0, 0}}, {4.0, {0, 3, -4}, {0, 0, 0}}};
constexpr float kFar = 100.0f;

TEST(CameraPath, TheCameraPassesThroughEveryKeyAtItsTime) {
    for (const CameraKey& key : kPath) {
        const Camera c = cameraOnPath(kPath, key.t, 0.6f, kFar);
        EXPECT_NEAR(glm::distance(cameraPosition(c), key.position), 0.0f, 1e-4f) << "t = " << key.t;
        EXPECT_NEAR(glm::distance(c.target, key.target), 0.0f, 1e-5f) << "t = " << key.t;
    }
}

TEST(CameraPath, ItHoldsTheEndsAndMovesWithoutAJump) {
    EXPECT_NEAR(glm::distance(cameraPosition(cameraOnPath(kPath, -2.0, 0.6f, kFar)), kPath.front().position), 0.0f, 1e-4f);
    EXPECT_NEAR(glm::distance(cameraPosition(cameraOnPath(kPath, 9.0, 0.6f, kFar)), kPath.back().position), 0.0f, 1e-4f);
    // Steps of a millisecond move the camera by at most a few millimetres (its speed here is
    // under 10 m/s), across keys too: position and velocity are continuous.
    glm::vec3 last = cameraPosition(cameraOnPath(kPath, 0.0, 0.6f, kFar));
    float fastest = 0.0f;
    for (double t = 0.001; t <= 4.0; t += 0.001) {
        const glm::vec3 p = cameraPosition(cameraOnPath(kPath, t, 0.6f, kFar));
        fastest = std::max(fastest, glm::distance(p, last));
        last = p;
    }
    EXPECT_LT(fastest, 0.01f);
    EXPECT_GT(fastest, 0.001f);  // and it does move
}

Result<Scene> sceneWithPath(const std::string& path) {
    const std::string file = testing::TempDir() + "/camera_path.json";
    FILE* f = std::fopen(file.c_str(), "w");
    std::fprintf(f, "{ \"camera\": { \"path\": %s } }", path.c_str());
    std::fclose(f);
    return loadScene(file);
}

TEST(CameraPath, APathTheRendererCannotFollowIsRefusedByName) {
    Result<Scene> one = sceneWithPath(R"([{"t": 0, "position": [1, 1, 1], "target": [0, 0, 0]}])");
    ASSERT_FALSE(one);
    EXPECT_NE(one.error().find("camera.path: expected a list of at least 2 keys"), std::string::npos) << one.error();
    Result<Scene> backwards = sceneWithPath(
        R"([{"t": 1, "position": [1, 1, 1], "target": [0, 0, 0]}, {"t": 1, "position": [2, 1, 1], "target": [0, 0, 0]}])");
    ASSERT_FALSE(backwards);
    EXPECT_NE(backwards.error().find("camera.path[1].t: must be after the key before it"), std::string::npos) << backwards.error();
    Result<Scene> blind = sceneWithPath(
        R"([{"t": 0, "position": [1, 1, 1], "target": [1, 1, 1]}, {"t": 1, "position": [2, 1, 1], "target": [0, 0, 0]}])");
    ASSERT_FALSE(blind);
    EXPECT_NE(blind.error().find("camera.path[0].target: must be at least 1 mm from the position"), std::string::npos);
    Result<Scene> good = sceneWithPath(
        R"([{"t": 0, "position": [1, 1, 1], "target": [0, 0, 0]}, {"t": 2, "position": [2, 1, 1], "target": [0, 0, 0]}])");
    ASSERT_TRUE(good) << good.error();
    ASSERT_EQ(good->camera.path.size(), 2u);
    EXPECT_EQ(good->camera.path[1].t, 2.0);
}

}  // namespace
}  // namespace frond
