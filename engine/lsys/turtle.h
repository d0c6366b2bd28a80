// The turtle of ABOP chapter 1 and cpfg: walks a derived module string and records what it
// draws (branch axes, surfaces, polygons) with the axes' parentage, for engine/lsys/grow.cpp to
// mesh. Model space, +Y up; the turtle starts at the origin heading +Y with left -X and up +Z.
// Orientation is a unit quaternion (kept in double and renormalised after every turn), so long
// strings do not drift. The symbols and their parameters are docs/lsystem-format.md's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/lsys/grammar.h"

namespace frond::lsys {

// One branch axis: the F's drawn from the root, or between a '[' and its ']', at one bracket
// level. Consecutive F's with turns between them continue the axis (a curved path); after a ']'
// the axis at that level continues; an f, or a move inside a polygon, ends it (the next F starts
// a new axis with the same parent).
struct DrawnAxis {
    std::vector<glm::vec3> points;  // the first F's start, then every F's end
    std::vector<float> widths;      // diameter per point: the first F's, then each F's own
    int color = 0;                  // colour index at the first F
    int parent = -1;                // the innermost enclosing axis that drew an F; -1 the anchor
    int depth = 0;                  // 0 for an axis from the anchor, parent's depth + 1 otherwise
};

enum class SurfaceKind : uint8_t { Leaf, Petal, Blade };
const char* surfaceKindName(SurfaceKind kind);  // "leaf", "petal", "blade"

// A predefined surface ~leaf(length, width, curl) where the turtle stood.
struct DrawnSurface {
    SurfaceKind kind = SurfaceKind::Leaf;
    glm::vec3 position{0.0f};
    glm::vec3 heading{0, 1, 0}, left{-1, 0, 0}, up{0, 0, 1};  // its length along heading, width
                                                               // along left, front face up
    float length = 1.0f;  // turtle units
    float width = 0.4f;   // fraction of length
    float curl = 20.0f;   // degrees the midrib bends over its length, toward -up
    int color = 0;
    int axis = -1;        // the innermost enclosing axis that drew an F; -1 the anchor
};

// A polygon { . . . }: the vertices in order.
struct DrawnPolygon {
    std::vector<glm::vec3> points;  // at least 3
    glm::vec3 up{0, 0, 1};          // the turtle's up at '}' (a normal for a degenerate polygon)
    int color = 0;
    int axis = -1;                  // as DrawnSurface::axis, at '{'
};

// The turtle's state after the last module (tests check positions and headings with it).
struct TurtleEnd {
    glm::vec3 position{0.0f};
    glm::vec3 heading{0, 1, 0}, left{-1, 0, 0}, up{0, 0, 1};
    float width = 0.0f;
    int color = 0;
};

struct Drawing {
    std::vector<DrawnAxis> axes;  // parents before children
    std::vector<DrawnSurface> surfaces;
    std::vector<DrawnPolygon> polygons;
    TurtleEnd end;
    uint64_t parts = 0;   // axes + surfaces + polygons the string draws, recorded or not
    uint64_t points = 0;  // axis and polygon points, likewise
    bool complete = true; // false: past a TurtleLimits the turtle only counted (the lists are
                          // partial and only good for an error naming the counts)
};

// Past these the turtle stops recording geometry and only counts, so that a string that makes a
// plant too large for the mesh limits costs no more memory than the limits allow.
struct TurtleLimits {
    uint64_t maxParts = UINT64_MAX;
    uint64_t maxPoints = UINT64_MAX;
};
// '[' or '{' nested deeper than this is an error (each level saves a turtle state).
inline constexpr size_t kMaxNesting = 100'000;

// Walks `string` with the turtle set by `def` (delta, length, width, width-ratio, tropism:
// after each F the heading turns toward the tropism direction by elasticity * |H x T| radians,
// ABOP 2.2). An Error is one line naming `file`, the module's index in the string and what is
// wrong: a ']' without '[', a '}' without '{', a '{' never closed, a '.' outside a polygon, a
// polygon of fewer than 3 vertices, a parameter count the symbol does not take, a non-finite
// parameter, an unknown surface name, nesting past kMaxNesting. Symbols the turtle does not
// know are skipped.
Result<Drawing> walkTurtle(const ModuleString& string, const TurtleDef& def, const std::string& file,
                           const TurtleLimits& limits = {});

}  // namespace frond::lsys
