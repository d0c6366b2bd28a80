// From a derived string to a frond plant: the turtle's drawing (turtle.h) becomes one stem part
// per branch axis, one leaf part per surface and polygon, with parents, colours, materials and
// stiffness; the limits are checked on counts before any vertex is allocated.
#include "engine/lsys/grow.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/base/clock.h"
#include "engine/lsys/mesh_parts.h"
#include "engine/lsys/turtle.h"

namespace frond::lsys {

namespace {

// The thickest stem is at most this many times as stiff as the thinnest (docs/motion-model.md:
// stiffness = min((w / w_ref)^2, kMaxWidthStiffness), w_ref the thinnest stem's base width).
// The square is a beam's bending rigidity per unit of the tube's cross-section scale, eased
// from the fourth power so that a trunk still sways; the cap keeps trunks from being rigid.
constexpr float kMaxWidthStiffness = 16.0f;

// With no `colors:` key the plant takes a palette by role instead of by index: stems a
// green-brown, leaves and polygons green, petals a pale cream (linear RGB).
enum Role { kStemRole = 0, kLeafRole = 1, kPetalRole = 2 };
const glm::vec3 kDefaultColors[3] = {{0.20f, 0.26f, 0.07f}, {0.09f, 0.32f, 0.05f}, {0.85f, 0.80f, 0.62f}};

// One material per colour slot used: the palette index (clamped to the palette), or the role
// when there is no palette.
struct Materials {
    const PlantLook& look;
    ModelMesh& model;
    std::vector<int> ofSlot;  // slot -> material index, -1 until used

    int slot(int color, Role role) const {
        if (look.colors.empty()) return role;
        return std::clamp(color, 0, static_cast<int>(look.colors.size()) - 1);
    }
    glm::vec3 rgb(int s) const { return look.colors.empty() ? kDefaultColors[s] : look.colors[static_cast<size_t>(s)]; }
    int material(int s) {
        if (ofSlot[static_cast<size_t>(s)] < 0) {
            ofSlot[static_cast<size_t>(s)] = static_cast<int>(model.materials.size());
            ModelMaterial m;
            m.name = "color " + std::to_string(s);
            m.baseColorFactor = glm::vec4(rgb(s), 1.0f);
            m.doubleSided = true;  // leaves are single sheets, seen from both sides
            model.materials.push_back(m);
        }
        return ofSlot[static_cast<size_t>(s)];
    }
};

// Counts parts and vertices and refuses a plant past the limits before anything is allocated.
struct Counts {
    uint64_t parts = 0, vertices = 0, indices = 0;
    std::vector<uint32_t> rings;  // per axis
};

Result<Counts> countPlant(const Drawing& d, const Grammar& g, int segmentsPerPart, const GrowLimits& limits) {
    Counts c;
    c.parts = d.parts;
    if (c.parts == 0) return Error{g.file + ": the derived string draws nothing (no F, surface or polygon)"};
    uint64_t perPart = static_cast<uint64_t>(std::max(segmentsPerPart, 1));
    if (c.parts * perPart > limits.maxSegments) {
        return Error{g.file + ": the plant has " + std::to_string(c.parts) + " stem and leaf parts: " +
                     std::to_string(c.parts * perPart) + " segments at " + std::to_string(perPart) +
                     " per part, more than the limit of " + std::to_string(limits.maxSegments) +
                     " (fewer derivation steps, or --segments)"};
    }
    uint64_t maxVertices = std::min<uint64_t>(limits.maxVertices, std::numeric_limits<uint32_t>::max());
    auto tooMany = [&](const std::string& count) {
        return Error{g.file + ": the plant has " + count + " vertices, more than the limit of " +
                     std::to_string(maxVertices) + " (fewer derivation steps)"};
    };
    // Every point the turtle counted is at least one vertex (a polygon's) or a ring of them.
    if (!d.complete) return tooMany("at least " + std::to_string(d.points));
    int sides = std::clamp(g.look.sides, 3, 16);
    std::vector<glm::vec3> points;
    std::vector<float> widths;
    c.rings.reserve(d.axes.size());
    for (const DrawnAxis& axis : d.axes) {
        cleanAxis(axis, points, widths);
        c.rings.push_back(tubeRings(points));
        c.vertices += tubeVertices(c.rings.back(), sides);
        c.indices += uint64_t(c.rings.back()) * uint64_t(sides) * 6;
    }
    c.vertices += d.surfaces.size() * kSheetVertices;
    c.indices += d.surfaces.size() * (kSheetRows - 1) * (kSheetColumns - 1) * 6;
    for (const DrawnPolygon& p : d.polygons) {
        c.vertices += p.points.size();
        c.indices += (p.points.size() - 2) * 3;
    }
    if (c.vertices > maxVertices || c.indices > std::numeric_limits<uint32_t>::max()) {
        return tooMany(std::to_string(c.vertices));
    }
    return c;
}

// Starts a part at the end of the mesh with its kind, parent, colour and material.
Part newPart(PartKind kind, std::string name, int parent, glm::vec3 color) {
    Part part;
    part.kind = kind;
    part.name = std::move(name);
    part.parent = parent;
    part.color = color;
    return part;
}

void addColors(ModelMesh& model, const Part& part) {
    model.colors.insert(model.colors.end(), part.vertexCount, glm::vec4(part.color, 1.0f));
}

void pushPart(GrownPlant& plant, Part part, int material, std::string reason, int depth) {
    addColors(plant.model, part);
    plant.model.plant.parts.push_back(std::move(part));
    plant.model.partInfo.push_back({material, std::move(reason), 0, 0, 0});
    plant.depth.push_back(depth);
}

// A stem's normal as generate.cpp gives one: model -Z made perpendicular to its axis (its frame
// follows the model axes; segment.cpp), +X where the axis is along Z.
glm::vec3 stemNormal(glm::vec3 start, glm::vec3 end) {
    glm::vec3 chord = end - start;
    float len = glm::length(chord);
    glm::vec3 axis = len > 0.0f ? chord / len : glm::vec3(0, 1, 0);
    glm::vec3 n = glm::vec3(0, 0, -1) + axis * axis.z;
    if (glm::length(n) < 1e-4f) n = glm::vec3(1, 0, 0) - axis * axis.x;
    return glm::normalize(n);
}

void addStems(GrownPlant& plant, const Drawing& d, const Grammar& g, Materials& materials) {
    std::vector<glm::vec3> points;
    std::vector<float> widths;
    points.reserve(64), widths.reserve(64);
    float thinnest = std::numeric_limits<float>::infinity();
    for (const DrawnAxis& axis : d.axes) {
        if (axis.widths.front() > 0.0f) thinnest = std::min(thinnest, axis.widths.front());
    }
    for (size_t a = 0; a < d.axes.size(); ++a) {
        const DrawnAxis& axis = d.axes[a];
        int slot = materials.slot(axis.color, kStemRole);
        Part part = newPart(PartKind::Stem, "axis " + std::to_string(a), axis.parent, materials.rgb(slot));
        cleanAxis(axis, points, widths);
        addTube(plant.model.plant, part, points, widths, g.look.sides);
        part.normal = stemNormal(part.axisStart, part.axisEnd);
        float ratio = axis.widths.front() > 0.0f && std::isfinite(thinnest) ? axis.widths.front() / thinnest : 1.0f;
        part.stiffness = g.look.stiffness * std::min(ratio * ratio, kMaxWidthStiffness);
        pushPart(plant, std::move(part), materials.material(slot),
                 "grammar: branch axis, depth " + std::to_string(axis.depth), axis.depth);
    }
}

std::string grownFrom(int axis) { return axis < 0 ? "the anchor" : "axis " + std::to_string(axis); }
// A leaf is one level past the stem it grows from (a fern's pinnules are its third level), a
// leaf on the anchor (a grass blade) at the root's level 0.
int depthOf(const Drawing& d, int axis) { return axis < 0 ? 0 : d.axes[static_cast<size_t>(axis)].depth + 1; }

void addLeaves(GrownPlant& plant, const Drawing& d, const Grammar& g, Materials& materials) {
    float stiffness = g.look.stiffness * g.look.leafStiffness;
    for (size_t i = 0; i < d.surfaces.size(); ++i) {
        const DrawnSurface& s = d.surfaces[i];
        int slot = materials.slot(s.color, s.kind == SurfaceKind::Petal ? kPetalRole : kLeafRole);
        std::string kind = surfaceKindName(s.kind);
        Part part = newPart(PartKind::Leaf, kind + " " + std::to_string(i), s.axis, materials.rgb(slot));
        addSheet(plant.model.plant, part, s);
        part.stiffness = stiffness;
        pushPart(plant, std::move(part), materials.material(slot), "grammar: ~" + kind + " on " + grownFrom(s.axis) +
                 ", depth " + std::to_string(depthOf(d, s.axis)), depthOf(d, s.axis));
    }
    for (size_t i = 0; i < d.polygons.size(); ++i) {
        const DrawnPolygon& p = d.polygons[i];
        int slot = materials.slot(p.color, kLeafRole);
        Part part = newPart(PartKind::Leaf, "polygon " + std::to_string(i), p.axis, materials.rgb(slot));
        addPolygon(plant.model.plant, part, p);
        part.stiffness = stiffness;
        pushPart(plant, std::move(part), materials.material(slot), "grammar: polygon on " + grownFrom(p.axis) +
                 ", depth " + std::to_string(depthOf(d, p.axis)), depthOf(d, p.axis));
    }
}

// Scales about the root (the origin) so that the mesh is `height` tall, then takes the bounds.
void scaleToHeight(ModelMesh& model, float height) {
    PlantMesh& mesh = model.plant;
    float low = std::numeric_limits<float>::infinity(), high = -low;
    for (const glm::vec3& p : mesh.positions) low = std::min(low, p.y), high = std::max(high, p.y);
    if (height > 0.0f && high - low > 1e-12f) {
        float k = height / (high - low);
        for (glm::vec3& p : mesh.positions) p *= k;
        for (Part& part : mesh.parts) {
            part.axisStart *= k;
            part.axisEnd *= k;
            for (glm::vec3& q : part.curve) q *= k;
        }
    }
    model.boundsMin = glm::vec3(std::numeric_limits<float>::infinity());
    model.boundsMax = -model.boundsMin;
    for (const glm::vec3& p : mesh.positions) {
        model.boundsMin = glm::min(model.boundsMin, p);
        model.boundsMax = glm::max(model.boundsMax, p);
    }
}

// Everything the turtle drew lies within this many turtle units of the root, so that no length
// the mesher and the cut square overflows a float (the turtle steps in double; a float holds
// 3.4e38, its square not).
constexpr float kMaxExtent = 1e15f;

bool within(glm::vec3 p) { return glm::all(glm::lessThanEqual(glm::abs(p), glm::vec3(kMaxExtent))); }
bool within(float v) { return std::abs(v) <= kMaxExtent; }  // false for a NaN too

bool drawingWithinReach(const Drawing& d) {
    for (const DrawnAxis& a : d.axes) {
        for (glm::vec3 p : a.points) if (!within(p)) return false;
        for (float w : a.widths) if (!within(w)) return false;
    }
    for (const DrawnSurface& s : d.surfaces)
        if (!within(s.position) || !within(s.length) || !within(s.length * s.width)) return false;
    for (const DrawnPolygon& p : d.polygons)
        for (glm::vec3 q : p.points) if (!within(q)) return false;
    return true;
}

Result<GrownPlant> meshDrawing(const Drawing& d, const Grammar& g, int segmentsPerPart, const GrowLimits& limits) {
    if (!drawingWithinReach(d))
        return Error{g.file + ": the plant's size is not a finite number (a step, width or surface too large)"};
    Result<Counts> counts = countPlant(d, g, segmentsPerPart, limits);
    if (!counts) return Error{counts.error()};
    GrownPlant plant;
    ModelMesh& model = plant.model;
    model.plant.positions.reserve(counts->vertices);
    model.plant.normals.reserve(counts->vertices);
    model.plant.indices.reserve(counts->indices);
    model.colors.reserve(counts->vertices);
    model.plant.parts.reserve(counts->parts);
    model.partInfo.reserve(counts->parts);
    plant.depth.reserve(counts->parts);
    Materials materials{g.look, model, std::vector<int>(std::max<size_t>(g.look.colors.size(), 3), -1)};
    addStems(plant, d, g, materials);
    addLeaves(plant, d, g, materials);
    model.uvs.assign(model.plant.positions.size(), glm::vec2(0.0f));
    scaleToHeight(model, g.turtle.height);
    if (!std::isfinite(model.boundsMin.x + model.boundsMin.y + model.boundsMin.z + model.boundsMax.x +
                       model.boundsMax.y + model.boundsMax.z)) {
        return Error{g.file + ": the plant's size is not a finite number (a step, width or surface too large)"};
    }
    return plant;
}

}  // namespace

Result<GrownPlant> growPlant(const Grammar& grammar, uint32_t seed, int segmentsPerPart, const GrowLimits& limits) {
    auto start = std::chrono::steady_clock::now();
    Result<ModuleString> string = derive(grammar, seed, limits.derive);
    if (!string) return Error{string.error()};
    double deriveMs = millisecondsSince(start);
    Result<GrownPlant> plant = growPlant(grammar, *string, segmentsPerPart, limits);
    if (plant) plant->deriveMs = deriveMs;
    return plant;
}

Result<GrownPlant> growPlant(const Grammar& grammar, const ModuleString& string, int segmentsPerPart,
                             const GrowLimits& limits) {
    auto start = std::chrono::steady_clock::now();
    // Past these counts the mesh limits refuse the plant anyway; the turtle stops recording.
    TurtleLimits turtleLimits;
    turtleLimits.maxParts = limits.maxSegments / static_cast<uint64_t>(std::max(segmentsPerPart, 1));
    turtleLimits.maxPoints = limits.maxVertices;
    Result<Drawing> drawing = walkTurtle(string, grammar.turtle, grammar.file, turtleLimits);
    if (!drawing) return Error{drawing.error()};
    Result<GrownPlant> plant = meshDrawing(*drawing, grammar, segmentsPerPart, limits);
    if (!plant) return plant;
    plant->modules = string.size();
    plant->meshMs = millisecondsSince(start);
    return plant;
}

}  // namespace frond::lsys
