// Wind sources. The paper randomises the wind "by simply randomly increasing or decreasing the
// wind vector components ... by very small steps" (5.1.1); frond draws each step uniformly in
// [-randomStep, randomStep], reflects it at the bounds of the range, and ticks at a fixed rate
// so that the wind does not depend on the frame rate or on the simulation's dt. A ramp moves the
// base linearly; the walk is kept around `vector` and shifted by the ramp's offset, so that a
// wind without a ramp is bit for bit what it was before ramps existed.
#include "engine/sim/wind.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace frond {

namespace {

Error fieldError(const char* field, const char* rule, double value) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "%s: must be %s, got %g", field, rule, value);
    return Error{buffer};
}

// Keeps a walked component inside [lo, hi] by reflecting the overshoot.
float reflectInto(float v, float lo, float hi) {
    if (v > hi) v = hi - (v - hi);
    if (v < lo) v = lo + (lo - v);
    return std::fmin(std::fmax(v, lo), hi);  // a step larger than the range
}

glm::vec3 walk(const WindDef& def, Rng& rng, glm::vec3 from) {
    glm::vec3 to = from;
    for (int i = 0; i < 3; ++i) {
        float step = rng.uniform(-def.randomStep, def.randomStep);
        to[i] = reflectInto(from[i] + step, def.vector[i] - def.randomRange, def.vector[i] + def.randomRange);
    }
    return to;
}

// The ramped base vector at time t: `vector` at t <= 0, exactly `rampTo` from rampSeconds on.
glm::vec3 rampedBase(const WindDef& def, double t) {
    if (t >= def.rampSeconds) return def.rampTo;
    const float f = static_cast<float>(std::fmax(t / def.rampSeconds, 0.0));
    return def.vector * (1.0f - f) + def.rampTo * f;
}

}  // namespace

WindDef defaultWindDef() { return WindDef{}; }

Status validateWindDef(const WindDef& def) {
    const char* names[3] = {"wind.vector.x", "wind.vector.y", "wind.vector.z"};
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(def.vector[i])) return fieldError(names[i], "finite", def.vector[i]);
    }
    if (!(std::isfinite(def.randomStep) && def.randomStep >= 0.0f))
        return fieldError("wind.randomStep", "a finite number >= 0", def.randomStep);
    if (!(std::isfinite(def.randomRange) && def.randomRange >= 0.0f))
        return fieldError("wind.randomRange", "a finite number >= 0", def.randomRange);
    if (!(std::isfinite(def.tickRate) && def.tickRate > 0.0f))
        return fieldError("wind.tickRate", "a finite number > 0", def.tickRate);
    if (!std::isfinite(def.cutAt)) return fieldError("wind.cutAt", "finite (negative: never)", def.cutAt);
    const char* rampNames[3] = {"wind.rampTo.x", "wind.rampTo.y", "wind.rampTo.z"};
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(def.rampTo[i])) return fieldError(rampNames[i], "finite", def.rampTo[i]);
    }
    if (!(std::isfinite(def.rampSeconds) && def.rampSeconds >= 0.0))
        return fieldError("wind.rampSeconds", "a finite number >= 0 (0: no ramp)", def.rampSeconds);
    return {};
}

Wind createWind(const WindDef& def) {
    Wind wind;
    wind.def = def;
    wind.rng = Rng(def.seed);
    wind.previous = def.vector;
    wind.next = def.randomised ? walk(def, wind.rng, def.vector) : def.vector;
    return wind;
}

Wind createWindAt(const WindDef& def, double start) {
    Wind wind = createWind(def);
    wind.tick = static_cast<int64_t>(std::floor(std::fmax(start, 0.0) * static_cast<double>(def.tickRate)));
    return wind;
}

glm::vec3 sampleWind(Wind& wind, double t) {
    const WindDef& def = wind.def;
    if (def.cutAt >= 0.0 && t >= def.cutAt) return glm::vec3(0.0f);
    const bool ramped = def.rampSeconds > 0.0;
    if (!def.randomised) return ramped ? rampedBase(def, t) : def.vector;
    double ticks = t * static_cast<double>(def.tickRate);
    while (ticks >= static_cast<double>(wind.tick + 1)) {
        wind.previous = wind.next;
        wind.next = walk(def, wind.rng, wind.next);
        ++wind.tick;
    }
    float f = static_cast<float>(ticks - static_cast<double>(wind.tick));
    f = std::fmin(std::fmax(f, 0.0f), 1.0f);
    glm::vec3 walked = wind.previous + (wind.next - wind.previous) * f;
    return ramped ? walked + (rampedBase(def, t) - def.vector) : walked;
}

namespace {

// The part of the step [t, t + step) before `edge`, an edge within `snap` of the step's ends
// moved onto them.
double partBefore(double t, double step, double edge, double snap) {
    const double d = edge - t;
    return d <= snap ? 0.0 : d >= step - snap ? step : d;
}

}  // namespace

float stepShare(double t, float dt, double from, double to) {
    const double step = static_cast<double>(dt), snap = 1e-3 * step;
    return static_cast<float>(std::fmax(0.0, partBefore(t, step, to, snap) - partBefore(t, step, from, snap)) / step);
}

float eventShare(double t, float dt, double event) {
    const double step = static_cast<double>(dt), part = partBefore(t, step, event, 1e-3 * step);
    return part > 0.0 && part < step ? static_cast<float>(part / step) : 1.0f;
}

bool actsFrom(double t, float dt, float share, double from, double to) {
    const double step = static_cast<double>(dt), at = t + static_cast<double>(share) * step + 1e-3 * step;
    return from <= at && at < to;
}

float cutShare(const Wind& wind, double t, float dt) {
    return wind.def.cutAt < 0.0 ? 1.0f : eventShare(t, dt, wind.def.cutAt);
}

glm::vec3 stepWind(Wind& wind, double t, float dt, float share) {
    const glm::vec3 w = sampleWind(wind, t);
    if (wind.def.cutAt < 0.0 || !actsFrom(t, dt, share, wind.def.cutAt, INFINITY)) return w;
    return glm::vec3(0.0f);
}

}  // namespace frond
