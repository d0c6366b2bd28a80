#include "engine/model/skin_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/base/input_file.h"
#include "engine/model/accessor.h"
#include "engine/model/frond_segments.h"
#include "engine/model/model.h"
#include "engine/model/tinygltf_include.h"

namespace frond {

namespace {

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
constexpr int kUByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kUShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;

// No file beside the one read: an export embeds its buffer (a .glb's chunk or a data: URI).
bool refuseFile(const std::string&, void*) { return false; }
std::string keepPath(const std::string& path, void*) { return path; }
bool refuseRead(std::vector<unsigned char>*, std::string* err, const std::string& path, void*) {
    if (err) *err = path + ": an exported file names no other file";
    return false;
}
bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "the skin reader writes nothing";
    return false;
}

// Images play no part in the rig: accept and drop them.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
               void*) {
    return true;
}

// frond's own exports are read as any model is (engine/base/input_file.h): a regular file under
// the model size limit, JSON no deeper than kMaxJsonDepth, and no file but this one opened (an
// export embeds its buffer).
Result<tinygltf::Model> parse(const std::string& path) {
    Result<std::string> bytes = readInputFile(path, defaultModelOptions().maxFileBytes, "model");
    if (!bytes) return Error{bytes.error()};
    if (std::optional<size_t> deep = findTooDeep(*bytes)) return Error{path + ": " + tooDeepMessage(*deep)};
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skipImage, nullptr);
    loader.SetFsCallbacks({refuseFile, keepPath, refuseRead, refuseWrite, nullptr});
    tinygltf::Model gltf;
    std::string err, warn;
    const auto* data = reinterpret_cast<const unsigned char*>(bytes->data());
    const auto size = static_cast<unsigned>(bytes->size());
    const bool ok = ext == ".glb" ? loader.LoadBinaryFromMemory(&gltf, &err, &warn, data, size, ".")
                                  : loader.LoadASCIIFromString(&gltf, &err, &warn, bytes->data(), size, ".");
    if (!ok) {
        std::replace(err.begin(), err.end(), '\n', ' ');
        return Error{path + ": " + (err.empty() ? std::string("cannot parse as glTF") : err)};
    }
    return gltf;
}

template <class Vec>
std::vector<Vec> toVectors(const FloatArray& a) {
    std::vector<Vec> out(a.count);
    for (size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < Vec::length(); ++c) out[i][c] = a.values[i * size_t(a.components) + size_t(c)];
    return out;
}

Status readPrimitive(const std::string& path, const tinygltf::Model& gltf, const tinygltf::Primitive& prim,
                     const std::string& where, SkinnedFile& out) {
    for (const char* name : {"POSITION", "JOINTS_0", "WEIGHTS_0"})
        if (!prim.attributes.count(name)) return Error{path + ": " + where + " has no " + name};
    Result<FloatArray> pos = readFloatAccessor(path, gltf, prim.attributes.at("POSITION"),
                                               {"POSITION of " + where, {TINYGLTF_TYPE_VEC3}, {kFloat}, 0});
    if (!pos) return Error{pos.error()};
    const int jointsIndex = prim.attributes.at("JOINTS_0");
    Result<FloatArray> joints = readFloatAccessor(path, gltf, jointsIndex,
                                                  {"JOINTS_0 of " + where, {TINYGLTF_TYPE_VEC4}, {kUByte, kUShort}, pos->count});
    if (!joints) return Error{joints.error()};
    Result<FloatArray> weights = readFloatAccessor(path, gltf, prim.attributes.at("WEIGHTS_0"),
                                                   {"WEIGHTS_0 of " + where, {TINYGLTF_TYPE_VEC4}, {kFloat, kUByte, kUShort}, pos->count});
    if (!weights) return Error{weights.error()};
    // readFloatAccessor normalises integers; joint indices are not normalised, so scale back.
    const float scale = gltf.accessors[size_t(jointsIndex)].componentType == kUByte ? 255.0f : 65535.0f;
    for (const glm::vec4& j : toVectors<glm::vec4>(*joints))
        out.joints.push_back(glm::uvec4(glm::round(j * scale)));
    for (const glm::vec3& p : toVectors<glm::vec3>(*pos)) out.positions.push_back(p);
    for (const glm::vec4& w : toVectors<glm::vec4>(*weights)) out.weights.push_back(w);
    PartKind kind = PartKind::Static;
    if (prim.extras.IsObject() && prim.extras.Has("frond") && prim.extras.Get("frond").Has("part")) {
        const tinygltf::Value& v = prim.extras.Get("frond").Get("part");
        const std::string name = v.IsString() ? v.Get<std::string>() : std::string();
        kind = name == "stem" ? PartKind::Stem : name == "leaf" ? PartKind::Leaf : PartKind::Static;
    }
    out.primitiveKinds.push_back(kind);
    out.primitiveVertices.push_back(uint32_t(pos->count));
    return {};
}

Status readSkin(const std::string& path, const tinygltf::Model& gltf, const tinygltf::Skin& skin,
                SkinnedFile& out) {
    const size_t n = skin.joints.size();
    std::vector<int> jointOfNode(gltf.nodes.size(), -1);
    for (size_t j = 0; j < n; ++j) {
        const int node = skin.joints[j];
        if (node < 0 || size_t(node) >= gltf.nodes.size())
            return Error{path + ": skins[0].joints[" + std::to_string(j) + "] names no node"};
        jointOfNode[size_t(node)] = int(j);
    }
    out.parent.assign(n, -1);
    for (size_t i = 0; i < gltf.nodes.size(); ++i)
        for (int child : gltf.nodes[i].children)
            if (child >= 0 && size_t(child) < gltf.nodes.size() && jointOfNode[size_t(child)] >= 0)
                out.parent[size_t(jointOfNode[size_t(child)])] = jointOfNode[i];
    for (size_t j = 0; j < n; ++j) {
        const tinygltf::Node& node = gltf.nodes[size_t(skin.joints[j])];
        if (!node.matrix.empty()) return Error{path + ": joint node " + std::to_string(skin.joints[j]) + " has a matrix; frond reads TRS only"};
        auto at = [](const std::vector<double>& v, size_t i, double fallback) { return i < v.size() ? v[i] : fallback; };
        out.names.push_back(node.name);
        out.translation.emplace_back(at(node.translation, 0, 0), at(node.translation, 1, 0), at(node.translation, 2, 0));
        out.scale.emplace_back(at(node.scale, 0, 1), at(node.scale, 1, 1), at(node.scale, 2, 1));
        out.rotation.push_back(glm::quat(float(at(node.rotation, 3, 1)), float(at(node.rotation, 0, 0)),
                                         float(at(node.rotation, 1, 0)), float(at(node.rotation, 2, 0))));
    }
    out.inverseBind.assign(n, glm::mat4(1.0f));
    if (skin.inverseBindMatrices >= 0) {
        Result<FloatArray> ibm = readFloatAccessor(path, gltf, skin.inverseBindMatrices,
                                                   {"skins[0].inverseBindMatrices", {TINYGLTF_TYPE_MAT4}, {kFloat}, n});
        if (!ibm) return Error{ibm.error()};
        for (size_t j = 0; j < n; ++j)
            for (int c = 0; c < 16; ++c) out.inverseBind[j][c / 4][c % 4] = ibm->values[j * 16 + size_t(c)];
    }
    // A joint's parent must come first for evaluateJoints' single pass; reorder-free files only.
    for (size_t j = 0; j < n; ++j)
        if (out.parent[j] >= int(j)) return Error{path + ": skins[0].joints lists a joint before its parent"};
    return {};
}

Status readAnimation(const std::string& path, const tinygltf::Model& gltf, const tinygltf::Skin& skin,
                     SkinnedFile& out) {
    out.rotationTracks.assign(skin.joints.size(), {});
    out.translationTracks.assign(skin.joints.size(), {});
    if (gltf.animations.empty()) return {};
    const tinygltf::Animation& animation = gltf.animations[0];
    for (size_t c = 0; c < animation.channels.size(); ++c) {
        const tinygltf::AnimationChannel& channel = animation.channels[c];
        const auto joint = std::find(skin.joints.begin(), skin.joints.end(), channel.target_node);
        const bool rotation = channel.target_path == "rotation";
        if (joint == skin.joints.end() || (!rotation && channel.target_path != "translation")) continue;
        const std::string where = "animations[0].channels[" + std::to_string(c) + "]";
        if (channel.sampler < 0 || size_t(channel.sampler) >= animation.samplers.size())
            return Error{path + ": " + where + ".sampler names no sampler"};
        const tinygltf::AnimationSampler& sampler = animation.samplers[size_t(channel.sampler)];
        if (sampler.interpolation == "CUBICSPLINE") return Error{path + ": " + where + ": CUBICSPLINE is not read"};
        Result<FloatArray> times = readFloatAccessor(path, gltf, sampler.input, {where + " input", {TINYGLTF_TYPE_SCALAR}, {kFloat}, 0});
        if (!times) return Error{times.error()};
        Result<FloatArray> values = readFloatAccessor(path, gltf, sampler.output,
                                                      {where + " output", {rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3}, {kFloat}, times->count});
        if (!values) return Error{values.error()};
        JointTrack& track = (rotation ? out.rotationTracks : out.translationTracks)[size_t(joint - skin.joints.begin())];
        track.times = times->values;
        track.step = sampler.interpolation == "STEP";
        for (size_t k = 0; k < values->count; ++k) {
            const float* v = &values->values[k * size_t(values->components)];
            track.values.emplace_back(v[0], v[1], v[2], rotation ? v[3] : 0.0f);
        }
        if (!track.times.empty()) out.duration = std::max(out.duration, track.times.back());
    }
    return {};
}

// Index k with times[k] <= t < times[k + 1] and the fraction between them, clamped at the ends.
std::pair<size_t, float> locate(const std::vector<float>& times, float t) {
    if (times.size() < 2 || t <= times.front()) return {0, 0.0f};
    if (t >= times.back()) return {times.size() - 1, 0.0f};
    const size_t k = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    return {k, (t - times[k]) / (times[k + 1] - times[k])};
}

glm::vec4 sampleTrack(const JointTrack& track, float t, bool rotation) {
    const auto [k, f] = locate(track.times, t);
    const glm::vec4 a = track.values[k];
    if (track.step || f == 0.0f) return a;
    const glm::vec4 b = track.values[k + 1];
    if (!rotation) return glm::mix(a, b, f);
    const glm::quat q = glm::slerp(glm::quat(a.w, a.x, a.y, a.z), glm::quat(b.w, b.x, b.y, b.z), f);
    return {q.x, q.y, q.z, q.w};
}

}  // namespace

Result<SkinnedFile> readSkinnedGltf(const std::string& path) {
    Result<tinygltf::Model> gltf = parse(path);
    if (!gltf) return Error{gltf.error()};
    const auto node = std::find_if(gltf->nodes.begin(), gltf->nodes.end(),
                                   [](const tinygltf::Node& n) { return n.skin >= 0 && n.mesh >= 0; });
    if (node == gltf->nodes.end()) return Error{path + ": no node has both a mesh and a skin"};
    if (size_t(node->skin) >= gltf->skins.size() || size_t(node->mesh) >= gltf->meshes.size())
        return Error{path + ": the skinned node names no skin or mesh"};
    SkinnedFile out;
    const tinygltf::Mesh& mesh = gltf->meshes[size_t(node->mesh)];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const std::string where = "meshes[" + std::to_string(node->mesh) + "].primitives[" + std::to_string(p) + "]";
        Status ok = readPrimitive(path, *gltf, mesh.primitives[p], where, out);
        if (!ok) return Error{ok.error()};
    }
    const tinygltf::Skin& skin = gltf->skins[size_t(node->skin)];
    if (Status ok = readSkin(path, *gltf, skin, out); !ok) return Error{ok.error()};
    if (Status ok = readAnimation(path, *gltf, skin, out); !ok) return Error{ok.error()};
    for (const glm::uvec4& j : out.joints)
        if (glm::any(glm::greaterThanEqual(j, glm::uvec4(uint32_t(out.parent.size())))))
            return Error{path + ": a JOINTS_0 index is past the skin's " + std::to_string(out.parent.size()) + " joints"};
    if (const auto ext = node->extensions.find("FROND_segments"); ext != node->extensions.end()) {
        const std::string where = path + ": nodes[" + std::to_string(node - gltf->nodes.begin()) + "].extensions.FROND_segments";
        Result<FrondSegments> segments = readFrondSegments(ext->second, where, out.parent.size());
        if (!segments) return Error{segments.error()};
        out.segments = std::move(*segments);
    }
    return out;
}

std::vector<glm::mat4> evaluateJoints(const SkinnedFile& file, float t) {
    const size_t n = file.parent.size();
    std::vector<glm::mat4> global(n);
    for (size_t j = 0; j < n; ++j) {
        glm::vec3 translation = file.translation[j];
        glm::quat rotation = file.rotation[j];
        if (!file.translationTracks[j].times.empty()) translation = glm::vec3(sampleTrack(file.translationTracks[j], t, false));
        if (!file.rotationTracks[j].times.empty()) {
            const glm::vec4 q = sampleTrack(file.rotationTracks[j], t, true);
            rotation = glm::quat(q.w, q.x, q.y, q.z);
        }
        const glm::mat4 local = glm::translate(glm::mat4(1.0f), translation) * glm::mat4_cast(glm::normalize(rotation)) *
                                glm::scale(glm::mat4(1.0f), file.scale[j]);
        global[j] = file.parent[j] >= 0 ? global[size_t(file.parent[j])] * local : local;
    }
    return global;
}

glm::vec3 skinVertex(const SkinnedFile& file, const std::vector<glm::mat4>& joints, size_t v) {
    glm::vec4 sum(0.0f);
    const glm::vec4 x(file.positions[v], 1.0f);
    for (int i = 0; i < 4; ++i) {
        const float w = file.weights[v][i];
        if (w == 0.0f) continue;
        const uint32_t j = file.joints[v][i];
        sum += w * (joints[j] * (file.inverseBind[j] * x));
    }
    return glm::vec3(sum);
}

}  // namespace frond
