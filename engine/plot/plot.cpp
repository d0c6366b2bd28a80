// The SVG writer behind `frond trace --svg`. Coordinates are written with one decimal (a tenth of
// a pixel), which keeps files small and the drawing exact to the eye.
#include "engine/plot/plot.h"

#include "engine/base/file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace frond {

namespace {

constexpr double kLeft = 84.0, kRight = 190.0, kTop = 46.0, kBottom = 58.0, kGap = 26.0;

std::string escapeXml(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, pattern, a, b, c, d);
    return buffer;
}

// A tick's label with as many decimals as the step needs, and no "-0".
std::string tickLabel(double v, double step) {
    if (std::fabs(v) < step * 1e-6) v = 0.0;
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    return buffer;
}

double finiteOrZero(double v) { return std::isfinite(v) ? v : 0.0; }

struct Frame {  // a panel's rectangle in pixels and the data range it shows
    double left, top, width, height;
    double x0, x1, y0, y1;
    double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
    double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

// Indices of the points to draw: all of them, or per pixel column its first, lowest, highest
// and last point, in order.
std::vector<size_t> pointsToDraw(const Frame& f, const std::vector<double>& x,
                                 const std::vector<double>& y) {
    const size_t n = std::min(x.size(), y.size());
    const auto columns = static_cast<size_t>(std::max(1.0, f.width));
    std::vector<size_t> keep;
    if (n <= 4 * columns) {
        for (size_t i = 0; i < n; ++i) keep.push_back(i);
        return keep;
    }
    size_t start = 0;
    while (start < n) {
        const double column = std::floor((x[start] - f.x0) / (f.x1 - f.x0) * double(columns));
        size_t end = start, lo = start, hi = start;
        while (end < n && std::floor((x[end] - f.x0) / (f.x1 - f.x0) * double(columns)) == column) {
            if (finiteOrZero(y[end]) < finiteOrZero(y[lo])) lo = end;
            if (finiteOrZero(y[end]) > finiteOrZero(y[hi])) hi = end;
            ++end;
        }
        size_t picks[4] = {start, std::min(lo, hi), std::max(lo, hi), end - 1};
        for (size_t p : picks)
            if (keep.empty() || keep.back() < p) keep.push_back(p);
        start = end;
    }
    return keep;
}

void drawSeries(std::string& svg, const Frame& f, const std::vector<double>& x,
                const PlotSeries& s) {
    svg += "<polyline fill=\"none\" stroke=\"" + escapeXml(s.color) + "\" stroke-width=\"1.6\"";
    if (s.dashed) svg += " stroke-dasharray=\"7 4\"";
    svg += " stroke-linejoin=\"round\" points=\"";
    for (size_t i : pointsToDraw(f, x, s.y))
        svg += format("%.1f,%.1f ", f.px(x[i]), f.py(finiteOrZero(s.y[i])));
    svg += "\"/>\n";
}

// The y range of a panel: its data (and 0), widened to nice ticks.
std::vector<double> panelTicks(const PlotPanel& panel) {
    double lo = panel.includeZero ? 0.0 : INFINITY, hi = panel.includeZero ? 0.0 : -INFINITY;
    for (const PlotSeries& s : panel.series)
        for (double v : s.y) {
            lo = std::min(lo, finiteOrZero(v));
            hi = std::max(hi, finiteOrZero(v));
        }
    if (!(lo < hi)) {
        const double pad = std::isfinite(lo) && lo != 0.0 ? std::fabs(lo) * 0.5 : 1.0;
        lo = (std::isfinite(lo) ? lo : 0.0) - pad;
        hi = (std::isfinite(hi) ? hi : 0.0) + pad;
    }
    return niceTicks(lo, hi, 5);
}

void drawPanel(std::string& svg, const Frame& f, const PlotPanel& panel,
               const std::vector<double>& yTicks, const std::vector<double>& xTicks,
               const std::vector<double>& x) {
    const double yStep = yTicks.size() > 1 ? yTicks[1] - yTicks[0] : 1.0;
    for (double t : xTicks)
        svg += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#e4e4e4\"/>\n",
                      f.px(t), f.top, f.px(t), f.top + f.height);
    for (double t : yTicks) {
        const bool zero = std::fabs(t) < yStep * 1e-6;
        svg += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"", f.left, f.py(t),
                      f.left + f.width, f.py(t));
        svg += zero ? " stroke=\"#9a9a9a\"/>\n" : " stroke=\"#e4e4e4\"/>\n";
        svg += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">", f.left - 6.0, f.py(t) + 4.0) +
               tickLabel(t, yStep) + "</text>\n";
    }
    const double midY = f.top + f.height / 2.0;
    svg += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 %.1f %.1f)\">",
                  f.left - 58.0, midY, f.left - 58.0, midY) +
           escapeXml(panel.yLabel) + "</text>\n";
    for (const PlotSeries& s : panel.series) drawSeries(svg, f, x, s);
    svg += format("<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#333\"/>\n",
                  f.left, f.top, f.width, f.height);
    double ly = f.top + 14.0;
    for (const PlotSeries& s : panel.series) {  // the legend, right of the panel
        const double lx = f.left + f.width + 14.0;
        svg += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke-width=\"2.5\"",
                      lx, ly - 4.0, lx + 26.0, ly - 4.0);
        svg += " stroke=\"" + escapeXml(s.color) + "\"" + (s.dashed ? " stroke-dasharray=\"7 4\"" : "") + "/>\n";
        svg += format("<text x=\"%.1f\" y=\"%.1f\">", lx + 32.0, ly) + escapeXml(s.label) + "</text>\n";
        ly += 18.0;
    }
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
    const double raw = (hi - lo) / double(std::max(1, target - 1));
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double norm = raw / magnitude;
    const double step = (norm <= 1.0 ? 1.0 : norm <= 2.0 ? 2.0 : norm <= 5.0 ? 5.0 : 10.0) * magnitude;
    const double first = std::floor(lo / step + 1e-9), last = std::ceil(hi / step - 1e-9);
    std::vector<double> ticks;
    for (double k = first; k <= last && ticks.size() < 64; k += 1.0) ticks.push_back(k * step);
    return ticks;
}

std::string plotSvg(const Plot& plot) {
    std::string svg = format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                             "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n",
                             plot.width, plot.height, plot.width, plot.height);
    svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    svg += format("<text x=\"%.1f\" y=\"24\" font-size=\"15\" font-weight=\"bold\">", kLeft) +
           escapeXml(plot.title) + "</text>\n";
    double x0 = plot.x.empty() ? 0.0 : plot.x.front(), x1 = plot.x.empty() ? 1.0 : plot.x.back();
    if (!(x1 > x0)) x1 = x0 + 1.0;
    std::vector<double> xTicks;
    for (double t : niceTicks(x0, x1, 9))
        if (t >= x0 - 1e-9 * (x1 - x0) && t <= x1 + 1e-9 * (x1 - x0)) xTicks.push_back(t);

    double weights = 0.0;
    for (const PlotPanel& p : plot.panels) weights += p.weight;
    const double n = double(plot.panels.size());
    const double available = double(plot.height) - kTop - kBottom - kGap * std::max(0.0, n - 1.0);
    const double width = double(plot.width) - kLeft - kRight;
    double top = kTop, bottom = kTop;
    for (const PlotPanel& panel : plot.panels) {
        const std::vector<double> yTicks = panelTicks(panel);
        const Frame f{kLeft, top, width, available * panel.weight / weights,
                      x0, x1, yTicks.front(), yTicks.back()};
        drawPanel(svg, f, panel, yTicks, xTicks, plot.x);
        bottom = top + f.height;
        top = bottom + kGap;
    }
    const Frame axis{kLeft, kTop, width, bottom - kTop, x0, x1, 0.0, 1.0};
    const double xStep = xTicks.size() > 1 ? xTicks[1] - xTicks[0] : 1.0;
    for (double t : xTicks)
        svg += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", axis.px(t), bottom + 18.0) +
               tickLabel(t, xStep) + "</text>\n";
    svg += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", kLeft + width / 2.0, bottom + 42.0) +
           escapeXml(plot.xLabel) + "</text>\n";
    for (const PlotMarker& m : plot.markers) {
        if (m.x < x0 || m.x > x1) continue;
        svg += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#d62728\" "
                      "stroke-width=\"1.4\" stroke-dasharray=\"4 3\"/>\n",
                      axis.px(m.x), kTop - 6.0, axis.px(m.x), bottom);
        svg += format("<text x=\"%.1f\" y=\"%.1f\" fill=\"#d62728\">", axis.px(m.x) + 4.0, kTop - 8.0) +
               escapeXml(m.label) + "</text>\n";
    }
    svg += "</svg>\n";
    return svg;
}

}  // namespace frond
