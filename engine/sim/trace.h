// Runs the motion model without rendering and records what `frond trace` writes: one row per
// step (plus the rest pose at t = 0) of the wind, the stem's and leaf 0's tip positions, leaf 0's
// tip normal, how many segment-axes are in restoration and oscillation mode, and optionally one
// probed segment's shown deflection and modes per axis (the paper's Figure 9). Model space.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/plant/plant.h"
#include "engine/sim/forces.h"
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
    // The probed segment (traceSim's `probe`), zero without one: its shown deflection per axis of
    // its own frame, radians (2 asin(c / 2) of the chord deflection c; x tips toward local +x, y
    // toward +y, z the roll, which stems never have), including the rest droop of gravity, and
    // its mode per axis.
    glm::vec3 probe{0.0f};
    std::array<AxisMode, 3> probeMode{AxisMode::None, AxisMode::None, AxisMode::None};
    // Forces (engine/sim/forces.h), zero without them.
    glm::vec3 push{0.0f};           // the sum of the pushes acting in the step that ended at t,
                                    // each weighted by the share of the step it covers
    float maxPenetration = 0.0f;    // m: the deepest point of any segment's capsule inside any
                                    // collider in that step before the contact resolved it (over
                                    // the sphere's sweep)
    float maxPenetrationAfter = 0.0f;  // m: the same after the resolve
    int64_t rainHits = 0;           // drops landed so far
};

// How segments are numbered, for `frond info` and `frond trace --help`: three lines, no final
// newline.
inline constexpr const char* kSegmentNumbering =
    "Segments are numbered from 1 (0 is the plant's unmoving anchor): part by part, each part\n"
    "after the part it hangs from and otherwise in the model's order, root to tip within a part,\n"
    "so segment k (1-based) of the i-th segmented part in that order is (i - 1) * N + k.";

// The segment a --probe names: a segment index (1 .. segments - 1), or `stem-tip` (the first
// stem's last segment), `stem-mid` (the first stem's segment at half its length, index
// segmentsPerPart / 2 in the part) or `leaf-tip` (the first leaf's last segment). An Error
// names the flag and the value.
Result<int> resolveProbe(const Skeleton& skeleton, std::span<const Part> parts, const std::string& name);

// The row for the state as it is now; `probe` a segment index, or -1 for none.
TraceRow traceRow(const SimState& state, glm::vec3 wind, int probe = -1);
// Its force columns from plant `plant` of `forces` after the step of dt that started at `stepStart`
// (nothing when the forces are inactive).
void traceForces(TraceRow& row, const Forces& forces, double stepStart, float dt, size_t plant = 0);

// Creates a sim and a wind from the definitions and steps it for `seconds` at def.dt,
// ceil(seconds / dt) steps (with a relative slack of 1e-7, so that a dt rounded to float adds
// no step); rows receives steps + 1 rows. Step k blows with the wind at stepStartTime(k, dt)
// (sim.h), split at a cut or a push's start or end inside it (stepInParts, forces.h), as the
// stage does. `probe` is a segment index from resolveProbe, or -1. An invalid
// definition, a probe out of range, or a negative or non-finite `seconds` is an error naming
// the field.
// `path` is the CPU implementation that steps it (SimPath::Compute is engine/gpu's: refused).
// `forces` act on the plant, which stands at the origin unturned (an invalid one is an error).
// Once an interrupt was asked for (engine/base/interrupt.h) it stops: fewer rows.
Result<std::vector<TraceRow>> traceSim(const Skeleton& skeleton, std::span<const Part> parts,
                                       const SimDef& def, const WindDef& wind, double seconds,
                                       int probe = -1, SimPath path = SimPath::Scalar,
                                       const ForcesDef& forces = {});

// The probe's CSV columns after the others, for `frond trace --probe`: the header text
// ",probe_x,probe_y,probe_z,probe_mode_x,probe_mode_y,probe_mode_z" (no newline), and a row's
// values in the same order (%.9g radians; modes 0 following, 1 restoration, 2 oscillation)
// written to `out`, each after a comma; returns the characters written (as snprintf).
inline constexpr const char* kProbeCsvHeader =
    ",probe_x,probe_y,probe_z,probe_mode_x,probe_mode_y,probe_mode_z";
int formatProbeCsv(char* out, size_t size, const TraceRow& row);

}  // namespace frond
