#include "engine/app/trace_files.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/base/interrupt.h"
#include "engine/model/model.h"
#include "engine/stage/stage.h"

namespace frond::app {

const char* const kTraceCsvHeader =
    "t,wind_x,wind_y,wind_z,stem_tip_x,stem_tip_y,stem_tip_z,leaf_tip_x,leaf_tip_y,leaf_tip_z,"
    "leaf_normal_x,leaf_normal_y,leaf_normal_z,restoring,oscillating,push_fx,push_fy,push_fz,max_penetration,"
    "max_penetration_after,rain_hits\n";

Status checkTraceLength(const Scene& scene, double seconds) {
    const double steps = std::ceil(seconds / double(scene.motion.dt) * (1.0 - 1e-7) - 1e-9);  // as traceSim
    if (steps <= kMaxTraceSteps) return {};
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "--seconds %g at --dt %g is %.3g steps; at most %.0f",
                  seconds, double(scene.motion.dt), steps, kMaxTraceSteps);
    return Error{buffer};
}

Result<SceneTrace> traceScene(const Scene& scene, double seconds, const std::string& probe) {
    PlantMesh mesh;
    if (scene.model.file.empty()) {
        mesh = generatePlant(scene.plant);
    } else {
        Result<StageModel> model = loadStageModel(scene);
        if (!model) return Error{model.error()};
        mesh = model->variants[0]->plant;
    }
    const Skeleton skeleton = segmentPlant(mesh, scene.segments);
    SceneTrace out;
    if (!probe.empty()) {
        Result<int> segment = resolveProbe(skeleton, mesh.parts, probe);
        if (!segment) return Error{segment.error()};
        out.probe = *segment;
    }
    Result<std::vector<TraceRow>> rows =
        traceSim(skeleton, mesh.parts, scene.motion, scene.wind, seconds, out.probe, scene.sim, scene.forces);
    if (!rows) return Error{rows.error()};
    out.rows = std::move(*rows);
    return out;
}

Result<SceneTrace> traceFieldPlant(const Scene& scene, double seconds, int plant, const std::string& probe) {
    Result<Stage> built = buildStage(scene);
    if (!built) return Error{built.error()};
    Stage& stage = *built;
    if (plant < 0 || size_t(plant) >= stage.plants.size())
        return Error{"--plant: the field has " + std::to_string(stage.plants.size()) + " plant(s), 0 to " +
                     std::to_string(stage.plants.size() - 1) + "; got " + std::to_string(plant)};
    const size_t k = size_t(plant);
    const PlantVariant& variant = stage.variants[stage.plants[k].variant];
    SceneTrace out;
    if (!probe.empty()) {
        Result<int> segment = resolveProbe(variant.skeleton, variant.mesh.parts, probe);
        if (!segment) return Error{segment.error()};
        out.probe = *segment;
    }
    if (Status ok = startMotion(stage, scene); !ok) return Error{ok.error()};
    syncPlantStates(stage);
    StageMotion& m = stage.motion;
    SimState& state = m.sims[k];
    PlantStepper stepper(state, scene.sim == SimPath::Scalar ? SimPath::Scalar : SimPath::Batched);
    const double ratio = seconds / double(m.def.dt);  // as traceSim counts
    const auto steps = int64_t(std::ceil(ratio * (1.0 - 1e-7) - 1e-9));
    out.rows.reserve(size_t(steps) + 1);
    out.rows.push_back(traceRow(state, plantWind(stage, k, 0), out.probe));
    // The inner loop of the stage's own stepPlants (stage.cpp), for this plant alone.
    for (int64_t step = 0; step < steps && interruptSignal() == 0; ++step) {
        glm::vec3 w;
        if (!stepPlantInParts(stage, k, step, [&](glm::vec3 wi, float h) { return stepper.step(wi, h); }, &w))
            return Error{"--plant " + std::to_string(plant) + ": the wind at t = " +
                         std::to_string(stepStartTime(step, m.def.dt)) + " s is not finite"};
        state.time = stepStartTime(step + 1, m.def.dt);
        if (resolveColliders(m.forces, k, state, state.time, m.def.dt)) stepper.reload();
        TraceRow row = traceRow(state, w, out.probe);
        traceForces(row, m.forces, stepStartTime(step, m.def.dt), m.def.dt, k);
        out.rows.push_back(row);
    }
    return out;
}

namespace {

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

}  // namespace

std::string traceCsv(const std::vector<TraceRow>& rows, bool probe) {
    std::string text = kTraceCsvHeader;
    if (probe) text.insert(text.size() - 1, kProbeCsvHeader);
    text.reserve(rows.size() * 200 + text.size());
    char line[512];
    for (const TraceRow& r : rows) {
        // %.9g: every float column reads back to the same float; t is step * dt.
        const int n = std::snprintf(
            line, sizeof line,
            "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%lld\n",
            r.t, double(r.wind.x), double(r.wind.y), double(r.wind.z), double(r.stemTip.x),
            double(r.stemTip.y), double(r.stemTip.z), double(r.leafTip.x), double(r.leafTip.y),
            double(r.leafTip.z), double(r.leafNormal.x), double(r.leafNormal.y),
            double(r.leafNormal.z), r.restoring, r.oscillating, double(r.push.x), double(r.push.y),
            double(r.push.z), double(r.maxPenetration), double(r.maxPenetrationAfter),
            static_cast<long long>(r.rainHits));
        text.append(line, size_t(n) - 1);  // the probe's columns go before the newline
        if (probe) text.append(line, size_t(formatProbeCsv(line, sizeof line, r)));
        text += '\n';
    }
    return text;
}

Plot tracePlot(const std::vector<TraceRow>& rows, const Scene& scene, const std::string& name, int probe) {
    Plot plot;
    plot.title = "frond trace: " + name + ", " + windTitle(scene.wind);
    plot.xLabel = "time (s)";
    std::vector<double> wind, push, restoring, oscillating;
    for (const TraceRow& r : rows) {
        plot.x.push_back(r.t);
        wind.push_back(double(glm::length(r.wind)));
        push.push_back(double(glm::length(r.push)));
        restoring.push_back(double(r.restoring));
        oscillating.push_back(double(r.oscillating));
    }
    PlotPanel tips{"tip displacement (mm)", {}, 2.2, true};
    tips.series.push_back({"stem tip", signedDisplacement(rows, &TraceRow::stemTip), "#1f5fa8", false});
    tips.series.push_back({"leaf 0 tip", signedDisplacement(rows, &TraceRow::leafTip), "#2e9e3e", false});
    PlotPanel windPanel{"|wind| (wind units)", {{"wind magnitude", wind, "#444444", false}}, 1.0, true};
    if (!scene.forces.pushes.empty()) {
        windPanel.yLabel = "|wind|, |push| (wind units)";
        windPanel.series.push_back({"push magnitude", push, "#c0392b", true});
    }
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
    for (const PushDef& p : scene.forces.pushes) {
        plot.markers.push_back({p.t0, "push"});
        plot.markers.push_back({p.t1, "release"});
    }
    return plot;
}

}  // namespace frond::app
