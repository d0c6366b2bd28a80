// The trace behind `frond trace` and the motion tests. Time is step * dt rather than a running
// sum so that long traces do not drift.
#include "engine/sim/trace.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/base/interrupt.h"
#include "engine/sim/batch.h"

namespace frond {

namespace {

// The first segment of the first part of `kind`, or -1.
int firstSegmentOf(const Skeleton& skeleton, std::span<const Part> parts, PartKind kind) {
    for (size_t p = 0; p < parts.size() && p < skeleton.partFirstSegment.size(); ++p)
        if (parts[p].kind == kind && skeleton.partFirstSegment[p] >= 0) return skeleton.partFirstSegment[p];
    return -1;
}

float chordToRadians(float c) { return 2.0f * std::asin(std::clamp(0.5f * c, -1.0f, 1.0f)); }

}  // namespace

Result<int> resolveProbe(const Skeleton& skeleton, std::span<const Part> parts, const std::string& name) {
    const int count = static_cast<int>(skeleton.segments.size());
    const int perPart = skeleton.segmentsPerPart;
    auto named = [&](PartKind kind, int inPart, const char* what) -> Result<int> {
        int first = firstSegmentOf(skeleton, parts, kind);
        if (first < 0) return Error{"--probe " + name + ": the plant has no " + what};
        return first + inPart;
    };
    if (name == "stem-tip") return named(PartKind::Stem, perPart - 1, "stem");
    if (name == "stem-mid") return named(PartKind::Stem, perPart / 2, "stem");
    if (name == "leaf-tip") return named(PartKind::Leaf, perPart - 1, "leaf");
    char* end = nullptr;
    errno = 0;
    const long index = name.empty() ? 0 : std::strtol(name.c_str(), &end, 10);
    if (name.empty() || *end != '\0' || errno != 0 || index < 1 || index >= count)
        return Error{"--probe: \"" + name + "\" is not a segment index in 1.." + std::to_string(count - 1) +
                     " nor stem-tip, stem-mid or leaf-tip"};
    return static_cast<int>(index);
}

TraceRow traceRow(const SimState& state, glm::vec3 wind, int probe) {
    TraceRow row;
    row.t = state.time;
    row.wind = wind;
    if (state.stemTip >= 0) row.stemTip = segmentTipPosition(state, state.stemTip);
    if (state.leafTip >= 0) {
        row.leafTip = segmentTipPosition(state, state.leafTip);
        row.leafNormal = segmentNormal(state, state.leafTip);
    }
    ModeCounts counts = countModes(state);
    row.restoring = counts.restoring;
    row.oscillating = counts.oscillating;
    if (probe >= 0) {
        const glm::vec3 c = state.shown[static_cast<size_t>(probe)];
        row.probe = glm::vec3(chordToRadians(c.x), chordToRadians(c.y), chordToRadians(c.z));
        row.probeMode = state.mode[static_cast<size_t>(probe)];
    }
    return row;
}

void traceForces(TraceRow& row, const Forces& forces, double stepStart, float dt, size_t plant) {
    if (!forces.active) return;
    row.push = pushSum(forces.def, stepStart, dt);
    row.maxPenetration = forces.plants[plant].maxPenetration;
    row.maxPenetrationAfter = forces.plants[plant].maxPenetrationAfter;
    row.rainHits = forces.plants[plant].rainHits;
}

Result<std::vector<TraceRow>> traceSim(const Skeleton& skeleton, std::span<const Part> parts,
                                       const SimDef& def, const WindDef& windDef, double seconds,
                                       int probe, SimPath path, const ForcesDef& forcesDef) {
    if (path == SimPath::Compute) return Error{"traceSim: the compute path traces through engine/gpu"};
    if (!(std::isfinite(seconds) && seconds >= 0.0 && seconds <= 1e6)) {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, "trace.seconds: must be in 0..1e6, got %g", seconds);
        return Error{buffer};
    }
    if (probe != -1 && (probe < 1 || static_cast<size_t>(probe) >= skeleton.segments.size()))
        return Error{"trace.probe: must be a segment index in 1.." + std::to_string(skeleton.segments.size() - 1) +
                     ", got " + std::to_string(probe)};
    if (Status s = validateWindDef(windDef); !s) return Error{s.error()};
    if (Status s = validateForcesDef(forcesDef); !s) return Error{s.error()};
    Result<SimState> created = createSim(skeleton, parts, def);
    if (!created) return Error{created.error()};
    SimState& state = *created;
    const glm::mat4 placement(1.0f);
    const Skeleton* shape = &skeleton;
    Forces forces = createForces(forcesDef, std::span<SimState>(&state, 1), std::span<const glm::mat4>(&placement, 1), def,
                                 false, std::span<const Skeleton* const>(&shape, 1));
    PlantStepper stepper(state, path);
    Wind wind = createWind(windDef);

    // dt is a float: --dt 0.01 is 0.00999999978, and 2 s over that is 200.0000045, which must be
    // 200 steps, not 201. The slack covers the float's relative rounding (2^-24) with margin.
    const double ratio = seconds / static_cast<double>(def.dt);
    auto steps = static_cast<int64_t>(std::ceil(ratio * (1.0 - 1e-7) - 1e-9));
    std::vector<TraceRow> rows;
    rows.reserve(static_cast<size_t>(steps) + 1);
    rows.push_back(traceRow(state, sampleWind(wind, 0.0), probe));
    for (int64_t k = 0; k < steps && interruptSignal() == 0; ++k) {
        // Step k blows with the wind at its start (the one clock, sim.h), split at a cut or a
        // push's start or end inside it (stepInParts): each takes effect at its time for every dt.
        const double t = stepStartTime(k, def.dt);
        const float share = std::min(cutShare(wind, t, def.dt), pushShare(forces, 0, t, def.dt));
        const glm::vec3 w = stepWind(wind, t, def.dt), after = stepWind(wind, t, def.dt, share);
        applyForces(forces, 0, state, k, def.dt, share);
        // cannot fail: the wind and dt were validated
        stepInParts(forces, 0, state, def.dt, share, w, after, [&](glm::vec3 wi, float h) { return stepper.step(wi, h); });
        state.time = stepStartTime(k + 1, def.dt);
        if (resolveColliders(forces, 0, state, state.time, def.dt)) stepper.reload();
        TraceRow row = traceRow(state, w, probe);
        traceForces(row, forces, stepStartTime(k, def.dt), def.dt);
        rows.push_back(row);
    }
    return rows;
}

int formatProbeCsv(char* out, size_t size, const TraceRow& row) {
    return std::snprintf(out, size, ",%.9g,%.9g,%.9g,%d,%d,%d", double(row.probe.x), double(row.probe.y),
                         double(row.probe.z), int(row.probeMode[0]), int(row.probeMode[1]),
                         int(row.probeMode[2]));
}

}  // namespace frond
