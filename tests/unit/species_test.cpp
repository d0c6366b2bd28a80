// The species library (plants/*.lsys, issue 19): every species loads and grows for several
// seeds, every stem and leaf part gets segments, every vertex is tagged to a segment of its own
// part, each moves in wind and comes back to rest, and the six differ in the structure their
// names promise.
#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/lsys/grow.h"
#include "engine/sim/sim.h"

namespace frond::lsys {
namespace {

constexpr int kSegments = 20;
constexpr float kMovedAtLeast = 0.005f;  // metres: a tip in wind 1.5 for 2 s moves more
constexpr float kRestTolerance = 1e-3f;  // metres from the rest tip once the wind has stopped

std::string plantsDir() { return FROND_PLANTS_DIR; }

std::vector<std::string> speciesFiles() {
    std::vector<std::string> out;
    for (const auto& entry : std::filesystem::directory_iterator(plantsDir()))
        if (entry.path().extension() == ".lsys") out.push_back(entry.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

Result<GrownPlant> growSpecies(const std::string& name, uint32_t seed = 1) {
    Result<Grammar> grammar = loadGrammar(plantsDir() + "/" + name + ".lsys");
    if (!grammar) return Error{grammar.error()};
    return growPlant(*grammar, seed, kSegments);
}

struct Structure {
    int stems = 0, leaves = 0, deepestStem = -1;
};

Structure structureOf(const GrownPlant& plant) {
    Structure s;
    const std::vector<Part>& parts = plant.model.plant.parts;
    for (size_t p = 0; p < parts.size(); ++p) {
        if (parts[p].kind == PartKind::Stem) {
            ++s.stems;
            s.deepestStem = std::max(s.deepestStem, plant.depth[p]);
        } else if (parts[p].kind == PartKind::Leaf) {
            ++s.leaves;
        }
    }
    return s;
}

TEST(Species, TheLibraryHoldsTheSixNamedSpecies) {
    std::vector<std::string> names;
    for (const std::string& f : speciesFiles()) names.push_back(std::filesystem::path(f).stem().string());
    for (const char* wanted : {"grass", "fern", "daisy", "herb", "shrub", "wheat"})
        EXPECT_NE(std::find(names.begin(), names.end(), wanted), names.end()) << wanted;
}

TEST(Species, EverySpeciesGrowsForSixteenSeedsAndEveryPartIsCutAndTagged) {
    for (const std::string& file : speciesFiles()) {
        Result<Grammar> grammar = loadGrammar(file);
        ASSERT_TRUE(grammar) << grammar.error();
        for (uint32_t seed = 1; seed <= 16; ++seed) {
            Result<GrownPlant> plant = growPlant(*grammar, seed, kSegments);
            ASSERT_TRUE(plant) << file << " seed " << seed << ": " << plant.error();
            const PlantMesh& mesh = plant->model.plant;
            const Skeleton skeleton = segmentPlant(mesh, kSegments);
            std::vector<uint32_t> tags;
            tagVertices(mesh, skeleton, tags);
            size_t untagged = 0, uncut = 0;
            for (size_t p = 0; p < mesh.parts.size(); ++p) {
                if (mesh.parts[p].kind == PartKind::Static) continue;
                if (skeleton.partFirstSegment[p] < 0) ++uncut;
                const Part& part = mesh.parts[p];
                for (uint32_t v = part.firstVertex; v < part.firstVertex + part.vertexCount; ++v)
                    if (skeleton.segments[tags[v]].part != int(p)) ++untagged;
            }
            EXPECT_EQ(uncut, 0u) << file << " seed " << seed;
            EXPECT_EQ(untagged, 0u) << file << " seed " << seed;
        }
    }
}

// Each species' tip (the main stem's, or the first leaf's for a plant without stems) in a
// steady wind, then in still air for the model's settle time.
TEST(Species, EverySpeciesMovesInWindAndComesBackToRest) {
    for (const std::string& file : speciesFiles()) {
        Result<Grammar> grammar = loadGrammar(file);
        ASSERT_TRUE(grammar) << grammar.error();
        Result<GrownPlant> plant = growPlant(*grammar, 1, kSegments);
        ASSERT_TRUE(plant) << plant.error();
        const PlantMesh& mesh = plant->model.plant;
        const Skeleton skeleton = segmentPlant(mesh, kSegments);
        const SimDef def = defaultSimDef();
        Result<SimState> created = createSim(skeleton, mesh.parts, def);
        ASSERT_TRUE(created) << file << ": " << created.error();
        SimState state = std::move(*created);
        const int tip = skeleton.partFirstSegment[0] + kSegments - 1;
        const glm::vec3 rest = segmentTipPosition(state, tip);
        for (int i = 0; i < int(2.0f / def.dt); ++i) ASSERT_TRUE(stepSim(state, glm::vec3(1.5f, 0, 0), def.dt));
        EXPECT_GT(glm::length(segmentTipPosition(state, tip) - rest), kMovedAtLeast) << file;
        for (int i = 0; i < int((settleTime(def) + 1.0f) / def.dt); ++i)
            ASSERT_TRUE(stepSim(state, glm::vec3(0.0f), def.dt));
        EXPECT_NEAR(glm::length(segmentTipPosition(state, tip) - rest), 0.0f, kRestTolerance) << file;
    }
}

// What the names promise, in parts and branch depths.
TEST(Species, TheSpeciesDifferInStructure) {
    std::map<std::string, Structure> s;
    for (const char* name : {"grass", "fern", "daisy", "herb", "shrub", "wheat"}) {
        Result<GrownPlant> plant = growSpecies(name);
        ASSERT_TRUE(plant) << plant.error();
        s[name] = structureOf(*plant);
    }
    EXPECT_EQ(s["grass"].stems, 0) << "a tuft of blades from the root";
    EXPECT_GE(s["grass"].leaves, 20);
    EXPECT_GE(s["fern"].deepestStem, 1) << "fronds (rachis) with pinnae stems";
    EXPECT_GT(s["fern"].leaves, 4 * s["fern"].stems) << "pinnules on every pinna";
    EXPECT_GE(s["shrub"].deepestStem, 3) << "four branch levels";
    EXPECT_LE(s["daisy"].stems, 3) << "one flowering stem";
    EXPECT_GE(s["daisy"].leaves, 20) << "basal leaves and a head of petals";
    EXPECT_EQ(s["herb"].leaves % 2, 0) << "opposite leaves come in pairs";
    EXPECT_GE(s["wheat"].stems, 1);
    EXPECT_GE(s["wheat"].leaves, 10) << "blades and spikelets";
}

}  // namespace
}  // namespace frond::lsys
