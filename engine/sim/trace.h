// Runs the motion model without rendering and records what `frond trace` writes: one row per
// step (plus the rest pose at t = 0) of the wind, the stem's and leaf 0's tip positions, leaf 0's
// tip normal, and how many segment-axes are in restoration and oscillation mode. Model space.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/plant/plant.h"
#include "engine/sim/sim.h"
#include "engine/sim/wind.h"

namespace frond {

struct TraceRow {
    double t = 0.0;                 // s
    glm::vec3 wind{0.0f};           // the wind of the step that ended at t, sampled at its start
    glm::vec3 stemTip{0.0f};        // zero when the plant has no stem
    glm::vec3 leafTip{0.0f};        // zero when it has no leaf
    glm::vec3 leafNormal{0.0f};
    int restoring = 0, oscillating = 0;
};

// The row for the state as it is now.
TraceRow traceRow(const SimState& state, glm::vec3 wind);

// Creates a sim and a wind from the definitions and steps it for `seconds` at def.dt,
// ceil(seconds / dt) steps (with a relative slack of 1e-7, so that a dt rounded to float adds
// no step); rows receives steps + 1 rows. An invalid definition or a negative or non-finite
// `seconds` is an error naming the field.
Result<std::vector<TraceRow>> traceSim(const Skeleton& skeleton, std::span<const Part> parts,
                                       const SimDef& def, const WindDef& wind, double seconds);

}  // namespace frond
