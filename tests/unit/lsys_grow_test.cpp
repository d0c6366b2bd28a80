// From a module string to a frond plant (engine/lsys/grow.h): stem parts along the turtle's
// axes with their parents, leaf parts from surfaces and polygons, materials and colours,
// stiffness with width, the height key, the limits, and that the run-time cut rigs the result
// so that it moves in wind and comes back to rest.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "engine/lsys/grow.h"
#include "engine/plant/plant.h"
#include "engine/sim/sim.h"
#include "tests/unit/lsys_test_strings.h"

namespace frond::lsys {
namespace {

using test::modules;

constexpr float kExact = 1e-5f;       // metres after float meshing and scaling
constexpr int kSegments = 20;         // per part, as the CLI's default
constexpr float kRestTolerance = 1e-3f;  // metres from the rest tip once the wind has stopped

Grammar grammar() {
    Grammar g;
    g.file = "test.lsys";
    g.turtle.delta = 90.0f;
    g.turtle.length = 1.0f;
    g.turtle.width = 0.1f;
    return g;
}

GrownPlant grow(const std::string& text, const Grammar& g = grammar()) {
    Result<GrownPlant> plant = growPlant(g, modules(text), kSegments);
    EXPECT_TRUE(plant) << plant.error();
    return plant ? std::move(*plant) : GrownPlant{};
}

void expectVec(glm::vec3 actual, glm::vec3 expected, float tolerance = kExact) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// A small tree: a main axis with branches two levels deep, leaves, petals and a polygon.
const char* kTree =
    "!(0.08)F[&(40)!(0.05)F[+(60)!(0.03)F~leaf(0.4)]F~leaf(0.5)]/(137.5)F"
    "[&(40)!(0.05)F[-(60)!(0.03)F~blade(0.6)]F[{.+F.-(120)F.}]]/(137.5)F~petal(0.3)~petal(0.3)";

TEST(LsysGrow, EveryAxisIsAStemPartHangingFromItsParentAlongItsPath) {
    GrownPlant plant = grow("F[+F]F");
    const std::vector<Part>& parts = plant.model.plant.parts;
    ASSERT_EQ(parts.size(), 2u);
    EXPECT_EQ(parts[0].kind, PartKind::Stem);
    EXPECT_EQ(parts[0].parent, -1);
    expectVec(parts[0].axisStart, {0, 0, 0});
    expectVec(parts[0].axisEnd, {0, 2, 0});
    ASSERT_EQ(parts[0].curve.size(), 3u);
    EXPECT_EQ(parts[1].kind, PartKind::Stem);
    EXPECT_EQ(parts[1].parent, 0);
    expectVec(parts[1].axisStart, {0, 1, 0});
    expectVec(parts[1].axisEnd, {-1, 1, 0});
    expectVec(parts[1].curve.front(), parts[1].axisStart);
    expectVec(parts[1].curve.back(), parts[1].axisEnd);
    EXPECT_EQ(plant.depth, (std::vector<int>{0, 1}));
    EXPECT_EQ(plant.modules, 6u);
}

TEST(LsysGrow, ATubeHasRadiusHalfTheWidthAndEnoughRingsToBend) {
    GrownPlant plant = grow("!(0.2)F(2)");
    const PlantMesh& mesh = plant.model.plant;
    const Part& stem = mesh.parts[0];
    // Every vertex but the tip's lies 0.1 from the Y axis; rings of 6 every 2/24 or closer.
    for (uint32_t v = stem.firstVertex; v + 1 < stem.firstVertex + stem.vertexCount; ++v) {
        glm::vec3 p = mesh.positions[v];
        EXPECT_NEAR(std::hypot(p.x, p.z), 0.1f, kExact);
    }
    EXPECT_GE((stem.vertexCount - 1) / 6, 25u);
    expectVec(mesh.positions[stem.firstVertex + stem.vertexCount - 1], {0, 2, 0});
}

TEST(LsysGrow, ATubeDoesNotTwistWhereTheTurtleRollsOnAStraightPath) {
    Grammar g = grammar();
    g.look.sides = 4;
    GrownPlant plant = grow("F/(90)F/(45)F\\(70)F", g);
    const PlantMesh& mesh = plant.model.plant;
    const Part& stem = mesh.parts[0];
    const uint32_t rings = (stem.vertexCount - 1) / 4;
    for (uint32_t ring = 1; ring < rings; ++ring) {
        for (uint32_t j = 0; j < 4; ++j) {
            glm::vec3 first = mesh.positions[stem.firstVertex + j];
            glm::vec3 here = mesh.positions[stem.firstVertex + ring * 4 + j];
            EXPECT_NEAR(here.x, first.x, kExact);
            EXPECT_NEAR(here.z, first.z, kExact);
        }
    }
}

TEST(LsysGrow, ATubeAlongAPlaneCurveKeepsItsFrameInThePlane) {
    Grammar g = grammar();
    g.look.sides = 4;
    GrownPlant plant = grow("F+(30)F+(30)F+(30)F", g);
    const PlantMesh& mesh = plant.model.plant;
    const Part& stem = mesh.parts[0];
    // Rotation-minimising frames on a curve in the XY plane: two vertices of every ring stay in
    // the plane and two stand off it by the radius (or more at a mitred turn).
    const uint32_t rings = (stem.vertexCount - 1) / 4;
    for (uint32_t ring = 0; ring < rings; ++ring) {
        const glm::vec3* v = &mesh.positions[stem.firstVertex + ring * 4];
        EXPECT_NEAR(v[0].z, 0.0f, kExact);
        EXPECT_NEAR(v[2].z, 0.0f, kExact);
        EXPECT_GE(std::fabs(v[1].z), 0.05f - kExact);
        EXPECT_NEAR(v[1].z, -v[3].z, kExact);
    }
}

TEST(LsysGrow, SurfacesAndPolygonsBecomeLeafPartsOfTheAxisTheyGrowFrom) {
    GrownPlant plant = grow("F[+F~leaf]F[{.+F.+F.}]~blade");
    const std::vector<Part>& parts = plant.model.plant.parts;
    ASSERT_EQ(parts.size(), 5u);  // two axes, two surfaces, one polygon
    EXPECT_EQ(parts[2].kind, PartKind::Leaf);
    EXPECT_EQ(parts[2].parent, 1);
    expectVec(parts[2].axisStart, {-1, 1, 0});
    EXPECT_EQ(plant.model.partInfo[2].reason, "grammar: ~leaf on axis 1, depth 2");
    EXPECT_EQ(parts[3].parent, 0);
    EXPECT_EQ(plant.model.partInfo[3].reason, "grammar: ~blade on axis 0, depth 1");
    EXPECT_EQ(parts[4].kind, PartKind::Leaf);
    EXPECT_EQ(parts[4].parent, 0);
    EXPECT_TRUE(parts[4].curve.empty());
    EXPECT_EQ(plant.model.partInfo[4].reason, "grammar: polygon on axis 0, depth 1");
    EXPECT_EQ(plant.depth, (std::vector<int>{0, 1, 2, 1, 1}));
}

TEST(LsysGrow, ALeafsMidribCurlsTowardMinusUpAsACircularArc) {
    GrownPlant plant = grow("~leaf(1,0.4,90)");
    const Part& leaf = plant.model.plant.parts[0];
    // Heading +Y, up +Z: a quarter circle of radius 2/pi ends at (0, 2/pi, -2/pi).
    const float r = 2.0f / 3.14159265f;
    expectVec(leaf.axisStart, {0, 0, 0});
    expectVec(leaf.axisEnd, {0, r, -r});
    expectVec(leaf.normal, {0, 0, 1});
    ASSERT_GE(leaf.curve.size(), 3u);
    for (const glm::vec3& p : leaf.curve) EXPECT_NEAR(glm::length(p - glm::vec3(0, 0, -r)), r, kExact);
}

TEST(LsysGrow, EveryVertexIsColouredAndEveryPartHasAMaterialOfItsColour) {
    Grammar g = grammar();
    g.look.colors = {{0.1f, 0.2f, 0.0f}, {0.0f, 0.5f, 0.0f}, {0.9f, 0.9f, 0.1f}};
    GrownPlant plant = grow("F'(2)[+F]~leaf", g);
    const ModelMesh& m = plant.model;
    ASSERT_EQ(m.materials.size(), 2u);
    EXPECT_EQ(m.materials[m.partInfo[0].material].name, "color 0");
    EXPECT_EQ(m.materials[m.partInfo[1].material].name, "color 2");
    EXPECT_EQ(m.partInfo[2].material, m.partInfo[1].material);
    EXPECT_TRUE(m.materials[0].doubleSided);
    ASSERT_EQ(m.colors.size(), m.plant.positions.size());
    EXPECT_EQ(m.uvs.size(), m.plant.positions.size());
    EXPECT_EQ(m.plant.normals.size(), m.plant.positions.size());
    for (size_t p = 0; p < m.plant.parts.size(); ++p) {
        const Part& part = m.plant.parts[p];
        glm::vec3 c = g.look.colors[p == 0 ? 0 : 2];
        expectVec(part.color, c);
        for (uint32_t v = part.firstVertex; v < part.firstVertex + part.vertexCount; ++v) expectVec(glm::vec3(m.colors[v]), c);
    }
}

TEST(LsysGrow, WithoutColoursStemsLeavesAndPetalsTakeTheirOwnDefaults) {
    GrownPlant plant = grow("F~leaf~petal");
    const std::vector<Part>& parts = plant.model.plant.parts;
    ASSERT_EQ(parts.size(), 3u);
    EXPECT_EQ(plant.model.materials.size(), 3u);
    EXPECT_GT(parts[1].color.g, parts[1].color.r);  // leaves green
    EXPECT_GT(parts[2].color.r, parts[1].color.r);  // petals paler
    EXPECT_NE(parts[0].color, parts[1].color);
}

TEST(LsysGrow, StiffnessGrowsWithTheSquareOfTheWidthUpToTheCap) {
    Grammar g = grammar();
    g.look.stiffness = 2.0f;
    g.look.leafStiffness = 0.5f;
    GrownPlant plant = grow("!(1)F[+!(0.1)F][-!(0.2)F][&!(0.3)F~leaf]", g);
    const std::vector<Part>& parts = plant.model.plant.parts;
    ASSERT_EQ(parts.size(), 5u);
    EXPECT_NEAR(parts[1].stiffness, 2.0f * 1.0f, kExact);   // the thinnest: w / w_ref = 1
    EXPECT_NEAR(parts[2].stiffness, 2.0f * 4.0f, kExact);   // twice as wide
    EXPECT_NEAR(parts[3].stiffness, 2.0f * 9.0f, kExact);
    EXPECT_NEAR(parts[0].stiffness, 2.0f * 16.0f, kExact);  // ten times: capped at 16
    EXPECT_NEAR(parts[4].stiffness, 2.0f * 0.5f, kExact);   // a leaf: stiffness x leaf-stiffness
}

TEST(LsysGrow, TheHeightKeyScalesThePlantAboutItsRoot) {
    Grammar g = grammar();
    g.turtle.height = 0.5f;
    GrownPlant plant = grow("F[+F~leaf]F", g);
    const ModelMesh& m = plant.model;
    EXPECT_NEAR(m.boundsMax.y - m.boundsMin.y, 0.5f, kExact);
    expectVec(m.plant.parts[0].axisStart, {0, 0, 0});
    // The mesh before scaling is 2 units tall (the tip of the main axis): everything halves...
    const float k = 0.25f;
    expectVec(m.plant.parts[0].axisEnd, {0, 2 * k, 0});
    expectVec(m.plant.parts[1].axisEnd, {-1 * k, 1 * k, 0});
    expectVec(m.plant.parts[1].curve.back(), m.plant.parts[1].axisEnd);
    // ...widths included: the main tube's radius 0.05 becomes 0.0125.
    glm::vec3 base = m.plant.positions[m.plant.parts[0].firstVertex];
    EXPECT_NEAR(std::hypot(base.x, base.z), 0.05f * k, kExact);
}

TEST(LsysGrow, EveryStemAndLeafPartGetsSegments) {
    GrownPlant plant = grow(kTree);
    const PlantMesh& mesh = plant.model.plant;
    ASSERT_GT(mesh.parts.size(), 8u);
    Skeleton skeleton = segmentPlant(mesh, kSegments);
    for (size_t p = 0; p < mesh.parts.size(); ++p) {
        EXPECT_GE(skeleton.partFirstSegment[p], 0) << mesh.parts[p].name;
    }
    EXPECT_EQ(skeleton.segments.size(), 1 + mesh.parts.size() * kSegments);
}

TEST(LsysGrow, EveryVertexIsTaggedToASegmentOfItsOwnPart) {
    GrownPlant plant = grow(kTree);
    const PlantMesh& mesh = plant.model.plant;
    Skeleton skeleton = segmentPlant(mesh, kSegments);
    std::vector<uint32_t> tags;
    tagVertices(mesh, skeleton, tags);
    size_t wrong = 0;
    for (size_t p = 0; p < mesh.parts.size(); ++p) {
        const Part& part = mesh.parts[p];
        for (uint32_t v = part.firstVertex; v < part.firstVertex + part.vertexCount; ++v) {
            if (skeleton.segments[tags[v]].part != static_cast<int>(p)) ++wrong;
        }
    }
    EXPECT_EQ(wrong, 0u);
    EXPECT_EQ(mesh.positions.size(), mesh.parts.back().firstVertex + mesh.parts.back().vertexCount);
}

TEST(LsysGrow, ThePlantMovesInWindAndComesBackToRest) {
    Grammar g = grammar();
    g.turtle.height = 0.4f;
    GrownPlant plant = grow(kTree, g);
    Skeleton skeleton = segmentPlant(plant.model.plant, kSegments);
    SimDef def = defaultSimDef();
    Result<SimState> created = createSim(skeleton, plant.model.plant.parts, def);
    ASSERT_TRUE(created) << created.error();
    SimState state = std::move(*created);
    // The tip of the main axis: its last segment.
    int tip = skeleton.partFirstSegment[0] + kSegments - 1;
    glm::vec3 rest = segmentTipPosition(state, tip);
    const int windSteps = static_cast<int>(2.0f / def.dt);
    for (int i = 0; i < windSteps; ++i) ASSERT_TRUE(stepSim(state, glm::vec3(1.5f, 0, 0), def.dt));
    float moved = glm::length(segmentTipPosition(state, tip) - rest);
    EXPECT_GT(moved, 10.0f * kRestTolerance);
    const int calmSteps = static_cast<int>((settleTime(def) + 1.0f) / def.dt);
    for (int i = 0; i < calmSteps; ++i) ASSERT_TRUE(stepSim(state, glm::vec3(0.0f), def.dt));
    EXPECT_NEAR(glm::length(segmentTipPosition(state, tip) - rest), 0.0f, kRestTolerance);
}

TEST(LsysGrow, TooManySegmentsIsAnErrorNamingTheCountsAndTheLimit) {
    GrowLimits limits;
    limits.maxSegments = 100;
    Result<GrownPlant> plant = growPlant(grammar(), modules("F[+F][-F][&F][^F][/F]"), kSegments, limits);
    ASSERT_FALSE(plant);
    EXPECT_EQ(plant.error(),
              "test.lsys: the plant has 6 stem and leaf parts: 120 segments at 20 per part, more than the limit "
              "of 100 (fewer derivation steps, or --segments)");
}

TEST(LsysGrow, TooManyVerticesIsAnErrorBeforeTheMeshIsBuilt) {
    GrowLimits limits;
    limits.maxVertices = 1000;
    Result<GrownPlant> plant = growPlant(grammar(), modules(test::repeated("[+F]", 10)), kSegments, limits);
    ASSERT_FALSE(plant);
    EXPECT_NE(plant.error().find("test.lsys: the plant has "), std::string::npos) << plant.error();
    EXPECT_NE(plant.error().find("vertices, more than the limit of 1000"), std::string::npos) << plant.error();
}

TEST(LsysGrow, AStringPastTheVertexLimitIsRefusedWhileTheTurtleCounts) {
    GrowLimits limits;
    limits.maxVertices = 10;
    Result<GrownPlant> plant = growPlant(grammar(), modules(test::repeated("F", 20)), kSegments, limits);
    ASSERT_FALSE(plant);
    EXPECT_EQ(plant.error(),
              "test.lsys: the plant has at least 21 vertices, more than the limit of 10 (fewer derivation steps)");
}

TEST(LsysGrow, APlantOfNonFiniteSizeIsAnError) {
    Result<GrownPlant> plant = growPlant(grammar(), modules("F(3e38)F(3e38)"), kSegments);
    ASSERT_FALSE(plant);
    EXPECT_EQ(plant.error(), "test.lsys: the plant's size is not a finite number (a step, width or surface too large)");
}

// A plant whose size is finite but whose squared lengths are not (1e20 squared overflows a
// float) is refused too, before the mesher or the cut divide by an infinite length.
TEST(LsysGrow, APlantTooLargeToMeasureIsAnError) {
    Result<GrownPlant> plant = growPlant(grammar(), modules("F(1e20)"), kSegments);
    ASSERT_FALSE(plant);
    EXPECT_EQ(plant.error(), "test.lsys: the plant's size is not a finite number (a step, width or surface too large)");
}

TEST(LsysGrow, AStringThatDrawsNothingIsAnError) {
    Result<GrownPlant> plant = growPlant(grammar(), modules("A+f[B]"), kSegments);
    ASSERT_FALSE(plant);
    EXPECT_EQ(plant.error(), "test.lsys: the derived string draws nothing (no F, surface or polygon)");
}

TEST(LsysGrow, TurtleErrorsComeBackNamingTheFile) {
    Result<GrownPlant> plant = growPlant(grammar(), modules("F]"), kSegments);
    ASSERT_FALSE(plant);
    EXPECT_EQ(plant.error().rfind("test.lsys: module 1", 0), 0u) << plant.error();
}

// A plant of about 10,000 segments (500 parts at 20): a main axis with 100 branches of two
// F's each carrying a leaf, a sub-branch and its leaf... timed, not asserted (issue 19's aim:
// derive + mesh + cut in 50 ms on one core; the meshing share should be a few ms).
TEST(LsysGrow, TimesMeshingAndCuttingAPlantOf10000Segments) {
    std::string text = "!(0.05)";
    for (int i = 0; i < 100; ++i) text += "F[&(50)!(0.02)F~leaf(0.3)F[+(40)!(0.01)FF~leaf(0.2)]~leaf(0.3)]/(137.5)";
    ModuleString string = modules(text);
    Result<GrownPlant> plant = growPlant(grammar(), string, kSegments);
    ASSERT_TRUE(plant) << plant.error();
    size_t parts = plant->model.plant.parts.size();
    EXPECT_EQ(parts, 501u);
    double best = 1e9, bestCut = 1e9;
    for (int run = 0; run < 5; ++run) {
        Result<GrownPlant> again = growPlant(grammar(), string, kSegments);
        best = std::min(best, again->meshMs);
        auto start = std::chrono::steady_clock::now();
        Skeleton skeleton = segmentPlant(again->model.plant, kSegments);
        std::vector<uint32_t> tags;
        tagVertices(again->model.plant, skeleton, tags);
        bestCut = std::min(bestCut, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    std::printf("[ timing   ] %zu parts, %zu segments, %zu vertices: turtle + mesh %.2f ms, cut + tag %.2f ms\n", parts,
                parts * kSegments, plant->model.plant.positions.size(), best, bestCut);
}

}  // namespace
}  // namespace frond::lsys
