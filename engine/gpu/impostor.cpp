#include "engine/gpu/impostor.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numbers>
#include <utility>
#include <vector>

namespace frond::gpu {

namespace {

constexpr uint32_t kTilePad = 2;  // transparent texels around each tile's picture: filtering
                                  // at a tile's edge reads no neighbour
constexpr uint32_t kAtlasColumns = 8;
constexpr float kAlphaCutoff = 0.5f;
// The alpha of a transparent texel. A mip's texel averages the texels below it, and a feature
// smaller than it (a daisy's head, a stem, a blade's tip) covers a small share c of them: with
// transparent texels at 0 it passes the cut only where c >= 0.5, so far cards lost every small
// bright thing on them. With a floor f it passes where c + (1 - c) f >= 0.5, c >= (0.5 - f) /
// (1 - f): 85 (f = 1/3) keeps what covers a quarter of a texel, and moves an outline at the
// full-size picture out by a quarter texel (where the bilinear filter crosses 0.5).
constexpr uint8_t kAlphaFloor = 85;

// The rectangle the cards span in model space: `reach` either side of the anchor's vertical,
// from `bottom` to `top`.
struct Card {
    float reach = 1e-3f, bottom = 0.0f, top = 1e-3f;
};

Card cardOf(const MeshData& mesh) {
    Card c;
    if (mesh.positions.empty()) return c;
    c.bottom = c.top = mesh.positions[0].y;
    for (const glm::vec3& p : mesh.positions) {
        c.reach = std::max(c.reach, std::hypot(p.x, p.z));
        c.bottom = std::min(c.bottom, p.y);
        c.top = std::max(c.top, p.y);
    }
    c.reach *= 1.02f;  // a texel of room on either side at the tile's size
    c.top = std::max(c.top, c.bottom + 1e-3f);
    return c;
}

// Side k's camera lies along this horizontal direction from the anchor.
glm::vec3 sideDirection(uint32_t k) {
    const float a = 2.0f * std::numbers::pi_v<float> * float(k) / float(kImpostorSides);
    return {std::sin(a), 0.0f, std::cos(a)};
}

// The screen's right for a camera at `d` looking back at the anchor, up +Y.
glm::vec3 sideRight(glm::vec3 d) { return glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), d); }

// The stem segment whose rest origin lies nearest below `height` (the anchor below them all).
uint32_t stemTag(const MeshData& mesh, float height) {
    uint32_t tag = 0;
    for (const StemJoint& j : mesh.stem)
        if (j.height <= height) tag = j.segment;
    return tag;
}

struct Atlas {
    uint32_t tile = kImpostorTile, columns = 1, rows = 1;
    uint32_t width() const { return columns * tile; }
    uint32_t height() const { return rows * tile; }
    // Tile t's picture in texels: left, top, and its side.
    glm::vec2 origin(uint32_t t) const {
        return {float((t % columns) * tile + kTilePad), float((t / columns) * tile + kTilePad)};
    }
    float inner() const { return float(tile - 2 * kTilePad); }
};

Atlas layOutAtlas(const Context& ctx, size_t tiles) {
    Atlas a;
    a.columns = uint32_t(std::min<size_t>(std::max<size_t>(tiles, 1), kAtlasColumns));
    a.rows = uint32_t((std::max<size_t>(tiles, 1) + a.columns - 1) / a.columns);
    const VkPhysicalDeviceLimits& l = ctx.properties.limits;
    const uint32_t limit = std::min({l.maxImageDimension2D, l.maxFramebufferWidth, l.maxFramebufferHeight});
    while (a.tile > 16 && a.height() > limit) a.tile /= 2;
    return a;
}

// Carries a rest vertex of the mesh into tile t's rectangle of clip space (with an identity
// view-projection), seen from side k: x along the side's right, y down from the card's top,
// depth from 0.25 (nearest the side's camera) to 0.75. Its determinant is positive, so a front
// face stays one, as under the renderer's own projection.
SegmentMatrix tileMatrix(const Atlas& atlas, uint32_t t, const Card& c, uint32_t k) {
    const glm::vec3 d = sideDirection(k), right = sideRight(d);
    const glm::vec2 o = atlas.origin(t);
    const float w = float(atlas.width()), h = float(atlas.height()), inner = atlas.inner();
    const float sx = inner / (2.0f * c.reach) * 2.0f / w;
    const float sy = -inner / (c.top - c.bottom) * 2.0f / h;
    const float sz = -0.25f / c.reach;
    SegmentMatrix m;
    m.rows[0] = glm::vec4(sx * right, -1.0f + 2.0f * (o.x + 0.5f * inner) / w);
    m.rows[1] = glm::vec4(0.0f, sy, 0.0f, -1.0f + 2.0f * (o.y + inner * c.top / (c.top - c.bottom)) / h);
    m.rows[2] = glm::vec4(sz * d, 0.5f);
    return m;
}

constexpr int kCardRows = int(kImpostorRows);
// Texels kept either side of the covered columns: the bilinear filter reaches a texel beyond
// them, and a mip's blur (kAlphaFloor) a little more.
constexpr float kTrimMargin = 2.0f;

// Of tile t's picture, the columns (texels from its left, [left, right)) that hold a covered
// texel in each band between two rows of the card's vertices, a texel above and below the band
// included. Reads the bake's alpha (0 or 255), before fillBackground. right < left: none.
struct Columns {
    float left = 0.0f, right = -1.0f;
};
std::array<Columns, kCardRows - 1> coveredColumns(const std::vector<uint8_t>& rgba, const Atlas& atlas, uint32_t t) {
    std::array<Columns, kCardRows - 1> bands{};
    const glm::vec2 o = atlas.origin(t);
    const uint32_t n = uint32_t(atlas.inner()), w = atlas.width();
    for (int b = 0; b + 1 < kCardRows; ++b) {
        // Band b lies between rows b and b + 1; texel rows run down from the card's top.
        const float top = (1.0f - float(b + 1) / float(kCardRows - 1)) * float(n);
        const float bottom = (1.0f - float(b) / float(kCardRows - 1)) * float(n);
        const uint32_t y0 = uint32_t(std::max(std::floor(top) - 1.0f, 0.0f));
        const uint32_t y1 = std::min(uint32_t(std::ceil(bottom)) + 1u, n);
        uint32_t left = n, right = 0;
        for (uint32_t y = y0; y < y1; ++y)
            for (uint32_t x = 0; x < n; ++x)
                if (rgba[((size_t(o.y) + y) * w + size_t(o.x) + x) * 4 + 3] >= 128) left = std::min(left, x), right = std::max(right, x + 1);
        if (left < right) bands[size_t(b)] = {float(left), float(right)};
    }
    return bands;
}

// Face k of the impostor: the card through the anchor facing side k, its picture tile t;
// kCardRows rows of 2 vertices, wound counter-clockwise seen from side k. Each row spans the
// columns the bands above and below it cover (`bands`), so each band's quad holds its covered
// texels: the quad between two rows holds the band's columns at both its ends.
void addFace(ImpostorMesh& out, const MeshData& mesh, const Atlas& atlas, uint32_t t, const Card& c, uint32_t k,
             glm::vec3 normal, const std::array<Columns, kCardRows - 1>& bands) {
    const glm::vec3 d = sideDirection(k), right = sideRight(d);
    const glm::vec2 o = atlas.origin(t);
    const float inner = atlas.inner();
    const uint32_t first = uint32_t(out.positions.size());
    for (int j = 0; j < kCardRows; ++j) {
        const float f = float(j) / float(kCardRows - 1), y = c.bottom + f * (c.top - c.bottom);
        const uint32_t tag = j == 0 ? 0u : stemTag(mesh, y);
        Columns span{0.5f * inner, 0.5f * inner};  // no cover either side: a degenerate row
        bool any = false;
        for (int b : {j - 1, j}) {
            if (b < 0 || b + 1 >= kCardRows || bands[size_t(b)].right < bands[size_t(b)].left) continue;
            span = any ? Columns{std::min(span.left, bands[size_t(b)].left), std::max(span.right, bands[size_t(b)].right)}
                       : bands[size_t(b)];
            any = true;
        }
        if (any) span = {std::max(span.left - kTrimMargin, 0.0f), std::min(span.right + kTrimMargin, inner)};
        for (const float x : {span.left, span.right}) {
            const float u = (2.0f * x / inner - 1.0f) * c.reach;
            out.positions.push_back(right * u + glm::vec3(0.0f, y, 0.0f));
            out.normals.push_back(normal);
            out.tags.push_back(tag);
            out.uvs.push_back(glm::vec2(o.x + x, o.y + (1.0f - f) * inner) / glm::vec2(float(atlas.width()), float(atlas.height())));
        }
    }
    for (int j = 0; j + 1 < kCardRows; ++j) {
        const uint32_t bl = first + uint32_t(2 * j), br = bl + 1, tl = bl + 2, tr = bl + 3;
        out.indices.insert(out.indices.end(), {bl, br, tr, bl, tr, tl});
    }
}

// plant.frag's light on a lit surface facing `n`, the base colour's multiplier, in two parts:
// the sky's, and the sun's in full sun (which the shadow map takes away). Its twin: a change to
// the one is a change to the other. `shadows`: the renderer's sky ambient and translucency with
// the shadow map, else the plain hemisphere's.
struct Light {
    glm::vec3 sky{0.0f}, sun{0.0f};
};

Light lightOn(glm::vec3 n, const Lighting& l, bool shadows) {
    const glm::vec3 sun = glm::normalize(l.sunDirection);
    const float direct = std::max(glm::dot(n, sun), 0.0f), behind = std::max(-glm::dot(n, sun), 0.0f);
    const float hemi = 0.5f + 0.5f * n.y;
    if (!shadows) return {glm::mix(l.skyAmbient * l.groundAmbient, l.skyAmbient, hemi), l.sunColor * (direct + 0.25f * behind)};
    const glm::vec3 horizon(0.50f, 0.62f, 0.78f), zenith(0.10f, 0.24f, 0.56f);  // shaders/sky.glsl
    const glm::vec3 sky = 0.7f * glm::mix(horizon, zenith, 0.5f * std::clamp(n.y, 0.0f, 1.0f));
    return {glm::mix(l.skyAmbient * l.groundAmbient, sky, hemi), l.sunColor * (direct + 0.4f * behind)};
}

float luminance(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// A face's normal and what its tile's colours are multiplied by, so that the card, lit by its one
// normal, shows the mean light the mesh's surfaces take seen from side `d`: the light on each
// triangle as plant.frag gives it (a double-sided leaf's normal turned toward the viewer;
// single-sided faces turned away culled; unlit ones lit by their gradient alone, as sky) weighted
// by the area it shows that side. A field turns each plant by its own angle, which the bake does
// not know, so the light is the mean over kSunTurns turns of the sun about the vertical (the
// default sun, the one every caller lights with). The normal is the face's tilted up or down
// (within 80 degrees) to where the sky's share of its light is the mesh's, and the ratio makes
// the sum the mesh's: then in the sun and in shadow alike (the shadow map takes the sun's part
// from card and leaf) the card is on the whole as bright as its leaves. Without it the card,
// whose normal faced the viewer and rose toward the sky, was brighter than the leaves it stands
// for, which face every way (issue 20 part 5). No self-shadowing.
struct FaceLight {
    glm::vec3 normal{0.0f, 1.0f, 0.0f}, ratio{1.0f};
};

constexpr int kSunTurns = 16;

Lighting turnedSun(int turn) {
    Lighting l;
    const float a = 2.0f * std::numbers::pi_v<float> * float(turn) / float(kSunTurns);
    const glm::vec3 s = l.sunDirection;
    l.sunDirection = {std::cos(a) * s.x + std::sin(a) * s.z, s.y, -std::sin(a) * s.x + std::cos(a) * s.z};
    return l;
}

// The light on `n` averaged over the sun's turns.
Light meanLightOn(glm::vec3 n, bool shadows) {
    Light sum;
    for (int t = 0; t < kSunTurns; ++t) {
        const Light one = lightOn(n, turnedSun(t), shadows);
        sum.sky += one.sky / float(kSunTurns);
        sum.sun += one.sun / float(kSunTurns);
    }
    return sum;
}

FaceLight faceLight(const MeshData& mesh, const std::vector<MaterialData>& materials, glm::vec3 d, bool shadows) {
    glm::dvec3 sky(0.0), sun(0.0);
    double area = 0.0;
    auto add = [&](uint32_t first, uint32_t count, uint32_t material) {
        const MaterialData m = material < materials.size() ? materials[material] : MaterialData{};
        for (uint32_t i = first; i + 2 < first + count && i + 2 < mesh.indices.size(); i += 3) {
            const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
            const glm::vec3 cross = glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
            const float facing = glm::dot(cross, d);  // twice the area it shows side d, signed
            if (facing == 0.0f || (facing < 0.0f && !m.doubleSided)) continue;
            glm::vec3 n = mesh.normals[a] + mesh.normals[b] + mesh.normals[c];
            if (glm::dot(n, n) == 0.0f) continue;
            n = glm::normalize(n) * (facing < 0.0f ? -1.0f : 1.0f);
            const Light lit = m.unlit ? Light{glm::vec3(glm::mix(0.8f, 1.0f, 0.5f + 0.5f * n.y))} : meanLightOn(n, shadows);
            sky += glm::dvec3(lit.sky) * double(std::abs(facing));
            sun += glm::dvec3(lit.sun) * double(std::abs(facing));
            area += std::abs(facing);
        }
    };
    if (mesh.sections.empty()) add(0, uint32_t(mesh.indices.size()), 0);
    for (const MeshSection& s : mesh.sections) add(s.firstIndex, s.indexCount, s.material);
    FaceLight best;
    best.normal = d;
    if (area == 0.0) return best;
    const glm::vec3 meshSky(sky / area), meshSun(sun / area);
    const float share = luminance(meshSky) / std::max(luminance(meshSky + meshSun), 1e-6f);
    float error = INFINITY;
    for (int degrees = -80; degrees <= 80; ++degrees) {
        const float a = float(degrees) * std::numbers::pi_v<float> / 180.0f;
        const glm::vec3 n = std::cos(a) * d + std::sin(a) * glm::vec3(0.0f, 1.0f, 0.0f);
        const Light card = meanLightOn(n, shadows);
        const float e = std::abs(luminance(card.sky) / std::max(luminance(card.sky + card.sun), 1e-6f) - share);
        if (e < error) error = e, best.normal = n;
    }
    const Light card = meanLightOn(best.normal, shadows);
    best.ratio = (meshSky + meshSun) / glm::max(card.sky + card.sun, glm::vec3(1e-6f));
    return best;
}

// Tile t's opaque texels times `ratio` (linear light), and from the bake's encoding (plant.frag's
// power of 1 / 2.2) to the atlas's sRGB, which the sampler decodes with the sRGB curve: left as
// baked, a dark green's red and blue (encoded 0.2, 0.0290 linear) would come back as 0.0331.
void scaleTile(std::vector<uint8_t>& rgba, const Atlas& atlas, size_t t, glm::vec3 ratio) {
    const uint32_t w = atlas.width();
    const uint32_t x0 = uint32_t(t % atlas.columns) * atlas.tile, y0 = uint32_t(t / atlas.columns) * atlas.tile;
    auto srgb = [](float linear) {
        const float c = std::clamp(linear, 0.0f, 1.0f);
        return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    };
    uint8_t table[3][256];
    for (int i = 0; i < 3; ++i)
        for (int v = 0; v < 256; ++v)
            table[i][v] = uint8_t(std::lround(255.0f * srgb(std::pow(float(v) / 255.0f, 2.2f) * ratio[i])));
    for (uint32_t y = y0; y < y0 + atlas.tile; ++y)
        for (uint32_t x = x0; x < x0 + atlas.tile; ++x) {
            uint8_t* p = &rgba[(size_t(y) * w + x) * 4];
            if (p[3] == 0) continue;
            for (int i = 0; i < 3; ++i) p[i] = table[i][p[i]];
        }
}

// Transparent texels take their tile's mean opaque colour, so that filtering and mipmaps blend
// a leaf's edge toward its own colour rather than toward black, and kAlphaFloor's alpha.
void fillBackground(std::vector<uint8_t>& rgba, const Atlas& atlas, size_t tiles) {
    const uint32_t w = atlas.width();
    for (size_t t = 0; t < tiles; ++t) {
        const uint32_t x0 = uint32_t(t % atlas.columns) * atlas.tile, y0 = uint32_t(t / atlas.columns) * atlas.tile;
        double sum[3] = {0, 0, 0};
        uint64_t n = 0;
        for (uint32_t y = y0; y < y0 + atlas.tile; ++y)
            for (uint32_t x = x0; x < x0 + atlas.tile; ++x) {
                const uint8_t* p = &rgba[(size_t(y) * w + x) * 4];
                if (p[3] < 128) continue;
                for (int i = 0; i < 3; ++i) sum[i] += p[i];
                ++n;
            }
        if (n == 0) continue;
        for (uint32_t y = y0; y < y0 + atlas.tile; ++y)
            for (uint32_t x = x0; x < x0 + atlas.tile; ++x) {
                uint8_t* p = &rgba[(size_t(y) * w + x) * 4];
                if (p[3] != 0) continue;
                for (int i = 0; i < 3; ++i) p[i] = uint8_t(sum[i] / double(n) + 0.5);
                p[3] = kAlphaFloor;
            }
    }
}

// What a bake yields from what it reads: every mesh's vertices, indices, sections and stem,
// the materials and textures, the atlas's layout and whether the renderer has shadows (which
// light faceLight matches). Their bytes, kept whole so that a hit is exact, and FNV-1a over
// them to compare first (the meadow's are 3.8 MB).
struct BakeKey {
    uint64_t hash = 14695981039346656037ull;
    std::vector<uint8_t> kept;
    void bytes(const void* data, size_t n) {
        const auto* b = static_cast<const uint8_t*>(data);
        for (size_t i = 0; i < n; ++i) hash = (hash ^ b[i]) * 1099511628211ull;
        kept.insert(kept.end(), b, b + n);
    }
    template <class T>
    void span(std::span<const T> v) {
        const uint64_t n = v.size();
        bytes(&n, sizeof n);
        bytes(v.data(), v.size_bytes());
    }
    template <class T>
    void value(const T& v) { bytes(&v, sizeof v); }
};

BakeKey bakeKey(const Geometry& g, const Atlas& atlas, bool shadows) {
    BakeKey h;
    h.value(atlas.tile), h.value(atlas.columns), h.value(shadows), h.value(g.meshes.size());
    for (const MeshData& m : g.meshes) {
        h.span(m.positions), h.span(m.normals), h.span(m.tags), h.span(m.colors), h.span(m.indices), h.span(m.uvs);
        for (const MeshSection& x : m.sections) h.value(x.firstIndex), h.value(x.indexCount), h.value(x.material);
        for (const StemJoint& j : m.stem) h.value(j.segment), h.value(j.height);
    }
    for (const MaterialData& m : g.materials) h.value(m.texture), h.value(m.alphaCutoff), h.value(m.doubleSided), h.value(m.unlit);
    for (const TextureData& t : g.textures) h.value(t.width), h.value(t.height), h.span(t.rgba);
    return h;
}

// The last bake, kept for the next renderer of the same geometry and options: the viewer makes
// a new renderer for the same stage when the shadows are turned (U), and its 20 meshes' bake
// took 0.9 s on lavapipe. One entry, a few MB (the meadow's atlas is 5 MB, its key 3.8);
// process-wide, so a mutex, as renderers may be made on several threads. A hit compares the
// key's bytes, not its hash alone.
struct BakeCache {
    std::mutex mutex;
    BakeKey key;
    bool held = false;
    std::vector<uint8_t> atlas;
    std::vector<ImpostorMesh> impostors;
    uint64_t bakes = 0;
};

BakeCache& bakeCache() {
    static BakeCache cache;
    return cache;
}

}  // namespace

bool impostorsWanted(const DrawOptions& draw, const Geometry& g) {
    return draw.impostors && !g.meshes.empty() && !g.instances.empty() && g.segmentCount <= FROND_SEGMENT_BASE_MASK;
}

uint32_t impostorFade(float error, float pixelsPerMetre, float threshold) {
    const float s = error * pixelsPerMetre / threshold;
    const float f = std::clamp((FROND_IMPOSTOR_BAND - s) / (FROND_IMPOSTOR_BAND - 1.0f), 0.0f, 1.0f);
    return uint32_t(std::floor(f * float(FROND_FADE_STEPS) + 0.5f));
}

namespace {

// The bake itself: fills g.impostorAtlas and g.impostors.
Status bakeAtlas(const Context& ctx, Renderer& r, const Atlas& atlas) {
    Geometry& g = r.geometry;
    const size_t meshes = g.meshes.size(), tiles = meshes * kImpostorSides;

    // The throwaway renderer: every mesh once per side, with its own run of matrices.
    Geometry bake;
    bake.meshes = g.meshes;
    bake.textures = g.textures;
    bake.materials = g.materials;
    std::vector<SegmentMatrix> matrices;
    std::vector<Card> cards(meshes);
    for (uint32_t m = 0; m < meshes; ++m) {
        const MeshData& mesh = g.meshes[m];
        cards[m] = cardOf(mesh);
        uint32_t segments = 1;
        for (uint32_t tag : mesh.tags) segments = std::max(segments, tag + 1);
        for (uint32_t k = 0; k < kImpostorSides; ++k) {
            bake.instances.push_back({m, uint32_t(matrices.size())});
            matrices.insert(matrices.end(), segments, tileMatrix(atlas, m * kImpostorSides + k, cards[m], k));
        }
    }
    bake.segmentCount = uint32_t(matrices.size());
    RendererOptions o;
    o.size = {atlas.width(), atlas.height()};
    o.framesInFlight = 1;
    o.samples = 1;
    o.cpuPath = false;
    o.clearColor = glm::vec3(0.0f);
    o.clearAlpha = 0.0f;
    o.draw.lod = 0;
    o.draw.cull = false;
    o.draw.gpuLists = false;
    o.draw.shadows = 0;
    Renderer baker = createRenderer(ctx, o, std::move(bake));
    FrameSlot& slot = acquireSlot(ctx, baker, 0);
    if (Status written = writeSegments(baker, slot, matrices); !written) {
        destroyRenderer(ctx, baker);
        return Error{"impostors: " + written.error()};
    }
    Lighting base;  // what plant.frag then shows is the base colour alone
    base.sunColor = glm::vec3(0.0f);
    base.skyAmbient = glm::vec3(1.0f);
    base.groundAmbient = 1.0f;
    submitFrame(ctx, baker, slot, Skinning::Gpu, makePushConstants(glm::mat4(1.0f), base));
    finishFrames(ctx, baker);
    const std::span<const uint8_t> pixels = readbackPixels(slot);
    g.impostorAtlas.assign(pixels.begin(), pixels.end());
    destroyRenderer(ctx, baker);
    std::vector<FaceLight> faces(tiles);
    std::vector<std::array<Columns, kCardRows - 1>> covered(tiles);
    for (uint32_t m = 0; m < meshes; ++m)
        for (uint32_t k = 0; k < kImpostorSides; ++k) {
            const uint32_t t = m * kImpostorSides + k;
            faces[t] = faceLight(g.meshes[m], g.materials, sideDirection(k), r.shadows);
            scaleTile(g.impostorAtlas, atlas, t, faces[t].ratio);
            covered[t] = coveredColumns(g.impostorAtlas, atlas, t);
        }
    fillBackground(g.impostorAtlas, atlas, tiles);

    const float flatten = std::sin(std::numbers::pi_v<float> / float(kImpostorSides));
    g.impostors.assign(meshes, {});
    for (uint32_t m = 0; m < meshes; ++m) {
        ImpostorMesh& out = g.impostors[m];
        for (uint32_t k = 0; k < kImpostorSides; ++k)
            addFace(out, g.meshes[m], atlas, m * kImpostorSides + k, cards[m], k, faces[m * kImpostorSides + k].normal,
                    covered[m * kImpostorSides + k]);
        out.error = cards[m].reach * flatten;
    }
    return {};
}

}  // namespace

uint64_t impostorBakes() {
    BakeCache& cache = bakeCache();
    const std::lock_guard<std::mutex> lock(cache.mutex);
    return cache.bakes;
}

Status bakeImpostors(const Context& ctx, Renderer& r) {
    const auto start = std::chrono::steady_clock::now();
    Geometry& g = r.geometry;
    const Atlas atlas = layOutAtlas(ctx, g.meshes.size() * kImpostorSides);
    BakeKey key = bakeKey(g, atlas, r.shadows);
    BakeCache& cache = bakeCache();
    bool kept = false;
    {
        const std::lock_guard<std::mutex> lock(cache.mutex);
        if (cache.held && cache.key.hash == key.hash && cache.key.kept == key.kept) {
            g.impostorAtlas = cache.atlas;
            g.impostors = cache.impostors;
            kept = true;
        }
    }
    if (!kept) {
        if (Status baked = bakeAtlas(ctx, r, atlas); !baked) return baked;
        const std::lock_guard<std::mutex> lock(cache.mutex);
        cache.key = std::move(key);
        cache.held = true;
        cache.atlas = g.impostorAtlas;
        cache.impostors = g.impostors;
        ++cache.bakes;
    }

    if (g.materials.empty()) g.materials.push_back({});  // the meshes' default stays material 0
    MaterialData card;
    card.texture = int(g.textures.size());
    card.alphaCutoff = kAlphaCutoff;
    card.doubleSided = false;  // each face shows its own side's picture
    g.textures.push_back({atlas.width(), atlas.height(), g.impostorAtlas});
    g.impostorMaterial = uint32_t(g.materials.size());
    g.materials.push_back(card);
    r.impostorBakeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return {};
}

}  // namespace frond::gpu
