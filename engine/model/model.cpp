// loadModel: read the file, name what can be named, split into pieces, let geometry decide the
// rest, and assemble the parts (model_internal.h lists the stages).
#include "engine/model/model.h"

#include <algorithm>
#include <exception>
#include <numeric>
#include <string>
#include <vector>

#include "engine/model/model_internal.h"

namespace frond {

namespace {

// Static parts never move, so they stay whole; stems and leaves (and what is still undecided)
// are split into connected pieces, one part each.
std::vector<Piece> splitPieces(const SourceModel& model) {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const SourcePart& part : model.parts)
        for (const glm::vec3& p : part.positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
    float weld = kWeldDistance * glm::length(hi - lo);
    std::vector<Piece> pieces;
    for (uint32_t s = 0; s < model.parts.size(); ++s) {
        const SourcePart& part = model.parts[s];
        std::vector<std::vector<uint32_t>> groups;
        if (part.kind == PartKind::Static) {
            groups.emplace_back(part.indices.size() / 3);
            std::iota(groups.back().begin(), groups.back().end(), 0u);
        } else {
            groups = connectedComponents(part.positions, part.indices, weld);
        }
        for (size_t g = 0; g < groups.size(); ++g) {
            Piece piece;
            piece.source = s;
            piece.triangles = std::move(groups[g]);
            std::vector<bool> used(part.positions.size(), false);
            for (uint32_t t : piece.triangles)
                for (size_t k = 0; k < 3; ++k) used[part.indices[size_t(t) * 3 + k]] = true;
            std::vector<uint32_t> local(part.positions.size(), 0);
            for (uint32_t v = 0; v < used.size(); ++v)
                if (used[v]) {
                    local[v] = static_cast<uint32_t>(piece.vertices.size());
                    piece.vertices.push_back(v);
                    piece.positions.push_back(part.positions[v]);
                }
            for (uint32_t t : piece.triangles)
                for (size_t k = 0; k < 3; ++k)
                    piece.indices.push_back(local[part.indices[size_t(t) * 3 + k]]);
            piece.shape = measureShape(piece.positions);
            piece.name = groups.size() > 1 ? part.name + "#" + std::to_string(g) : part.name;
            piece.kind = part.kind;
            piece.reason = part.reason;
            pieces.push_back(std::move(piece));
        }
    }
    return pieces;
}

}  // namespace

ModelOptions defaultModelOptions() { return ModelOptions{}; }

Result<ModelMesh> loadModel(const std::string& path, const ModelOptions& options) {
    try {
        Result<SourceModel> source = readGltf(path, options);
        if (!source) return Error{source.error()};
        classifyByRules(source->parts, options);
        std::vector<Piece> pieces = splitPieces(*source);
        size_t moving = static_cast<size_t>(std::count_if(
            pieces.begin(), pieces.end(), [](const Piece& p) { return p.kind != PartKind::Static; }));
        if (moving > options.maxParts)
            return Error{path + ": " + std::to_string(moving) +
                         " separate pieces that could move, more than the limit of " +
                         std::to_string(options.maxParts) +
                         " (mark large primitives \"static\" in their glTF extras)"};
        classifyByGeometry(pieces);
        return assembleModel(std::move(*source), pieces);
    } catch (const std::exception& e) {
        // tinygltf and the standard library may throw (bad_alloc on a hostile file); the engine
        // reports errors as values.
        return Error{path + ": cannot load: " + e.what()};
    }
}

}  // namespace frond
