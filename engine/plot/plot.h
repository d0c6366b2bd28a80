// Line plots as SVG, for `frond trace --svg` (the tip displacement over time, like the paper's
// Figure 9): stacked panels that share one x axis, each with its own y axis, ticks, grid, axis
// labels and legend, and vertical markers (a wind cut) through every panel. Plain text out; no
// fonts or libraries beyond what any browser or image viewer has.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/base/result.h"

namespace frond {

struct PlotSeries {
    std::string label;       // legend text
    std::vector<double> y;   // one value per Plot::x; non-finite values are drawn as 0
    std::string color = "#1f77b4";  // any SVG colour
    bool dashed = false;
};

struct PlotPanel {
    std::string yLabel;      // axis label with its unit, e.g. "displacement (mm)"
    std::vector<PlotSeries> series;
    double weight = 1.0;     // share of the plot's height, relative to the other panels
    bool includeZero = true; // the y range always contains 0
};

struct PlotMarker {
    double x = 0.0;
    std::string label;       // written at the top of the first panel
};

struct Plot {
    std::string title;
    std::string xLabel;              // e.g. "time (s)"
    std::vector<double> x;           // non-decreasing
    std::vector<PlotPanel> panels;   // top to bottom
    std::vector<PlotMarker> markers; // dashed vertical lines; those outside the x range are skipped
    int width = 960, height = 640;   // px
};

// The whole SVG document. A series of more points than the panel has pixel columns is reduced
// to each column's first, lowest, highest and last point, so peaks survive and a trace of an
// hour stays a file of a few hundred kilobytes.
std::string plotSvg(const Plot& plot);

// Tick positions covering [lo, hi] at a "nice" step (1, 2 or 5 times a power of ten), about
// `target` of them; the first is <= lo and the last >= hi. lo < hi, target >= 2.
std::vector<double> niceTicks(double lo, double hi, int target);


}  // namespace frond
