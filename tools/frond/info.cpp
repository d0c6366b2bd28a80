// frond info: what frond made of a glTF model or a grammar, so that a user sees why it moves as
// it does: its parts (stem, leaf or static, and the rule that decided), their vertices and
// segments, where each hangs from, the bounds, the materials and the loader's warnings; for a
// grammar also the derivation (info_grammar.cpp). No Vulkan.
#include <algorithm>
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>

#include "command.h"
#include "info.h"
#include "engine/model/model.h"
#include "engine/plant/lod.h"
#include "engine/scene/scene.h"
#include "engine/sim/trace.h"
#include "engine/stage/stage.h"

namespace frond::cli {

namespace {

std::string hangsFrom(const Attachment& at, int segmentsPerPart) {
    if (at.part < 0) return "anchor";
    return "part " + std::to_string(at.part) + " seg " + std::to_string(at.segment) + "/" +
           std::to_string(segmentsPerPart);
}

}  // namespace

Attachment attachmentOf(const Skeleton& skeleton, size_t part) {
    const int first = skeleton.partFirstSegment[part];
    if (first < 0) return {};
    const int parent = skeleton.segments[size_t(first)].parent;
    if (parent <= 0) return {};  // segment 0 is the anchor
    const Segment& s = skeleton.segments[size_t(parent)];
    return {s.part, s.indexInPart + 1};
}

const char* alphaName(AlphaMode mode) {
    switch (mode) {
    case AlphaMode::Opaque: return "opaque";
    case AlphaMode::Mask: return "mask";
    case AlphaMode::Blend: return "blend";
    }
    return "?";
}

std::string textureText(const ModelMesh& m, const ModelMaterial& mat) {
    if (mat.baseColorImage < 0) return "no texture";
    const ModelImage& image = m.images[size_t(mat.baseColorImage)];
    return "image " + std::to_string(mat.baseColorImage) + " (" + std::to_string(image.width) + "x" +
           std::to_string(image.height) + ")";
}

double restLength(const Skeleton& skeleton, const Part& p, size_t i) {
    const int first = skeleton.partFirstSegment[i];
    if (first < 0) return double(glm::length(p.axisEnd - p.axisStart));
    return double(skeleton.segments[size_t(first)].length) * skeleton.segmentsPerPart;
}

void printModelTable(const std::string& file, const ModelMesh& m, const Skeleton& skeleton, const std::vector<MeshLod>& lods) {
    const std::vector<Part>& parts = m.plant.parts;
    int counts[3] = {0, 0, 0};
    for (const Part& p : parts) ++counts[int(p.kind)];
    const glm::vec3 lo = m.boundsMin, hi = m.boundsMax;
    std::printf("%s: %zu vertices, %zu triangles, %zu parts (%d stem, %d leaf, %d static), "
                "%d segments per stem or leaf\n",
                file.c_str(), m.plant.positions.size(), m.plant.indices.size() / 3, parts.size(),
                counts[0], counts[1], counts[2], skeleton.segmentsPerPart);
    std::printf("bounds: (%.4g, %.4g, %.4g) to (%.4g, %.4g, %.4g) m; size %.4g x %.4g x %.4g m\n",
                double(lo.x), double(lo.y), double(lo.z), double(hi.x), double(hi.y), double(hi.z),
                double(hi.x - lo.x), double(hi.y - lo.y), double(hi.z - lo.z));
    std::printf("levels of detail (each part simplified alone; engine/plant/lod.h), triangles and largest deviation:");
    for (size_t l = 0; l < lods.size(); ++l)
        std::printf("%s %zu: %zu (%.3g mm)", l ? "," : "", l, lods[l].indices.size() / 3, double(lods[l].error) * 1e3);
    std::printf("\n");
    int nameWidth = 4;
    for (const Part& p : parts) nameWidth = std::max(nameWidth, int(std::min<size_t>(p.name.size(), 40)));
    std::printf("\n%4s  %-6s  %-*s  %8s  %9s  %8s  %-18s  %9s  %-8s  %s\n", "part", "kind", nameWidth,
                "name", "vertices", "triangles", "segments", "hangs from", "len (m)", "material",
                "why this kind");
    for (size_t i = 0; i < parts.size(); ++i) {
        const Part& p = parts[i];
        const ModelPart& info = m.partInfo[i];
        const int segments = skeleton.partFirstSegment[i] < 0 ? 0 : skeleton.segmentsPerPart;
        std::printf("%4zu  %-6s  %-*.*s  %8u  %9u  %8d  %-18s  %9.4g  %-8d  %s\n", i,
                    partKindName(p.kind), nameWidth, nameWidth, p.name.c_str(), p.vertexCount,
                    p.indexCount / 3, segments,
                    p.kind == PartKind::Static ? "-" : hangsFrom(attachmentOf(skeleton, i), skeleton.segmentsPerPart).c_str(),
                    restLength(skeleton, p, i), info.material, info.reason.c_str());
    }
    std::printf("\n%s\nHere N = %d (frond trace --probe SEGMENT).\n", kSegmentNumbering, skeleton.segmentsPerPart);
    std::printf("\n%8s  %-24s  %-30s  %-22s  %-12s  %s\n", "material", "name", "base colour (linear RGBA)",
                "texture", "alpha", "sides, shading");
    for (size_t i = 0; i < m.materials.size(); ++i) {
        const ModelMaterial& mat = m.materials[i];
        char colour[64], alpha[32];
        const glm::vec4 c = mat.baseColorFactor;
        std::snprintf(colour, sizeof colour, "%.3f %.3f %.3f %.3f", double(c.r), double(c.g),
                      double(c.b), double(c.a));
        std::snprintf(alpha, sizeof alpha, mat.alphaMode == AlphaMode::Mask ? "%s %.3g" : "%s",
                      alphaName(mat.alphaMode), double(mat.alphaCutoff));
        std::printf("%8zu  %-24.24s  %-30s  %-22s  %-12s  %s, %s\n", i, mat.name.c_str(), colour,
                    textureText(m, mat).c_str(), alpha, mat.doubleSided ? "double-sided" : "single-sided",
                    mat.unlit ? "unlit" : "lit");
    }
    std::printf("\n%zu warning(s)\n", m.warnings.size());
    for (const std::string& w : m.warnings) std::printf("  %s\n", w.c_str());
}

namespace {

int run(const InfoArgs& a) {
    const std::string cmd = "info";
    Result<Scene> loaded = app::sceneFromFlags(a.flags);
    if (!loaded) return fail(cmd, loaded.error(), kExitUsage);
    Scene& scene = *loaded;
    if (!a.file.empty()) scene.model.file = a.file;
    if (a.field || (scene.model.file.empty() && !a.flags.scene.empty())) {
        Result<Stage> stage = buildStage(scene);
        if (!stage) return fail(cmd, stage.error(), kExitUsage);
        const std::string source = a.flags.scene.empty() ? "the default scene" : a.flags.scene;
        if (a.json) std::printf("%s\n", fieldInfoJson(source, scene, *stage).dump(2).c_str());
        else printFieldTable(source, scene, *stage);
        return kExitOk;
    }
    if (scene.model.file.empty())
        return fail(cmd, "no model: give FILE.gltf|FILE.glb|FILE.lsys, or a --scene with model.file (or --field for the field)", kExitUsage);
    if (isGrammarFile(scene.model.file)) return runGrammarInfo(scene, a);
    if (a.string) return fail(cmd, "--string: " + scene.model.file + " is not a grammar (.lsys)", kExitUsage);
    Result<StageModel> model = loadStageModel(scene);
    if (!model) return fail(cmd, model.error(), kExitUsage);
    const ModelMesh& m = *model->variants[0];
    const Skeleton skeleton = segmentPlant(m.plant, scene.segments);
    const std::vector<MeshLod> lods = buildLods(m.plant);
    if (a.json) std::printf("%s\n", modelInfoJson(scene.model.file, m, skeleton, lods).dump(2).c_str());
    else printModelTable(scene.model.file, m, skeleton, lods);
    return kExitOk;
}

}  // namespace

Command addInfoCommand(CLI::App& root) {
    auto args = std::make_shared<InfoArgs>();
    CLI::App* app = root.add_subcommand(
        "info", "Show what frond makes of a glTF model or a grammar (parts, kinds and why, segments, attachments), "
                "or of a scene's field (--field: where each plant stands)");
    app->footer(
        "Each part is a stem, a leaf or static (docs/scene-format.md, \"model\", gives the rules);\n"
        "'why this kind' names the rule that decided. A stem or leaf is cut into the given number\n"
        "of segments along its axis and hangs from the plant's anchor or from a segment of\n"
        "another part (counted from that part's root). For a grammar (.lsys) it also prints the\n"
        "derivation: steps, modules and the milliseconds to derive, to mesh and to cut; --string\n"
        "prints the derived module string instead (docs/lsystem-format.md).");
    app->add_option("file", args->file, "The model (.gltf, .glb or .lsys); default: the scene's model.file")
        ->option_text("FILE");
    app::addSceneFlags(*app, args->flags, app::kSceneFlag | app::kSegmentsFlag | app::kSeedFlag | app::kPlantsFlag);
    app->add_flag("--field", args->field, "The scene's field instead of a model: each plant's index, variant, root "
                  "position, turn and scale, and the ground (the default for a --scene without model.file)");
    app->add_flag("--json", args->json, "Print the same as JSON");
    app->add_flag("--string", args->string, "A grammar's derived module string, one line (with --json: as JSON)");
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
