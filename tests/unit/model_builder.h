// Tiny glTF documents built in memory for the model tests, written as .gltf (+ .bin) or .glb
// into a fresh directory per test. Only what the tests need: float positions, uint32 indices,
// optional normals/colours/uvs, meshes, nodes, materials.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace frond::test {

constexpr int kFloat = 5126, kUnsignedInt = 5125, kUnsignedByte = 5121, kUnsignedShort = 5123;
constexpr int kTriangles = 4, kStrip = 5, kFan = 6, kLines = 1, kPoints = 0;

// A directory of its own for the running test, emptied first.
inline std::string testDirectory() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "frond_model_tests" /
                                (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

struct GltfBuilder {
    nlohmann::json doc = {
        {"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", nlohmann::json::array()}}}}};
    std::vector<uint8_t> bin;

    int push(const char* array, nlohmann::json value) {
        doc[array].push_back(std::move(value));
        return static_cast<int>(doc[array].size()) - 1;
    }
    int addView(const void* data, size_t bytes) {
        while (bin.size() % 4) bin.push_back(0);
        size_t offset = bin.size();
        bin.resize(offset + bytes);
        if (bytes) std::memcpy(bin.data() + offset, data, bytes);
        return push("bufferViews", {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    }
    int addAccessor(int view, int componentType, size_t count, const char* type) {
        return push(
            "accessors",
            {{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}});
    }
    int addVec3(const std::vector<glm::vec3>& v) {
        return addAccessor(addView(v.data(), v.size() * sizeof(glm::vec3)), kFloat, v.size(), "VEC3");
    }
    int addVec4(const std::vector<glm::vec4>& v) {
        return addAccessor(addView(v.data(), v.size() * sizeof(glm::vec4)), kFloat, v.size(), "VEC4");
    }
    int addVec2(const std::vector<glm::vec2>& v) {
        return addAccessor(addView(v.data(), v.size() * sizeof(glm::vec2)), kFloat, v.size(), "VEC2");
    }
    int addIndices(const std::vector<uint32_t>& v) {
        return addAccessor(addView(v.data(), v.size() * 4), kUnsignedInt, v.size(), "SCALAR");
    }
    nlohmann::json primitive(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                             int material = -1, int mode = kTriangles) {
        nlohmann::json p = {{"attributes", {{"POSITION", addVec3(positions)}}}, {"mode", mode}};
        if (!indices.empty()) p["indices"] = addIndices(indices);
        if (material >= 0) p["material"] = material;
        return p;
    }
    int addMesh(const std::string& name, std::vector<nlohmann::json> primitives) {
        return push("meshes", {{"name", name}, {"primitives", primitives}});
    }
    int addMaterial(const std::string& name, glm::vec4 baseColor = glm::vec4(1.0f)) {
        return push("materials",
                    {{"name", name},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", {baseColor.r, baseColor.g, baseColor.b, baseColor.a}}}}});
    }
    // A node drawing `mesh` (-1: none), listed in the scene when `root`.
    int addNode(const std::string& name, int mesh, bool root = true,
                nlohmann::json extra = nlohmann::json::object()) {
        nlohmann::json node = extra;
        node["name"] = name;
        if (mesh >= 0) node["mesh"] = mesh;
        int index = push("nodes", node);
        if (root) doc["scenes"][0]["nodes"].push_back(index);
        return index;
    }
    // One mesh of one primitive on one root node, all named `name`.
    int addObject(const std::string& name, const std::vector<glm::vec3>& positions,
                  const std::vector<uint32_t>& indices, int material = -1) {
        return addNode(name, addMesh(name, {primitive(positions, indices, material)}));
    }

    nlohmann::json withBuffer(const std::string& uri) const {
        nlohmann::json d = doc;
        if (bin.empty()) return d;
        d["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
        if (!uri.empty()) d["buffers"][0]["uri"] = uri;
        return d;
    }
    // Writes name.gltf and name.bin into dir; returns the .gltf path.
    std::string writeGltf(const std::string& dir, const std::string& name) const {
        std::ofstream(dir + "/" + name + ".bin", std::ios::binary)
            .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
        std::string path = dir + "/" + name + ".gltf";
        std::ofstream(path) << withBuffer(name + ".bin").dump(1);
        return path;
    }
    std::vector<uint8_t> glbBytes() const {
        std::string json = withBuffer("").dump();
        while (json.size() % 4) json += ' ';
        std::vector<uint8_t> b = bin;
        while (b.size() % 4) b.push_back(0);
        std::vector<uint8_t> out;
        auto u32 = [&](uint32_t v) {
            for (int k = 0; k < 4; ++k) out.push_back(uint8_t(v >> (8 * k)));
        };
        u32(0x46546C67u);  // "glTF"
        u32(2);
        u32(uint32_t(12 + 8 + json.size() + 8 + b.size()));
        u32(uint32_t(json.size()));
        u32(0x4E4F534Au);  // JSON
        out.insert(out.end(), json.begin(), json.end());
        u32(uint32_t(b.size()));
        u32(0x004E4942u);  // BIN
        out.insert(out.end(), b.begin(), b.end());
        return out;
    }
    std::string writeGlb(const std::string& dir, const std::string& name) const {
        std::vector<uint8_t> bytes = glbBytes();
        std::string path = dir + "/" + name + ".glb";
        std::ofstream(path, std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        return path;
    }
};

// A flat quad in the XY plane from (x0, y0) to (x1, y1) at depth z: 4 vertices, 2 triangles.
inline void appendQuad(std::vector<glm::vec3>& positions, std::vector<uint32_t>& indices, glm::vec2 a,
                       glm::vec2 b, float z = 0.0f) {
    uint32_t base = static_cast<uint32_t>(positions.size());
    positions.insert(positions.end(), {{a.x, a.y, z}, {b.x, a.y, z}, {b.x, b.y, z}, {a.x, b.y, z}});
    indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// A closed square tube along +Y: `sides` corners around (x, z) of half-width r, from y0 to y1.
inline void appendTube(std::vector<glm::vec3>& positions, std::vector<uint32_t>& indices, glm::vec3 bottom,
                       float top, float r) {
    uint32_t base = static_cast<uint32_t>(positions.size());
    const glm::vec2 corners[4] = {{-r, -r}, {r, -r}, {r, r}, {-r, r}};
    for (float y : {bottom.y, top})
        for (glm::vec2 c : corners) positions.push_back({bottom.x + c.x, y, bottom.z + c.y});
    for (uint32_t k = 0; k < 4; ++k) {
        uint32_t a = base + k, b = base + (k + 1) % 4;
        indices.insert(indices.end(), {a, b, b + 4, a, b + 4, a + 4});
    }
    indices.insert(indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    indices.insert(indices.end(), {base + 4, base + 5, base + 6, base + 4, base + 6, base + 7});
}

}  // namespace frond::test
