// The turtle: one pass over the string, a stack of saved states for '[' ']' and a stack of open
// polygons for '{' '}'. The state is kept in double so that a string of a million turns ends
// where its angles say it should (the output is float).
#include "engine/lsys/turtle.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/quaternion.hpp>

namespace frond::lsys {

namespace {

constexpr double kDegrees = glm::pi<double>() / 180.0;
constexpr double kMaxColor = 1e6;  // a colour index past this is clamped (no int overflow)

// Local axes of the turtle's frame (turtle.h): heading +Y, left -X, up +Z. (H, L, U) is
// right-handed, so a positive turn about U takes H toward L, about L takes H toward -U and about
// H takes L toward U: + & \ are the positive turns, - ^ / their inverses.
const glm::dvec3 kHeading{0, 1, 0}, kLeft{-1, 0, 0}, kUp{0, 0, 1};

struct State {
    glm::dvec3 position{0.0};
    glm::dquat orientation{1, 0, 0, 0};
    double width = 0.1;
    int color = 0;

    glm::dvec3 heading() const { return orientation * kHeading; }
    glm::dvec3 left() const { return orientation * kLeft; }
    glm::dvec3 up() const { return orientation * kUp; }
    // Turns by `degrees` about one of the turtle's own axes.
    void turn(double degrees, glm::dvec3 localAxis) {
        orientation = glm::normalize(orientation * glm::angleAxis(degrees * kDegrees, localAxis));
    }
};

// What '[' saves: the turtle and the bracket level's axis bookkeeping.
struct Saved {
    State state;
    int axis = -1;       // the axis being drawn at that level (-1: none since its last '[' or f)
    int enclosing = -1;  // the parent for a new axis at that level
};

// A polygon begun and not yet closed; `vertices` counts its '.' even when the turtle is only
// counting (points then stays empty).
struct OpenPolygon {
    DrawnPolygon polygon;
    size_t vertices = 0;
};

// An axis the turtle counted but did not record (past TurtleLimits): F's continue it.
constexpr int kUnrecorded = -2;

struct Walk {
    const ModuleString& string;
    const TurtleDef& def;
    const std::string& file;
    const TurtleLimits& limits;
    Drawing drawing;
    State state;
    std::vector<Saved> stack;
    std::vector<OpenPolygon> open;  // innermost last
    int axis = -1, enclosing = -1;
    glm::dvec3 tropism{0.0};
    double elasticity = 0.0;

    // Counts a new part or point; false once past a limit (nothing more is recorded).
    bool countPart() {
        ++drawing.parts;
        drawing.complete = drawing.complete && drawing.parts <= limits.maxParts;
        return drawing.complete;
    }
    bool countPoint() {
        ++drawing.points;
        drawing.complete = drawing.complete && drawing.points <= limits.maxPoints;
        return drawing.complete;
    }
};

Error moduleError(const Walk& w, size_t index, const std::string& what) {
    const Module& m = w.string.modules[index];
    return Error{w.file + ": module " + std::to_string(index) + " of the derived string ('" +
                 std::string(1, m.symbol) + "'): " + what};
}

// The most parameters each symbol the turtle draws with takes; -1 for symbols it skips.
int maxParameters(char symbol) {
    switch (symbol) {
        case 'F': case 'f': case '+': case '-': case '&': case '^': case '\\': case '/':
        case '!': case '\'':
            return 1;
        case '|': case '$': case '[': case ']': case '{': case '.': case '}':
            return 0;
        case '~':
            return 3;
        default:
            return -1;
    }
}

// The inner-most axis that a branch, surface or polygon drawn now grows from.
int growingFrom(const Walk& w) { return w.axis >= 0 ? w.axis : w.enclosing; }

void drawForward(Walk& w, double length) {
    glm::dvec3 start = w.state.position;
    w.state.position += w.state.heading() * length;
    if (!w.open.empty()) {
        w.axis = -1;  // the turtle jumped: the axis it was drawing ends here
        return;
    }
    float width = static_cast<float>(w.state.width);
    if (w.axis == -1) {
        if (!w.countPart() || !w.countPoint()) {
            w.axis = kUnrecorded;
            return;
        }
        DrawnAxis a;
        a.parent = w.enclosing;
        a.depth = a.parent < 0 ? 0 : w.drawing.axes[static_cast<size_t>(a.parent)].depth + 1;
        a.color = w.state.color;
        a.points.push_back(glm::vec3(start));
        a.widths.push_back(width);
        w.axis = static_cast<int>(w.drawing.axes.size());
        w.drawing.axes.push_back(std::move(a));
    }
    if (!w.countPoint() || w.axis < 0) return;
    DrawnAxis& a = w.drawing.axes[static_cast<size_t>(w.axis)];
    a.points.push_back(glm::vec3(w.state.position));
    a.widths.push_back(width);
}

// ABOP 2.2: the heading bends toward T by elasticity |H x T| about H x T (a turn in model
// space, so it multiplies the orientation on the left).
void applyTropism(Walk& w) {
    if (w.elasticity == 0.0) return;
    glm::dvec3 bendAxis = glm::cross(w.state.heading(), w.tropism);
    double sine = glm::length(bendAxis);
    if (sine < 1e-12) return;
    glm::dquat bend = glm::angleAxis(w.elasticity * sine, bendAxis / sine);
    w.state.orientation = glm::normalize(bend * w.state.orientation);
}

// ABOP 2.3: roll about H so that L is horizontal, L = V x H / |V x H| with V = +Y.
void levelLeft(State& s) {
    glm::dvec3 h = s.heading();
    glm::dvec3 l = glm::cross(glm::dvec3(0, 1, 0), h);
    double len = glm::length(l);
    if (len < 1e-12) return;  // heading vertical: every left is horizontal
    l /= len;
    glm::dvec3 u = glm::cross(h, l);
    s.orientation = glm::normalize(glm::quat_cast(glm::dmat3(-l, h, u)));
}

Status addSurface(Walk& w, size_t index, const Module& m) {
    const std::string& name = m.name < w.string.names.size() ? w.string.names[m.name] : std::string();
    DrawnSurface s;
    if (name == "leaf") {
        s.kind = SurfaceKind::Leaf, s.width = 0.4f, s.curl = 20.0f;
    } else if (name == "petal") {
        s.kind = SurfaceKind::Petal, s.width = 0.35f, s.curl = 10.0f;
    } else if (name == "blade") {
        s.kind = SurfaceKind::Blade, s.width = 0.08f, s.curl = 45.0f;
    } else {
        return moduleError(w, index, "unknown surface '~" + name + "' (leaf, petal or blade)");
    }
    s.length = m.count > 0 ? w.string.param(m, 0) : w.def.length;
    if (m.count > 1) s.width = w.string.param(m, 1);
    if (m.count > 2) s.curl = w.string.param(m, 2);
    s.position = glm::vec3(w.state.position);
    s.heading = glm::vec3(w.state.heading());
    s.left = glm::vec3(w.state.left());
    s.up = glm::vec3(w.state.up());
    s.color = w.state.color;
    s.axis = growingFrom(w);
    if (w.countPart()) w.drawing.surfaces.push_back(s);
    return {};
}

Status closePolygon(Walk& w, size_t index) {
    if (w.open.empty()) return moduleError(w, index, "a '}' without its '{'");
    OpenPolygon closed = std::move(w.open.back());
    w.open.pop_back();
    if (closed.vertices < 3) {
        return moduleError(w, index, "a polygon of " + std::to_string(closed.vertices) + " vertices (at least 3)");
    }
    closed.polygon.up = glm::vec3(w.state.up());
    if (w.countPart() && closed.polygon.points.size() == closed.vertices) {
        w.drawing.polygons.push_back(std::move(closed.polygon));
    }
    return {};
}

Status checkParameters(const Walk& w, size_t index, const Module& m, int most) {
    if (m.count > most) {
        return moduleError(w, index, std::to_string(m.count) + " parameters (it takes at most " +
                                         std::to_string(most) + ")");
    }
    for (int i = 0; i < m.count; ++i) {
        if (!std::isfinite(w.string.param(m, i))) {
            return moduleError(w, index, "parameter " + std::to_string(i + 1) + " is not a finite number");
        }
    }
    return {};
}

Status step(Walk& w, size_t index) {
    const Module& m = w.string.modules[index];
    int most = maxParameters(m.symbol);
    if (most < 0) return {};
    if (Status ok = checkParameters(w, index, m, most); !ok) return ok;
    bool given = m.count > 0;
    double p = given ? w.string.param(m, 0) : 0.0;
    double angle = given ? p : w.def.delta;
    State& s = w.state;
    switch (m.symbol) {
        case 'F': drawForward(w, given ? p : w.def.length); applyTropism(w); break;
        case 'f': s.position += s.heading() * (given ? p : w.def.length); w.axis = -1; break;
        case '+': s.turn(angle, kUp); break;
        case '-': s.turn(-angle, kUp); break;
        case '&': s.turn(angle, kLeft); break;
        case '^': s.turn(-angle, kLeft); break;
        case '\\': s.turn(angle, kHeading); break;
        case '/': s.turn(-angle, kHeading); break;
        case '|': s.turn(180.0, kUp); break;
        case '$': levelLeft(s); break;
        case '!': s.width = std::max(0.0, given ? p : s.width * w.def.widthRatio); break;
        case '\'': s.color = given ? static_cast<int>(std::floor(std::clamp(p, 0.0, kMaxColor))) : s.color + 1; break;
        case '[':
            if (w.stack.size() >= kMaxNesting) return moduleError(w, index, "brackets nested deeper than " + std::to_string(kMaxNesting));
            w.stack.push_back({s, w.axis, w.enclosing});
            w.enclosing = growingFrom(w);
            w.axis = -1;
            break;
        case ']':
            if (w.stack.empty()) return moduleError(w, index, "a ']' without its '['");
            s = w.stack.back().state;
            w.axis = w.stack.back().axis;
            w.enclosing = w.stack.back().enclosing;
            w.stack.pop_back();
            break;
        case '{': {
            if (w.open.size() >= kMaxNesting) return moduleError(w, index, "polygons nested deeper than " + std::to_string(kMaxNesting));
            OpenPolygon polygon;
            polygon.polygon.color = s.color;
            polygon.polygon.axis = growingFrom(w);
            w.open.push_back(std::move(polygon));
            break;
        }
        case '.':
            if (w.open.empty()) return moduleError(w, index, "a '.' outside a polygon");
            if (w.countPoint()) w.open.back().polygon.points.push_back(glm::vec3(s.position));
            ++w.open.back().vertices;
            break;
        case '}': return closePolygon(w, index);
        case '~': return addSurface(w, index, m);
        default: break;
    }
    return {};
}

}  // namespace

const char* surfaceKindName(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Leaf: return "leaf";
        case SurfaceKind::Petal: return "petal";
        case SurfaceKind::Blade: return "blade";
    }
    return "surface";
}

Result<Drawing> walkTurtle(const ModuleString& string, const TurtleDef& def, const std::string& file,
                           const TurtleLimits& limits) {
    Walk w{string, def, file, limits, {}, {}, {}, {}, -1, -1, glm::dvec3(0.0), 0.0};
    w.state.width = def.width;
    double tropismLength = glm::length(glm::dvec3(def.tropism));
    if (tropismLength > 0.0 && std::isfinite(tropismLength) && std::isfinite(def.elasticity)) {
        w.tropism = glm::dvec3(def.tropism) / tropismLength;
        w.elasticity = def.elasticity;
    }
    for (size_t i = 0; i < string.size(); ++i) {
        if (Status ok = step(w, i); !ok) return Error{ok.error()};
    }
    if (!w.open.empty()) {
        return Error{file + ": the derived string ends inside a polygon (a '{' without its '}')"};
    }
    if (!w.stack.empty()) {
        return Error{file + ": the derived string ends inside " + std::to_string(w.stack.size()) +
                     " branch(es) (a '[' without its ']')"};
    }
    w.drawing.end = {glm::vec3(w.state.position), glm::vec3(w.state.heading()), glm::vec3(w.state.left()),
                     glm::vec3(w.state.up()),     static_cast<float>(w.state.width), w.state.color};
    return std::move(w.drawing);
}

}  // namespace frond::lsys
