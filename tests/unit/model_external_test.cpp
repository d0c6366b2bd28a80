// The real models of ../shared/testdata/external (each with its SOURCE.txt and license) load
// with the parts a person would name. Each test prints what was made, then pins it; the
// directory missing is a failure, not a skip.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/model/model.h"

namespace frond {
namespace {

constexpr float kPositionTolerance = 1e-3f;  // metres, on bounds read back from the file

Result<ModelMesh> loadExternal(const std::string& relative) {
    std::string path = std::string(FROND_EXTERNAL_MODELS_DIR) + "/" + relative;
    EXPECT_TRUE(std::filesystem::exists(path))
        << path << " is missing: the model tests need ../shared/testdata";
    return loadModel(path, defaultModelOptions());
}

void printParts(const std::string& name, const ModelMesh& model) {
    std::printf("%s: %zu vertices, %zu triangles\n", name.c_str(), model.plant.positions.size(),
                model.plant.indices.size() / 3);
    for (size_t i = 0; i < model.plant.parts.size(); ++i) {
        const Part& p = model.plant.parts[i];
        std::printf("  [%zu] %-6s %-34s %4u vertices, parent %2d: %s\n", i, partKindName(p.kind),
                    p.name.c_str(), p.vertexCount, p.parent, model.partInfo[i].reason.c_str());
    }
}

std::vector<uint32_t> vertexCounts(const ModelMesh& model, PartKind kind) {
    std::vector<uint32_t> counts;
    for (const Part& p : model.plant.parts)
        if (p.kind == kind) counts.push_back(p.vertexCount);
    return counts;
}

int indexOfKind(const ModelMesh& model, PartKind kind) {
    for (size_t i = 0; i < model.plant.parts.size(); ++i)
        if (model.plant.parts[i].kind == kind) return static_cast<int>(i);
    return -1;
}

TEST(ModelExternal, FlowerIsOneStemHoldingPetalsSepalsAndCentre) {
    Result<ModelMesh> m = loadExternal("google_poly_flower/Flower.glb");
    ASSERT_TRUE(m) << m.error();
    printParts("Flower.glb", *m);
    EXPECT_EQ(m->plant.positions.size(), 279u + 89u + 73u);  // its three primitives, once
    EXPECT_EQ(vertexCounts(*m, PartKind::Stem), (std::vector<uint32_t>{48}));
    EXPECT_EQ(vertexCounts(*m, PartKind::Leaf),
              (std::vector<uint32_t>{279, 41, 73}));  // petals, sepals, centre
    EXPECT_TRUE(vertexCounts(*m, PartKind::Static).empty());
    int stem = indexOfKind(*m, PartKind::Stem);
    for (const Part& p : m->plant.parts) {
        if (p.kind == PartKind::Leaf) { EXPECT_EQ(p.parent, stem) << p.name; }
    }
    // The node's scale (0.0097) is applied: about 2.6 m tall.
    EXPECT_NEAR(m->boundsMax.y, 264.993f * 0.009726f, kPositionTolerance);
}

TEST(ModelExternal, GrassIsNineBladesAnchoredAtTheGround) {
    Result<ModelMesh> m = loadExternal("kenney_grass/grass.glb");
    ASSERT_TRUE(m) << m.error();
    printParts("grass.glb", *m);
    EXPECT_EQ(m->plant.positions.size(),
              264u);  // node 1 is listed by the scene and a child of node 0: drawn once
    EXPECT_EQ(vertexCounts(*m, PartKind::Leaf), (std::vector<uint32_t>{40, 40, 24, 24, 40, 24, 24, 24, 24}));
    EXPECT_TRUE(vertexCounts(*m, PartKind::Stem).empty());
    for (const Part& p : m->plant.parts) {
        EXPECT_EQ(p.parent, -1) << p.name;
        EXPECT_NEAR(p.axisStart.y, m->boundsMin.y, kPositionTolerance) << p.name;
    }
    EXPECT_NEAR(m->boundsMin.y, -0.05f, kPositionTolerance);  // node 1's translation
}

TEST(ModelExternal, TreeIsATrunkHoldingLeafClusters) {
    Result<ModelMesh> m = loadExternal("kenney_tree_detailed_fall/tree_detailed_fall.glb");
    ASSERT_TRUE(m) << m.error();
    printParts("tree_detailed_fall.glb", *m);
    EXPECT_EQ(m->plant.positions.size(), 758u);  // three primitives share one vertex accessor
    EXPECT_EQ(vertexCounts(*m, PartKind::Stem), (std::vector<uint32_t>{226}));  // woodBirch
    EXPECT_EQ(vertexCounts(*m, PartKind::Leaf),
              (std::vector<uint32_t>{100, 326, 100, 6}));  // leafsFall x3, _defaultMat
    int trunk = indexOfKind(*m, PartKind::Stem);
    for (const Part& p : m->plant.parts) {
        if (p.kind == PartKind::Leaf) { EXPECT_EQ(p.parent, trunk) << p.name; }
    }
    const Part& stem = m->plant.parts[size_t(trunk)];
    EXPECT_NEAR(stem.axisStart.y, -0.05f, kPositionTolerance);
    EXPECT_GT(stem.axisEnd.y, 0.8f);
}

TEST(ModelExternal, EveryModelSegmentsIntoAValidSkeleton) {
    for (const char* f : {"google_poly_flower/Flower.glb", "kenney_grass/grass.glb",
                          "kenney_tree_detailed_fall/tree_detailed_fall.glb"}) {
        Result<ModelMesh> m = loadExternal(f);
        ASSERT_TRUE(m) << m.error();
        constexpr int kSegments = 5;
        Skeleton skeleton = segmentPlant(m->plant, kSegments);
        for (size_t s = 1; s < skeleton.segments.size(); ++s) {
            EXPECT_LT(skeleton.segments[s].parent, static_cast<int>(s)) << f;
            EXPECT_GT(skeleton.segments[s].length, 0.0f) << f;
        }
    }
}

}  // namespace
}  // namespace frond
