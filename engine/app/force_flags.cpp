// --push, --sphere and --rain: pushes, colliders and rain from the command line
// (engine/sim/forces.h; scene keys pushes, colliders, rain in docs/scene-format.md).
#include <cmath>
#include <string>
#include <vector>

#include "engine/app/flags.h"

namespace frond::app {

namespace {

// `count` comma-separated finite numbers, or an error naming the flag, the value and the form.
std::string parseNumbers(const std::string& flag, const std::string& text, size_t count, const char* form,
                         std::vector<double>& out) {
    out.clear();
    const std::string bad = flag + " " + text + ": expected " + form + ", " + std::to_string(count) +
                            " finite numbers separated by commas";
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
    return out.size() == count ? std::string() : bad;
}

std::string checkTimes(const std::string& flag, const std::string& text, double t0, double t1) {
    char buffer[96];
    if (!(t0 >= 0.0 && t0 <= kMaxForceTime && t1 <= kMaxForceTime)) {
        std::snprintf(buffer, sizeof buffer, ": times must be seconds in 0..1e6, got %g and %g", t0, t1);
        return flag + " " + text + buffer;
    }
    if (!(t1 > t0)) {
        std::snprintf(buffer, sizeof buffer, ": T1 (%g) must be after T0 (%g)", t1, t0);
        return flag + " " + text + buffer;
    }
    return {};
}

std::string checkRange(const std::string& flag, const std::string& text, const std::vector<double>& v,
                       size_t first, size_t last, double limit, const char* what) {
    for (size_t i = first; i < last; ++i) {
        if (std::fabs(v[i]) <= limit) continue;
        char buffer[128];
        std::snprintf(buffer, sizeof buffer, ": %s must be within %g, got %g", what, limit, v[i]);
        return flag + " " + text + buffer;
    }
    return {};
}

std::string parsePush(const std::string& text, PushDef& push) {
    const std::string flag = "--push";
    std::vector<double> v;
    if (std::string e = parseNumbers(flag, text, 8, "T0,T1,X,Y,Z,FX,FY,FZ", v); !e.empty()) return e;
    if (std::string e = checkTimes(flag, text, v[0], v[1]); !e.empty()) return e;
    if (std::string e = checkRange(flag, text, v, 2, 5, kMaxForceCoordinate, "the point (m)"); !e.empty()) return e;
    if (std::string e = checkRange(flag, text, v, 5, 8, kMaxForce, "the force (wind units)"); !e.empty()) return e;
    push.t0 = v[0];
    push.t1 = v[1];
    push.point = glm::vec3(float(v[2]), float(v[3]), float(v[4]));
    push.force = glm::vec3(float(v[5]), float(v[6]), float(v[7]));
    return {};
}

std::string parseSphere(const std::string& text, ColliderDef& sphere) {
    const std::string flag = "--sphere";
    std::vector<double> v;
    if (std::string e = parseNumbers(flag, text, 9, "T0,X0,Y0,Z0,T1,X1,Y1,Z1,R", v); !e.empty()) return e;
    if (std::string e = checkTimes(flag, text, v[0], v[4]); !e.empty()) return e;
    for (size_t first : {size_t(1), size_t(5)})
        if (std::string e = checkRange(flag, text, v, first, first + 3, kMaxForceCoordinate, "a centre (m)"); !e.empty())
            return e;
    if (!(v[8] > 0.0 && v[8] <= 1000.0)) {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, ": R must be a radius in (0, 1000] metres, got %g", v[8]);
        return flag + " " + text + buffer;
    }
    sphere.radius = float(v[8]);
    sphere.path = {{v[0], glm::vec3(float(v[1]), float(v[2]), float(v[3]))},
                   {v[4], glm::vec3(float(v[5]), float(v[6]), float(v[7]))}};
    return {};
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

std::string applyForceFlags(const SceneFlags& f, ForcesDef& forces) {
    for (const std::string& text : f.pushes) {
        PushDef push;
        if (std::string e = parsePush(text, push); !e.empty()) return e;
        forces.pushes.push_back(push);
    }
    for (const std::string& text : f.spheres) {
        ColliderDef sphere;
        if (std::string e = parseSphere(text, sphere); !e.empty()) return e;
        forces.colliders.push_back(std::move(sphere));
    }
    if (f.rain >= 0.0f) forces.rain.rate = f.rain;
    if (std::optional<Error> e = validateForcesDef(forces)) return e->message;
    return {};
}

}  // namespace frond::app
