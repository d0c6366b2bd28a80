// The trace behind `frond trace` and the motion tests. Time is step * dt rather than a running
// sum so that long traces do not drift.
#include "engine/sim/trace.h"

#include <cmath>
#include <cstdio>

namespace frond {

TraceRow traceRow(const SimState& state, glm::vec3 wind) {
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
    return row;
}

Result<std::vector<TraceRow>> traceSim(const Skeleton& skeleton, std::span<const Part> parts,
                                       const SimDef& def, const WindDef& windDef, double seconds) {
    if (!(std::isfinite(seconds) && seconds >= 0.0 && seconds <= 1e6)) {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, "trace.seconds: must be in 0..1e6, got %g", seconds);
        return Error{buffer};
    }
    if (auto e = validateWindDef(windDef)) return *e;
    Result<SimState> created = createSim(skeleton, parts, def);
    if (!created) return Error{created.error()};
    SimState& state = *created;
    Wind wind = createWind(windDef);

    // dt is a float: --dt 0.01 is 0.00999999978, and 2 s over that is 200.0000045, which must be
    // 200 steps, not 201. The slack covers the float's relative rounding (2^-24) with margin.
    const double ratio = seconds / static_cast<double>(def.dt);
    auto steps = static_cast<int64_t>(std::ceil(ratio * (1.0 - 1e-7) - 1e-9));
    std::vector<TraceRow> rows;
    rows.reserve(static_cast<size_t>(steps) + 1);
    rows.push_back(traceRow(state, sampleWind(wind, 0.0)));
    for (int64_t i = 1; i <= steps; ++i) {
        // The step from t - dt to t blows with the wind at its start: a cut at a multiple of
        // dt then takes effect at the same instant for every dt.
        glm::vec3 w = sampleWind(wind, static_cast<double>(i - 1) * static_cast<double>(def.dt));
        stepSim(state, w, def.dt);  // cannot fail: the wind and dt were validated
        state.time = static_cast<double>(i) * static_cast<double>(def.dt);
        rows.push_back(traceRow(state, w));
    }
    return rows;
}

}  // namespace frond
