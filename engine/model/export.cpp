#include "engine/model/export.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <stb_image_write.h>

#include "engine/base/file.h"
#include "engine/model/tinygltf_include.h"

namespace frond {

namespace {

using tinygltf::Value;

constexpr int kArrayBuffer = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kElementBuffer = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// The one buffer, and views and accessors into it. Every view starts 4-byte aligned.
struct Builder {
    tinygltf::Model gltf;
    std::vector<unsigned char>& bytes() { return gltf.buffers[0].data; }

    int addView(const void* data, size_t size, int target, int stride) {
        std::vector<unsigned char>& b = bytes();
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = b.size();
        view.byteLength = size;
        view.target = target;
        view.byteStride = size_t(stride);
        const auto* p = static_cast<const unsigned char*>(data);
        b.insert(b.end(), p, p + size);
        b.resize((b.size() + 3) & ~size_t(3), 0);
        gltf.bufferViews.push_back(view);
        return int(gltf.bufferViews.size()) - 1;
    }

    int addAccessor(int view, size_t offset, int componentType, int type, size_t count,
                    bool normalized = false, std::vector<double> lo = {}, std::vector<double> hi = {}) {
        tinygltf::Accessor a;
        a.bufferView = view;
        a.byteOffset = offset;
        a.componentType = componentType;
        a.type = type;
        a.count = count;
        a.normalized = normalized;
        a.minValues = std::move(lo);
        a.maxValues = std::move(hi);
        gltf.accessors.push_back(a);
        return int(gltf.accessors.size()) - 1;
    }
};

template <class T>
int addArrayView(Builder& b, const std::vector<T>& v, int target, int stride) {
    return b.addView(v.data(), v.size() * sizeof(T), target, stride);
}

Value object(Value::Object o) { return Value(std::move(o)); }
Value number(double v) { return Value(v); }
Value integer(size_t v) { return Value(int(v)); }

// ---- input checks ----

Status checkPlant(const ExportPlant& plant, const ExportOptions& options) {
    const std::string& path = options.path;
    if (!plant.mesh || !plant.skeleton) return Error{path + ": nothing to export (no mesh or skeleton)"};
    const PlantMesh& mesh = *plant.mesh;
    const size_t n = mesh.positions.size(), segments = plant.skeleton->segments.size();
    if (n == 0 || segments == 0) return Error{path + ": nothing to export (an empty mesh)"};
    if (mesh.normals.size() != n || plant.tags.size() != n || plant.colors.size() != n)
        return Error{path + ": normals, tags and colours must have one entry per vertex (" + std::to_string(n) + ")"};
    if (plant.model && plant.model->uvs.size() != n) return Error{path + ": model uvs must have one entry per vertex"};
    if (plant.model && plant.model->partInfo.size() != mesh.parts.size())
        return Error{path + ": model part info must have one entry per part"};
    for (size_t s = 0; s < segments; ++s) {
        const int parent = plant.skeleton->segments[s].parent;
        if ((s == 0) != (parent < 0) || parent >= int(s))
            return Error{path + ": segment " + std::to_string(s) + " does not come after its parent"};
        const int part = plant.skeleton->segments[s].part;
        if (part >= int(mesh.parts.size())) return Error{path + ": segment " + std::to_string(s) + " names no part"};
    }
    if (!plant.rigidity.empty() && plant.rigidity.size() != segments)
        return Error{path + ": rigidity must have one entry per segment (" + std::to_string(segments) + ")"};
    for (uint32_t tag : plant.tags)
        if (tag >= segments) return Error{path + ": a vertex tag " + std::to_string(tag) + " names no segment"};
    for (const glm::vec3& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return Error{path + ": a vertex position is not finite"};
    for (size_t i = 0; i < mesh.parts.size(); ++i) {
        const Part& part = mesh.parts[i];
        const std::string where = path + ": parts[" + std::to_string(i) + "]";
        if (uint64_t(part.firstVertex) + part.vertexCount > n ||
            uint64_t(part.firstIndex) + part.indexCount > mesh.indices.size())
            return Error{where + " runs past the mesh"};
        for (uint32_t k = part.firstIndex; k < part.firstIndex + part.indexCount; ++k)
            if (mesh.indices[k] < part.firstVertex || mesh.indices[k] - part.firstVertex >= part.vertexCount)
                return Error{where + " has an index outside its own vertices"};
    }
    if (const BakedClip* clip = options.clip) {
        if (clip->segments != segments || clip->local.size() != clip->frames * clip->segments || clip->frames == 0)
            return Error{path + ": the clip has " + std::to_string(clip->segments) + " segments and " +
                         std::to_string(clip->frames) + " frames; the skeleton " + std::to_string(segments)};
        if (!(clip->fps > 0.0f) || !std::isfinite(clip->fps)) return Error{path + ": clip fps must be > 0"};
        if (double(clip->frames) * double(segments) > kMaxBakedKeys)
            return Error{path + ": the clip has more than " + std::to_string(size_t(kMaxBakedKeys)) + " keyframes"};
    }
    return {};
}

// ---- materials ----

void writeToVector(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(context);
    const auto* p = static_cast<const unsigned char*>(data);
    out->insert(out->end(), p, p + size);
}

// The image as a PNG in the buffer; -1 when it cannot be encoded (then the material keeps its
// colour only).
int addImage(Builder& b, const ModelImage& image) {
    if (image.width == 0 || image.height == 0 || image.rgba.size() != size_t(image.width) * image.height * 4)
        return -1;
    std::vector<unsigned char> png;
    if (!stbi_write_png_to_func(writeToVector, &png, int(image.width), int(image.height), 4,
                                image.rgba.data(), int(image.width * 4)))
        return -1;
    tinygltf::Image out;
    out.mimeType = "image/png";
    out.bufferView = b.addView(png.data(), png.size(), 0, 0);
    b.gltf.images.push_back(out);
    tinygltf::Texture texture;
    texture.source = int(b.gltf.images.size()) - 1;
    b.gltf.textures.push_back(texture);
    return int(b.gltf.textures.size()) - 1;
}

tinygltf::Material plainMaterial(const std::string& name) {
    tinygltf::Material m;
    m.name = name;
    m.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
    m.pbrMetallicRoughness.metallicFactor = 0.0;  // plants are dielectric
    m.pbrMetallicRoughness.roughnessFactor = 1.0;
    return m;
}

// glTF material index per ModelMesh material (or the one material of a generated plant).
// The base colour factor stays white: the per-vertex colours already carry it.
void addMaterials(Builder& b, const ExportPlant& plant) {
    if (!plant.model) {
        tinygltf::Material m = plainMaterial("frond plant");
        m.doubleSided = true;  // leaves are single sheets, seen from both sides
        b.gltf.materials.push_back(m);
        return;
    }
    std::vector<int> textureOf(plant.model->images.size(), -2);  // -2: not yet encoded
    for (const ModelMaterial& source : plant.model->materials) {
        tinygltf::Material m = plainMaterial(source.name);
        m.doubleSided = source.doubleSided;
        if (source.alphaMode == AlphaMode::Mask) {
            m.alphaMode = "MASK";
            m.alphaCutoff = double(source.alphaCutoff);
        } else if (source.alphaMode == AlphaMode::Blend) {
            m.alphaMode = "BLEND";
        }
        const int image = source.baseColorImage;
        if (image >= 0 && size_t(image) < textureOf.size()) {
            if (textureOf[size_t(image)] == -2) textureOf[size_t(image)] = addImage(b, plant.model->images[size_t(image)]);
            m.pbrMetallicRoughness.baseColorTexture.index = textureOf[size_t(image)];
        }
        if (source.unlit) {
            m.extensions["KHR_materials_unlit"] = object({});
            if (std::find(b.gltf.extensionsUsed.begin(), b.gltf.extensionsUsed.end(), "KHR_materials_unlit") ==
                b.gltf.extensionsUsed.end())
                b.gltf.extensionsUsed.push_back("KHR_materials_unlit");
        }
        b.gltf.materials.push_back(m);
    }
}

// ---- mesh ----

struct VertexViews {
    int position = -1, normal = -1, color = -1, uv = -1, joints = -1, weights = -1, indices = -1;
    int jointType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    size_t jointSize = 4;
};

VertexViews addVertexViews(Builder& b, const ExportPlant& plant) {
    const PlantMesh& mesh = *plant.mesh;
    const size_t n = mesh.positions.size();
    VertexViews v;
    v.position = addArrayView(b, mesh.positions, kArrayBuffer, 12);
    std::vector<glm::vec3> normals(n);
    for (size_t i = 0; i < n; ++i) {
        const float len = glm::length(mesh.normals[i]);
        // The validator requires unit normals; a degenerate one gets +Y rather than failing.
        normals[i] = std::isfinite(len) && len > 1e-12f ? mesh.normals[i] / len : glm::vec3(0, 1, 0);
    }
    v.normal = addArrayView(b, normals, kArrayBuffer, 12);
    v.color = b.addView(plant.colors.data(), n * 4, kArrayBuffer, 4);
    if (plant.model && !b.gltf.textures.empty()) v.uv = addArrayView(b, plant.model->uvs, kArrayBuffer, 8);
    if (plant.skeleton->segments.size() <= 256) {
        std::vector<uint8_t> joints(n * 4, 0);
        for (size_t i = 0; i < n; ++i) joints[i * 4] = uint8_t(plant.tags[i]);
        v.joints = addArrayView(b, joints, kArrayBuffer, 4);
    } else {
        std::vector<uint16_t> joints(n * 4, 0);
        for (size_t i = 0; i < n; ++i) joints[i * 4] = uint16_t(plant.tags[i]);
        v.joints = addArrayView(b, joints, kArrayBuffer, 8);
        v.jointType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
        v.jointSize = 8;
    }
    std::vector<glm::vec4> weights(n, glm::vec4(1, 0, 0, 0));
    v.weights = addArrayView(b, weights, kArrayBuffer, 16);
    std::vector<uint32_t> indices(mesh.indices.size());
    for (const Part& part : mesh.parts)
        for (uint32_t k = part.firstIndex; k < part.firstIndex + part.indexCount; ++k)
            indices[k] = mesh.indices[k] - part.firstVertex;  // primitives index their own vertices
    v.indices = addArrayView(b, indices, kElementBuffer, 0);
    return v;
}

tinygltf::Primitive partPrimitive(Builder& b, const ExportPlant& plant, const VertexViews& v, size_t p) {
    const Part& part = plant.mesh->parts[p];
    const size_t first = part.firstVertex, count = part.vertexCount;
    glm::vec3 lo = plant.mesh->positions[first], hi = lo;
    for (size_t i = first; i < first + count; ++i) {
        lo = glm::min(lo, plant.mesh->positions[i]);
        hi = glm::max(hi, plant.mesh->positions[i]);
    }
    constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = b.addAccessor(v.position, first * 12, kFloat, TINYGLTF_TYPE_VEC3, count, false,
                                                {lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z});
    prim.attributes["NORMAL"] = b.addAccessor(v.normal, first * 12, kFloat, TINYGLTF_TYPE_VEC3, count);
    prim.attributes["COLOR_0"] = b.addAccessor(v.color, first * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                               TINYGLTF_TYPE_VEC4, count, true);
    prim.material = plant.model ? plant.model->partInfo[p].material : 0;
    // Texture coordinates only where a texture uses them (the validator notes unused ones).
    if (v.uv >= 0 && b.gltf.materials[size_t(prim.material)].pbrMetallicRoughness.baseColorTexture.index >= 0)
        prim.attributes["TEXCOORD_0"] = b.addAccessor(v.uv, first * 8, kFloat, TINYGLTF_TYPE_VEC2, count);
    prim.attributes["JOINTS_0"] = b.addAccessor(v.joints, first * v.jointSize, v.jointType, TINYGLTF_TYPE_VEC4, count);
    prim.attributes["WEIGHTS_0"] = b.addAccessor(v.weights, first * 16, kFloat, TINYGLTF_TYPE_VEC4, count);
    prim.indices = b.addAccessor(v.indices, size_t(part.firstIndex) * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                 TINYGLTF_TYPE_SCALAR, part.indexCount);
    prim.extras = object({{"frond", object({{"part", Value(std::string(partKindName(part.kind)))}})}});
    return prim;
}

// One primitive per part, so that the loader reads each part's kind back from its extras.
// Parts without triangles draw nothing and are left out.
void addMesh(Builder& b, const ExportPlant& plant) {
    const VertexViews views = addVertexViews(b, plant);
    tinygltf::Mesh mesh;
    mesh.name = "plant";
    for (size_t p = 0; p < plant.mesh->parts.size(); ++p)
        if (plant.mesh->parts[p].indexCount > 0 && plant.mesh->parts[p].vertexCount > 0)
            mesh.primitives.push_back(partPrimitive(b, plant, views, p));
    b.gltf.meshes.push_back(mesh);
}

// ---- skeleton ----

std::string jointName(const ExportPlant& plant, const Segment& segment) {
    if (segment.part < 0) return "anchor";
    const Part& part = plant.mesh->parts[size_t(segment.part)];
    const std::string base = part.name.empty() ? partKindName(part.kind) + std::to_string(segment.part) : part.name;
    return base + "." + std::to_string(segment.indexInPart);
}

Value segmentExtras(const ExportPlant& plant, size_t s) {
    const Segment& segment = plant.skeleton->segments[s];
    const glm::quat f = segment.frame;
    Value::Object o = {
        {"segment", integer(s)},
        {"part", Value(segment.part)},
        {"kind", Value(std::string(segment.part < 0 ? "anchor"
                                                    : partKindName(plant.mesh->parts[size_t(segment.part)].kind)))},
        {"indexInPart", Value(segment.indexInPart)},
        {"length", number(double(segment.length))},
        {"frame", Value(Value::Array{number(double(f.x)), number(double(f.y)), number(double(f.z)), number(double(f.w))})},
    };
    return object({{"frondSegment", object(std::move(o))}});
}

Value vec(std::initializer_list<float> v) {
    Value::Array a;
    for (float x : v) a.push_back(number(double(x)));  // a float as a double: read back exactly
    return Value(std::move(a));
}

// FROND_segments (docs/gltf-frond-segments.md): what an engine needs to run the motion model
// on the exported skeleton, and what skin_reader.h turns back into a Skeleton.
Value segmentsExtension(const ExportPlant& plant) {
    const Skeleton& skeleton = *plant.skeleton;
    Value::Array parts;
    for (size_t i = 0; i < plant.mesh->parts.size(); ++i) {
        const Part& part = plant.mesh->parts[i];
        const int first = i < skeleton.partFirstSegment.size() ? skeleton.partFirstSegment[i] : -1;
        parts.push_back(object({{"kind", Value(std::string(partKindName(part.kind)))},
                                {"parent", Value(part.parent)},
                                {"stiffness", number(double(part.stiffness))},
                                {"firstSegment", Value(first)}}));
    }
    Value::Array segments;
    for (size_t s = 0; s < skeleton.segments.size(); ++s) {
        const Segment& g = skeleton.segments[s];
        Value::Object o = {
            {"joint", integer(s)},
            {"parent", Value(g.parent)},
            {"part", Value(g.part)},
            {"indexInPart", Value(g.indexInPart)},
            {"origin", vec({g.origin.x, g.origin.y, g.origin.z})},
            {"frame", vec({g.frame.x, g.frame.y, g.frame.z, g.frame.w})},
            {"length", number(double(g.length))},
            {"distance", number(double(g.distance))},
            {"distanceInPart", number(double(g.distanceInPart))},
            {"radius", number(double(g.radius))},
        };
        if (!plant.rigidity.empty()) {
            const glm::vec3 r = plant.rigidity[s];
            o["rigidity"] = vec({r.x, r.y, r.z});
        }
        segments.push_back(object(std::move(o)));
    }
    return object({{"version", Value(1)},
                   {"segmentsPerPart", Value(skeleton.segmentsPerPart)},
                   {"parts", Value(std::move(parts))},
                   {"segments", Value(std::move(segments))}});
}

// Nodes 0..S-1 are the joints (segment order, so parents come first), node S the mesh.
void addSkeleton(Builder& b, const ExportPlant& plant) {
    const std::vector<Segment>& segments = plant.skeleton->segments;
    tinygltf::Skin skin;
    skin.name = "frond skeleton";
    skin.skeleton = 0;
    std::vector<glm::mat4> inverseBind(segments.size());
    for (size_t s = 0; s < segments.size(); ++s) {
        const Segment& segment = segments[s];
        tinygltf::Node node;
        node.name = jointName(plant, segment);
        const glm::vec3 origin = segment.origin;
        const glm::vec3 t = origin - (segment.parent >= 0 ? segments[size_t(segment.parent)].origin : glm::vec3(0.0f));
        if (t != glm::vec3(0.0f)) node.translation = {double(t.x), double(t.y), double(t.z)};
        node.extras = segmentExtras(plant, s);
        b.gltf.nodes.push_back(node);
        if (s > 0) b.gltf.nodes[size_t(segment.parent)].children.push_back(int(s));
        inverseBind[s] = glm::mat4(1.0f);
        inverseBind[s][3] = glm::vec4(-origin, 1.0f);
        skin.joints.push_back(int(s));
    }
    skin.inverseBindMatrices = b.addAccessor(addArrayView(b, inverseBind, 0, 0), 0, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                             TINYGLTF_TYPE_MAT4, segments.size());
    b.gltf.skins.push_back(skin);
    tinygltf::Node meshNode;
    meshNode.name = "plant";
    meshNode.mesh = 0;
    meshNode.skin = 0;
    meshNode.extensions["FROND_segments"] = segmentsExtension(plant);
    b.gltf.extensionsUsed.push_back("FROND_segments");
    b.gltf.nodes.push_back(meshNode);
    tinygltf::Scene scene;
    scene.name = "frond plant";
    scene.nodes = {0, int(segments.size())};
    b.gltf.scenes.push_back(scene);
    b.gltf.defaultScene = 0;
}

// ---- animation ----

// Only rotations are animated, and this is exact. Joint s's global transform is
// G_s = G_parent T(o_s - o_parent) R(r_s): its rotation is R_s = R_parent r_s and its origin
// g_s = g_parent + R_parent (o_s - o_parent). With r_s = F_s q_s F_s^-1 (jointRotation), and
// by induction from the anchor (R = 1, g = o_anchor, 0 in practice), R_s = D_parent F_s q_s F_s^-1 = D_s and
// g_s = p_parent + D_parent (o_s - o_parent) = p_s: skin.h's D_s and p_s. The skinned vertex
// G_s IBM_s x = g_s + R_s (x - o_s) is then skin.h's M_s(x) with placement 1. The rest
// translations never change, so no translation channel is needed.
void addAnimation(Builder& b, const ExportPlant& plant, const BakedClip& clip) {
    const size_t frames = clip.frames, segments = clip.segments;
    std::vector<float> times(frames);
    for (size_t k = 0; k < frames; ++k) times[k] = float(double(k) / double(clip.fps));
    const int input = b.addAccessor(addArrayView(b, times, 0, 0), 0, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                    TINYGLTF_TYPE_SCALAR, frames, false, {double(times.front())},
                                    {double(times.back())});
    // Joint-major: each joint's keys are one contiguous run of the view.
    std::vector<glm::vec4> keys;
    keys.reserve((segments - 1) * frames);
    for (size_t s = 1; s < segments; ++s) {
        glm::quat previous(1, 0, 0, 0);
        for (size_t k = 0; k < frames; ++k) {
            glm::quat r = jointRotation(plant.skeleton->segments[s], clip.local[k * segments + s]);
            if (glm::dot(r, previous) < 0.0f) r = -r;  // same hemisphere: interpolation takes the short way
            previous = r;
            keys.emplace_back(r.x, r.y, r.z, r.w);  // glTF order
        }
    }
    if (keys.empty()) return;  // a skeleton of the anchor alone has nothing to animate
    const int view = addArrayView(b, keys, 0, 0);
    tinygltf::Animation animation;
    animation.name = "frond wind";
    for (size_t s = 1; s < segments; ++s) {
        tinygltf::AnimationSampler sampler;
        sampler.input = input;
        sampler.output = b.addAccessor(view, (s - 1) * frames * 16, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                       TINYGLTF_TYPE_VEC4, frames);
        sampler.interpolation = "LINEAR";
        animation.samplers.push_back(sampler);
        tinygltf::AnimationChannel channel;
        channel.sampler = int(animation.samplers.size()) - 1;
        channel.target_node = int(s);
        channel.target_path = "rotation";
        animation.channels.push_back(channel);
    }
    b.gltf.animations.push_back(animation);
}

// ---- file ----

Status writeAtomically(const std::string& path, const std::string& bytes) {
    return writeFileAtomically(path, bytes);
}

Value sceneExtras(const ExportPlant& plant, const BakedClip* clip) {
    Value::Object o = {
        {"segmentsPerPart", Value(plant.skeleton->segmentsPerPart)},
        {"joints", integer(plant.skeleton->segments.size())},
        {"parts", integer(plant.mesh->parts.size())},
        {"jointFrames", Value(std::string("axis-aligned"))},
    };
    if (clip) {
        o["fps"] = number(double(clip->fps));
        o["frames"] = integer(clip->frames);
    }
    return object({{"frond", object(std::move(o))}});
}

}  // namespace

Status checkExportPath(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".gltf" || ext == ".glb") return {};
    return Error{path + ": unknown extension \"" + ext + "\"; expected .gltf or .glb"};
}

glm::quat jointRotation(const Segment& segment, glm::quat local) {
    return glm::normalize(segment.frame * local * glm::inverse(segment.frame));
}

Status exportGltf(const ExportPlant& plant, const ExportOptions& options) {
    if (Status s = checkExportPath(options.path); !s) return s;
    if (Status s = checkPlant(plant, options); !s) return s;
    Builder b;
    b.gltf.asset.version = "2.0";
    b.gltf.asset.generator = options.generator;
    b.gltf.buffers.emplace_back();
    addMaterials(b, plant);
    addMesh(b, plant);
    addSkeleton(b, plant);
    if (options.clip) addAnimation(b, plant, *options.clip);
    b.gltf.scenes[0].extras = sceneExtras(plant, options.clip);
    b.gltf.buffers[0].data.resize((b.gltf.buffers[0].data.size() + 3) & ~size_t(3), 0);

    const bool binary = lowerExtension(options.path) == ".glb";
    std::ostringstream out;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&b.gltf, out, /*prettyPrint=*/!binary, binary))
        return Error{options.path + ": cannot serialise the glTF"};
    return writeAtomically(options.path, out.str());
}

}  // namespace frond
