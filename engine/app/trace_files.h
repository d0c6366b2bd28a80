// frond trace's work and outputs: the motion model of a scene's plant without rendering, one
// row per fixed step, written as CSV, and plotted like the paper's Figure 9. No Vulkan.
#pragma once

#include <string>
#include <vector>

#include "engine/plot/plot.h"
#include "engine/scene/scene.h"
#include "engine/sim/trace.h"

namespace frond::app {

// The CSV's header line (with its newline); `frond trace --help` documents each column.
extern const char* const kTraceCsvHeader;

// Documented limits (docs/scene-format.md, `frond trace --help`): an hour of simulated time,
// and a million steps, which keeps the rows in memory and the CSV under about 200 MB.
inline constexpr double kMaxTraceSeconds = 3600.0;
inline constexpr double kMaxTraceSteps = 1e6;

// Why `seconds` at the scene's dt is more steps than kMaxTraceSteps, if it is.
Status checkTraceLength(const Scene& scene, double seconds);

// What traceScene traced: one row per step, and the probed segment (-1: none).
struct SceneTrace {
    std::vector<TraceRow> rows;
    int probe = -1;
};

// The scene's plant alone, at the origin and unturned (its model space is the world's), traced
// for `seconds`: a field's other plants and its gusts play no part. A model's probes are its
// first stem part's tip and its first leaf part's tip (zero when it has none). `probe`, when
// not empty, names one segment to follow as resolveProbe reads it (an index, stem-tip,
// stem-mid, leaf-tip). An Error names the model file, the motion field or the probe.
Result<SceneTrace> traceScene(const Scene& scene, double seconds, const std::string& probe = {});

// Plant `plant` of the scene's field (engine/stage: its variant, its place, turn and scale),
// traced for `seconds` with the wind it has at its place (its gust delay and the front's
// scaling, in its own frame) and the forces as they meet it there; the columns are in its model
// frame, as the lone plant's are. Only that plant is stepped: plants do not act on each other,
// so it moves exactly as it does in the running field (tests/unit/trace_plant_test.cpp). An
// Error names --plant and the field's size, the model, the motion field or the probe.
Result<SceneTrace> traceFieldPlant(const Scene& scene, double seconds, int plant, const std::string& probe = {});

// The rows as CSV: the header, then one line per row, numbers as %.9g; with `probe`, the
// probe's six columns after the others (kProbeCsvHeader).
std::string traceCsv(const std::vector<TraceRow>& rows, bool probe = false);

// The tips' displacement from rest over time, the wind and the mode counts, the cut marked;
// with a probe (a segment index; -1: none) its deflection per axis as well, the paper's
// Figure 9. `name` (the model's or scene's file name) goes in the title.
Plot tracePlot(const std::vector<TraceRow>& rows, const Scene& scene, const std::string& name,
               int probe = -1);

}  // namespace frond::app
