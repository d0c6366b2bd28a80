#include "engine/stage/placement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/camera/camera.h"
#include "engine/plant/random.h"

namespace frond {

namespace {

constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

// Candidates Bridson tries around a point before retiring it (his k = 30): fewer leave more
// for the sweep to fill, more cost time for a denser packing.
constexpr int kCandidates = 30;

// The scatter's own stream of the field's seed, so its points do not share draws with the
// plants' turns and scales.
constexpr uint64_t kScatterStream = 0x5ca77e2d15cULL;

// A turn in [0, yawDegrees): 2 pi times the fraction, so that the default full turn draws
// exactly today's uniform(0, 2 pi) and a grid lays out as it did.
float drawYaw(Rng& rng, const FieldDef& field) {
    return rng.uniform(0.0f, kTwoPi * (field.yawDegrees / 360.0f));
}

float drawScale(Rng& rng, const FieldDef& field) {
    return rng.uniform(1.0f - field.scaleJitter, 1.0f + field.scaleJitter);
}

// Jittered grid, ceil(sqrt(n)) wide, centred on the origin. The draws per plant (jitter in x
// and z, turn, scale, variant) are in the order they always were: a grid is unchanged.
void layOutGrid(const FieldDef& field, float spacing, uint32_t variants, std::vector<PlantPlace>& out) {
    const int n = field.plants;
    const int columns = int(std::ceil(std::sqrt(double(n))));
    const int rows = (n + columns - 1) / columns;
    Rng rng(field.seed);
    for (int i = 0; i < n; ++i) {
        const float gx = (float(i % columns) - 0.5f * float(columns - 1)) * spacing;
        const float gz = (float(i / columns) - 0.5f * float(rows - 1)) * spacing;
        const float jx = rng.uniform(-field.jitter, field.jitter) * spacing;
        const float jz = rng.uniform(-field.jitter, field.jitter) * spacing;
        PlantPlace p;
        p.position = {gx + jx, gz + jz};
        p.yaw = drawYaw(rng, field);
        p.scale = drawScale(rng, field);
        p.variant = rng.nextU32() % variants;
        out.push_back(p);
    }
}

float chebyshev(glm::vec2 p) { return std::max(std::abs(p.x), std::abs(p.y)); }

// Nearest the centre first by the square's own norm, so that the first n of the points are a
// square with every point inside it kept.
void sortByCentre(std::vector<glm::vec2>& points) {
    std::sort(points.begin(), points.end(), [](glm::vec2 a, glm::vec2 b) {
        const float ca = chebyshev(a), cb = chebyshev(b);
        if (ca != cb) return ca < cb;
        return a.x != b.x ? a.x < b.x : a.y < b.y;  // no two points coincide: a total order
    });
}

// The first n points as plants, each turned, scaled and given a variant from the field's seed.
void drawPlaces(const FieldDef& field, const std::vector<glm::vec2>& points, size_t n, uint32_t variants,
                std::vector<PlantPlace>& out) {
    Rng rng(field.seed);
    for (size_t i = 0; i < n; ++i) {
        PlantPlace p;
        p.position = points[i];
        p.yaw = drawYaw(rng, field);
        p.scale = drawScale(rng, field);
        p.variant = rng.nextU32() % variants;
        out.push_back(p);
    }
}

// Blue noise over a square that holds at least n points, cut to the n nearest the centre.
// Plant 0 is the centre, where the scatter starts.
void scatter(const FieldDef& field, float spacing, uint32_t variants, std::vector<PlantPlace>& out) {
    const auto n = size_t(field.plants);
    std::vector<glm::vec2> points;
    for (float side = scatterSide(field.plants, spacing);; side *= 1.1f) {
        scatterSquare(side, spacing, field.seed, points);
        if (points.size() >= n) break;
    }
    sortByCentre(points);
    drawPlaces(field, points, n, variants, out);
}

// The density's own stream of the field's seed: one draw per candidate, in the scatter's order.
constexpr uint64_t kDensityStream = 0xde45171ULL;

// Whether a plant may stand at p: on the ground (when there is one), kept by the density map
// (stretched over [-mapHalf, mapHalf]^2) for its uniform draw, within the slope and height.
bool allowed(const FieldDef& f, const Ground& g, float mapHalf, glm::vec2 p, float draw) {
    if (g.present && std::max(std::abs(p.x), std::abs(p.y)) > 0.5f * g.size) return false;
    if (f.densityMap && !(draw < mapValue(*f.densityMap, 0.5f + 0.5f * p.x / mapHalf, 0.5f + 0.5f * p.y / mapHalf)))
        return false;
    if (!g.present) return true;
    const float h = groundHeight(g, p.x, p.y);
    if (h < f.heightLo || h > f.heightHi) return false;
    return f.slopeMaxDegrees >= 90.0f || groundSlopeDegrees(g, p.x, p.y) <= f.slopeMaxDegrees;
}

}  // namespace

float scatterSide(int plants, float spacing) {
    return spacing * std::sqrt(float(std::max(plants, 1)) / kScatterDensity);
}

namespace {

// Candidate first points a species tries when the centre is taken by another species.
constexpr int kStartDarts = 1000;

// Bridson (2007), "Fast Poisson disk sampling in arbitrary dimensions": a background grid of
// cells spacing / sqrt 2 wide holds at most one point each, so a candidate's neighbours within
// a spacing lie in the 5 x 5 cells about its own. Bridson's retired points can leave gaps a
// little over a spacing wide; a sweep over a lattice of pitch spacing / 2 then adds every
// lattice point still a spacing from all others, which bounds the largest hole (kScatterCover).
// `blocked(q)`: q is too near a point of another species (never for a field of one); the scatter
// then starts from the first of kStartDarts darts that is free when the centre is not.
template <class Blocked>
void scatterAmong(float side, float spacing, Rng& rng, Blocked blocked, std::vector<glm::vec2>& out) {
    const float cell = spacing / std::numbers::sqrt2_v<float>;
    const int cells = std::max(1, int(std::ceil(side / cell)));
    const float half = 0.5f * side, r2 = spacing * spacing;
    std::vector<int32_t> grid(size_t(cells) * size_t(cells), -1);
    std::vector<int32_t> active;
    out.clear();
    out.reserve(grid.size());
    active.reserve(grid.size());
    auto cellOf = [&](float c) { return std::clamp(int((c + half) / cell), 0, cells - 1); };
    auto fits = [&](glm::vec2 p) {
        const int cx = cellOf(p.x), cz = cellOf(p.y);
        if (grid[size_t(cz) * size_t(cells) + size_t(cx)] >= 0) return false;  // within a spacing
        for (int z = std::max(cz - 2, 0); z <= std::min(cz + 2, cells - 1); ++z)
            for (int x = std::max(cx - 2, 0); x <= std::min(cx + 2, cells - 1); ++x) {
                const int32_t q = grid[size_t(z) * size_t(cells) + size_t(x)];
                if (q < 0) continue;
                const glm::vec2 d = out[size_t(q)] - p;
                if (glm::dot(d, d) < r2) return false;
            }
        return !blocked(p);
    };
    auto add = [&](glm::vec2 p) {
        grid[size_t(cellOf(p.y)) * size_t(cells) + size_t(cellOf(p.x))] = int32_t(out.size());
        out.push_back(p);
    };
    glm::vec2 start(0.0f);
    for (int t = 0; t < kStartDarts && blocked(start); ++t) start = {rng.uniform(-half, half), rng.uniform(-half, half)};
    if (!blocked(start)) {
        add(start);
        active.push_back(0);
    }
    while (!active.empty()) {
        const size_t k = rng.nextU32() % active.size();
        const glm::vec2 p = out[size_t(active[k])];
        bool placed = false;
        for (int t = 0; t < kCandidates && !placed; ++t) {
            const float angle = rng.uniform(0.0f, kTwoPi);
            // Uniform over the annulus [spacing, 2 spacing]: the radius's square is uniform.
            const float radius = spacing * std::sqrt(1.0f + 3.0f * rng.nextFloat());
            const glm::vec2 q = p + radius * glm::vec2(std::cos(angle), std::sin(angle));
            if (std::abs(q.x) > half || std::abs(q.y) > half || !fits(q)) continue;
            active.push_back(int32_t(out.size()));
            add(q);
            placed = true;
        }
        if (!placed) {
            active[k] = active.back();
            active.pop_back();
        }
    }
    const float pitch = 0.5f * spacing;
    const int steps = int(std::ceil(side / pitch));
    for (int i = 0; i <= steps; ++i)
        for (int j = 0; j <= steps; ++j) {
            const glm::vec2 q(-half + std::min(float(j) * pitch, side), -half + std::min(float(i) * pitch, side));
            if (fits(q)) add(q);
        }
}

}  // namespace

void scatterSquare(float side, float spacing, uint64_t seed, std::vector<glm::vec2>& out) {
    Rng rng(seed, kScatterStream);
    scatterAmong(side, spacing, rng, [](glm::vec2) { return false; }, out);
}

std::vector<PlantPlace> placeField(const FieldDef& field, float spacing, uint32_t variants) {
    std::vector<PlantPlace> out;
    variants = std::max(variants, 1u);
    if (field.plants <= 1) {
        out.push_back({});
        return out;
    }
    out.reserve(size_t(field.plants));
    if (field.layout == FieldLayout::Grid) {
        layOutGrid(field, spacing, variants, out);
    } else {
        // A plant of no width (or a caller's NaN) still scatters: at least a millimetre apart.
        scatter(field, spacing > 1e-3f ? spacing : 1e-3f, variants, out);
    }
    return out;
}

FieldPlaces placeFieldOnGround(const FieldDef& field, const GroundDef& ground, float spacing, uint32_t variants,
                               float plantWidth) {
    FieldPlaces out;
    if (field.layout != FieldLayout::Scatter || field.plants <= 1 || !fieldHasLimits(field)) {
        out.places = placeField(field, spacing, variants);
        return out;
    }
    variants = std::max(variants, 1u);
    spacing = spacing > 1e-3f ? spacing : 1e-3f;
    const auto n = size_t(field.plants);
    const bool fixed = ground.present && ground.size > 0.0f;
    if (fixed) out.ground = createGround(ground, 0.0f);
    std::vector<glm::vec2> points, kept, dropped;
    const float first = scatterSide(field.plants, spacing);
    for (float side = first;; side *= 1.1f) {
        if (ground.present && !fixed) out.ground = createGround(ground, 0.5f * (side + plantWidth));
        scatterSquare(side, spacing, field.seed, points);
        const float mapHalf = 0.5f * (ground.present ? out.ground.size : side);
        Rng rng(field.seed, kDensityStream);
        kept.clear();
        dropped.clear();
        for (glm::vec2 p : points) (allowed(field, out.ground, mapHalf, p, rng.nextFloat()) ? kept : dropped).push_back(p);
        // Past a fixed ground's square a larger one adds only points off it.
        const bool last = side >= kMaxScatterGrowth * first || (fixed && side >= out.ground.size);
        if (kept.size() >= n || (last && points.size() >= n)) break;
    }
    sortByCentre(kept);
    if (kept.size() < n) {
        sortByCentre(dropped);
        kept.insert(kept.end(), dropped.begin(), dropped.begin() + std::ptrdiff_t(n - kept.size()));
    }
    out.places.reserve(n);
    drawPlaces(field, kept, n, variants, out.places);
    return out;
}

std::vector<int> speciesCounts(std::span<const SpeciesPlacing> species, int plants) {
    double sum = 0.0;
    for (const SpeciesPlacing& s : species) sum += double(s.weight);
    std::vector<int> counts(species.size(), 0);
    std::vector<double> remainder(species.size(), 0.0);
    int given = 0;
    for (size_t i = 0; i < species.size(); ++i) {
        const double share = double(plants) * double(species[i].weight) / sum;
        counts[i] = int(std::floor(share));
        remainder[i] = share - double(counts[i]);
        given += counts[i];
    }
    for (; given < plants; ++given) {
        size_t best = 0;
        for (size_t i = 1; i < species.size(); ++i)
            if (remainder[i] > remainder[best]) best = i;
        ++counts[best];
        remainder[best] = -1.0;
    }
    return counts;
}

namespace {

// Every species' points of one square, each species' from its own stream of the seed.
struct SpeciesPoint {
    glm::vec2 position;
    uint32_t species;
};

// The points already scattered, in buckets of `cell` metres, for the cross-species test.
struct PointBuckets {
    float half = 0.0f, cell = 1.0f;
    int cells = 1;
    std::vector<std::vector<uint32_t>> buckets;  // into `points`
    std::vector<SpeciesPoint> points;

    int cellOf(float c) const { return std::clamp(int((c + half) / cell), 0, cells - 1); }
    void add(SpeciesPoint p) {
        buckets[size_t(cellOf(p.position.y)) * size_t(cells) + size_t(cellOf(p.position.x))].push_back(uint32_t(points.size()));
        points.push_back(p);
    }
};

// The species scattered over a square of `side`, sparsest first, into points[s].
void scatterSpecies(float side, const FieldDef& field, std::span<const SpeciesPlacing> species,
                    const std::vector<float>& spread, const std::vector<int>& counts,
                    std::vector<std::vector<glm::vec2>>& points) {
    std::vector<size_t> order;
    float least = std::numeric_limits<float>::infinity();
    for (size_t s = 0; s < species.size(); ++s) {
        points[s].clear();
        if (counts[s] == 0) continue;
        order.push_back(s);
        least = std::min(least, species[s].spacing);
    }
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return spread[a] > spread[b]; });
    PointBuckets placed;
    placed.half = 0.5f * side;
    // Buckets as wide as the least cross distance, but no more than 2,048 a side.
    placed.cell = std::max(kSpeciesCross * least, side / 2048.0f);
    placed.cells = std::max(1, int(std::ceil(side / placed.cell)));
    placed.buckets.resize(size_t(placed.cells) * size_t(placed.cells));
    for (size_t k = 0; k < order.size(); ++k) {
        const size_t s = order[k];
        const float own = species[s].spacing;
        const int reach = int(std::ceil(kSpeciesCross * own / placed.cell));
        auto blocked = [&](glm::vec2 q) {
            const int cx = placed.cellOf(q.x), cz = placed.cellOf(q.y);
            for (int z = std::max(cz - reach, 0); z <= std::min(cz + reach, placed.cells - 1); ++z)
                for (int x = std::max(cx - reach, 0); x <= std::min(cx + reach, placed.cells - 1); ++x)
                    for (uint32_t i : placed.buckets[size_t(z) * size_t(placed.cells) + size_t(x)]) {
                        const SpeciesPoint& o = placed.points[i];
                        const float cross = kSpeciesCross * std::min(own, species[o.species].spacing);
                        const glm::vec2 d = o.position - q;
                        if (glm::dot(d, d) < cross * cross) return true;
                    }
            return false;
        };
        Rng rng(field.seed, kScatterStream + 1 + s);  // a stream per species
        scatterAmong(side, spread[s], rng, blocked, points[s]);
        for (glm::vec2 q : points[s]) placed.add({q, uint32_t(s)});
    }
}

}  // namespace

FieldPlaces placeSpecies(const FieldDef& field, const GroundDef& ground, std::span<const SpeciesPlacing> species,
                         float plantWidth) {
    FieldPlaces out;
    const std::vector<int> counts = speciesCounts(species, std::max(field.plants, 1));
    if (field.plants <= 1) {
        const size_t s = size_t(std::max_element(counts.begin(), counts.end()) - counts.begin());
        PlantPlace one;
        one.variant = species[s].firstVariant;
        one.species = uint32_t(s);
        out.places.push_back(one);
        return out;
    }
    // The square the densest species needs at its own spacing; each other species spreads its
    // count over it (its spacing grows to spread, never shrinks below its own).
    float first = 0.0f;
    for (size_t s = 0; s < species.size(); ++s)
        if (counts[s] > 0) first = std::max(first, scatterSide(counts[s], species[s].spacing));
    std::vector<float> spread(species.size());
    for (size_t s = 0; s < species.size(); ++s)
        spread[s] = counts[s] > 0 ? std::max(species[s].spacing, first * std::sqrt(kScatterDensity / float(counts[s])))
                                  : species[s].spacing;
    const bool limited = fieldHasLimits(field);
    const bool fixed = limited && ground.present && ground.size > 0.0f;
    if (fixed) out.ground = createGround(ground, 0.0f);
    std::vector<std::vector<glm::vec2>> points(species.size()), kept(species.size()), dropped(species.size());
    for (float side = first;; side *= 1.1f) {
        if (limited && ground.present && !fixed) out.ground = createGround(ground, 0.5f * (side + plantWidth));
        scatterSpecies(side, field, species, spread, counts, points);
        const float mapHalf = 0.5f * (out.ground.present ? out.ground.size : side);
        Rng rng(field.seed, kDensityStream);
        bool enough = true, all = true;
        for (size_t s = 0; s < species.size(); ++s) {
            kept[s].clear();
            dropped[s].clear();
            for (glm::vec2 p : points[s])
                (!limited || allowed(field, out.ground, mapHalf, p, rng.nextFloat()) ? kept[s] : dropped[s]).push_back(p);
            enough = enough && kept[s].size() >= size_t(counts[s]);
            all = all && points[s].size() >= size_t(counts[s]);
        }
        const bool last = limited && (side >= kMaxScatterGrowth * first || (fixed && side >= out.ground.size));
        if (enough || (last && all)) break;
    }
    if (!limited) out.ground = {};  // the stage builds it about the laid-out field
    std::vector<SpeciesPoint> chosen;
    for (size_t s = 0; s < species.size(); ++s) {
        sortByCentre(kept[s]);
        if (kept[s].size() < size_t(counts[s])) {
            sortByCentre(dropped[s]);
            kept[s].insert(kept[s].end(), dropped[s].begin(), dropped[s].begin() + std::ptrdiff_t(size_t(counts[s]) - kept[s].size()));
        }
        for (size_t i = 0; i < size_t(counts[s]); ++i) chosen.push_back({kept[s][i], uint32_t(s)});
    }
    std::sort(chosen.begin(), chosen.end(), [](const SpeciesPoint& a, const SpeciesPoint& b) {
        const float ca = chebyshev(a.position), cb = chebyshev(b.position);
        if (ca != cb) return ca < cb;
        if (a.position.x != b.position.x) return a.position.x < b.position.x;
        return a.position.y != b.position.y ? a.position.y < b.position.y : a.species < b.species;
    });
    Rng rng(field.seed);
    out.places.reserve(chosen.size());
    for (const SpeciesPoint& c : chosen) {
        const SpeciesPlacing& sp = species[c.species];
        PlantPlace p;
        p.position = c.position;
        p.yaw = drawYaw(rng, field);
        p.scale = rng.uniform(sp.scaleLo, sp.scaleHi);
        p.variant = sp.firstVariant + rng.nextU32() % std::max(sp.variants, 1u);
        p.species = c.species;
        out.places.push_back(p);
    }
    return out;
}

float groundSlopeDegrees(const Ground& g, float x, float z) {
    if (!g.present) return 0.0f;
    const float d = g.size / float(g.cells);
    const float sx = (groundHeight(g, x + d, z) - groundHeight(g, x - d, z)) / (2.0f * d);
    const float sz = (groundHeight(g, x, z + d) - groundHeight(g, x, z - d)) / (2.0f * d);
    return std::atan(std::sqrt(sx * sx + sz * sz)) * (180.0f / std::numbers::pi_v<float>);
}

namespace {

// A part the plant stands on: one that hangs from the plant's anchor and is not a leaf (a pot,
// a base, a stem rising from the ground). A rosette's basal leaves hang from the anchor too and
// curl lower than the stem: standing on one would set the plant off its root.
bool standsOn(const Part& part) { return part.parent < 0 && part.kind != PartKind::Leaf; }

// Calls f on each vertex of the parts the mesh stands on, or on every vertex when it has none.
template <class F>
void forStandingVertices(const PlantMesh& mesh, F f) {
    bool any = false;
    for (const Part& part : mesh.parts) any = any || (standsOn(part) && part.vertexCount > 0);
    if (!any) {
        for (const glm::vec3& p : mesh.positions) f(p);
        return;
    }
    for (const Part& part : mesh.parts)
        if (standsOn(part))
            for (uint32_t v = part.firstVertex; v < part.firstVertex + part.vertexCount; ++v) f(mesh.positions[v]);
}

}  // namespace

glm::vec3 meshFootprint(const PlantMesh& mesh) {
    if (mesh.positions.empty()) return glm::vec3(0.0f);
    const Bounds b = computeBounds(mesh.positions);
    float lowest = std::numeric_limits<float>::infinity();
    forStandingVertices(mesh, [&](glm::vec3 p) { lowest = std::min(lowest, p.y); });
    // The bottom of those parts, not all of them: a stem leaning from its root stands on the
    // root, not on the middle of its lean.
    const float top = lowest + kFootprintSlab * (b.max.y - b.min.y);
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    forStandingVertices(mesh, [&](glm::vec3 p) {
        if (p.y > top) return;
        lo = glm::min(lo, glm::vec2(p.x, p.z));
        hi = glm::max(hi, glm::vec2(p.x, p.z));
    });
    return {0.5f * (lo.x + hi.x), b.min.y, 0.5f * (lo.y + hi.y)};
}

glm::mat4 placementMatrix(const PlantPlace& place, glm::vec3 footprint) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(place.position.x, 0.0f, place.position.y));
    m = glm::rotate(m, place.yaw, glm::vec3(0, 1, 0));
    m = glm::scale(m, glm::vec3(place.scale));
    return glm::translate(m, -footprint);
}

}  // namespace frond
