// Run-time segmentation (paper section 2.1): every stem and leaf is cut into equal-length
// segments along its rest axis and each vertex is tagged to the segment whose span holds it. The
// mesh is never changed, so the segment count can be altered at any time by segmenting and
// tagging again. A part with a rest curve (Part::curve) is cut along the curve's arc length
// instead of its chord: the paper's parts are straight enough for the chord, a turtle stem or a
// curled leaf is not, and the chord would give a bent part's segments unequal lengths of mesh
// and tag a curled leaf's tip to the middle of its chord.
#include "engine/plant/plant.h"
#include "engine/plant/rest_curve.h"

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
Attachment findAttachment(const PlantMesh& mesh, const std::vector<RestCurve>& curves, const Skeleton& skeleton,
                          const Part& part) {
    Attachment at;
    int parent = part.parent;
    if (parent < 0 || parent >= static_cast<int>(mesh.parts.size())) return at;
    int parentFirst = skeleton.partFirstSegment[static_cast<size_t>(parent)];
    if (parentFirst < 0) return at;  // hangs from a static part: from the anchor
    float rootDistance = skeleton.segments[static_cast<size_t>(parentFirst)].distance;
    const RestCurve& curve = curves[static_cast<size_t>(parent)];
    if (curve.curved()) {
        RestCurve::Search search;
        float arc = std::clamp(curve.nearestArc(part.axisStart, search), 0.0f, curve.length());
        at.segment = parentFirst + segmentInPart(arc / curve.length(), skeleton.segmentsPerPart);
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
void appendCurvedPart(Skeleton& skeleton, const Part& part, const RestCurve& curve, Segment segment,
                      const Attachment& at) {
    int n = skeleton.segmentsPerPart;
    int first = static_cast<int>(skeleton.segments.size());
    bool stem = part.kind == PartKind::Stem;
    segment.length = curve.length() / static_cast<float>(n);
    glm::vec3 origin = curve.front();
    glm::vec3 z = partAxis(part).direction;  // the fallback for a span whose chord is zero
    for (int i = 0; i < n; ++i) {
        glm::vec3 next = i + 1 == n ? curve.back() : curve.pointAt(segment.length * static_cast<float>(i + 1));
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

    std::vector<RestCurve> curves(mesh.parts.size());
    for (size_t p = 0; p < mesh.parts.size(); ++p)
        if (isMoving(mesh.parts[p])) curves[p] = RestCurve(mesh.parts[p].curve);
    for (int p : partsParentsFirst(mesh)) {
        const Part& part = mesh.parts[static_cast<size_t>(p)];
        if (!isMoving(part)) continue;
        Attachment at = findAttachment(mesh, curves, skeleton, part);
        skeleton.partFirstSegment[static_cast<size_t>(p)] = static_cast<int>(skeleton.segments.size());
        Segment segment;
        segment.part = p;
        const RestCurve& curve = curves[static_cast<size_t>(p)];
        if (curve.curved()) appendCurvedPart(skeleton, part, curve, segment, at);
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
        RestCurve curve(part.curve);
        if (curve.curved()) {
            // Only the part's own curve is searched.
            RestCurve::Search search;
            for (uint32_t v = part.firstVertex; v < end; ++v) {
                float arc = curve.nearestArc(mesh.positions[v], search);
                int inPart = segmentInPart(arc / curve.length(), skeleton.segmentsPerPart);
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
