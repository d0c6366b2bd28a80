// --push, --sphere and --rain: pushes, colliders and rain from the command line
// (engine/sim/forces.h; scene keys pushes, colliders, rain in docs/scene-format.md).
#include <cmath>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/app/flags.h"

namespace frond::app {

namespace {

// `count` comma-separated finite numbers, or an error naming the flag, the value and the form.
Result<std::vector<double>> parseNumbers(const std::string& flag, const std::string& text, size_t count,
                                         const char* form) {
    std::vector<double> out;
    const Error bad{flag + " " + text + ": expected " + form + ", " + std::to_string(count) +
                    " finite numbers separated by commas"};
    size_t at = 0;
    while (true) {
        const size_t comma = text.find(',', at);
        const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        try {
            size_t end = 0;
            const double v = std::stod(part, &end);
            if (end != part.size() || !std::isfinite(v)) return bad;
            out.push_back(v);
        } catch (const std::exception&) {
            return bad;
        }
        if (comma == std::string::npos) break;
        at = comma + 1;
    }
    if (out.size() != count) return bad;
    return out;
}

Status checkTimes(const std::string& flag, const std::string& text, double t0, double t1) {
    char buffer[96];
    if (!(t0 >= 0.0 && t0 <= kMaxForceTime && t1 <= kMaxForceTime)) {
        std::snprintf(buffer, sizeof buffer, ": times must be seconds in 0..1e6, got %g and %g", t0, t1);
        return Error{flag + " " + text + buffer};
    }
    if (!(t1 > t0)) {
        std::snprintf(buffer, sizeof buffer, ": T1 (%g) must be after T0 (%g)", t1, t0);
        return Error{flag + " " + text + buffer};
    }
    return {};
}

Status checkRange(const std::string& flag, const std::string& text, const std::vector<double>& v,
                  size_t first, size_t last, double limit, const char* what) {
    for (size_t i = first; i < last; ++i) {
        if (std::fabs(v[i]) <= limit) continue;
        char buffer[128];
        std::snprintf(buffer, sizeof buffer, ": %s must be within %g, got %g", what, limit, v[i]);
        return Error{flag + " " + text + buffer};
    }
    return {};
}

Result<PushDef> parsePush(const std::string& text) {
    const std::string flag = "--push";
    Result<std::vector<double>> numbers = parseNumbers(flag, text, 8, "T0,T1,X,Y,Z,FX,FY,FZ");
    if (!numbers) return Error{numbers.error()};
    const std::vector<double>& v = *numbers;
    if (Status s = checkTimes(flag, text, v[0], v[1]); !s) return Error{s.error()};
    if (Status s = checkRange(flag, text, v, 2, 5, kMaxForceCoordinate, "the point (m)"); !s) return Error{s.error()};
    if (Status s = checkRange(flag, text, v, 5, 8, kMaxForce, "the force (wind units)"); !s) return Error{s.error()};
    PushDef push;
    push.t0 = v[0];
    push.t1 = v[1];
    push.point = glm::vec3(float(v[2]), float(v[3]), float(v[4]));
    push.force = glm::vec3(float(v[5]), float(v[6]), float(v[7]));
    return push;
}

Result<ColliderDef> parseSphere(const std::string& text) {
    const std::string flag = "--sphere";
    Result<std::vector<double>> numbers = parseNumbers(flag, text, 9, "T0,X0,Y0,Z0,T1,X1,Y1,Z1,R");
    if (!numbers) return Error{numbers.error()};
    const std::vector<double>& v = *numbers;
    if (Status s = checkTimes(flag, text, v[0], v[4]); !s) return Error{s.error()};
    for (size_t first : {size_t(1), size_t(5)})
        if (Status s = checkRange(flag, text, v, first, first + 3, kMaxForceCoordinate, "a centre (m)"); !s)
            return Error{s.error()};
    if (!(v[8] > 0.0 && v[8] <= 1000.0)) {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, ": R must be a radius in (0, 1000] metres, got %g", v[8]);
        return Error{flag + " " + text + buffer};
    }
    ColliderDef sphere;
    sphere.radius = float(v[8]);
    sphere.path = {{v[0], glm::vec3(float(v[1]), float(v[2]), float(v[3]))},
                   {v[4], glm::vec3(float(v[5]), float(v[6]), float(v[7]))}};
    return sphere;
}

}  // namespace

void addForceFlags(CLI::App& app, SceneFlags& f) {
    app.add_option("--push", f.pushes,
                   "Push the plant from T0 to T1 seconds at the world point X,Y,Z (metres; the nearest "
                   "segment of any plant at rest takes it) with the force FX,FY,FZ (wind units): that "
                   "segment and those below it bend, those above ride along, and on release the chain "
                   "restores and oscillates. Repeatable; added to the scene's pushes")
        ->option_text("T0,T1,X,Y,Z,FX,FY,FZ ");  // the space: the description goes below
    app.add_option("--sphere", f.spheres,
                   "A sphere of radius R metres moving in a straight line from X0,Y0,Z0 at T0 to "
                   "X1,Y1,Z1 at T1 (resting there outside that window); segments it reaches are turned "
                   "out of it each step and spring back as it leaves. Repeatable; added to the "
                   "scene's colliders")
        ->option_text("T0,X0,Y0,Z0,T1,X1,Y1,Z1,R");
    app.add_option("--rain", f.rain,
                   "Rain: seeded drops per second per square metre of ground; a drop that lands on a "
                   "leaf pushes it down briefly and the leaf bobs (default: the scene's rain.rate, 0)")
        ->check(finiteNumber() & CLI::Range(0.0f, kMaxRainRate))->option_text("RATE");
}

Status applyForceFlags(const SceneFlags& f, ForcesDef& forces) {
    for (const std::string& text : f.pushes) {
        Result<PushDef> push = parsePush(text);
        if (!push) return Error{push.error()};
        forces.pushes.push_back(*push);
    }
    for (const std::string& text : f.spheres) {
        Result<ColliderDef> sphere = parseSphere(text);
        if (!sphere) return Error{sphere.error()};
        forces.colliders.push_back(std::move(*sphere));
    }
    if (f.rain >= 0.0f) forces.rain.rate = f.rain;
    return validateForcesDef(forces);
}

}  // namespace frond::app
