// From classified pieces to the parts segmentPlant cuts: each stem's and leaf's rest axis and
// parent (model.h), its rest curve when it bends, its surface normal and colour, and the final
// vertex and index arrays with every part contiguous.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "engine/model/model_internal.h"
#include "engine/plant/mesh_build.h"

namespace frond {

namespace {

// The centroid of the points whose height is within `band` of the lowest: the middle of a
// blade's cut base rather than one of its corners.
glm::vec3 lowestPoint(const std::vector<glm::vec3>& points, float band) {
    float lowest = INFINITY;
    for (const glm::vec3& p : points) lowest = std::min(lowest, p.y);
    glm::dvec3 sum(0.0);
    size_t n = 0;
    for (const glm::vec3& p : points)
        if (p.y <= lowest + band) {
            sum += glm::dvec3(p);
            ++n;
        }
    return glm::vec3(sum / double(std::max<size_t>(n, 1)));
}

glm::vec3 farthestFrom(const std::vector<glm::vec3>& points, glm::vec3 from) {
    glm::vec3 best = from;
    float bestSquared = -1.0f;
    for (const glm::vec3& p : points) {
        float d = glm::dot(p - from, p - from);
        if (d > bestSquared) {
            bestSquared = d;
            best = p;
        }
    }
    return best;
}

// Centroid of the points whose projection on `direction` lies within `band` of the extreme one
// (the largest when `top`): the centre of a tube's end cap.
glm::vec3 capCentre(const std::vector<glm::vec3>& points, glm::vec3 direction, float band, bool top) {
    float extreme = top ? -INFINITY : INFINITY;
    for (const glm::vec3& p : points) {
        float t = glm::dot(p, direction);
        extreme = top ? std::max(extreme, t) : std::min(extreme, t);
    }
    glm::dvec3 sum(0.0);
    size_t n = 0;
    for (const glm::vec3& p : points) {
        float t = glm::dot(p, direction);
        if (top ? t >= extreme - band : t <= extreme + band) {
            sum += glm::dvec3(p);
            ++n;
        }
    }
    return glm::vec3(sum / double(std::max<size_t>(n, 1)));
}

constexpr float kCapBand = 0.02f;      // of a stem's length: its end caps
constexpr float kLowestBand = 0.001f;  // of a piece's height: ties for its lowest point

struct Placement {
    int parent = -1;
    glm::vec3 start{0.0f}, end{0.0f};
    std::string attachment;  // for the reason string
};

// Stems tallest first: the tallest hangs from the anchor, each other from an earlier stem it
// touches (a branch) or else from the anchor.
void placeStems(const std::vector<Piece>& pieces, const ModelFrame& frame, std::vector<Placement>& placed) {
    std::vector<size_t> order;
    for (size_t i = 0; i < pieces.size(); ++i)
        if (pieces[i].kind == PartKind::Stem) order.push_back(i);
    glm::vec3 centre = 0.5f * (frame.lo + frame.hi);
    auto offCentre = [&](size_t i) {
        glm::vec3 c = pieces[i].shape.centroid;
        return glm::length(glm::vec2(c.x - centre.x, c.z - centre.z));
    };
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        float ha = pieces[a].shape.hi.y - pieces[a].shape.lo.y,
              hb = pieces[b].shape.hi.y - pieces[b].shape.lo.y;
        return ha != hb ? ha > hb : offCentre(a) < offCentre(b);
    });
    for (size_t k = 0; k < order.size(); ++k) {
        const Piece& stem = pieces[order[k]];
        Placement& p = placed[order[k]];
        float best = INFINITY;
        for (size_t j = 0; j < k; ++j) {
            const Piece& other = pieces[order[j]];
            if (boxDistance(stem.shape, other.shape) > std::min(best, frame.touch())) continue;
            NearestPair near = nearestPoints(stem.positions, other.positions, other.indices);
            if (near.distance <= frame.touch() && near.distance < best) {
                best = near.distance;
                p.parent = static_cast<int>(order[j]);
                p.start = near.onA;
            }
        }
        float band = kLowestBand * (stem.shape.hi.y - stem.shape.lo.y);
        if (p.parent < 0) p.start = lowestPoint(stem.positions, band);
        glm::vec3 far = farthestFrom(stem.positions, p.start);
        float length = glm::length(far - p.start);
        if (length > 0.0f) {
            glm::vec3 d = (far - p.start) / length;
            if (p.parent < 0) p.start = capCentre(stem.positions, d, kCapBand * length, false);
            far = capCentre(stem.positions, d, kCapBand * length, true);
        }
        p.end = far;
        p.attachment =
            p.parent < 0 ? "anchored at its lowest point" : "branch of " + pieces[size_t(p.parent)].name;
    }
}

// A leaf hangs from the nearest stem when it floats or touches one; otherwise (and always in a
// stemless model) from the anchor at its lowest point.
void placeLeaf(const std::vector<Piece>& pieces, const ModelFrame& frame, const std::vector<size_t>& stems,
               size_t leaf, Placement& p) {
    const Piece& piece = pieces[leaf];
    float best = INFINITY;
    int nearest = -1;
    glm::vec3 onLeaf{0.0f};
    for (size_t s : stems) {
        if (boxDistance(piece.shape, pieces[s].shape) >= best) continue;
        NearestPair near = nearestPoints(piece.positions, pieces[s].positions, pieces[s].indices);
        if (near.distance < best) {
            best = near.distance;
            nearest = static_cast<int>(s);
            onLeaf = near.onA;
        }
    }
    bool hangs = nearest >= 0 && (!isGrounded(frame, piece.shape) || best <= frame.touch());
    if (hangs) {
        p.parent = nearest;
        p.start = onLeaf;
        p.attachment = "hangs from " + pieces[size_t(nearest)].name;
    } else {
        p.start = lowestPoint(piece.positions, kLowestBand * (piece.shape.hi.y - piece.shape.lo.y));
        p.attachment = "anchored at its lowest point";
    }
    p.end = farthestFrom(piece.positions, p.start);
}

// The area-weighted face normal of `triangles` (into the source's index list) made
// perpendicular to the axis start..end. A closed or two-sided piece sums to nothing; its
// thinnest principal direction stands in.
glm::vec3 restNormal(const SourcePart& source, const Piece& piece, const std::vector<uint32_t>& triangles,
                     glm::vec3 start, glm::vec3 end) {
    glm::vec3 axis = end - start;
    float length = glm::length(axis);
    glm::vec3 d = length > 0.0f ? axis / length : glm::vec3(0, 1, 0);
    glm::dvec3 sum(0.0);
    double area = 0.0;
    for (uint32_t t : triangles) {
        const uint32_t* tri = &source.indices[size_t(t) * 3];
        glm::vec3 a = source.positions[tri[0]], b = source.positions[tri[1]], c = source.positions[tri[2]];
        glm::vec3 n = glm::cross(b - a, c - a);
        sum += glm::dvec3(n);
        area += double(glm::length(n));
    }
    constexpr double kCancelled = 0.05;  // net over total normal length: the faces cancel out
    glm::vec3 n = glm::length(sum) > kCancelled * area ? glm::vec3(sum) : piece.shape.axes[2];
    if (glm::length(sum) <= kCancelled * area && n.y < 0.0f) n = -n;
    n -= glm::dot(n, d) * d;
    float len = glm::length(n);
    return len > 1e-6f && std::isfinite(len) ? n / len : anyPerpendicular(d);
}

// ---- The rest curve of a bent piece ----

constexpr int kCurveBins = 16;             // curve points between the ends
constexpr float kCurveDeparture = 0.03f;   // of the axis length: a curve nearer the chord is dropped
constexpr float kCurveSpread = 0.15f;      // of the surface distance to the tip: a bin's RMS radius
constexpr float kRootShare = 0.125f;       // of the surface distance to the tip: a bent piece's root
constexpr float kRootTie = 0.1f;           // relative: nodes as near the start as the nearest one

// The piece's vertices with equal positions joined (an exporter splits them at UV and normal
// seams, which would cut the surface's edge graph in two), as one node index per vertex.
std::vector<uint32_t> weldedNodes(const std::vector<glm::vec3>& positions, uint32_t& nodeCount) {
    std::vector<uint32_t> order(positions.size());
    std::iota(order.begin(), order.end(), 0u);
    auto less = [&](uint32_t a, uint32_t b) {
        const glm::vec3 &p = positions[a], &q = positions[b];
        return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z < q.z;
    };
    std::sort(order.begin(), order.end(), less);
    std::vector<uint32_t> node(positions.size());
    nodeCount = 0;
    for (size_t k = 0; k < order.size(); ++k) {
        if (k > 0 && positions[order[k]] != positions[order[k - 1]]) ++nodeCount;
        node[order[k]] = nodeCount;
    }
    if (!order.empty()) ++nodeCount;
    return node;
}

// Distance along the surface's edges from the nearest of `sources` to every node (Dijkstra;
// INFINITY where unreachable). Edges as a compressed adjacency list built from the triangles.
std::vector<float> edgeDistances(const std::vector<glm::vec3>& at, const std::vector<uint32_t>& indices,
                                 const std::vector<uint32_t>& sources) {
    size_t n = at.size();
    std::vector<uint32_t> first(n + 1, 0);
    for (size_t t = 0; t + 2 < indices.size(); t += 3)
        for (size_t k = 0; k < 3; ++k) first[indices[t + k] + 1] += 2;
    std::partial_sum(first.begin(), first.end(), first.begin());
    std::vector<uint32_t> fill(first.begin(), first.end() - 1), next(first.back());
    for (size_t t = 0; t + 2 < indices.size(); t += 3)
        for (size_t k = 0; k < 3; ++k) {
            uint32_t a = indices[t + k];
            next[fill[a]++] = indices[t + (k + 1) % 3];
            next[fill[a]++] = indices[t + (k + 2) % 3];
        }
    std::vector<float> distance(n, INFINITY);
    using Entry = std::pair<float, uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    for (uint32_t source : sources) {
        distance[source] = 0.0f;
        open.push({0.0f, source});
    }
    while (!open.empty()) {
        auto [d, a] = open.top();
        open.pop();
        if (d > distance[a]) continue;  // an older, longer entry
        for (uint32_t e = first[a]; e < first[a + 1]; ++e) {
            uint32_t b = next[e];
            float through = d + glm::distance(at[a], at[b]);
            if (through < distance[b]) {
                distance[b] = through;
                open.push({through, b});
            }
        }
    }
    return distance;
}

// The nodes of a piece's root cross-section: those as near `start` as the nearest one, within
// kRootTie (the two corners of a blade's cut base, the ring round a stalk's cap centre).
std::vector<uint32_t> rootNodes(const std::vector<glm::vec3>& at, glm::vec3 start, float length) {
    float nearest = INFINITY;
    for (const glm::vec3& p : at) nearest = std::min(nearest, glm::distance(p, start));
    float reach = nearest * (1.0f + kRootTie) + kRootTie * kCurveDeparture * length;
    std::vector<uint32_t> nodes;
    for (uint32_t a = 0; a < at.size(); ++a)
        if (glm::distance(at[a], start) <= reach) nodes.push_back(a);
    return nodes;
}

uint32_t nearestIndex(const std::vector<glm::vec3>& points, glm::vec3 to) {
    uint32_t best = 0;
    float bestSquared = INFINITY;
    for (uint32_t i = 0; i < points.size(); ++i) {
        float d = glm::dot(points[i] - to, points[i] - to);
        if (d < bestSquared) {
            bestSquared = d;
            best = i;
        }
    }
    return best;
}

float distanceToSegment(glm::vec3 p, glm::vec3 a, glm::vec3 b) {
    glm::vec3 d = b - a;
    float d2 = glm::dot(d, d);
    float t = d2 > 0.0f ? std::clamp(glm::dot(p - a, d) / d2, 0.0f, 1.0f) : 0.0f;
    return glm::length(p - (a + t * d));
}

struct PieceCurve {
    std::vector<glm::vec3> points;        // empty: the chord
    std::vector<uint32_t> rootTriangles;  // the piece's triangles (source indices) near the start
};

// The centreline of a bent stem or leaf from its attachment `start` to its tip `end`: the
// piece's (welded) vertices binned by their distance along the surface from its root cross-
// section (rootNodes), up to that of the vertex nearest `end`, each bin's centroid a curve
// point. Measured from the whole cross-section, a row across a blade or a ring round a stalk
// falls in one bin; from one corner of a blade's base the far corner of each row would fall a
// bin later, and a low-poly blade's curve would zig-zag between its edges. Binning
// by surface distance follows a stalk or blade round a bend, where the straight distance from
// the start would mix its two sides. Empty, so that the part keeps its chord as before, when
// the curve stays within kCurveDeparture of the chord, or when a bin is not a narrow cross-
// section (a branched trunk, a head of petals, a round blade: its centroid is off the surface).
PieceCurve restCurve(const Piece& piece, glm::vec3 start, glm::vec3 end) {
    float length = glm::length(end - start);
    if (!(length > 0.0f) || piece.positions.size() < 3) return {};
    uint32_t nodes = 0;
    std::vector<uint32_t> node = weldedNodes(piece.positions, nodes);
    std::vector<glm::vec3> at(nodes);
    for (size_t v = 0; v < node.size(); ++v) at[node[v]] = piece.positions[v];
    std::vector<uint32_t> indices(piece.indices.size());
    for (size_t k = 0; k < indices.size(); ++k) indices[k] = node[piece.indices[k]];
    std::vector<float> distance = edgeDistances(at, indices, rootNodes(at, start, length));
    float tip = distance[nearestIndex(at, end)];
    if (!(tip > 0.0f) || !std::isfinite(tip)) return {};

    std::vector<glm::dvec3> sum(kCurveBins, glm::dvec3(0.0));
    std::vector<double> squares(kCurveBins, 0.0);
    std::vector<size_t> count(kCurveBins, 0);
    for (uint32_t a = 0; a < nodes; ++a) {
        if (!(distance[a] <= tip)) continue;  // past the tip (a branch) or unreachable
        int bin = std::min(static_cast<int>(distance[a] / tip * kCurveBins), kCurveBins - 1);
        glm::dvec3 p(at[a] - start);  // about the start, so the squares keep their precision
        sum[size_t(bin)] += p;
        squares[size_t(bin)] += glm::dot(p, p);
        ++count[size_t(bin)];
    }
    std::vector<glm::vec3> curve{start};
    float departure = 0.0f;
    for (size_t b = 0; b < size_t(kCurveBins); ++b) {
        if (count[b] == 0) continue;
        glm::dvec3 centre = sum[b] / double(count[b]);
        double spread = std::sqrt(std::max(0.0, squares[b] / double(count[b]) - glm::dot(centre, centre)));
        if (spread > double(kCurveSpread * tip)) return {};
        curve.push_back(start + glm::vec3(centre));
        departure = std::max(departure, distanceToSegment(curve.back(), start, end));
    }
    curve.push_back(end);
    if (!(departure > kCurveDeparture * length)) return {};
    // A curled blade's faces turn through the bend and their summed normal with them (half a
    // turn cancels it), so the normal that starts the blade's frame comes from its root.
    PieceCurve out;
    out.points = std::move(curve);
    for (size_t t = 0; t < piece.triangles.size(); ++t)
        if (distance[indices[3 * t]] <= kRootShare * tip) out.rootTriangles.push_back(piece.triangles[t]);
    return out;
}

glm::vec3 srgbToLinear(glm::vec3 c) {
    auto f = [](float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); };
    return glm::vec3(f(c.r), f(c.g), f(c.b));
}

// Mean linear colour of an image, from at most about 4096 pixels.
glm::vec3 meanColour(const ModelImage& image) {
    size_t pixels = size_t(image.width) * image.height;
    if (pixels == 0) return glm::vec3(1.0f);
    size_t step = std::max<size_t>(1, pixels / 4096);
    glm::dvec3 sum(0.0);
    size_t n = 0;
    for (size_t i = 0; i < pixels; i += step, ++n) {
        const uint8_t* p = &image.rgba[i * 4];
        sum += glm::dvec3(srgbToLinear(glm::vec3(p[0], p[1], p[2]) / 255.0f));
    }
    return glm::vec3(sum / double(n));
}

void appendPiece(const SourceModel& model, const Piece& piece, ModelMesh& out, Part part) {
    const SourcePart& source = model.parts[piece.source];
    PlantMesh& mesh = out.plant;
    part.firstVertex = static_cast<uint32_t>(mesh.positions.size());
    part.vertexCount = static_cast<uint32_t>(piece.vertices.size());
    part.firstIndex = static_cast<uint32_t>(mesh.indices.size());
    part.indexCount = static_cast<uint32_t>(piece.triangles.size() * 3);
    std::vector<uint32_t> local(source.positions.size(), 0);
    glm::dvec3 colour(0.0);
    for (size_t i = 0; i < piece.vertices.size(); ++i) {
        uint32_t v = piece.vertices[i];
        local[v] = part.firstVertex + static_cast<uint32_t>(i);
        mesh.positions.push_back(source.positions[v]);
        mesh.normals.push_back(source.normals[v]);
        out.uvs.push_back(source.uvs[v]);
        out.colors.push_back(source.colors[v]);
        colour += glm::dvec3(glm::vec3(source.colors[v]));
    }
    for (uint32_t t : piece.triangles)
        for (size_t k = 0; k < 3; ++k) mesh.indices.push_back(local[source.indices[size_t(t) * 3 + k]]);
    part.color = glm::vec3(colour / double(std::max<size_t>(piece.vertices.size(), 1)));
    const ModelMaterial& material = out.materials[static_cast<size_t>(source.material)];
    if (material.baseColorImage >= 0) part.color *= meanColour(out.images[size_t(material.baseColorImage)]);
    mesh.parts.push_back(std::move(part));
}

}  // namespace

ModelMesh assembleModel(SourceModel&& model, const std::vector<Piece>& pieces) {
    ModelMesh out;
    out.materials = std::move(model.materials);
    out.images = std::move(model.images);
    out.warnings = std::move(model.warnings);
    ModelFrame frame = frameOf(pieces);
    std::vector<Placement> placed(pieces.size());
    placeStems(pieces, frame, placed);
    std::vector<size_t> stems;
    for (size_t i = 0; i < pieces.size(); ++i)
        if (pieces[i].kind == PartKind::Stem) stems.push_back(i);
    for (size_t i = 0; i < pieces.size(); ++i)
        if (pieces[i].kind == PartKind::Leaf) placeLeaf(pieces, frame, stems, i, placed[i]);
    for (size_t i = 0; i < pieces.size(); ++i) {
        const Piece& piece = pieces[i];
        const SourcePart& source = model.parts[piece.source];
        Part part;
        part.kind = piece.kind.value_or(PartKind::Leaf);
        part.name = piece.name;
        if (part.kind != PartKind::Static) {
            part.parent = placed[i].parent;
            part.axisStart = placed[i].start;
            part.axisEnd = placed[i].end;
            PieceCurve curve = restCurve(piece, part.axisStart, part.axisEnd);
            if (curve.points.empty()) {
                part.normal = restNormal(source, piece, piece.triangles, part.axisStart, part.axisEnd);
            } else {
                part.normal = restNormal(source, piece, curve.rootTriangles, part.axisStart, curve.points[1]);
                part.curve = std::move(curve.points);
            }
        }
        appendPiece(model, piece, out, part);
        std::string reason = piece.reason;
        if (part.kind != PartKind::Static) reason += "; " + placed[i].attachment;
        out.partInfo.push_back(
            ModelPart{source.material, reason, source.node, source.mesh, source.primitive});
    }
    out.boundsMin = frame.lo;
    out.boundsMax = frame.hi;
    return out;
}

}  // namespace frond
