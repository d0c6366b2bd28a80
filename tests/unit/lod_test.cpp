// Levels of detail (engine/plant/lod.h): fewer triangles level by level over the same vertices,
// each part within its own vertices and still one piece, for the generated plant and glTF models.
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/model/model.h"
#include "engine/plant/lod.h"
#include "engine/lsys/grow.h"

namespace frond {
namespace {

// Connected pieces of a triangle list (triangles sharing a vertex are one piece).
int pieces(const uint32_t* indices, size_t count) {
    std::vector<uint32_t> vertices(indices, indices + count);
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    std::vector<size_t> root(vertices.size());
    std::iota(root.begin(), root.end(), 0);
    auto slot = [&](uint32_t v) { return size_t(std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin()); };
    auto find = [&](size_t a) {
        while (root[a] != a) a = root[a] = root[root[a]];
        return a;
    };
    for (size_t t = 0; t + 2 < count; t += 3)
        for (int k = 1; k < 3; ++k) root[find(slot(indices[t + size_t(k)]))] = find(slot(indices[t]));
    int n = 0;
    for (size_t a = 0; a < root.size(); ++a) n += find(a) == a;
    return n;
}

size_t triangles(const MeshLod& lod) { return lod.indices.size() / 3; }

std::vector<MeshLod> expectValidLevels(const PlantMesh& mesh, const std::string& name) {
    const std::vector<MeshLod> levels = buildLods(mesh);
    EXPECT_EQ(levels.size(), size_t(kLodLevels)) << name;
    if (levels.size() != size_t(kLodLevels)) return levels;
    EXPECT_EQ(levels[0].indices, mesh.indices) << name << ": level 0 is the mesh as made";
    for (int l = 0; l < kLodLevels; ++l) {
        const MeshLod& lod = levels[size_t(l)];
        EXPECT_EQ(lod.partFirstIndex.size(), mesh.parts.size());
        if (lod.partFirstIndex.size() != mesh.parts.size()) return levels;
        EXPECT_EQ(lod.indices.size() % 3, 0u);
        EXPECT_GE(lod.error, 0.0f);
        for (size_t p = 0; p < mesh.parts.size(); ++p) {
            const Part& part = mesh.parts[p];
            const uint32_t* first = lod.indices.data() + lod.partFirstIndex[p];
            const size_t count = lod.partIndexCount[p];
            EXPECT_GT(count, 0u) << name << " level " << l << " part " << p << " vanished";
            for (size_t k = 0; k < count; ++k) {
                // The part's own vertices only: each keeps its segment tag.
                EXPECT_GE(first[k], part.firstVertex) << name << " level " << l << " part " << p;
                EXPECT_LT(first[k], part.firstVertex + part.vertexCount) << name << " level " << l << " part " << p;
            }
            for (size_t t = 0; t + 2 < count; t += 3)
                EXPECT_TRUE(first[t] != first[t + 1] && first[t + 1] != first[t + 2] && first[t] != first[t + 2])
                    << name << " level " << l << " part " << p << ": a degenerate triangle";
            const uint32_t* made = mesh.indices.data() + part.firstIndex;
            EXPECT_LE(pieces(first, count), pieces(made, part.indexCount))
                << name << " level " << l << " part " << p << " broke apart";
            if (l > 0) {
                EXPECT_LE(count, levels[size_t(l) - 1].partIndexCount[p]) << name << " level " << l << " part " << p;
            }
        }
    }
    std::printf("%s: triangles per level", name.c_str());
    for (const MeshLod& lod : levels) std::printf(" %zu (%.2g mm)", triangles(lod), lod.error * 1e3);
    std::printf("\n");
    return levels;
}

TEST(Lod, GeneratedPlantLevelsHaveFewerTrianglesOverTheSameVerticesAndKeepEachPartWhole) {
    const std::vector<MeshLod> levels = expectValidLevels(generatePlant(defaultPlantDef()), "default plant");
    // The generated plant is dense enough that every level takes more away than the one before.
    for (size_t l = 1; l < levels.size(); ++l) EXPECT_LT(triangles(levels[l]), triangles(levels[l - 1])) << l;
}

// The flower is smooth-shaded: its coarsest level has fewer triangles. The kenney grass is
// low-poly with hard edges (264 vertices for 132 triangles: its blades' faces share few
// vertices), so within the levels' error budgets it may keep every triangle (it does).
TEST(Lod, ModelLevelsHaveFewerTrianglesOverTheSameVerticesAndKeepEachPartWhole) {
    for (const char* file : {"google_poly_flower/Flower.glb", "kenney_grass/grass.glb"}) {
        const std::string path = std::string(FROND_EXTERNAL_MODELS_DIR) + "/" + file;
        ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: the model tests need ../shared/testdata";
        Result<ModelMesh> model = loadModel(path, defaultModelOptions());
        ASSERT_TRUE(model) << model.error();
        const std::vector<MeshLod> levels = expectValidLevels(model->plant, file);
        if (std::string(file).find("Flower") != std::string::npos && levels.size() == size_t(kLodLevels)) {
            EXPECT_LT(triangles(levels.back()), triangles(levels[0])) << file << ": no level simplified anything";
        }
    }
}

// A grammar's grass blade holds some vertices twice at one place with one normal, where its
// pieces meet; meshoptimizer keeps each such pair as a seam. Level 3 also simplifies each part
// with them welded and keeps the fewer triangles (lod.cpp): the grass's 56 blades of 88
// triangles keep 2.7 each at level 3 (149 of 4,928), where the seams left 6.6 (371).
TEST(Lod, AGrammarsBladesCollapseAcrossTheirDoubledVerticesAtLevelThree) {
    Result<lsys::Grammar> grammar = lsys::loadGrammar(std::string(FROND_PLANTS_DIR) + "/grass.lsys");
    ASSERT_TRUE(grammar) << grammar.error();
    Result<lsys::GrownPlant> grown = lsys::growPlant(*grammar, 1, 6);
    ASSERT_TRUE(grown) << grown.error();
    const PlantMesh& mesh = grown->model.plant;
    const std::vector<MeshLod> levels = expectValidLevels(mesh, "grass.lsys");
    ASSERT_EQ(levels.size(), size_t(kLodLevels));
    const double perBlade = double(triangles(levels[3])) / double(mesh.parts.size());
    std::printf("grass: %zu parts, level 0 %zu triangles, level 3 %zu (%.1f a blade)\n", mesh.parts.size(),
                triangles(levels[0]), triangles(levels[3]), perBlade);
    EXPECT_LE(perBlade, 4.0);
    EXPECT_LT(triangles(levels[3]), triangles(levels[2]));
}

TEST(Lod, SameMeshSameLevels) {
    const PlantMesh mesh = generatePlant(defaultPlantDef());
    const std::vector<MeshLod> a = buildLods(mesh), b = buildLods(mesh);
    for (int l = 0; l < kLodLevels; ++l) EXPECT_EQ(a[size_t(l)].indices, b[size_t(l)].indices);
}

}  // namespace
}  // namespace frond
