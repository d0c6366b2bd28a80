// frond trace: the motion model without rendering, one CSV row per fixed step, and optionally a
// plot of the tips' motion over time like the paper's Figure 9 (engine/app/trace_files.h).
// No Vulkan, except with --sim gpu: the compute pass steps (engine/app/trace_device.h).
#include <cstdio>
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "command.h"
#include "engine/app/trace_device.h"
#include "engine/app/trace_files.h"
#include "engine/base/file.h"
#include "engine/base/interrupt.h"

namespace frond::cli {

namespace {

const std::string kCmd = "trace";

struct TraceArgs {
    app::SceneFlags flags;
    std::string csv, svg, probe;
    double seconds = -1.0;  // negative: the scene's render duration
    double dt = 0.0;        // 0: the scene's motion.dt
    int plant = -1;         // --plant K: plant K of the field; negative: the plant alone
};

// The scene with trace's own flags applied, its length checked, or the error.
Status resolveTrace(const TraceArgs& a, Scene& scene, double& seconds) {
    if (a.dt != 0.0) scene.motion.dt = float(a.dt);
    seconds = a.seconds >= 0.0 ? a.seconds : double(scene.render.frames) / double(scene.render.fps);
    if (Status s = app::checkTraceLength(scene, seconds); !s) return s;
    const std::string& f = a.flags.scene.empty() ? a.flags.model : a.flags.scene;
    const std::string where = f.empty() ? std::string("default scene") : f;
    if (Status s = validateSimDef(scene.motion); !s) return Error{where + ": " + s.error()};
    if (Status s = validateWindDef(scene.wind); !s) return Error{where + ": " + s.error()};
    return {};
}

// The plot's name for what was traced: the model's or the scene's file name.
std::string traceName(const app::SceneFlags& f) {
    if (!f.model.empty()) return std::filesystem::path(f.model).filename().string();
    if (!f.scene.empty()) return std::filesystem::path(f.scene).filename().string();
    return "default scene";
}

const std::string kNoDevice = "--sim gpu: ";

// --sim gpu: the steps on the device. No device is an Error starting with kNoDevice (exit 1,
// as render's); `messages` receives the validation layer's count.
Result<app::SceneTrace> traceOnDevice(const TraceArgs& a, const Scene& scene, double seconds, int& messages) {
    Result<gpu::Context> created = gpu::createContext(contextOptions(a.flags));
    if (!created) return Error{kNoDevice + created.error()};
    if (Status runs = gpu::checkSimPass(*created); !runs) {
        gpu::destroyContext(*created);
        return Error{"--sim gpu: " + runs.error() + "; use --sim cpu"};  // exit 2
    }
    Result<app::SceneTrace> trace = app::traceSceneOnDevice(*created, scene, seconds, a.probe);
    messages = gpu::validationMessages(*created);
    gpu::destroyContext(*created);
    return trace;
}

// Why --csv or --svg cannot be written (a link, a device, a directory), before any work.
Status checkOutputs(const TraceArgs& a) {
    if (Status s = checkOutputFlag("--csv", a.csv); !s) return s;
    return checkOutputFlag("--svg", a.svg);
}

// The CSV and the plot in place together or neither, or the line naming the flag.
Status writeOutputs(const TraceArgs& a, const std::string& csv, const std::string& svg) {
    PendingFiles pending;
    Result<PendingFile> csvFile = writeTemporaryFile(a.csv, csv);
    if (!csvFile) return Error{"--csv " + csvFile.error()};
    pending.add(std::move(*csvFile));
    if (!a.svg.empty()) {
        Result<PendingFile> svgFile = writeTemporaryFile(a.svg, svg);
        if (!svgFile) return Error{"--svg " + svgFile.error()};
        pending.add(std::move(*svgFile));
    }
    Status ok = pending.commit();
    if (ok) return {};
    return Error{(ok.error().rfind(a.csv + ":", 0) == 0 ? "--csv " : "--svg ") + ok.error()};
}

int run(const TraceArgs& a) {
    installInterruptHandlers();  // the steps stop at the next one; nothing is written
    Result<Scene> scene = app::sceneFromFlags(a.flags);
    if (!scene) return fail(kCmd, scene.error(), kExitUsage);
    double seconds = 0.0;
    if (Status s = resolveTrace(a, *scene, seconds); !s) return fail(kCmd, s.error(), kExitUsage);
    if (Status s = checkOutputs(a); !s) return fail(kCmd, s.error(), kExitFailure);
    int messages = 0;
    if (a.plant >= 0 && scene->sim == SimPath::Compute)
        return fail(kCmd, "--plant with --sim gpu: the device traces the plant alone; use --sim cpu or scalar", kExitUsage);
    Result<app::SceneTrace> trace = a.plant >= 0                   ? app::traceFieldPlant(*scene, seconds, a.plant, a.probe)
                                    : scene->sim == SimPath::Compute ? traceOnDevice(a, *scene, seconds, messages)
                                                                     : app::traceScene(*scene, seconds, a.probe);
    if (!trace) return fail(kCmd, trace.error(), trace.error().rfind(kNoDevice, 0) == 0 ? kExitFailure : kExitUsage);
    const std::vector<TraceRow>& rows = trace->rows;
    std::string svg;
    Status written;
    const bool writing = interruptSignal() == 0;  // a signal before this point: nothing is written
    if (writing) {
        if (!a.svg.empty()) svg = plotSvg(app::tracePlot(rows, *scene, traceName(a.flags), trace->probe));
        written = writeOutputs(a, app::traceCsv(rows, trace->probe >= 0), svg);
    }
    if (const int signal = interruptSignal(); signal != 0 && (!writing || !written)) {
        char line[160];
        std::snprintf(line, sizeof line, "interrupted (%s) at t = %g s of %g s; nothing written",
                      interruptName(signal).c_str(), rows.back().t, seconds);
        return fail(kCmd, line, interruptExitCode(signal));
    }
    if (!written) return fail(kCmd, written.error() + "; nothing written", kExitFailure);
    std::printf("frond trace: %zu rows, %g s at dt %g s -> %s%s%s\n", rows.size(), seconds,
                double(scene->motion.dt), a.csv.c_str(), a.svg.empty() ? "" : ", ", a.svg.c_str());
    if (messages > 0) return fail(kCmd, "the Vulkan validation layer reported messages (printed above)", kExitValidation);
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
        "restoring,oscillating,push_fx,push_fy,push_fz,max_penetration,max_penetration_after,\n"
        "rain_hits: seconds, the\n"
        "wind of the step (wind units), the first stem's tip and leaf 0's tip (metres, world\n"
        "space, +Y up, the plant alone at the origin), the normal of leaf 0's tip segment, how\n"
        "many segment-axes are in restoration and oscillation mode, the sum of the pushes acting\n"
        "in the step (wind units), the deepest point of any segment's capsule inside a sphere\n"
        "in the step before the contact resolved it and after (metres) and the rain drops\n"
        "landed so far (zero without --push, --sphere, --rain).\n"
        "Numbers are %.9g; the same flags and seed give a byte-identical file.\n"
        "With --probe, then probe_x,probe_y,probe_z,probe_mode_x,probe_mode_y,probe_mode_z: the\n"
        "segment's shown deflection per axis of its own frame (radians, with gravity's rest droop)\n"
        "and its modes (0 following, 1 restoration, 2 oscillation). SEGMENT is an index or\n"
        "stem-tip, stem-mid, leaf-tip (the first stem's or leaf's).\n" + std::string(kSegmentNumbering) +
        "\nN is --segments, the segments per part.");
    app::addSceneFlags(*app, args->flags,
                       app::kSceneFlag | app::kModelFlag | app::kSegmentsFlag | app::kSeedFlag | app::kPlantsFlag |
                           app::kWindFlags | app::kForceFlags | app::kSimFlag | app::kDeviceFlags);
    app->add_option("--seconds", args->seconds,
                    "Simulated time (default: the scene's frames / fps, 2 s for the default scene; "
                    "at most 3600, and at most 1000000 steps)")
        ->check(app::finiteNumber() & CLI::Range(0.0, app::kMaxTraceSeconds))->option_text("S");
    app->add_option("--dt", args->dt,
                    "Fixed timestep in seconds (default: the scene's motion.dt, 1/120; at most "
                    "1/30, tested down to 1/240)")
        ->check(app::finiteNumber() & CLI::Range(1e-5, double(kMaxDt)))->option_text("DT");
    app->add_option("--csv", args->csv, "Write the trace here (required)")->required()->option_text("FILE");
    app->add_option("--svg", args->svg,
                    "Also plot the stem and leaf tips' displacement from rest over time, with the "
                    "wind and the mode counts below and the cut marked (like the paper's Figure 9)")
        ->option_text("FILE");
    app->add_option("--probe", args->probe,
                    "Also write one segment's deflection and modes per step: a segment index, or "
                    "stem-tip, stem-mid, leaf-tip (see below); --svg then plots it")
        ->option_text("SEGMENT");
    app->add_option("--plant", args->plant,
                    "Trace plant K of the scene's field (--plants, field.*) at its place, with the wind "
                    "and forces it meets there; columns in its own model frame (default: the plant "
                    "alone at the origin)")
        ->check(CLI::Range(0, 100000))->option_text("K");
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
