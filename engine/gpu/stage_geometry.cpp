#include "engine/gpu/stage_geometry.h"

#include <algorithm>
#include <numeric>

#include "engine/model/model.h"
#include "engine/plant/lod.h"

namespace frond::gpu {

namespace {

// glTF's alpha modes as the renderer draws them. BLEND is drawn as a mask at 0.5: frond does
// not sort transparent triangles (docs/scene-format.md, "model").
MaterialData gpuMaterial(const ModelMaterial& m, int textureBase) {
    MaterialData g;
    g.texture = m.baseColorImage < 0 ? -1 : textureBase + m.baseColorImage;
    g.alphaCutoff = m.alphaMode == AlphaMode::Mask ? m.alphaCutoff
                  : m.alphaMode == AlphaMode::Blend ? 0.5f : 0.0f;
    g.doubleSided = m.doubleSided;
    g.unlit = m.unlit;
    return g;
}

// The model's parts in index order, merged where neighbours share a material; indices that no
// part covers draw with the model's first material. Part i covers partFirst[i], partCount[i] of
// an index list `indexCount` long (the mesh's own, or a level of detail's).
std::vector<MeshSection> modelSections(const ModelMesh& model, uint32_t materialBase,
                                       const std::vector<uint32_t>& partFirst,
                                       const std::vector<uint32_t>& partCount, uint32_t indexCount) {
    std::vector<size_t> order(partFirst.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return partFirst[a] < partFirst[b]; });
    std::vector<MeshSection> sections;
    auto add = [&](uint32_t first, uint32_t end, uint32_t material) {
        if (end <= first) return;
        if (!sections.empty() && sections.back().material == material &&
            sections.back().firstIndex + sections.back().indexCount == first)
            sections.back().indexCount += end - first;
        else
            sections.push_back({first, end - first, material});
    };
    uint32_t cursor = 0;
    for (size_t i : order) {
        const uint32_t first = std::max(partFirst[i], cursor);
        const uint32_t end = partFirst[i] + partCount[i];
        add(cursor, first, materialBase);
        const int material = i < model.partInfo.size() ? model.partInfo[i].material : 0;
        add(first, end, materialBase + uint32_t(std::max(material, 0)));
        cursor = std::max(cursor, end);
    }
    add(cursor, indexCount, materialBase);
    return sections;
}

// The sphere about the plant's anchor that holds every pose (poseReach), in world space.
void placeSphere(Instance& instance, const PlantInstance& plant, float reach) {
    instance.scale = glm::length(glm::vec3(plant.placement[0]));
    instance.sphere = glm::vec4(glm::vec3(plant.placement[3]), reach * instance.scale);
}

// The impostor's stem (engine/gpu/impostor.h): the chain from the anchor up to the segment whose
// top end stands highest at rest, so its cards sway with what holds the plant's top.
std::vector<StemJoint> stemOf(const Skeleton& skeleton) {
    const std::vector<Segment>& segments = skeleton.segments;
    int top = -1;
    float best = 0.0f;
    for (size_t i = 1; i < segments.size(); ++i) {
        const Segment& s = segments[i];
        const float end = s.origin.y + s.length * (s.frame * glm::vec3(0.0f, 0.0f, 1.0f)).y;
        if (top < 0 || end > best) top = int(i), best = end;
    }
    std::vector<StemJoint> stem;
    for (int i = top; i >= 0 && i < int(segments.size()) && stem.size() < segments.size(); i = segments[size_t(i)].parent)
        stem.push_back({uint32_t(i), segments[size_t(i)].origin.y});
    std::reverse(stem.begin(), stem.end());
    return stem;
}

}  // namespace

namespace {

// The ground's colours lit once, as plant.frag lights a plant's (the default Lighting's sun and
// sky-to-ground ambient, gamma-encoded for the UNORM target): the ground does not move, and the
// scenery pipeline that draws it takes a colour per vertex.
void lightGround(const Ground& ground, Geometry& g) {
    if (!ground.present) return;
    const Lighting light;
    const glm::vec3 sun = glm::normalize(light.sunDirection);
    g.groundVertices.resize(ground.positions.size());
    for (size_t i = 0; i < ground.positions.size(); ++i) {
        const glm::vec3 n = ground.normals[i];
        const float hemi = 0.5f + 0.5f * n.y;
        const glm::vec3 ambient = glm::mix(light.skyAmbient * light.groundAmbient, light.skyAmbient, hemi);
        const glm::vec3 lit = ground.colors[i] * (ambient + light.sunColor * std::max(glm::dot(n, sun), 0.0f));
        const glm::vec3 encoded = glm::pow(glm::clamp(lit, 0.0f, 1.0f), glm::vec3(1.0f / 2.2f));
        g.groundVertices[i] = {ground.positions[i], packColor(encoded)};
    }
    g.groundIndices = ground.indices;
}

}  // namespace

Lighting stageLighting(const Stage& stage, float cameraDistance) {
    Lighting l;
    if (!stage.ground.present) return l;
    const glm::vec3 extent = stage.bounds.max - stage.bounds.min;
    const float fieldRadius = 0.5f * std::max(extent.x, extent.z);
    l.fogStart = cameraDistance + fieldRadius;  // the field's far side: the field itself stays clear
    l.fogEnd = l.fogStart + std::max(stage.ground.size, 4.0f * fieldRadius);
    return l;
}

Geometry stageGeometry(const Stage& stage) {
    Geometry g;
    int generatedMaterial = -1;  // shared by every generated variant
    for (const PlantVariant& v : stage.variants) {
        MeshData mesh{v.mesh.positions, v.mesh.normals, v.tags, v.colors, v.mesh.indices, {}, {}};
        mesh.stem = stemOf(v.skeleton);
        if (v.model) {
            const uint32_t materialBase = uint32_t(g.materials.size());
            const int textureBase = int(g.textures.size());
            for (const ModelImage& image : v.model->images)
                g.textures.push_back({image.width, image.height, image.rgba});
            for (const ModelMaterial& m : v.model->materials)
                g.materials.push_back(gpuMaterial(m, textureBase));
            if (v.model->materials.empty()) g.materials.push_back({});
            mesh.uvs = v.model->uvs;
            std::vector<uint32_t> first, count;
            for (const Part& part : v.model->plant.parts) {
                first.push_back(part.firstIndex);
                count.push_back(part.indexCount);
            }
            mesh.sections = modelSections(*v.model, materialBase, first, count, uint32_t(v.mesh.indices.size()));
            const std::vector<MeshLod> lods = buildLods(v.mesh);
            for (size_t l = 1; l < lods.size(); ++l)
                mesh.levels.push_back({lods[l].indices,
                                       modelSections(*v.model, materialBase, lods[l].partFirstIndex,
                                                     lods[l].partIndexCount, uint32_t(lods[l].indices.size())),
                                       lods[l].error});
        } else {
            if (generatedMaterial < 0) {
                generatedMaterial = int(g.materials.size());
                g.materials.push_back({});
            }
            mesh.sections.push_back({0, uint32_t(v.mesh.indices.size()), uint32_t(generatedMaterial)});
            const std::vector<MeshLod> lods = buildLods(v.mesh);
            for (size_t l = 1; l < lods.size(); ++l) {
                const uint32_t count = uint32_t(lods[l].indices.size());
                mesh.levels.push_back({lods[l].indices, {{0, count, uint32_t(generatedMaterial)}}, lods[l].error});
            }
        }
        g.meshes.push_back(std::move(mesh));
    }
    // Instances of one mesh must be contiguous for its instanced draw.
    for (uint32_t m = 0; m < stage.variants.size(); ++m)
        for (const PlantInstance& p : stage.plants)
            if (p.variant == m) {
                g.instances.push_back({m, p.segmentBase});
                placeSphere(g.instances.back(), p, stage.variants[m].reach);
            }
    g.segmentCount = uint32_t(stage.matrices.size());
    lightGround(stage.ground, g);
    return g;
}

}  // namespace frond::gpu
