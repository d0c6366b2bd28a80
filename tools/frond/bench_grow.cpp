// frond bench --paths grow: the time to build what render draws, for a grammar plant (derive,
// mesh, cut) and for a field of them (issue 19's aims: a plant of 10,000 segments in 50 ms on
// one core, a field of 1,000 plants of 16 variants in 2 s). No device is made.
#include "bench_grow.h"

#include <chrono>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command.h"
#include "engine/app/bench.h"
#include "engine/base/clock.h"
#include "engine/base/file.h"
#include "engine/lsys/grow.h"
#include "engine/sim/batch.h"

namespace frond::cli {

namespace {

const std::string kCmd = "bench";

using Clock = std::chrono::steady_clock;

struct GrowFigures {
    std::vector<double> derive, mesh, cut, field, motion;  // ms per repeat
    size_t segments = 0, vertices = 0, variants = 0, fieldSegments = 0;
};

// One plant alone, on this thread: derive and mesh (growPlant's own clocks), then the cut.
Status measurePlant(const Scene& scene, const lsys::Grammar& grammar, GrowFigures& out) {
    Result<lsys::GrownPlant> grown = lsys::growPlant(grammar, scene.plant.seed, scene.segments);
    if (!grown) return Error{grown.error()};
    const auto start = Clock::now();
    const Skeleton skeleton = segmentPlant(grown->model.plant, scene.segments);
    std::vector<uint32_t> tags;
    tagVertices(grown->model.plant, skeleton, tags);
    out.cut.push_back(millisecondsSince(start));
    out.derive.push_back(grown->deriveMs);
    out.mesh.push_back(grown->meshMs);
    out.segments = skeleton.segments.size() - 1;
    out.vertices = grown->model.plant.positions.size();
    return {};
}

// The field as render builds it: the variants grown, laid out and cut (buildStage), then the
// motion started (every plant's drooped rest shape and state, the batches), timed apart.
Status measureField(const Scene& scene, GrowFigures& out) {
    const auto start = Clock::now();
    Result<Stage> stage = buildStage(scene);
    if (!stage) return Error{stage.error()};
    out.field.push_back(millisecondsSince(start));
    const auto motion = Clock::now();
    if (Status ok = startMotion(*stage, scene); !ok) return ok;
    out.motion.push_back(millisecondsSince(motion));
    out.variants = stage->variants.size();
    out.fieldSegments = stage->matrices.size();
    return {};
}

nlohmann::json spreadJson(const std::vector<double>& v) {
    const app::Spread s = app::spreadOf(v);
    return {s.min, s.median, s.max};
}

void printSpread(const char* name, const std::vector<double>& v) {
    const app::Spread s = app::spreadOf(v);
    std::printf("  %-36s %9.2f %9.2f %9.2f\n", name, s.min, s.median, s.max);
}

}  // namespace

Status checkBenchPaths(const std::string& paths) {
    std::stringstream in(paths);
    bool grow = false, other = false;
    for (std::string path; std::getline(in, path, ',');) {
        if (path == "grow") grow = true;
        else if (path == "gpu" || path == "cpu" || path == "static" || path == "motion") other = true;
        else return Error{"--paths " + paths + ": '" + path + "' is not one of gpu, cpu, static, motion, grow"};
    }
    if (grow && other)
        return Error{"--paths " + paths + ": grow times building the field and draws nothing; give it alone"};
    return {};
}

int runGrowBench(Scene scene, const std::vector<int>& counts, int repeats, const std::string& json) {
    if (!isGrammarFile(scene.model.file))
        return fail(kCmd, "--paths grow: times a grammar plant; give --model FILE.lsys (plants/ has some)", kExitUsage);
    Result<lsys::Grammar> grammar = lsys::loadGrammar(scene.model.file);
    if (!grammar) return fail(kCmd, grammar.error(), kExitUsage);
    std::printf("frond bench --paths grow: %s, seed %u, %d segments per part, %d repeats, %u hardware threads, "
                "simd %s, commit %s\n", scene.model.file.c_str(), scene.plant.seed, scene.segments, repeats,
                std::max(1u, std::thread::hardware_concurrency()), batchTargetName(), kCommit);
    std::printf("  one plant: derive, mesh (turtle and tubes) and cut (segmentPlant + tagVertices) on one thread; "
                "field: buildStage (the variants grown in parallel, laid out, cut), then startMotion\n");
    nlohmann::json runs = nlohmann::json::array();
    for (int plants : counts) {
        scene.field.plants = plants;
        GrowFigures f;
        for (int r = 0; r < repeats; ++r) {
            Status ok = measurePlant(scene, *grammar, f);
            if (ok) ok = measureField(scene, f);
            if (!ok) return fail(kCmd, ok.error(), kExitUsage);
        }
        std::printf("plants %d: %zu variants; one plant %zu segments, %zu vertices; field %zu segments\n", plants,
                    f.variants, f.segments, f.vertices, f.fieldSegments);
        std::printf("  %-36s %9s %9s %9s\n", "ms", "min", "median", "max");
        printSpread("derive (one plant)", f.derive);
        printSpread("mesh (one plant)", f.mesh);
        printSpread("cut (one plant)", f.cut);
        printSpread("field built (grown, cut, laid out)", f.field);
        printSpread("motion started (rest shapes, state)", f.motion);
        std::fflush(stdout);
        runs.push_back({{"plants", plants}, {"variants", f.variants}, {"plant_segments", f.segments},
                        {"plant_vertices", f.vertices}, {"field_segments", f.fieldSegments},
                        {"derive_ms", spreadJson(f.derive)}, {"mesh_ms", spreadJson(f.mesh)},
                        {"cut_ms", spreadJson(f.cut)}, {"field_ms", spreadJson(f.field)},
                        {"motion_start_ms", spreadJson(f.motion)}});
    }
    if (json.empty()) return kExitOk;
    const nlohmann::json doc = {{"model", scene.model.file}, {"seed", scene.plant.seed}, {"segments", scene.segments},
                                {"repeats", repeats}, {"simd_target", batchTargetName()}, {"commit", kCommit},
                                {"spread", "[min, median, max] ms"}, {"runs", runs}};
    Status ok = writeFileAtomically(json, doc.dump(2) + "\n");
    return ok ? kExitOk : fail(kCmd, "--json " + ok.error() + "; nothing written", kExitFailure);
}

}  // namespace frond::cli
