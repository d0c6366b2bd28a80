#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/trace.h"
#include "engine/stage/stage.h"

namespace frond {
namespace {

Scene smallField() {
    Scene scene = defaultScene();
    scene.field.plants = 3;
    scene.wind.vector = glm::vec3(0.9f, 0.0f, 0.3f);
    scene.wind.randomised = true;
    return scene;
}

bool allFinite(const Stage& s) {
    for (const SegmentMatrix& m : s.matrices)
        for (const glm::vec4& row : m.rows)
            for (int i = 0; i < 4; ++i)
                if (!std::isfinite(row[i])) return false;
    return true;
}

TEST(Stage, ResegmentingARunningFieldRestartsItsMotionOnTheNewSkeletons) {
    const Scene scene = smallField();
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    advanceStage(stage, 0.5);
    const double before = stage.motion.time;
    ASSERT_TRUE(resegmentStage(stage, 40));
    ASSERT_TRUE(stage.motion.active);
    syncPlantStates(stage);
    for (size_t i = 0; i < stage.plants.size(); ++i)
        EXPECT_EQ(stage.motion.sims[i].local.size(),
                  stage.variants[stage.plants[i].variant].skeleton.segments.size());
    EXPECT_EQ(stage.motion.time, before);  // the clock and the wind carry on
    advanceStage(stage, 0.5);
    EXPECT_TRUE(allFinite(stage));
    EXPECT_GT(stage.motion.time, before);
}

// A plant's stem tip in world space.
glm::vec3 worldStemTip(Stage& stage, size_t plant) {
    syncPlantStates(stage);
    const SimState& sim = stage.motion.sims[plant];
    return glm::vec3(stage.plants[plant].placement * glm::vec4(segmentTipPosition(sim, sim.stemTip), 1.0f));
}

TEST(Stage, ChangingTheWindMidRunBendsThePlantsTheNewWay) {
    Scene scene = smallField();
    scene.wind.randomised = false;
    scene.wind.vector = glm::vec3(1.0f, 0.0f, 0.0f);
    scene.gust.strength = 0.0f;
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    std::vector<glm::vec3> rest;
    for (size_t i = 0; i < stage.plants.size(); ++i) rest.push_back(worldStemTip(stage, i));
    ASSERT_TRUE(advanceStage(stage, 2.0, 1 << 20));
    for (size_t i = 0; i < stage.plants.size(); ++i)
        EXPECT_GT(worldStemTip(stage, i).x - rest[i].x, 0.01f) << "plant " << i << " bends along +x";
    WindDef reversed = scene.wind;
    reversed.vector = glm::vec3(-1.0f, 0.0f, 0.0f);
    setStageWind(stage, reversed);
    ASSERT_TRUE(advanceStage(stage, 3.0, 1 << 20));
    for (size_t i = 0; i < stage.plants.size(); ++i)
        EXPECT_LT(worldStemTip(stage, i).x - rest[i].x, -0.01f) << "plant " << i << " bends along -x";
}

// Issue 9: one clock. A single plant on the stage, advanced by uneven frames, has after every
// frame exactly the tips `frond trace` (traceSim) has after as many steps, with a randomised
// wind that is cut, so that a sample time off by one step would show.
TEST(Stage, StageAndTraceGiveTheSameTipsForTheSameScene) {
    Scene scene = defaultScene();
    scene.wind.vector = glm::vec3(0.8f, 0.1f, 0.3f);
    scene.wind.randomised = true;
    scene.wind.cutAt = 1.0;
    const double seconds = 2.0;
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    const PlantVariant& v = stage.variants[0];
    Result<std::vector<TraceRow>> rows = traceSim(v.skeleton, v.mesh.parts, scene.motion, scene.wind, seconds, -1, scene.sim);
    ASSERT_TRUE(rows);
    int frames = 0;
    while (stage.motion.steps + 4 < int64_t(rows->size())) {
        ASSERT_TRUE(advanceStage(stage, frames % 2 ? 1.0 / 47.0 : 1.0 / 60.0, 1 << 20));
        syncPlantStates(stage);
        const SimState& sim = stage.motion.sims[0];
        const TraceRow& row = (*rows)[size_t(stage.motion.steps)];
        const glm::vec3 stem = segmentTipPosition(sim, sim.stemTip), leaf = segmentTipPosition(sim, sim.leafTip);
        ASSERT_EQ(stem, row.stemTip) << "step " << stage.motion.steps;
        ASSERT_EQ(leaf, row.leafTip) << "step " << stage.motion.steps;
        EXPECT_EQ(stage.motion.time, row.t);
        ++frames;
    }
    EXPECT_GT(frames, 100);
}

TEST(Stage, TheAnchorAndPotStayPutWhileThePlantMoves) {
    const Scene scene = smallField();
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    const std::vector<SegmentMatrix> rest = stage.matrices;
    ASSERT_TRUE(advanceStage(stage, 1.0, 1 << 20));
    syncPlantStates(stage);
    for (const PlantInstance& p : stage.plants) {
        const SegmentMatrix& anchor = stage.matrices[p.segmentBase];  // the pot is tagged to it
        for (int r = 0; r < 3; ++r) EXPECT_EQ(anchor.rows[r], rest[p.segmentBase].rows[r]);
        const SimState& sim = stage.motion.sims[&p - stage.plants.data()];
        const SegmentMatrix& tip = stage.matrices[p.segmentBase + uint32_t(sim.stemTip)];
        EXPECT_NE(tip.rows[0], rest[p.segmentBase + uint32_t(sim.stemTip)].rows[0]) << "the stem moved";
    }
}

// A wind finite on its own but infinite once the gusts scale it: the stage stops the motion and
// says why, instead of ignoring stepSim's refusal.
TEST(Stage, ARefusedStepStopsTheMotionWithAnError) {
    Scene scene = smallField();
    scene.wind.randomised = false;
    scene.wind.vector = glm::vec3(1000.0f, 0.0f, 0.0f);
    scene.gust.strength = 3e38f;  // the first gusted step overflows
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    Result<int> stepped = advanceStage(stage, 1.0, 1 << 20);
    ASSERT_FALSE(stepped);
    EXPECT_NE(stepped.error().find("not finite"), std::string::npos) << stepped.error();
    EXPECT_FALSE(stage.motion.active);
    EXPECT_EQ(stage.motion.error, stepped.error());
    EXPECT_TRUE(allFinite(stage));
}

TEST(Stage, ResegmentingReportsWhyTheMotionCannotRestart) {
    const Scene scene = smallField();
    Stage stage = createStage(scene);
    ASSERT_TRUE(startMotion(stage, scene));
    stage.motion.def.dt = -1.0f;  // createSim refuses it on the new skeletons
    Status ok = resegmentStage(stage, 10);
    ASSERT_FALSE(ok);
    EXPECT_NE(ok.error().find("sim.dt"), std::string::npos) << ok.error();
    EXPECT_FALSE(stage.motion.active);
    EXPECT_TRUE(allFinite(stage));
}

// The field on the batched path against the scalar one: mixed variants, partly filled
// batches, the gust front and a cut; every segment's matrix over 6 s of frames.
TEST(Stage, BatchedFieldMatchesTheScalarFieldAndWritesTheSameMatricesStraightToATarget) {
    Scene scene = defaultScene();
    scene.field.plants = 23;  // 8 variants: batches of 2 to 4 plants
    scene.wind.vector = glm::vec3(0.9f, 0.1f, 0.3f);
    scene.wind.randomised = true;
    scene.wind.cutAt = 4.0;
    Stage scalar = createStage(scene), batched = createStage(scene);
    scene.sim = SimPath::Scalar;
    ASSERT_TRUE(startMotion(scalar, scene));
    scene.sim = SimPath::Batched;
    ASSERT_TRUE(startMotion(batched, scene));
    // One batch a variant here (each has fewer than kBatchLanes plants), some lanes empty.
    std::vector<int> perVariant(batched.variants.size(), 0);
    for (const PlantInstance& p : batched.plants) ++perVariant[p.variant];
    ASSERT_EQ(batched.motion.batches.size(), size_t(std::count_if(perVariant.begin(), perVariant.end(),
                                                                  [](int n) { return n > 0; })));
    for (const PlantBatch& b : batched.motion.batches)
        EXPECT_EQ(int(b.sim.lanes), perVariant[batched.plants[b.plants[0]].variant]);
    std::vector<SegmentMatrix> target(batched.matrices.size());
    float worst = 0.0f;
    for (int frame = 0; frame < 360; ++frame) {
        ASSERT_TRUE(advanceStage(scalar, 1.0 / 60.0));
        ASSERT_TRUE(advanceStage(batched, 1.0 / 60.0, 16, nullptr, target));
        for (size_t i = 0; i < target.size(); ++i)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c)
                    worst = std::max(worst, std::fabs(target[i].rows[r][c] - scalar.matrices[i].rows[r][c]));
    }
    EXPECT_LT(worst, 1e-5f);  // m (translations; rotations unitless)
    EXPECT_EQ(stageModes(batched).restoring + stageModes(batched).oscillating,
              stageModes(scalar).restoring + stageModes(scalar).oscillating);
    // The target got the matrices; Stage::matrices kept what startMotion left.
    EXPECT_NE(std::memcmp(target.data(), batched.matrices.data(), target.size() * sizeof(SegmentMatrix)), 0);
}

// A path switch mid-run (the viewer's M key) carries every plant's state over: a field switched
// from the batched path to the scalar one and back moves as one that stayed batched.
TEST(Stage, SwitchingTheSimPathMidRunCarriesTheMotionOver) {
    Scene scene = defaultScene();
    scene.field.plants = 19;  // 8 variants, one batch each
    scene.wind.vector = glm::vec3(0.7f, 0.0f, -0.4f);
    scene.wind.randomised = true;
    scene.wind.cutAt = 2.5;
    Stage stayed = createStage(scene), switched = createStage(scene);
    ASSERT_TRUE(startMotion(stayed, scene));
    ASSERT_TRUE(startMotion(switched, scene));
    float worst = 0.0f;
    for (int frame = 0; frame < 300; ++frame) {
        if (frame == 70) {
            setStagePath(switched, SimPath::Scalar);
            EXPECT_TRUE(switched.motion.batches.empty());
        }
        if (frame == 190) {
            setStagePath(switched, SimPath::Batched);
            EXPECT_EQ(switched.motion.batches.size(), stayed.motion.batches.size());
        }
        ASSERT_TRUE(advanceStage(stayed, 1.0 / 60.0));
        ASSERT_TRUE(advanceStage(switched, 1.0 / 60.0));
        for (size_t i = 0; i < stayed.matrices.size(); ++i)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c)
                    worst = std::max(worst, std::fabs(stayed.matrices[i].rows[r][c] - switched.matrices[i].rows[r][c]));
    }
    EXPECT_LT(worst, 1e-5f);
    // And the switch did move the motion on: it is not at rest when compared.
    syncPlantStates(stayed);
    EXPECT_GT(stageModes(stayed).restoring + stageModes(stayed).oscillating, 0);
}

}  // namespace
}  // namespace frond
