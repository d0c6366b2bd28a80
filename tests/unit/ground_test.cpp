// The ground (engine/stage/ground.h, issue 20 part 1): a heightfield whose relief follows its
// keys, deterministic by seed, and plants whose roots stand on the triangles that are drawn.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "engine/model/model.h"
#include "engine/plant/plant.h"
#include "engine/stage/ground.h"
#include "engine/stage/placement.h"
#include "engine/stage/stage.h"
#include "tests/unit/offset_model.h"

namespace frond {
namespace {

GroundDef hills(uint32_t seed = 3) {
    GroundDef def;
    def.present = true;
    def.height = 0.25f;
    def.seed = seed;
    return def;
}

// The height of the drawn surface at (x, z), found the slow way: the triangle of the index list
// whose projection on the ground plane holds the point, interpolated barycentrically.
std::optional<float> meshHeight(const Ground& g, float x, float z) {
    for (size_t t = 0; t + 2 < g.indices.size(); t += 3) {
        const glm::vec3 a = g.positions[g.indices[t]], b = g.positions[g.indices[t + 1]], c = g.positions[g.indices[t + 2]];
        const float det = (b.z - c.z) * (a.x - c.x) + (c.x - b.x) * (a.z - c.z);
        const float l0 = ((b.z - c.z) * (x - c.x) + (c.x - b.x) * (z - c.z)) / det;
        const float l1 = ((c.z - a.z) * (x - c.x) + (a.x - c.x) * (z - c.z)) / det;
        const float l2 = 1.0f - l0 - l1;
        constexpr float kEdge = -1e-5f;  // a point on a shared edge belongs to both triangles
        if (l0 >= kEdge && l1 >= kEdge && l2 >= kEdge) return l0 * a.y + l1 * b.y + l2 * c.y;
    }
    return std::nullopt;
}

TEST(Ground, EveryRootStandsOnTheDrawnSurface) {
    Scene scene = defaultScene();
    scene.field.plants = 25;
    scene.ground = hills();
    const Stage stage = createStage(scene);
    ASSERT_TRUE(stage.ground.present);
    float lowest = 1e9f, highest = -1e9f;
    for (const PlantInstance& p : stage.plants) {
        const glm::vec3 root(p.placement[3]);
        const std::optional<float> surface = meshHeight(stage.ground, root.x, root.z);
        ASSERT_TRUE(surface) << "plant at " << root.x << ", " << root.z << " is off the ground";
        EXPECT_NEAR(root.y, *surface, 0.01f);  // issue 20: within 1 cm of the ground's height
        lowest = std::min(lowest, root.y);
        highest = std::max(highest, root.y);
    }
    // The relief is real where the plants stand: their roots are not all at one height.
    EXPECT_GT(highest - lowest, 0.02f);
}

TEST(Ground, TheReliefFollowsTheHeightKeyAndAFlatGroundIsFlat) {
    for (float height : {0.0f, 0.1f, 0.4f}) {
        GroundDef def = hills();
        def.height = height;
        const Ground g = createGround(def, 2.0f);
        EXPECT_GE(g.minHeight, -0.5f * height - 1e-6f);
        EXPECT_LE(g.maxHeight, 0.5f * height + 1e-6f);
        if (height == 0.0f) EXPECT_EQ(g.maxHeight - g.minHeight, 0.0f);
        else EXPECT_GT(g.maxHeight - g.minHeight, 0.3f * height);  // the noise uses much of its range
    }
}

TEST(Ground, TheSameSeedGivesTheSameGroundAndAnotherSeedAnother) {
    const Ground a = createGround(hills(3), 2.0f), b = createGround(hills(3), 2.0f), c = createGround(hills(4), 2.0f);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    size_t differ = 0;
    for (size_t i = 0; i < a.positions.size(); ++i) {
        EXPECT_EQ(a.positions[i], b.positions[i]);
        differ += a.positions[i].y != c.positions[i].y;
    }
    EXPECT_GT(differ, a.positions.size() / 2);
}

TEST(Ground, ItReachesPastTheFieldAndItsNormalsPointUp) {
    const Ground g = createGround(hills(), 2.5f);
    EXPECT_GE(0.5f * g.size, 2.5f + 1.0f);  // a margin beyond the outermost plant
    for (const glm::vec3& n : g.normals) {
        EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
        EXPECT_GT(n.y, 0.0f);
    }
    GroundDef sized = hills();
    sized.size = 7.0f;
    EXPECT_EQ(createGround(sized, 2.5f).size, 7.0f);
}

TEST(Ground, WithoutTheKeyThereIsNoGroundAndPlantsStandAtZero) {
    Scene scene = defaultScene();
    scene.field.plants = 9;
    const Stage stage = createStage(scene);
    EXPECT_FALSE(stage.ground.present);
    EXPECT_TRUE(stage.ground.indices.empty());
    for (const PlantInstance& p : stage.plants) EXPECT_EQ(p.placement[3].y, 0.0f);
    EXPECT_EQ(groundHeight(stage.ground, 0.3f, -0.2f), 0.0f);
}

// The ground moves where a plant stands, not how it moves: the stem tip's path relative to its
// root is the same on the hills as on flat ground (the wind is sampled by place in x and z).
TEST(Ground, APlantOnTheHillsMovesAsItDoesOnTheFlat) {
    Scene flat = defaultScene();
    flat.field.plants = 4;
    flat.wind.vector = glm::vec3(1.0f, 0.0f, 0.3f);
    Scene hilly = flat;
    hilly.ground = hills();
    Stage a = createStage(flat), b = createStage(hilly);
    ASSERT_TRUE(startMotion(a, flat));
    ASSERT_TRUE(startMotion(b, hilly));
    advanceStage(a, 1.0);
    advanceStage(b, 1.0);
    const float lift = b.plants[1].placement[3].y;
    EXPECT_NE(lift, 0.0f);
    // Every segment of plant 1: its matrix (placement * [R | t], rows of a 3x4) turns alike, and
    // its translation is the flat one's raised by the root's height.
    const size_t first = a.plants[1].segmentBase, count = a.variants[a.plants[1].variant].skeleton.segments.size();
    for (size_t i = first; i < first + count; ++i)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                EXPECT_NEAR(a.matrices[i].rows[r][c] + (r == 1 && c == 3 ? lift : 0.0f), b.matrices[i].rows[r][c], 1e-5f)
                    << "segment " << i - first << " row " << r << " column " << c;
}

// A model exported from a larger scene (its plant 50 m off its origin and 3 m up) stands on the
// ground by its footprint, its root, not by its origin: the root of each plant lies on the
// drawn surface, as the centred model's roots do.
TEST(Ground, AnOffsetModelStandsOnTheGroundByItsRoot) {
    Scene scene = defaultScene();
    scene.field.plants = 12;
    scene.ground = hills();
    const Stage stage = createModelStage(scene, test::offsetPlantModel(scene.plant, glm::vec3(50.0f, 3.0f, -20.0f)));
    const glm::vec4 foot(meshFootprint(stage.variants[0].mesh), 1.0f);
    float lowest = 1e9f, highest = -1e9f;
    for (const PlantInstance& p : stage.plants) {
        const glm::vec3 root(p.placement * foot);
        const std::optional<float> surface = meshHeight(stage.ground, root.x, root.z);
        ASSERT_TRUE(surface) << "a root at " << root.x << ", " << root.z << " is off the ground";
        EXPECT_NEAR(root.y, *surface, 0.01f);
        lowest = std::min(lowest, root.y);
        highest = std::max(highest, root.y);
    }
    EXPECT_GT(highest - lowest, 0.01f);
}

// A heightmap instead of the noise: tests/cli/data/ramp16.png is a 16-bit ramp from black at
// its left column to white at its right, so the ground rises linearly along +x from -height/2
// to +height/2 and is level along z.
TEST(Ground, AHeightmapGivesTheGroundItsRelief) {
    Result<Scene> scene = loadScene(std::string(FROND_CLI_DATA_DIR) + "/ramp_ground.json");
    ASSERT_TRUE(scene) << scene.error();
    ASSERT_TRUE(scene->ground.map);
    EXPECT_EQ(scene->ground.map->width, 64u);
    const Ground g = createGround(scene->ground, 1.0f);
    const float h = scene->ground.height, half = 0.5f * g.size;
    for (float x : {-0.9f, -0.3f, 0.0f, 0.45f, 0.8f})
        for (float z : {-0.7f, 0.0f, 0.6f}) {
            const float expected = h * (x * half + half) / g.size - 0.5f * h;
            EXPECT_NEAR(groundHeight(g, x * half, z * half), expected, 1e-4f) << x << ", " << z;
        }
    EXPECT_NEAR(g.minHeight, -0.5f * h, 1e-5f);
    EXPECT_NEAR(g.maxHeight, 0.5f * h, 1e-5f);
}

}  // namespace
}  // namespace frond
