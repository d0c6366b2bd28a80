#include "engine/gpu/impostor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace frond::gpu {

namespace {

constexpr uint32_t kTilePad = 2;  // transparent texels around each tile's picture: filtering
                                  // at a tile's edge reads no neighbour
constexpr uint32_t kAtlasColumns = 8;
constexpr float kAlphaCutoff = 0.5f;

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

// Face k of the impostor: the card through the anchor facing side k, its picture tile t; 2
// columns by 3 rows of vertices, wound counter-clockwise seen from side k.
void addFace(ImpostorMesh& out, const MeshData& mesh, const Atlas& atlas, uint32_t t, const Card& c, uint32_t k) {
    const glm::vec3 d = sideDirection(k), right = sideRight(d);
    const glm::vec3 normal = glm::normalize(d + glm::vec3(0.0f, kImpostorNormalLift, 0.0f));
    const glm::vec2 o = atlas.origin(t);
    const float inner = atlas.inner();
    const uint32_t first = uint32_t(out.positions.size());
    constexpr int kRows = 3;
    for (int j = 0; j < kRows; ++j) {
        const float f = float(j) / float(kRows - 1), y = c.bottom + f * (c.top - c.bottom);
        const uint32_t tag = j == 0 ? 0u : stemTag(mesh, y);
        for (int col = 0; col < 2; ++col) {
            const float u = col == 0 ? -c.reach : c.reach;
            out.positions.push_back(right * u + glm::vec3(0.0f, y, 0.0f));
            out.normals.push_back(normal);
            out.tags.push_back(tag);
            out.uvs.push_back(glm::vec2(o.x + float(col) * inner, o.y + (1.0f - f) * inner) /
                              glm::vec2(float(atlas.width()), float(atlas.height())));
        }
    }
    for (int j = 0; j + 1 < kRows; ++j) {
        const uint32_t bl = first + uint32_t(2 * j), br = bl + 1, tl = bl + 2, tr = bl + 3;
        out.indices.insert(out.indices.end(), {bl, br, tr, bl, tr, tl});
    }
}

// Transparent texels take their tile's mean opaque colour, so that filtering and mipmaps blend
// a leaf's edge toward its own colour rather than toward black.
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
                if (p[3] == 0)
                    for (int i = 0; i < 3; ++i) p[i] = uint8_t(sum[i] / double(n) + 0.5);
            }
    }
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

Status bakeImpostors(const Context& ctx, Renderer& r) {
    const auto start = std::chrono::steady_clock::now();
    Geometry& g = r.geometry;
    const size_t meshes = g.meshes.size(), tiles = meshes * kImpostorSides;
    const Atlas atlas = layOutAtlas(ctx, tiles);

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
    fillBackground(g.impostorAtlas, atlas, tiles);

    if (g.materials.empty()) g.materials.push_back({});  // the meshes' default stays material 0
    MaterialData card;
    card.texture = int(g.textures.size());
    card.alphaCutoff = kAlphaCutoff;
    card.doubleSided = false;  // each face shows its own side's picture
    g.textures.push_back({atlas.width(), atlas.height(), g.impostorAtlas});
    g.impostorMaterial = uint32_t(g.materials.size());
    g.materials.push_back(card);

    const float flatten = std::sin(std::numbers::pi_v<float> / float(kImpostorSides));
    g.impostors.assign(meshes, {});
    for (uint32_t m = 0; m < meshes; ++m) {
        ImpostorMesh& out = g.impostors[m];
        for (uint32_t k = 0; k < kImpostorSides; ++k) addFace(out, g.meshes[m], atlas, m * kImpostorSides + k, cards[m], k);
        out.error = cards[m].reach * flatten;
    }
    r.impostorBakeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return {};
}

}  // namespace frond::gpu
