// frond info --json for a model: the same as the table (info.cpp), as JSON.
#include "info.h"

namespace frond::cli {

namespace {
nlohmann::json vec3Json(glm::vec3 v) { return {v.x, v.y, v.z}; }
}  // namespace

nlohmann::json modelInfoJson(const std::string& file, const ModelMesh& m, const Skeleton& skeleton,
                        const std::vector<MeshLod>& lods) {
    nlohmann::json doc = {{"file", file},
                          {"vertices", m.plant.positions.size()},
                          {"triangles", m.plant.indices.size() / 3},
                          {"segments_per_part", skeleton.segmentsPerPart},
                          {"bounds", {{"min", vec3Json(m.boundsMin)}, {"max", vec3Json(m.boundsMax)}}},
                          {"parts", nlohmann::json::array()},
                          {"materials", nlohmann::json::array()},
                          {"warnings", m.warnings},
                          {"lod", nlohmann::json::array()}};
    for (const MeshLod& lod : lods)
        doc["lod"].push_back({{"triangles", lod.indices.size() / 3}, {"error_m", lod.error}});
    for (size_t i = 0; i < m.plant.parts.size(); ++i) {
        const Part& p = m.plant.parts[i];
        const Attachment at = attachmentOf(skeleton, i);
        nlohmann::json j = {{"kind", partKindName(p.kind)}, {"name", p.name},
                            {"reason", m.partInfo[i].reason}, {"vertices", p.vertexCount},
                            {"triangles", p.indexCount / 3},
                            {"segments", skeleton.partFirstSegment[i] < 0 ? 0 : skeleton.segmentsPerPart},
                            {"material", m.partInfo[i].material},
                            {"axis_start", vec3Json(p.axisStart)}, {"axis_end", vec3Json(p.axisEnd)},
                            {"axis_length", glm::length(p.axisEnd - p.axisStart)},
                            {"rest_length", restLength(skeleton, p, i)}};
        j["parent_part"] = p.kind == PartKind::Static || at.part < 0 ? nlohmann::json(nullptr) : nlohmann::json(at.part);
        j["parent_segment"] = p.kind == PartKind::Static || at.part < 0 ? nlohmann::json(nullptr) : nlohmann::json(at.segment);
        doc["parts"].push_back(j);
    }
    for (const ModelMaterial& mat : m.materials) {
        const glm::vec4 c = mat.baseColorFactor;
        nlohmann::json j = {{"name", mat.name}, {"base_color_factor", {c.r, c.g, c.b, c.a}},
                            {"alpha_mode", alphaName(mat.alphaMode)}, {"alpha_cutoff", mat.alphaCutoff},
                            {"double_sided", mat.doubleSided}, {"unlit", mat.unlit}};
        j["texture"] = mat.baseColorImage < 0 ? nlohmann::json(nullptr) : nlohmann::json(textureText(m, mat));
        doc["materials"].push_back(j);
    }
    return doc;
}

}  // namespace frond::cli
