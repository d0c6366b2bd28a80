#include "engine/plant/lod.h"

#include <algorithm>

#include <meshoptimizer.h>

namespace frond {

namespace {

bool lockBorder(const Part& part, int level) {
    return level < kLodFreeBorderLevel && (part.kind != PartKind::Leaf || level < kLodFreeSheetLevel);
}

// One part's triangles at `share` of their count, as indices into the whole mesh. The part's
// vertices are handed over alone (indices rebased), so the simplifier sees only this part.
std::vector<uint32_t> simplifyPart(const PlantMesh& mesh, const Part& part, int level, float& error) {
    const auto first = mesh.indices.begin() + part.firstIndex;
    std::vector<uint32_t> local(first, first + part.indexCount);
    for (uint32_t& i : local) i -= part.firstVertex;
    const size_t target = std::max<size_t>(3, size_t(float(local.size() / 3) * kLodTriangleShare[level]) * 3);
    // The simplifier sees each vertex moved along its normal by kLodNormalWeight of the part's
    // extent: an offset surface, on which a flat run stays flat (free to collapse) while a bend
    // of the normals (a pot's lip, a curved wall) becomes a bend of the surface, so collapses
    // that would smear the shading cost error as a crease would.
    const float scale = meshopt_simplifyScale(&mesh.positions[part.firstVertex].x, part.vertexCount, sizeof(glm::vec3));
    std::vector<glm::vec3> seen(mesh.positions.begin() + part.firstVertex,
                                mesh.positions.begin() + part.firstVertex + part.vertexCount);
    if (part.kind == PartKind::Static && level < kLodFreeBorderLevel && mesh.normals.size() == mesh.positions.size())
        for (size_t v = 0; v < seen.size(); ++v) seen[v] += kLodNormalWeight * scale * mesh.normals[part.firstVertex + v];
    const unsigned options = lockBorder(part, level) ? meshopt_SimplifyLockBorder : 0;
    // meshoptimizer over `indices` (the part's own, or welded) and the vertices as `seen`.
    const auto simplify = [&](const std::vector<uint32_t>& indices, float& indicesError) {
        std::vector<uint32_t> kept(indices.size());
        kept.resize(meshopt_simplify(kept.data(), indices.data(), indices.size(), &seen[0].x, seen.size(),
                                     sizeof(glm::vec3), target, kLodRelativeError[level], options, &indicesError));
        return kept;
    };
    float partError = 0.0f;
    std::vector<uint32_t> out = simplify(local, partError);
    // Where every border is free, the part is simplified again with the vertices it holds twice
    // at one place with one normal (a grammar's blade has them where its pieces meet) taken as
    // one, the first of them: to meshoptimizer each such pair is a seam it must keep, so a
    // grass blade stopped at 6.6 of its 88 triangles (2.7 welded). The fewer triangles win, so
    // no part keeps more than it did unwelded.
    if (level >= kLodFreeBorderLevel && mesh.normals.size() == mesh.positions.size()) {
        const meshopt_Stream streams[2] = {{&seen[0].x, sizeof(glm::vec3), sizeof(glm::vec3)},
                                           {&mesh.normals[part.firstVertex].x, sizeof(glm::vec3), sizeof(glm::vec3)}};
        std::vector<uint32_t> remap(seen.size());
        meshopt_generateVertexRemapMulti(remap.data(), local.data(), local.size(), seen.size(), streams, 2);
        std::vector<uint32_t> firstOf(seen.size(), ~0u);
        for (uint32_t v = 0; v < seen.size(); ++v)
            if (remap[v] != ~0u && firstOf[remap[v]] == ~0u) firstOf[remap[v]] = v;
        std::vector<uint32_t> welded(local);
        for (uint32_t& i : welded) i = firstOf[remap[i]];
        float weldedError = 0.0f;
        std::vector<uint32_t> fewer = simplify(welded, weldedError);
        if (fewer.size() < out.size()) out = std::move(fewer), partError = weldedError;
    }
    // Relative error into metres: meshoptimizer scales by the extent of what it saw.
    error = std::max(error, partError * meshopt_simplifyScale(&seen[0].x, seen.size(), sizeof(glm::vec3)));
    for (uint32_t& i : out) i += part.firstVertex;
    return out;
}

// Whether every index of the part lies in its own vertex range (what simplifyPart needs).
bool ownsItsVertices(const PlantMesh& mesh, const Part& part) {
    for (uint32_t k = part.firstIndex; k < part.firstIndex + part.indexCount; ++k)
        if (mesh.indices[k] < part.firstVertex || mesh.indices[k] >= part.firstVertex + part.vertexCount) return false;
    return true;
}

}  // namespace

std::vector<MeshLod> buildLods(const PlantMesh& mesh) {
    std::vector<MeshLod> levels(kLodLevels);
    for (int level = 0; level < kLodLevels; ++level) {
        MeshLod& lod = levels[size_t(level)];
        for (const Part& part : mesh.parts) {
            lod.partFirstIndex.push_back(uint32_t(lod.indices.size()));
            const auto first = mesh.indices.begin() + part.firstIndex;
            if (level == 0 || part.indexCount < 6 || !ownsItsVertices(mesh, part)) {
                lod.indices.insert(lod.indices.end(), first, first + part.indexCount);
            } else {
                const std::vector<uint32_t> simplified = simplifyPart(mesh, part, level, lod.error);
                lod.indices.insert(lod.indices.end(), simplified.begin(), simplified.end());
            }
            lod.partIndexCount.push_back(uint32_t(lod.indices.size()) - lod.partFirstIndex.back());
        }
    }
    return levels;
}

}  // namespace frond
