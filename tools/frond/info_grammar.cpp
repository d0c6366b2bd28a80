// frond info FILE.lsys: the derivation of a grammar plant (steps, modules, the milliseconds to
// derive, to mesh and to cut, the parts by branch depth) before the parts table every model
// gets, or with --string the derived module string itself, so that a grammar can be checked
// against a book. No Vulkan.
#include <chrono>
#include <cstdio>
#include <map>

#include "command.h"
#include "engine/base/clock.h"
#include "engine/lsys/grow.h"
#include "info.h"

namespace frond::cli {

namespace {

const std::string kCmd = "info";

// Parts counted by depth and kind: depth -> {stems, leaves}.
std::map<int, std::pair<int, int>> partsByDepth(const lsys::GrownPlant& plant) {
    std::map<int, std::pair<int, int>> out;
    const std::vector<Part>& parts = plant.model.plant.parts;
    for (size_t i = 0; i < parts.size(); ++i) {
        auto& [stems, leaves] = out[plant.depth[i]];
        (parts[i].kind == PartKind::Stem ? stems : leaves) += 1;
    }
    return out;
}

int printString(const Scene& scene, const lsys::Grammar& grammar, const InfoArgs& a) {
    Result<lsys::ModuleString> derived = lsys::derive(grammar, scene.plant.seed);
    if (!derived) return fail(kCmd, derived.error(), kExitUsage);
    const std::string text = lsys::formatModules(*derived);
    if (a.json) {
        const nlohmann::json doc = {{"file", scene.model.file}, {"seed", scene.plant.seed},
                                    {"steps", grammar.steps}, {"modules", derived->size()}, {"string", text}};
        std::printf("%s\n", doc.dump(2).c_str());
    } else {
        std::printf("%s\n", text.c_str());
    }
    return kExitOk;
}

}  // namespace

int runGrammarInfo(const Scene& scene, const InfoArgs& a) {
    Result<lsys::Grammar> grammar = lsys::loadGrammar(scene.model.file);
    if (!grammar) return fail(kCmd, grammar.error(), kExitUsage);
    if (a.string) return printString(scene, *grammar, a);
    Result<lsys::GrownPlant> grown = lsys::growPlant(*grammar, scene.plant.seed, scene.segments);
    if (!grown) return fail(kCmd, grown.error(), kExitUsage);
    const ModelMesh& m = grown->model;
    const auto start = std::chrono::steady_clock::now();
    const Skeleton skeleton = segmentPlant(m.plant, scene.segments);
    std::vector<uint32_t> tags;
    tagVertices(m.plant, skeleton, tags);
    const double cutMs = millisecondsSince(start);
    const std::vector<MeshLod> lods = buildLods(m.plant);
    const auto depths = partsByDepth(*grown);
    if (a.json) {
        nlohmann::json doc = modelInfoJson(scene.model.file, m, skeleton, lods);
        doc["grammar"] = {{"seed", scene.plant.seed}, {"steps", grammar->steps}, {"modules", grown->modules},
                          {"derive_ms", grown->deriveMs}, {"mesh_ms", grown->meshMs}, {"cut_ms", cutMs},
                          {"segments", skeleton.segments.size() - 1}};
        for (size_t i = 0; i < doc["parts"].size(); ++i) doc["parts"][i]["depth"] = grown->depth[i];
        std::printf("%s\n", doc.dump(2).c_str());
        return kExitOk;
    }
    std::printf("%s: grammar, seed %u: %d steps, %zu modules, %zu segments; derived in %.2f ms, meshed in "
                "%.2f ms, cut in %.2f ms (one thread)\n",
                scene.model.file.c_str(), scene.plant.seed, grammar->steps, size_t(grown->modules),
                skeleton.segments.size() - 1, grown->deriveMs, grown->meshMs, cutMs);
    std::printf("parts by branch depth (stems, leaves):");
    for (const auto& [depth, counts] : depths) std::printf(" %d: %d, %d;", depth, counts.first, counts.second);
    std::printf("\n\n");
    printModelTable(scene.model.file, m, skeleton, lods);
    return kExitOk;
}

}  // namespace frond::cli
