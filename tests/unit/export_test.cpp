// Skinned glTF export (engine/model/export.h) read back by engine/model/skin_reader.h and by
// frond's own loader: the same vertices, tags and part kinds come back, the joints mirror the
// skeleton, and the baked clip replayed from the file moves the vertices as frond's own
// simulation does. The validator's verdict on exported files is tests/cli/export_ok.sh.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/app/bake.h"
#include "engine/image/image.h"
#include "engine/model/export.h"
#include "engine/model/model.h"
#include "engine/model/skin_reader.h"
#include "engine/stage/stage.h"
#include "tests/unit/model_builder.h"

namespace frond {
namespace {

// Metres. The file stores positions as the same floats, so a re-import is exact; skinning
// from the file composes the same rotations in another order (joint hierarchy vs. skin.h's
// accumulated quaternions), which differs by float rounding over chains of ~40 segments.
constexpr float kReplayTolerance = 1e-4f;
constexpr float kBindTolerance = 1e-5f;
constexpr float kVisibleMotion = 0.01f;  // the clip must move some vertex at least this far

Scene singlePlantScene(int segments = 6) {
    Scene scene = defaultScene();
    scene.field.plants = 1;
    scene.segments = segments;
    scene.wind.vector = glm::vec3(0.8f, 0.0f, 0.0f);
    scene.wind.cutAt = 0.5;
    return scene;
}

ExportPlant view(const Stage& stage) {
    const PlantVariant& v = stage.variants[0];
    return {&v.mesh, &v.skeleton, v.tags, v.colors, v.model.get()};
}

// Frame k is the simulation after the whole number of fixed steps nearest t = k / fps, as
// `frond export --bake` samples it.
void stepTo(Stage& stage, double t) {
    while (stage.motion.time + 0.5 * double(stage.motion.def.dt) <= t) stepStage(stage);
}

std::string exportTo(const Stage& stage, const std::string& name, const BakedClip* clip = nullptr) {
    ExportOptions options;
    options.path = test::testDirectory() + "/" + name;
    options.clip = clip;
    Status ok = exportGltf(view(stage), options);
    EXPECT_TRUE(ok) << ok.error();
    return options.path;
}

void expectSameVerticesAndTags(const Stage& stage, const std::string& path) {
    Result<SkinnedFile> file = readSkinnedGltf(path);
    ASSERT_TRUE(file) << file.error();
    const PlantVariant& v = stage.variants[0];
    ASSERT_EQ(file->positions.size(), v.mesh.positions.size());
    for (size_t i = 0; i < v.mesh.positions.size(); ++i) {
        ASSERT_EQ(file->positions[i], v.mesh.positions[i]) << "vertex " << i;
        ASSERT_EQ(file->joints[i].x, v.tags[i]) << "vertex " << i;
        ASSERT_EQ(file->weights[i], glm::vec4(1, 0, 0, 0)) << "vertex " << i;
    }
    ASSERT_EQ(file->primitiveKinds.size(), v.mesh.parts.size());
    for (size_t p = 0; p < v.mesh.parts.size(); ++p) EXPECT_EQ(file->primitiveKinds[p], v.mesh.parts[p].kind);
}

TEST(ExportGltf, GltfReadBackGivesTheSameVerticesAndTags) {
    const Stage stage = createStage(singlePlantScene());
    expectSameVerticesAndTags(stage, exportTo(stage, "plant.gltf"));
}

TEST(ExportGltf, GlbReadBackGivesTheSameVerticesAndTags) {
    const Stage stage = createStage(singlePlantScene(20));  // 421 joints: 16-bit JOINTS_0
    expectSameVerticesAndTags(stage, exportTo(stage, "plant.glb"));
}

TEST(ExportGltf, ExternalModelsReadBackWithTheSameVerticesAndTags) {
    for (const char* model : {"google_poly_flower/Flower.glb", "kenney_grass/grass.glb",
                              "kenney_tree_detailed_fall/tree_detailed_fall.glb"}) {
        SCOPED_TRACE(model);
        Scene scene = singlePlantScene();
        scene.model.file = std::string(FROND_EXTERNAL_MODELS_DIR) + "/" + model;
        Result<Stage> stage = buildStage(scene);
        ASSERT_TRUE(stage) << stage.error();
        expectSameVerticesAndTags(*stage, exportTo(*stage, "model.glb"));
    }
}

TEST(ExportGltf, LoadModelReadsThePartKindsBackFromExtras) {
    const Stage stage = createStage(singlePlantScene());
    Result<ModelMesh> back = loadModel(exportTo(stage, "plant.glb"), defaultModelOptions());
    ASSERT_TRUE(back) << back.error();
    const PlantMesh& mesh = stage.variants[0].mesh;
    EXPECT_EQ(back->plant.positions.size(), mesh.positions.size());
    ASSERT_EQ(back->plant.parts.size(), mesh.parts.size());
    for (size_t p = 0; p < mesh.parts.size(); ++p) {
        EXPECT_EQ(back->plant.parts[p].kind, mesh.parts[p].kind) << p;
        EXPECT_EQ(back->plant.parts[p].vertexCount, mesh.parts[p].vertexCount) << p;
    }
}

TEST(ExportGltf, JointsMirrorTheSkeletonAndBindToTheRestMesh) {
    const Stage stage = createStage(singlePlantScene());
    Result<SkinnedFile> file = readSkinnedGltf(exportTo(stage, "plant.gltf"));
    ASSERT_TRUE(file) << file.error();
    const Skeleton& skeleton = stage.variants[0].skeleton;
    ASSERT_EQ(file->parent.size(), skeleton.segments.size());
    for (size_t s = 0; s < skeleton.segments.size(); ++s) {
        const Segment& seg = skeleton.segments[s];
        EXPECT_EQ(file->parent[s], seg.parent) << s;
        const glm::vec3 parentOrigin = seg.parent >= 0 ? skeleton.segments[size_t(seg.parent)].origin : glm::vec3(0);
        EXPECT_EQ(file->translation[s], seg.origin - parentOrigin) << s;
        EXPECT_EQ(file->rotation[s], glm::quat(1, 0, 0, 0)) << s;
        EXPECT_EQ(file->inverseBind[s][3], glm::vec4(-seg.origin, 1.0f)) << s;
    }
    // Without animation the joints' rest TRS times the inverse bind matrices is the identity.
    const std::vector<glm::mat4> joints = evaluateJoints(*file, 0.0f);
    for (size_t v = 0; v < file->positions.size(); v += 7)
        EXPECT_LT(glm::length(skinVertex(*file, joints, v) - file->positions[v]), kBindTolerance) << v;
}

TEST(ExportGltf, BakedClipReplayedFromTheFileMatchesTheSimulation) {
    const Scene scene = singlePlantScene();
    Stage baked = createStage(scene);
    ASSERT_TRUE(startMotion(baked, scene));
    const float fps = 30.0f;
    const Result<BakedClip> bakedClip = app::bakeMotion(baked, 1.0, fps);  // what frond export --bake runs
    ASSERT_TRUE(bakedClip) << bakedClip.error();
    const BakedClip& clip = *bakedClip;
    Result<SkinnedFile> file = readSkinnedGltf(exportTo(baked, "baked.glb", &clip));
    ASSERT_TRUE(file) << file.error();
    EXPECT_NEAR(file->duration, 1.0f, 1e-6f);

    // The reference: a stage of its own, simulated to each sample time, posed by skin.h.
    Stage reference = createStage(scene);
    ASSERT_TRUE(startMotion(reference, scene));
    const PlantVariant& plant = reference.variants[0];
    std::vector<SegmentMatrix> matrices(plant.skeleton.segments.size());
    std::vector<glm::quat> worldRotation(matrices.size());
    std::vector<glm::vec3> posedOrigin(matrices.size());
    float largestMotion = 0.0f;
    for (int k : {0, 1, 9, 15, 16, 24, 30}) {
        const float t = float(k) / fps;
        stepTo(reference, double(k) / double(fps));
        syncPlantStates(reference);
        computeSegmentMatrices(plant.skeleton, reference.motion.sims[0].local, glm::mat4(1.0f), matrices,
                               worldRotation, posedOrigin);
        const std::vector<glm::mat4> joints = evaluateJoints(*file, t);
        float worst = 0.0f;
        for (size_t v = 0; v < plant.mesh.positions.size(); ++v) {
            const glm::vec3 expected = transformPoint(matrices[plant.tags[v]], plant.mesh.positions[v]);
            worst = std::max(worst, glm::length(skinVertex(*file, joints, v) - expected));
            largestMotion = std::max(largestMotion, glm::length(expected - plant.mesh.positions[v]));
        }
        EXPECT_LT(worst, kReplayTolerance) << "at t = " << t << " s";
    }
    EXPECT_GT(largestMotion, kVisibleMotion);
}

TEST(ExportGltf, TexturedModelKeepsItsTextureUvsAndAlphaMode) {
    const std::string dir = test::testDirectory();
    ImageRgba image{2, 1, {40, 140, 30, 255, 0, 0, 0, 0}};
    ASSERT_TRUE(writePng(dir + "/leaf.png", image));
    test::GltfBuilder b;
    const int material = b.addMaterial("leaf");
    b.doc["images"] = {{{"uri", "leaf.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    b.doc["materials"][material]["alphaMode"] = "MASK";
    b.doc["materials"][material]["doubleSided"] = true;
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    test::appendQuad(positions, indices, {0.0f, 0.0f}, {0.02f, 0.1f}, 0.0f);
    nlohmann::json prim = b.primitive(positions, indices, material);
    prim["attributes"]["TEXCOORD_0"] = b.addVec2({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    b.addNode("leaf", b.addMesh("leaf", {prim}));
    Scene scene = singlePlantScene(3);
    scene.model.file = b.writeGltf(dir, "textured");
    Result<Stage> stage = buildStage(scene);
    ASSERT_TRUE(stage) << stage.error();

    Result<ModelMesh> back = loadModel(exportTo(*stage, "textured.glb"), defaultModelOptions());
    ASSERT_TRUE(back) << back.error();
    ASSERT_EQ(back->images.size(), 1u);
    EXPECT_EQ(back->images[0].rgba, image.pixels);
    ASSERT_EQ(back->materials.size(), 1u);
    EXPECT_EQ(back->materials[0].alphaMode, AlphaMode::Mask);
    EXPECT_TRUE(back->materials[0].doubleSided);
    EXPECT_EQ(back->uvs, stage->variants[0].model->uvs);
}

TEST(ExportGltf, UnknownExtensionIsAnErrorAndWritesNothing) {
    const Stage stage = createStage(singlePlantScene(2));
    ExportOptions options;
    options.path = test::testDirectory() + "/plant.obj";
    Status ok = exportGltf(view(stage), options);
    ASSERT_FALSE(ok);
    EXPECT_NE(ok.error().find(".obj"), std::string::npos) << ok.error();
    EXPECT_TRUE(std::filesystem::is_empty(std::filesystem::path(options.path).parent_path()));
}

TEST(ExportGltf, UnwritableDirectoryIsAnErrorNamingTheFile) {
    const Stage stage = createStage(singlePlantScene(2));
    ExportOptions options;
    options.path = test::testDirectory() + "/no-such-dir/plant.glb";
    Status ok = exportGltf(view(stage), options);
    ASSERT_FALSE(ok);
    EXPECT_NE(ok.error().find("no-such-dir/plant.glb"), std::string::npos) << ok.error();
}

TEST(ExportGltf, ClipOfAnotherSkeletonIsRefused) {
    const Stage stage = createStage(singlePlantScene(2));
    BakedClip clip;
    clip.frames = 2;
    clip.segments = 3;
    clip.local.assign(6, glm::quat(1, 0, 0, 0));
    ExportOptions options;
    options.path = test::testDirectory() + "/plant.glb";
    options.clip = &clip;
    Status ok = exportGltf(view(stage), options);
    ASSERT_FALSE(ok);
    EXPECT_FALSE(std::filesystem::exists(options.path));
}

}  // namespace
}  // namespace frond
