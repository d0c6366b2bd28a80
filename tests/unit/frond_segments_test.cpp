// The FROND_segments glTF extension (docs/gltf-frond-segments.md): an exported plant's skeleton
// read back from the file is the skeleton frond cut, field for field, and the motion model
// stepped on it moves exactly as on the original (the bound is zero: every float is written
// as a double and read back to the same float); an extension that does not hold together is
// one error naming the field.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/model/export.h"
#include "engine/model/skin_reader.h"
#include "engine/sim/sim.h"
#include "engine/stage/stage.h"
#include "tests/unit/model_builder.h"

namespace frond {
namespace {

struct Exported {
    Stage stage;
    std::string path;
    std::vector<glm::vec3> rigidity;
};

Exported exportScene(const Scene& scene, const std::string& name) {
    Result<Stage> stage = buildStage(scene);
    EXPECT_TRUE(stage) << stage.error();
    Exported out{std::move(*stage), test::testDirectory() + "/" + name, {}};
    const PlantVariant& v = out.stage.variants[0];
    Result<SimState> sim = createSim(v.skeleton, v.mesh.parts, scene.motion);
    EXPECT_TRUE(sim) << sim.error();
    for (const glm::vec3& inverse : sim->inverseRigidity) out.rigidity.push_back(1.0f / inverse);
    ExportOptions options;
    options.path = out.path;
    Status ok = exportGltf({&v.mesh, &v.skeleton, v.tags, v.colors, v.model.get(), out.rigidity}, options);
    EXPECT_TRUE(ok) << ok.error();
    return out;
}

void expectSameSkeleton(const Skeleton& a, const Skeleton& b) {
    ASSERT_EQ(a.segments.size(), b.segments.size());
    EXPECT_EQ(a.segmentsPerPart, b.segmentsPerPart);
    EXPECT_EQ(a.partFirstSegment, b.partFirstSegment);
    for (size_t s = 0; s < a.segments.size(); ++s) {
        const Segment &x = a.segments[s], &y = b.segments[s];
        EXPECT_EQ(x.parent, y.parent) << s;
        EXPECT_EQ(x.part, y.part) << s;
        EXPECT_EQ(x.indexInPart, y.indexInPart) << s;
        EXPECT_EQ(x.origin, y.origin) << s;
        EXPECT_EQ(x.frame, y.frame) << s;
        EXPECT_EQ(x.length, y.length) << s;
        EXPECT_EQ(x.distance, y.distance) << s;
        EXPECT_EQ(x.distanceInPart, y.distanceInPart) << s;
        EXPECT_EQ(x.radius, y.radius) << s;
    }
}

// Two seconds of a gusting wind with a cut: following, restoration and oscillation all run.
void expectSameMotion(const Exported& e, const FrondSegments& read, const SimDef& def) {
    const PlantVariant& v = e.stage.variants[0];
    Result<SimState> original = createSim(v.skeleton, v.mesh.parts, def);
    Result<SimState> fromFile = createSim(read.skeleton, read.parts, def);
    ASSERT_TRUE(original && fromFile) << fromFile.error();
    for (int k = 0; k < 240; ++k) {
        const glm::vec3 wind = k < 150 ? glm::vec3(1.0f + 0.3f * std::sin(0.1f * float(k)), 0.1f, 0.4f) : glm::vec3(0.0f);
        ASSERT_TRUE(stepSim(*original, wind, def.dt));
        ASSERT_TRUE(stepSim(*fromFile, wind, def.dt));
        for (size_t s = 0; s < original->local.size(); ++s)
            ASSERT_EQ(original->local[s], fromFile->local[s]) << "segment " << s << " at step " << k;
    }
}

TEST(FrondSegments, TheGeneratedPlantComesBackAndMovesExactlyAsFrondsOwn) {
    Scene scene = defaultScene();
    const Exported e = exportScene(scene, "segments_plant.glb");
    Result<SkinnedFile> file = readSkinnedGltf(e.path);
    ASSERT_TRUE(file) << file.error();
    ASSERT_TRUE(file->segments.has_value());
    expectSameSkeleton(e.stage.variants[0].skeleton, file->segments->skeleton);
    ASSERT_EQ(file->segments->parts.size(), e.stage.variants[0].mesh.parts.size());
    for (size_t p = 0; p < file->segments->parts.size(); ++p) {
        EXPECT_EQ(file->segments->parts[p].kind, e.stage.variants[0].mesh.parts[p].kind);
        EXPECT_EQ(file->segments->parts[p].stiffness, e.stage.variants[0].mesh.parts[p].stiffness);
    }
    EXPECT_EQ(file->segments->rigidity, e.rigidity);
    expectSameMotion(e, *file->segments, scene.motion);
}

TEST(FrondSegments, AGrammarPlantWithStiffBranchesComesBackAsText) {
    Scene scene = defaultScene();
    scene.model.file = std::string(FROND_PLANTS_DIR) + "/shrub.lsys";
    scene.segments = 8;
    const Exported e = exportScene(scene, "segments_shrub.gltf");
    Result<SkinnedFile> file = readSkinnedGltf(e.path);
    ASSERT_TRUE(file) << file.error();
    ASSERT_TRUE(file->segments.has_value());
    expectSameSkeleton(e.stage.variants[0].skeleton, file->segments->skeleton);
    bool stiffer = false;  // a thick branch's stiffness is carried, not reset to 1
    for (const Part& p : file->segments->parts) stiffer |= p.stiffness > 1.0f;
    EXPECT_TRUE(stiffer);
    expectSameMotion(e, *file->segments, scene.motion);
}

// The .gltf's JSON with `from` replaced by `to` once, written beside it.
std::string edited(const std::string& path, const std::string& from, const std::string& to) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    const std::string out = path + ".edited.gltf";
    std::ofstream(out) << s;
    return out;
}

TEST(FrondSegments, AnExtensionThatDoesNotHoldTogetherIsOneErrorNamingTheField) {
    Scene scene = defaultScene();
    scene.segments = 4;
    const Exported e = exportScene(scene, "segments_bad.gltf");
    struct Case {
        std::string from, to, field;
    };
    // The exporter writes each segment's keys in this order (tinygltf sorts them).
    const Case cases[] = {
        {"\"version\": 1", "\"version\": 2", "FROND_segments.version"},
        {"\"joint\": 3,\n", "\"joint\": 3,\n", ""},  // the control: an unchanged file reads
        {"\"parent\": 2,\n", "\"parent\": 7,\n", "FROND_segments.segments[3].parent"},
        {"\"firstSegment\": 1,", "\"firstSegment\": 2,", "FROND_segments.parts[0].firstSegment"},
        {"\"stiffness\": 1.0", "\"stiffness\": -1.0", "FROND_segments.parts[0].stiffness"},
        {"\"segments\": [", "\"segments\": 3, \"unused\": [", "FROND_segments.segments"},
    };
    for (const Case& c : cases) {
        Result<SkinnedFile> file = readSkinnedGltf(edited(e.path, c.from, c.to));
        if (c.field.empty()) {
            EXPECT_TRUE(file) << file.error();
            continue;
        }
        ASSERT_FALSE(file) << c.field;
        EXPECT_NE(file.error().find(c.field), std::string::npos) << file.error();
        EXPECT_EQ(file.error().find('\n'), std::string::npos) << file.error();
    }
}

}  // namespace
}  // namespace frond
