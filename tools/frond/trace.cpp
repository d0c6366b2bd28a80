// frond trace: the motion model without rendering, one CSV row per fixed step, and optionally a
// plot of the tips' motion over time like the paper's Figure 9. No Vulkan.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.h"
#include "engine/io/plot.h"
#include "engine/model/model.h"
#include "engine/scene/scene.h"
#include "engine/sim/trace.h"
#include "engine/stage/stage.h"

namespace frond::cli {

namespace {

// Documented limits (docs/scene-format.md, `frond trace --help`): an hour of simulated time, and
// a million steps, which keeps the rows in memory and the CSV under about 200 MB.
constexpr double kMaxTraceSeconds = 3600.0;
constexpr double kMaxTraceSteps = 1e6;

constexpr const char* kCsvHeader =
    "t,wind_x,wind_y,wind_z,stem_tip_x,stem_tip_y,stem_tip_z,leaf_tip_x,leaf_tip_y,leaf_tip_z,"
    "leaf_normal_x,leaf_normal_y,leaf_normal_z,restoring,oscillating\n";

struct TraceArgs {
    std::string scene, model, csv, svg, probe;
    double seconds = -1.0;  // negative: the scene's render duration
    double dt = 0.0;        // 0: the scene's motion.dt
    int segments = 0;
    int64_t seed = -1;
    WindFlags wind;
};

// Builds the scene from the file (if any) and the flags and checks the motion and wind
// definitions; returns an empty string or the error.
std::string resolveScene(const TraceArgs& a, Scene& scene, double& seconds) {
    if (!a.scene.empty()) {
        Result<Scene> loaded = loadScene(a.scene);
        if (!loaded) return loaded.error();
        scene = *loaded;
    }
    if (!a.model.empty()) scene.model.file = a.model;
    WindFlags wind = a.wind;
    if (a.seed >= 0) wind.windSeed = a.seed;
    if (std::string error = applyWindFlags(wind, scene.wind); !error.empty()) return error;
    if (a.segments != 0) scene.segments = a.segments;
    if (a.dt != 0.0) scene.motion.dt = float(a.dt);
    seconds = a.seconds >= 0.0 ? a.seconds : double(scene.render.frames) / double(scene.render.fps);
    const double steps = std::ceil(seconds / double(scene.motion.dt) * (1.0 - 1e-7) - 1e-9);  // as traceSim
    if (steps > kMaxTraceSteps) {
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "--seconds %g at --dt %g is %.3g steps; at most %.0f",
                      seconds, double(scene.motion.dt), steps, kMaxTraceSteps);
        return buffer;
    }
    const std::string where = !a.scene.empty() ? a.scene : !a.model.empty() ? a.model
                                                                            : std::string("default scene");
    if (std::optional<Error> e = validateSimDef(scene.motion)) return where + ": " + e->message;
    if (std::optional<Error> e = validateWindDef(scene.wind)) return where + ": " + e->message;
    return {};
}

std::string csvText(const std::vector<TraceRow>& rows, bool probe) {
    std::string text = kCsvHeader;
    if (probe) text.insert(text.size() - 1, kProbeCsvHeader);
    text.reserve(rows.size() * 200 + text.size());
    char line[512];
    for (const TraceRow& r : rows) {
        // %.9g: every float column reads back to the same float; t is step * dt.
        const int n = std::snprintf(
            line, sizeof line,
            "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d\n", r.t,
            double(r.wind.x), double(r.wind.y), double(r.wind.z), double(r.stemTip.x),
            double(r.stemTip.y), double(r.stemTip.z), double(r.leafTip.x), double(r.leafTip.y),
            double(r.leafTip.z), double(r.leafNormal.x), double(r.leafNormal.y),
            double(r.leafNormal.z), r.restoring, r.oscillating);
        text.append(line, size_t(n) - 1);  // the probe's columns go before the newline
        if (probe) text.append(line, size_t(formatProbeCsv(line, sizeof line, r)));
        text += '\n';
    }
    return text;
}

// A tip's displacement from its rest position (row 0), signed along the direction of its
// largest displacement, in mm: a swing past rest shows as a crossing of zero, as in Figure 9.
std::vector<double> signedDisplacement(const std::vector<TraceRow>& rows, glm::vec3 TraceRow::*tip) {
    const glm::vec3 rest = rows.front().*tip;
    glm::vec3 largest(0.0f);
    for (const TraceRow& r : rows)
        if (glm::length(r.*tip - rest) > glm::length(largest)) largest = r.*tip - rest;
    const glm::vec3 direction = glm::length(largest) > 0.0f ? glm::normalize(largest) : glm::vec3(0.0f);
    std::vector<double> out;
    out.reserve(rows.size());
    for (const TraceRow& r : rows) out.push_back(1000.0 * double(glm::dot(r.*tip - rest, direction)));
    return out;
}

std::string windTitle(const WindDef& w) {
    char buffer[200];
    int n = std::snprintf(buffer, sizeof buffer, "wind (%g, %g, %g)", double(w.vector.x),
                          double(w.vector.y), double(w.vector.z));
    if (w.rampSeconds > 0.0)
        n += std::snprintf(buffer + n, sizeof buffer - size_t(n), " ramped to (%g, %g, %g) over %g s",
                           double(w.rampTo.x), double(w.rampTo.y), double(w.rampTo.z), w.rampSeconds);
    if (w.randomised)
        n += std::snprintf(buffer + n, sizeof buffer - size_t(n), ", randomised (seed %llu)",
                           static_cast<unsigned long long>(w.seed));
    if (w.cutAt >= 0.0) std::snprintf(buffer + n, sizeof buffer - size_t(n), ", cut at %g s", w.cutAt);
    return buffer;
}

Plot tracePlot(const std::vector<TraceRow>& rows, const Scene& scene, const std::string& name, int probe) {
    Plot plot;
    plot.title = "frond trace: " + name + ", " + windTitle(scene.wind);
    plot.xLabel = "time (s)";
    std::vector<double> wind, restoring, oscillating;
    for (const TraceRow& r : rows) {
        plot.x.push_back(r.t);
        wind.push_back(double(glm::length(r.wind)));
        restoring.push_back(double(r.restoring));
        oscillating.push_back(double(r.oscillating));
    }
    PlotPanel tips{"tip displacement (mm)", {}, 2.2, true};
    tips.series.push_back({"stem tip", signedDisplacement(rows, &TraceRow::stemTip), "#1f5fa8", false});
    tips.series.push_back({"leaf 0 tip", signedDisplacement(rows, &TraceRow::leafTip), "#2e9e3e", false});
    PlotPanel windPanel{"|wind| (wind units)", {{"wind magnitude", wind, "#444444", false}}, 1.0, true};
    PlotPanel modes{"segment-axes", {}, 1.0, true};
    modes.series.push_back({"restoring", restoring, "#e07b00", false});
    modes.series.push_back({"oscillating", oscillating, "#8a4fbf", true});
    plot.panels = {tips, windPanel, modes};
    if (probe >= 0) {  // Figure 9: the probed segment's damped cosine about its rest, per axis
        PlotPanel p{"segment " + std::to_string(probe) + " from rest (mrad)", {}, 1.6, true};
        for (int a = 0; a < 3; ++a) {
            std::vector<double> y;
            for (const TraceRow& r : rows) y.push_back(1000.0 * double(r.probe[a] - rows.front().probe[a]));
            p.series.push_back({std::string("probe ") + "xyz"[a], y, a == 0 ? "#c0392b" : a == 1 ? "#16a085" : "#7f8c8d", a == 2});
        }
        plot.panels.insert(plot.panels.begin() + 1, p);
    }
    if (scene.wind.cutAt >= 0.0) plot.markers.push_back({scene.wind.cutAt, "wind cut"});
    return plot;
}

// The plot's name for what was traced: the model's or the scene's file name.
std::string traceName(const TraceArgs& a) {
    if (!a.model.empty()) return std::filesystem::path(a.model).filename().string();
    if (!a.scene.empty()) return std::filesystem::path(a.scene).filename().string();
    return "default scene";
}

int run(const TraceArgs& a) {
    const std::string cmd = "trace";
    Scene scene = defaultScene();
    double seconds = 0.0;
    if (std::string error = resolveScene(a, scene, seconds); !error.empty())
        return fail(cmd, error, kExitUsage);

    // The trace runs the scene's plant alone, at the origin and unturned: its model space is
    // the world's. A field's other plants and its gusts play no part. A model's probes are its
    // first stem part's tip and its first leaf part's tip (zero when it has none).
    PlantMesh mesh;
    if (scene.model.file.empty()) {
        mesh = generatePlant(scene.plant);
    } else {
        Result<std::shared_ptr<const ModelMesh>> model = loadStageModel(scene);
        if (!model) return fail(cmd, model.error(), kExitUsage);
        mesh = (*model)->plant;
    }
    const Skeleton skeleton = segmentPlant(mesh, scene.segments);
    Result<int> probe = a.probe.empty() ? Result<int>(-1) : resolveProbe(skeleton, mesh.parts, a.probe);
    if (!probe) return fail(cmd, probe.error(), kExitUsage);
    Result<std::vector<TraceRow>> rows = traceSim(skeleton, mesh.parts, scene.motion, scene.wind, seconds, *probe);
    if (!rows) return fail(cmd, rows.error(), kExitUsage);

    std::string svg;
    if (!a.svg.empty())
        svg = plotSvg(tracePlot(*rows, scene, traceName(a), *probe));
    if (Result<bool> ok = writeTextFile(a.csv, csvText(*rows, *probe >= 0)); !ok)
        return fail(cmd, ok.error(), kExitFailure);
    if (!a.svg.empty()) {
        if (Result<bool> ok = writeTextFile(a.svg, svg); !ok) {
            std::remove(a.csv.c_str());  // all or nothing: no CSV without the plot asked for
            return fail(cmd, ok.error(), kExitFailure);
        }
    }
    std::printf("frond trace: %zu rows, %g s at dt %g s -> %s%s%s\n", rows->size(), seconds,
                double(scene.motion.dt), a.csv.c_str(), a.svg.empty() ? "" : ", ", a.svg.c_str());
    return kExitOk;
}

}  // namespace

Command addTraceCommand(CLI::App& root) {
    auto args = std::make_shared<TraceArgs>();
    CLI::App* app = root.add_subcommand(
        "trace", "Run the motion model without rendering: one CSV row per step, and a plot");
    app->footer(
        "The CSV has a header line and then one row per step, the rest pose first at t = 0, so\n"
        "ceil(seconds / dt) + 1 rows. Columns: t,wind_x,wind_y,wind_z,stem_tip_x,stem_tip_y,\n"
        "stem_tip_z,leaf_tip_x,leaf_tip_y,leaf_tip_z,leaf_normal_x,leaf_normal_y,leaf_normal_z,\n"
        "restoring,oscillating: seconds, the wind of the step (wind units), the first stem's tip\n"
        "and leaf 0's tip (metres, world space, +Y up, the plant alone at the origin), the normal\n"
        "of leaf 0's tip segment, and how many segment-axes are in restoration and oscillation\n"
        "mode. Numbers are %.9g; the same flags and seed give a byte-identical file.\n"
        "With --probe, then probe_x,probe_y,probe_z,probe_mode_x,probe_mode_y,probe_mode_z: the\n"
        "segment's shown deflection per axis of its own frame (radians, with gravity's rest droop)\n"
        "and its modes (0 following, 1 restoration, 2 oscillation). SEGMENT is an index or\n"
        "stem-tip, stem-mid, leaf-tip (the first stem's or leaf's).\n" + std::string(kSegmentNumbering) +
        "\nN is --segments, the segments per part.");
    app->add_option("--scene", args->scene, "Scene file (JSON; docs/scene-format.md): its plant, "
                                            "motion and wind")
        ->option_text("FILE");
    addModelFlag(*app, args->model);
    app->add_option("--seconds", args->seconds,
                    "Simulated time (default: the scene's frames / fps, 2 s for the default scene; "
                    "at most 3600, and at most 1000000 steps)")
        ->check(finiteNumber() & CLI::Range(0.0, kMaxTraceSeconds))->option_text("S");
    app->add_option("--dt", args->dt,
                    "Fixed timestep in seconds (default: the scene's motion.dt, 1/120; at most "
                    "1/30, tested down to 1/240)")
        ->check(finiteNumber() & CLI::Range(1e-5, double(kMaxDt)))->option_text("DT");
    app->add_option("--segments", args->segments, "Segments per stem or leaf (default 20)")
        ->check(CLI::Range(1, kMaxSegments))->option_text("N");
    app->add_option("--seed", args->seed, "Seed of the randomised wind, like --wind-seed (default 1)")
        ->check(CLI::Range(int64_t(0), int64_t(2147483647)))->option_text("S");
    app->add_option("--csv", args->csv, "Write the trace here (required)")->required()->option_text("FILE");
    app->add_option("--svg", args->svg,
                    "Also plot the stem and leaf tips' displacement from rest over time, with the "
                    "wind and the mode counts below and the cut marked (like the paper's Figure 9)")
        ->option_text("FILE");
    app->add_option("--probe", args->probe,
                    "Also write one segment's deflection and modes per step: a segment index, or "
                    "stem-tip, stem-mid, leaf-tip (see below); --svg then plots it")
        ->option_text("SEGMENT");
    addWindFlags(*app, args->wind);
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
