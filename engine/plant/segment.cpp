// Run-time segmentation (paper section 2.1): every stem and leaf is cut into equal-length
// segments along its rest axis and each vertex is tagged to the segment whose span holds it. The
// mesh is never changed, so the segment count can be altered at any time by segmenting and
// tagging again. A part with a rest curve (Part::curve) is cut along the curve's arc length
// instead of its chord: the paper's parts are straight enough for the chord, a turtle stem or a
// curled leaf is not, and the chord would give a bent part's segments unequal lengths of mesh
// and tag a curled leaf's tip to the middle of its chord.
#include "engine/plant/plant.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace frond {

namespace {

// A part's rest axis as a unit direction and a length. A zero-length axis (which a generator
// should not produce) gets +Y so that frames stay well defined.
struct Axis {
    glm::vec3 start{0.0f}, direction{0.0f, 1.0f, 0.0f};
    float length = 0.0f;
};

Axis partAxis(const Part& part) {
    Axis axis;
    axis.start = part.axisStart;
    glm::vec3 chord = part.axisEnd - part.axisStart;
    axis.length = glm::length(chord);
    if (axis.length > 1e-9f) axis.direction = chord / axis.length;
    return axis;
}

bool isMoving(const Part& part) { return part.kind != PartKind::Static; }

// Fraction of the way along the axis of p's projection, unclamped.
float axisFraction(const Axis& axis, glm::vec3 p) {
    if (axis.length <= 1e-9f) return 0.0f;
    return glm::dot(p - axis.start, axis.direction) / axis.length;
}

int segmentInPart(float fraction, int segmentsPerPart) {
    // Clamp in float before converting so that far-off points cannot overflow the int; the
    // negated test also sends a NaN to the first segment.
    float scaled = std::floor(fraction * static_cast<float>(segmentsPerPart));
    if (!(scaled > 0.0f)) return 0;
    return static_cast<int>(std::min(scaled, static_cast<float>(segmentsPerPart - 1)));
}

// Rest frame as a quaternion: z along the axis, y the part's normal made perpendicular to z by
// Gram-Schmidt, x = y cross z (plant.h). A normal parallel to the axis falls back to whichever
// world axis is least parallel to it.
glm::quat restFrame(glm::vec3 z, glm::vec3 normal) {
    glm::vec3 y = normal - glm::dot(normal, z) * z;
    if (glm::length(y) < 1e-4f) {
        glm::vec3 a = glm::abs(z);
        glm::vec3 helper = (a.x <= a.y && a.x <= a.z) ? glm::vec3(1, 0, 0)
                         : (a.y <= a.z)               ? glm::vec3(0, 1, 0)
                                                      : glm::vec3(0, 0, 1);
        y = helper - glm::dot(helper, z) * z;
    }
    y = glm::normalize(y);
    glm::vec3 x = glm::cross(y, z);
    return glm::normalize(glm::quat_cast(glm::mat3(x, y, z)));
}

// A stem's frame comes from the plant's model axes, not from its mesh: y is model -Z made
// perpendicular to the stem's axis, so x = y cross z is model +X made perpendicular (for an
// upright stem). The stem's rigidity x then resists wind along model X and y wind along model
// Z, whatever the mesh's faces; a round stem (rigidity x = y) bends alike from every side, and
// in a field the axes turn with each plant's placement. Leaves keep their blade frame (y the
// surface normal). The paper gives rigidity per direction (2.2) but no stem frame.
constexpr glm::vec3 kStemNormal{0.0f, 0.0f, -1.0f};

// A part's rest curve (Part::curve) with the arc length at each of its points, and each edge's
// middle and half length for the bounding-sphere test of nearestArc. Empty (no points) for a
// part cut along its chord: one with fewer than two curve points or a curve of no length.
struct Path {
    std::vector<glm::vec3> points;
    std::vector<float> arc;  // arc[k]: length along the curve from points[0] to points[k]
    std::vector<glm::vec4> edges;  // xyz the middle of edge k (points[k]..points[k+1]), w half its length
    // Per edge h, a lower bound of the distance from edge h to every edge more than kWindow
    // edges away along the curve (INFINITY where there is none); empty for a long curve.
    std::vector<float> apart;
    bool curved() const { return !points.empty(); }
    float length() const { return arc.back(); }
};

Path partPath(const Part& part) {
    Path path;
    if (part.curve.size() < 2) return path;
    path.arc.reserve(part.curve.size());
    path.arc.push_back(0.0f);
    for (size_t k = 1; k < part.curve.size(); ++k) {
        float edge = glm::length(part.curve[k] - part.curve[k - 1]);
        path.arc.push_back(path.arc.back() + edge);
        path.edges.push_back(glm::vec4(0.5f * (part.curve[k] + part.curve[k - 1]), 0.5f * edge));
    }
    // A curve of no length or with a non-finite point has no arc to follow: the chord's
    // handling of a degenerate axis applies instead.
    if (!(path.length() > 1e-9f) || !std::isfinite(path.length())) return Path{};
    path.points = part.curve;
    return path;
}

// The window nearestArc searches first, and the longest curve given a table of `apart` (its
// cost grows with the square of the edges).
constexpr size_t kWindow = 2, kApartEdges = 512;

// |middle_h - middle_k| - half_h - half_k bounds the distance between edges h and k from below.
void measureApart(Path& path) {
    size_t edges = path.edges.size();
    if (edges > kApartEdges) return;
    path.apart.assign(edges, INFINITY);
    for (size_t h = 0; h < edges; ++h)
        for (size_t k = h + kWindow + 1; k < edges; ++k) {
            float gap = glm::distance(glm::vec3(path.edges[h]), glm::vec3(path.edges[k])) - path.edges[h].w -
                        path.edges[k].w;
            path.apart[h] = std::min(path.apart[h], gap);
            path.apart[k] = std::min(path.apart[k], gap);
        }
}

// The point at arc length s along the path, s clamped to [0, length].
glm::vec3 pointAt(const Path& path, float s) {
    if (!(s > 0.0f)) return path.points.front();
    if (s >= path.length()) return path.points.back();
    size_t k = static_cast<size_t>(std::upper_bound(path.arc.begin(), path.arc.end(), s) - path.arc.begin());
    k = std::clamp<size_t>(k, 1, path.points.size() - 1);  // s lies on edge k - 1
    float edge = path.arc[k] - path.arc[k - 1];
    float t = edge > 0.0f ? (s - path.arc[k - 1]) / edge : 0.0f;
    return glm::mix(path.points[k - 1], path.points[k], t);
}

// Squared distance from p to edge k and the arc length of the edge's point nearest p.
float edgeDistance(const Path& path, size_t k, glm::vec3 p, float& arc) {
    glm::vec3 a = path.points[k], d = path.points[k + 1] - a;
    float d2 = glm::dot(d, d);
    float t = d2 > 0.0f ? std::clamp(glm::dot(p - a, d) / d2, 0.0f, 1.0f) : 0.0f;
    arc = path.arc[k] + t * (path.arc[k + 1] - path.arc[k]);
    glm::vec3 off = p - (a + t * d);
    return glm::dot(off, off);
}

struct Nearest {
    size_t edge = 0;
    float squared = INFINITY, arc = 0.0f;
};

void tryEdge(const Path& path, size_t k, glm::vec3 p, Nearest& best) {
    float arc = 0.0f;
    float d2 = edgeDistance(path, k, p, arc);
    if (d2 < best.squared || (d2 == best.squared && k < best.edge)) best = Nearest{k, d2, arc};
}

// Every edge, skipping on a bounding-sphere test (|p - middle| - half length bounds the
// distance to an edge from below) those that cannot be nearer than `best`.
void scanAllEdges(const Path& path, glm::vec3 p, Nearest& best) {
    float reachBase = std::sqrt(best.squared);
    for (size_t k = 0; k < path.edges.size(); ++k) {
        glm::vec3 off = p - glm::vec3(path.edges[k]);
        float reach = reachBase + path.edges[k].w;
        if (glm::dot(off, off) > reach * reach) continue;
        tryEdge(path, k, p, best);
        reachBase = std::sqrt(best.squared);
    }
}

// Arc length of the point of the path nearest p. A mesh's consecutive vertices mostly lie by
// the same edge, so the search starts at edge `hint` (and returns the nearest edge there): it
// walks the curve to the nearest edge within kWindow of where it stands, and stops there when
// that edge is nearer than half the `apart` bound of the edges beyond the window (then none of
// them can be nearer: triangle inequality), a few edge tests instead of one per edge. A part
// that curls back near itself fails that test and is scanned whole.
float nearestArc(const Path& path, glm::vec3 p, size_t& hint) {
    size_t edges = path.edges.size();
    Nearest best;
    size_t centre = std::min(hint, edges - 1);
    bool settled = false;  // every edge within kWindow of best.edge tried
    for (size_t walk = 0; walk < edges && !settled; ++walk) {
        size_t lo = centre > kWindow ? centre - kWindow : 0, hi = std::min(centre + kWindow, edges - 1);
        for (size_t k = lo; k <= hi; ++k) tryEdge(path, k, p, best);
        settled = best.edge == centre;
        centre = best.edge;
    }
    float apart = settled && !path.apart.empty() ? path.apart[best.edge] : -INFINITY;
    if (!(apart > 0.0f && 4.0f * best.squared <= apart * apart)) scanAllEdges(path, p, best);
    hint = best.edge;
    return best.arc;
}

// The smallest rotation taking unit vector `from` to unit vector `to`, in the half-angle form
// (1 + cos, sin * axis) that stays accurate for small turns; a half turn picks any axis.
glm::quat smallestRotation(glm::vec3 from, glm::vec3 to) {
    float c = glm::dot(from, to);
    if (c < -1.0f + 1e-6f) {
        glm::vec3 a = glm::abs(from);
        glm::vec3 helper = (a.x <= a.y && a.x <= a.z) ? glm::vec3(1, 0, 0)
                         : (a.y <= a.z)               ? glm::vec3(0, 1, 0)
                                                      : glm::vec3(0, 0, 1);
        glm::vec3 axis = glm::normalize(glm::cross(from, helper));
        return glm::quat(0.0f, axis.x, axis.y, axis.z);
    }
    glm::vec3 axis = glm::cross(from, to);
    return glm::normalize(glm::quat(1.0f + c, axis.x, axis.y, axis.z));
}

// Parts in an order where every part comes after the part it hangs from, keeping the mesh's
// order otherwise; segments are appended in this order so parents precede children. A parent
// index that is out of range or forms a cycle is treated as hanging from the anchor.
std::vector<int> partsParentsFirst(const PlantMesh& mesh) {
    int count = static_cast<int>(mesh.parts.size());
    std::vector<int> depth(mesh.parts.size(), 0);
    for (int p = 0; p < count; ++p) {
        int steps = 0;
        for (int q = mesh.parts[static_cast<size_t>(p)].parent; q >= 0 && q < count && steps <= count;
             q = mesh.parts[static_cast<size_t>(q)].parent) {
            ++steps;
        }
        depth[static_cast<size_t>(p)] = std::min(steps, count);
    }
    std::vector<int> order(mesh.parts.size());
    for (int p = 0; p < count; ++p) order[static_cast<size_t>(p)] = p;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return depth[static_cast<size_t>(a)] < depth[static_cast<size_t>(b)];
    });
    return order;
}

// Where a part hangs in the skeleton: the parent's segment whose span holds the part's
// attachment, and the distance of that attachment from the plant's root along the chain.
struct Attachment {
    int segment = 0;  // the anchor unless the part hangs from a segmented part
    float distance = 0.0f;
};

// The attachment is projected on the parent's rest curve where it has one (the nearest point
// of the polyline, as tagVertices tags a vertex), else on its chord.
Attachment findAttachment(const PlantMesh& mesh, const std::vector<Path>& paths, const Skeleton& skeleton,
                          const Part& part) {
    Attachment at;
    int parent = part.parent;
    if (parent < 0 || parent >= static_cast<int>(mesh.parts.size())) return at;
    int parentFirst = skeleton.partFirstSegment[static_cast<size_t>(parent)];
    if (parentFirst < 0) return at;  // hangs from a static part: from the anchor
    float rootDistance = skeleton.segments[static_cast<size_t>(parentFirst)].distance;
    const Path& path = paths[static_cast<size_t>(parent)];
    if (path.curved()) {
        size_t hint = 0;
        float arc = std::clamp(nearestArc(path, part.axisStart, hint), 0.0f, path.length());
        at.segment = parentFirst + segmentInPart(arc / path.length(), skeleton.segmentsPerPart);
        at.distance = rootDistance + arc;
        return at;
    }
    Axis axis = partAxis(mesh.parts[static_cast<size_t>(parent)]);
    float fraction = std::clamp(axisFraction(axis, part.axisStart), 0.0f, 1.0f);
    at.segment = parentFirst + segmentInPart(fraction, skeleton.segmentsPerPart);
    at.distance = rootDistance + fraction * axis.length;
    return at;
}

void appendStraightPart(Skeleton& skeleton, const Part& part, Segment segment, const Attachment& at) {
    int n = skeleton.segmentsPerPart;
    int first = static_cast<int>(skeleton.segments.size());
    Axis axis = partAxis(part);
    segment.length = axis.length / static_cast<float>(n);
    segment.frame = restFrame(axis.direction, part.kind == PartKind::Stem ? kStemNormal : part.normal);
    for (int i = 0; i < n; ++i) {
        segment.parent = i == 0 ? at.segment : first + i - 1;
        segment.indexInPart = i;
        segment.distanceInPart = segment.length * static_cast<float>(i);
        segment.origin = axis.start + axis.direction * segment.distanceInPart;
        segment.distance = at.distance + segment.distanceInPart;
        skeleton.segments.push_back(segment);
    }
}

// Segment i spans arc lengths [i L, (i + 1) L] of the curve; its z points along the chord of
// that span. A stem keeps its model-axes frame per segment (kStemNormal). A leaf's blade frame
// starts from its normal and is carried from segment to segment by parallel transport, the
// smallest rotation taking one z to the next: Gram-Schmidt against the one normal would flip
// the blade's y wherever the curve turns past the normal, as a leaf curled by 90 degrees does.
void appendCurvedPart(Skeleton& skeleton, const Part& part, const Path& path, Segment segment,
                      const Attachment& at) {
    int n = skeleton.segmentsPerPart;
    int first = static_cast<int>(skeleton.segments.size());
    bool stem = part.kind == PartKind::Stem;
    segment.length = path.length() / static_cast<float>(n);
    glm::vec3 origin = path.points.front();
    glm::vec3 z = partAxis(part).direction;  // the fallback for a span whose chord is zero
    for (int i = 0; i < n; ++i) {
        glm::vec3 next = i + 1 == n ? path.points.back() : pointAt(path, segment.length * static_cast<float>(i + 1));
        glm::vec3 chord = next - origin;
        float chordLength = glm::length(chord);
        glm::vec3 previous = z;
        if (chordLength > 1e-9f) z = chord / chordLength;
        if (stem || i == 0) segment.frame = restFrame(z, stem ? kStemNormal : part.normal);
        else segment.frame = glm::normalize(smallestRotation(previous, z) * segment.frame);
        segment.parent = i == 0 ? at.segment : first + i - 1;
        segment.indexInPart = i;
        segment.distanceInPart = segment.length * static_cast<float>(i);
        segment.origin = origin;
        segment.distance = at.distance + segment.distanceInPart;
        skeleton.segments.push_back(segment);
        origin = next;
    }
}

// Each segment's capsule radius (Segment::radius): the farthest of its tagged vertices from its
// rest centre line, origin to origin + length along its z. A stem's tube gives its radius, a
// blade its half-width (its edge vertices lie that far from the midrib), so that a collider
// meets the mesh rather than the line inside it.
void measureRadii(const PlantMesh& mesh, Skeleton& skeleton) {
    std::vector<uint32_t> tags;
    tagVertices(mesh, skeleton, tags);
    for (size_t v = 0; v < tags.size(); ++v) {
        Segment& s = skeleton.segments[tags[v]];
        if (tags[v] == 0 || !std::isfinite(mesh.positions[v].x)) continue;
        const glm::vec3 z = s.frame * glm::vec3(0.0f, 0.0f, 1.0f), off = mesh.positions[v] - s.origin;
        const float along = std::clamp(glm::dot(off, z), 0.0f, s.length);
        const float d = glm::length(off - along * z);
        if (std::isfinite(d)) s.radius = std::max(s.radius, d);
    }
}

}  // namespace

Skeleton segmentPlant(const PlantMesh& mesh, int segmentsPerPart) {
    // The CLI and scene loader reject a count below one; reaching here with one is a bug, and a
    // release build clamps rather than divide by zero.
    assert(segmentsPerPart >= 1);
    int n = std::max(segmentsPerPart, 1);

    Skeleton skeleton;
    skeleton.segmentsPerPart = n;
    skeleton.partFirstSegment.assign(mesh.parts.size(), -1);
    size_t moving = static_cast<size_t>(std::count_if(mesh.parts.begin(), mesh.parts.end(), isMoving));
    skeleton.segments.reserve(1 + moving * static_cast<size_t>(n));
    skeleton.segments.push_back(Segment{});  // the anchor: identity frame, no length

    std::vector<Path> paths(mesh.parts.size());
    for (size_t p = 0; p < mesh.parts.size(); ++p)
        if (isMoving(mesh.parts[p])) paths[p] = partPath(mesh.parts[p]);  // children are few: no apart
    for (int p : partsParentsFirst(mesh)) {
        const Part& part = mesh.parts[static_cast<size_t>(p)];
        if (!isMoving(part)) continue;
        Attachment at = findAttachment(mesh, paths, skeleton, part);
        skeleton.partFirstSegment[static_cast<size_t>(p)] = static_cast<int>(skeleton.segments.size());
        Segment segment;
        segment.part = p;
        const Path& path = paths[static_cast<size_t>(p)];
        if (path.curved()) appendCurvedPart(skeleton, part, path, segment, at);
        else appendStraightPart(skeleton, part, segment, at);
    }
    measureRadii(mesh, skeleton);
    return skeleton;
}

void tagVertices(const PlantMesh& mesh, const Skeleton& skeleton, std::vector<uint32_t>& tags) {
    tags.assign(mesh.positions.size(), 0u);
    for (size_t p = 0; p < mesh.parts.size(); ++p) {
        const Part& part = mesh.parts[p];
        int first = p < skeleton.partFirstSegment.size() ? skeleton.partFirstSegment[p] : -1;
        if (first < 0) continue;  // static: stays on the anchor
        uint32_t end = std::min(part.firstVertex + part.vertexCount, static_cast<uint32_t>(tags.size()));
        Path path = partPath(part);
        if (path.curved()) {
            measureApart(path);
            // Only the part's own curve is searched: the cost is its vertices times its edges.
            size_t hint = 0;
            for (uint32_t v = part.firstVertex; v < end; ++v) {
                float arc = nearestArc(path, mesh.positions[v], hint);
                int inPart = segmentInPart(arc / path.length(), skeleton.segmentsPerPart);
                tags[v] = static_cast<uint32_t>(first + inPart);
            }
            continue;
        }
        Axis axis = partAxis(part);
        for (uint32_t v = part.firstVertex; v < end; ++v) {
            int inPart = segmentInPart(axisFraction(axis, mesh.positions[v]), skeleton.segmentsPerPart);
            tags[v] = static_cast<uint32_t>(first + inPart);
        }
    }
}

}  // namespace frond
