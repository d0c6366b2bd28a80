// From a glTF file to SourceParts: tinygltf parses, then this file walks the scene, applies node
// transforms, reads every triangle primitive through the checked accessors of accessor.cpp and
// keeps only the vertices each primitive's triangles use (exporters often share one vertex
// buffer among primitives). Every failure is an Error naming the file and the glTF field.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string_view>
#include <numeric>
#include <string>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <stb_image.h>

#include "engine/base/input_file.h"
#include "engine/model/accessor.h"
#include "engine/model/model_internal.h"

namespace frond {

namespace {

// tinygltf's messages span lines; frond's errors are one line.
std::string oneLine(const std::string& text) {
    std::string out;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(start, end - start);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (!line.empty()) out += (out.empty() ? "" : "; ") + line;
        start = end + 1;
    }
    return out;
}

void appendLines(std::vector<std::string>& lines, const std::string& text) {
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        if (end > start) lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
}

std::string at(const char* array, size_t index) {
    return std::string(array) + "[" + std::to_string(index) + "]";
}

// What the loader's callbacks share: the model's folder and limits, and the first refusal, which
// becomes the load's error whatever tinygltf makes of the callback's answer.
struct LoadContext {
    std::string folder;              // the model file's folder, as tinygltf joins URIs to it
    std::filesystem::path realFolder;  // the same, canonical
    uint64_t maxFileBytes = 0;
    uint32_t maxTextureSize = 0;
    std::string refusal;
    void refuse(std::string why) {
        if (refusal.empty()) refusal = std::move(why);
    }
};

// A URI in a message: short, one line.
std::string shownUri(const std::string& uri) { return "URI \"" + shownPrefix(uri, 60) + "\""; }

// Why `uri` (percent-decoded, as tinygltf hands it over) does not name a file inside the model's
// folder, or fine when it does: no scheme (data: never reaches here), not absolute, no `..`
// climbing above the folder, and no symlink on the way that leads out of it.
Status insideFolder(const LoadContext& ctx, const std::string& uri) {
    const std::string rule = " (a model reads only files inside its folder, and data: URIs)";
    size_t colon = uri.find(':');
    if (colon != std::string::npos && colon > 0 && std::isalpha(static_cast<unsigned char>(uri[0])) &&
        std::all_of(uri.begin(), uri.begin() + std::ptrdiff_t(colon), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
        }))
        return Error{shownUri(uri) + " names a scheme other than data:" + rule};
    if (!uri.empty() && uri[0] == '/') return Error{shownUri(uri) + " is an absolute path" + rule};
    int depth = 0;
    for (size_t start = 0; start <= uri.size();) {
        size_t end = std::min(uri.find('/', start), uri.size());
        std::string_view segment(uri.data() + start, end - start);
        if (segment == "..") {
            if (--depth < 0) return Error{shownUri(uri) + " climbs out of the model's folder" + rule};
        } else if (!segment.empty() && segment != ".") {
            ++depth;
        }
        start = end + 1;
    }
    std::error_code ec;
    std::filesystem::path real = std::filesystem::weakly_canonical(ctx.realFolder / uri, ec);
    if (ec) return {};  // left to the read, which names the reason
    if (std::mismatch(ctx.realFolder.begin(), ctx.realFolder.end(), real.begin(), real.end()).first !=
        ctx.realFolder.end())
        return Error{shownUri(uri) + " leads out of the model's folder through a symbolic link" + rule};
    return {};
}

// tinygltf's file system: every path it asks for is its base directory (the model's folder)
// joined to a decoded URI, then "." joined to it; only the first is answered, and only inside
// the folder. Nothing outside it is opened, and nothing is ever written.
bool fileExists(const std::string& path, void* user) {
    LoadContext& ctx = *static_cast<LoadContext*>(user);
    const std::string prefix = ctx.folder.back() == '/' ? ctx.folder : ctx.folder + "/";
    if (path.size() <= prefix.size() || path.compare(0, prefix.size(), prefix) != 0) return false;
    if (Status inside = insideFolder(ctx, path.substr(prefix.size())); !inside) {
        ctx.refuse(inside.error());
        return false;
    }
    std::error_code ec;
    return std::filesystem::exists(path, ec);
}

std::string expandFilePath(const std::string& path, void*) { return path; }

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    LoadContext& ctx = *static_cast<LoadContext*>(user);
    Result<std::string> bytes = readInputFile(path, ctx.maxFileBytes, "a file the model names");
    if (!bytes) {
        ctx.refuse(bytes.error());
        if (err) *err = bytes.error();
        return false;
    }
    out->assign(bytes->begin(), bytes->end());
    return true;
}

bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "frond's model reader writes nothing";
    return false;
}

// tinygltf's image callback: frond decodes every image to RGBA8 itself so that an oversized
// image is refused from its header before any pixel memory is allocated. An image that cannot
// be decoded leaves the model loadable, drawn untextured, with a warning.
bool decodeImage(tinygltf::Image* image, const int index, std::string*, std::string* warn, int, int,
                 const unsigned char* bytes, int size, void* user) {
    LoadContext& ctx = *static_cast<LoadContext*>(user);
    std::string name = at("images", static_cast<size_t>(index));
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes, size, &w, &h, &channels)) {
        if (warn) *warn += name + ": cannot decode (" + stbi_failure_reason() + "), drawn untextured\n";
        return true;
    }
    if (w <= 0 || h <= 0 || static_cast<uint32_t>(w) > ctx.maxTextureSize ||
        static_cast<uint32_t>(h) > ctx.maxTextureSize) {
        ctx.refuse(name + ": " + std::to_string(w) + "x" + std::to_string(h) + " is larger than the limit of " +
                   std::to_string(ctx.maxTextureSize) + " pixels a side");
        return false;
    }
    stbi_uc* pixels = stbi_load_from_memory(bytes, size, &w, &h, &channels, 4);
    if (!pixels) {
        if (warn) *warn += name + ": cannot decode (" + stbi_failure_reason() + "), drawn untextured\n";
        return true;
    }
    image->width = w;
    image->height = h;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.assign(pixels, pixels + static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
    stbi_image_free(pixels);
    return true;
}

uint32_t readLe32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// Checks what tinygltf would otherwise report vaguely, or not at all: a .glb's header (its
// version, lengths and first chunk); and finds the JSON text, which `json` is set to.
Status checkContainer(const std::string& path, const std::string& bytes, bool& binary,
                      std::string_view& json) {
    const auto* header = reinterpret_cast<const unsigned char*>(bytes.data());
    const size_t size = bytes.size();
    binary = size >= 4 && std::memcmp(header, "glTF", 4) == 0;
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".glb" && !binary) return Error{path + ": not a binary glTF: it does not start with \"glTF\""};
    json = bytes;
    if (!binary) return {};
    constexpr size_t kHeader = 20;
    if (size < kHeader)
        return Error{path + ": truncated: " + std::to_string(size) + " bytes, shorter than a .glb header"};
    if (readLe32(header + 4) != 2)
        return Error{path + ": GLB container version " + std::to_string(readLe32(header + 4)) +
                     ", frond reads only version 2"};
    if (readLe32(header + 8) > size)
        return Error{path + ": truncated: its header says " + std::to_string(readLe32(header + 8)) +
                     " bytes, the file has " + std::to_string(size)};
    if (uint64_t(kHeader) + readLe32(header + 12) > size)
        return Error{path + ": JSON chunk of " + std::to_string(readLe32(header + 12)) +
                     " bytes runs past the end of the file (" + std::to_string(size) + " bytes)"};
    if (readLe32(header + 16) != 0x4E4F534Au)
        return Error{path + ": the first chunk is not JSON (chunk type " + std::to_string(readLe32(header + 16)) + ")"};
    json = std::string_view(bytes).substr(kHeader, readLe32(header + 12));
    return {};
}

Result<tinygltf::Model> parseFile(const std::string& path, const ModelOptions& options,
                                  std::vector<std::string>& warnings) {
    Result<std::string> bytes = readInputFile(path, options.maxFileBytes, "model");
    if (!bytes) return Error{bytes.error()};
    bool binary = false;
    std::string_view json;
    Status checked = checkContainer(path, *bytes, binary, json);
    if (!checked) return Error{checked.error()};
    // tinygltf parses extras recursively: the depth is bounded before it sees the text.
    if (std::optional<size_t> deep = findTooDeep(json))
        return Error{path + ": " + tooDeepMessage(*deep + size_t(json.data() - bytes->data()))};
    if (Status schema = checkGltfSchema(json); !schema) return Error{path + ": " + schema.error()};
    LoadContext ctx;
    ctx.folder = std::filesystem::path(path).parent_path().string();
    if (ctx.folder.empty()) ctx.folder = ".";
    std::error_code ec;
    ctx.realFolder = std::filesystem::weakly_canonical(ctx.folder, ec);
    if (ec) return Error{path + ": cannot resolve its folder: " + ec.message()};
    ctx.maxFileBytes = options.maxFileBytes;
    ctx.maxTextureSize = options.maxTextureSize;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(decodeImage, &ctx);
    loader.SetFsCallbacks({fileExists, expandFilePath, readWholeFile, writeWholeFile, &ctx});
    tinygltf::Model gltf;
    std::string err, warn;
    const auto* data = reinterpret_cast<const unsigned char*>(bytes->data());
    bool ok = binary ? loader.LoadBinaryFromMemory(&gltf, &err, &warn, data, static_cast<unsigned>(bytes->size()),
                                                   ctx.folder)
                     : loader.LoadASCIIFromString(&gltf, &err, &warn, bytes->data(),
                                                  static_cast<unsigned>(bytes->size()), ctx.folder);
    if (!ctx.refusal.empty()) return Error{path + ": " + ctx.refusal};
    if (!ok) return Error{path + ": " + (err.empty() ? std::string("cannot parse as glTF") : oneLine(err))};
    appendLines(warnings, warn);
    for (const std::string& ext : gltf.extensionsRequired)
        if (ext != "KHR_materials_unlit")
            return Error{path + ": extensionsRequired lists " + ext + ", which frond cannot read"};
    return gltf;
}

// ---- extras ----

Result<std::optional<PartKind>> frondExtras(const std::string& path, const tinygltf::Value& extras,
                                            const std::string& where) {
    if (!extras.IsObject() || !extras.Has("frond")) return std::optional<PartKind>{};
    const tinygltf::Value& frond = extras.Get("frond");
    std::string field = where + ".extras.frond";
    if (!frond.IsObject()) return Error{path + ": " + field + " is not an object"};
    for (const std::string& key : frond.Keys())
        if (key != "part")
            return Error{path + ": " + field + "." + key + " is not a known key (only \"part\")"};
    if (!frond.Has("part")) return Error{path + ": " + field + " has no \"part\""};
    const tinygltf::Value& part = frond.Get("part");
    std::string value = part.IsString() ? part.Get<std::string>() : std::string();
    if (value == "stem") return std::optional<PartKind>{PartKind::Stem};
    if (value == "leaf") return std::optional<PartKind>{PartKind::Leaf};
    if (value == "static") return std::optional<PartKind>{PartKind::Static};
    return Error{path + ": " + field + ".part must be \"stem\", \"leaf\" or \"static\"" +
                 (part.IsString() ? ", not \"" + value + "\"" : "")};
}

// Primitive, then material, then mesh, then node: the most specific statement wins.
Status applyExtras(const std::string& path, const tinygltf::Model& gltf, SourcePart& part,
                   int material) {
    const tinygltf::Mesh& mesh = gltf.meshes[part.mesh];
    std::vector<std::pair<const tinygltf::Value*, std::string>> places = {
        {&mesh.primitives[part.primitive].extras,
         at("meshes", part.mesh) + "." + at("primitives", part.primitive)}};
    if (material >= 0)
        places.push_back({&gltf.materials[static_cast<size_t>(material)].extras,
                          at("materials", static_cast<size_t>(material))});
    places.push_back({&mesh.extras, at("meshes", part.mesh)});
    places.push_back({&gltf.nodes[part.node].extras, at("nodes", part.node)});
    for (const auto& [value, where] : places) {
        Result<std::optional<PartKind>> kind = frondExtras(path, *value, where);
        if (!kind) return Error{kind.error()};
        if (*kind && !part.extrasKind) {
            part.extrasKind = *kind;
            part.extrasWhere = where + ".extras.frond.part";
        }
    }
    return {};
}

// ---- materials ----

struct MaterialUse {
    int texCoord = 0;      // TEXCOORD_n of the base colour texture
    bool textured = false;  // it has a base colour texture
};

Status readMaterials(const std::string& path, const tinygltf::Model& gltf, SourceModel& out,
                     std::vector<MaterialUse>& uses) {
    for (const tinygltf::Image& image : gltf.images) {
        ModelImage m;
        bool decoded = image.component == 4 && image.bits == 8 && image.width > 0 && image.height > 0 &&
                       image.image.size() == size_t(image.width) * size_t(image.height) * 4;
        if (decoded) {
            m.width = static_cast<uint32_t>(image.width);
            m.height = static_cast<uint32_t>(image.height);
            m.rgba = image.image;
        }
        out.images.push_back(std::move(m));
    }
    for (size_t i = 0; i < gltf.materials.size(); ++i) {
        const tinygltf::Material& src = gltf.materials[i];
        std::string where = at("materials", i);
        ModelMaterial m;
        m.name = src.name;
        const std::vector<double>& f = src.pbrMetallicRoughness.baseColorFactor;
        if (f.size() != 4 || !std::all_of(f.begin(), f.end(), [](double v) { return std::isfinite(v); }))
            return Error{path + ": " + where +
                         ".pbrMetallicRoughness.baseColorFactor must be 4 finite numbers"};
        m.baseColorFactor = glm::vec4(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
        MaterialUse use;
        int texture = src.pbrMetallicRoughness.baseColorTexture.index;
        if (texture >= static_cast<int>(gltf.textures.size()))
            return Error{path + ": " + where + ".pbrMetallicRoughness.baseColorTexture.index " +
                         std::to_string(texture) + " is not below the " +
                         std::to_string(gltf.textures.size()) + " textures"};
        if (texture >= 0) {
            int source = gltf.textures[static_cast<size_t>(texture)].source;
            if (source >= static_cast<int>(out.images.size()))
                return Error{path + ": " + at("textures", size_t(texture)) + ".source " +
                             std::to_string(source) + " is not below the " +
                             std::to_string(out.images.size()) + " images"};
            if (source >= 0 && !out.images[static_cast<size_t>(source)].rgba.empty())
                m.baseColorImage = source;
            else
                out.warnings.push_back(
                    where + ": base colour texture has no image that could be read, drawn untextured");
            use.texCoord = src.pbrMetallicRoughness.baseColorTexture.texCoord;
            use.textured = m.baseColorImage >= 0;  // an image drawn: its TEXCOORD_n must exist
            if (use.texCoord < 0)
                return Error{path + ": " + where + ".pbrMetallicRoughness.baseColorTexture.texCoord is " +
                             std::to_string(use.texCoord) + ", not a TEXCOORD set"};
        }
        if (src.alphaMode == "MASK")
            m.alphaMode = AlphaMode::Mask;
        else if (src.alphaMode == "BLEND")
            m.alphaMode = AlphaMode::Blend;
        else if (src.alphaMode != "OPAQUE")
            return Error{path + ": " + where + ".alphaMode must be OPAQUE, MASK or BLEND, not \"" +
                         src.alphaMode + "\""};
        m.alphaCutoff = static_cast<float>(src.alphaCutoff);
        m.doubleSided = src.doubleSided;
        m.unlit = src.extensions.count("KHR_materials_unlit") > 0;
        out.materials.push_back(std::move(m));
        uses.push_back(use);
    }
    return {};
}

// ---- scene ----

struct DrawnNode {
    uint32_t node = 0;
    glm::mat4 world{1.0f};
};

Result<glm::mat4> localMatrix(const std::string& path, const tinygltf::Node& node, size_t index) {
    std::string where = path + ": " + at("nodes", index);
    auto finite = [](const std::vector<double>& v) {
        return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16 || !finite(node.matrix))
            return Error{where + ".matrix must be 16 finite numbers"};
        glm::mat4 m;
        for (int i = 0; i < 16; ++i)
            glm::value_ptr(m)[i] = static_cast<float>(node.matrix[static_cast<size_t>(i)]);
        return m;  // column-major in both glTF and GLM
    }
    const auto& t = node.translation;
    const auto& r = node.rotation;
    const auto& s = node.scale;
    if ((!t.empty() && (t.size() != 3 || !finite(t))))
        return Error{where + ".translation must be 3 finite numbers"};
    if ((!r.empty() && (r.size() != 4 || !finite(r))))
        return Error{where + ".rotation must be 4 finite numbers"};
    if ((!s.empty() && (s.size() != 3 || !finite(s))))
        return Error{where + ".scale must be 3 finite numbers"};
    glm::mat4 m(1.0f);
    if (!t.empty()) m = glm::translate(m, glm::vec3(float(t[0]), float(t[1]), float(t[2])));
    if (!r.empty()) {  // glTF stores x, y, z, w
        glm::quat q{static_cast<float>(r[3]), static_cast<float>(r[0]), static_cast<float>(r[1]),
                    static_cast<float>(r[2])};
        if (glm::length(q) > 0.0f) m *= glm::mat4_cast(glm::normalize(q));
    }
    if (!s.empty()) m = glm::scale(m, glm::vec3(float(s[0]), float(s[1]), float(s[2])));
    return m;
}

// Each node's parent, or -1. glTF's nodes form a forest: a node that is its own child, a node
// with two parents and a cycle are refused, each naming a node.
Result<std::vector<int>> nodeParents(const std::string& path, const tinygltf::Model& gltf) {
    const size_t n = gltf.nodes.size();
    std::vector<int> parent(n, -1);
    for (size_t i = 0; i < n; ++i)
        for (size_t c = 0; c < gltf.nodes[i].children.size(); ++c) {
            const int child = gltf.nodes[i].children[c];
            const std::string field = path + ": " + at("nodes", i) + "." + at("children", c) + " is " +
                                      std::to_string(child);
            if (child < 0 || static_cast<size_t>(child) >= n)
                return Error{field + ", but there are " + std::to_string(n) + " nodes"};
            if (static_cast<size_t>(child) == i) return Error{field + ": the node is its own child"};
            int& p = parent[static_cast<size_t>(child)];
            if (p >= 0)
                return Error{field + ", which is already a child of " + at("nodes", size_t(p)) +
                             " (a node has at most one parent)"};
            p = static_cast<int>(i);
        }
    // With one parent each, a cycle is a walk up that meets itself; each node is walked once.
    std::vector<uint8_t> state(n, 0);  // 0 unseen, 1 on the current walk, 2 leads to a root
    for (size_t i = 0; i < n; ++i) {
        size_t k = i;
        while (state[k] == 0) {
            state[k] = 1;
            if (parent[k] < 0) break;
            k = static_cast<size_t>(parent[k]);
        }
        if (state[k] == 1 && parent[k] >= 0)
            return Error{path + ": " + at("nodes", k) + " is its own ancestor (its children lead back to it)"};
        for (k = i; state[k] == 1; k = static_cast<size_t>(parent[k])) {
            state[k] = 2;
            if (parent[k] < 0) break;
        }
    }
    return parent;
}

// Each node reachable from the scene once, parents before children, with its world transform
// taken along its parent chain. A scene that lists a node which is also another node's child
// (SCENE_NON_ROOT_NODE) reaches that node twice: it is drawn once. Linear in the nodes, however
// deep their chains.
Result<std::vector<DrawnNode>> drawnNodes(const std::string& path, const tinygltf::Model& gltf) {
    const size_t n = gltf.nodes.size();
    Result<std::vector<int>> parents = nodeParents(path, gltf);
    if (!parents) return Error{parents.error()};
    const std::vector<int>& parent = *parents;
    if (gltf.defaultScene >= 0 && size_t(gltf.defaultScene) >= gltf.scenes.size())
        return Error{path + ": scene is " + std::to_string(gltf.defaultScene) + ", but there are " +
                     std::to_string(gltf.scenes.size()) + " scenes"};
    std::vector<int> roots;
    if (!gltf.scenes.empty()) {
        const size_t scene = gltf.defaultScene >= 0 ? size_t(gltf.defaultScene) : 0;
        for (size_t k = 0; k < gltf.scenes[scene].nodes.size(); ++k) {
            int node = gltf.scenes[scene].nodes[k];
            if (node < 0 || static_cast<size_t>(node) >= n)
                return Error{path + ": " + at("scenes", scene) + "." + at("nodes", k) + " is " +
                             std::to_string(node) + ", but there are " + std::to_string(n) + " nodes"};
            roots.push_back(node);
        }
    } else {
        for (size_t i = 0; i < n; ++i)
            if (parent[i] < 0) roots.push_back(static_cast<int>(i));
    }
    // World transforms of every node, from each true root down (every node has one).
    std::vector<glm::mat4> world(n);
    std::vector<int> stack;
    for (size_t i = 0; i < n; ++i) {
        Result<glm::mat4> m = localMatrix(path, gltf.nodes[i], i);
        if (!m) return Error{m.error()};
        world[i] = *m;
        if (parent[i] < 0) stack.push_back(static_cast<int>(i));
    }
    while (!stack.empty()) {
        const size_t node = static_cast<size_t>(stack.back());
        stack.pop_back();
        for (int c : gltf.nodes[node].children) {
            world[static_cast<size_t>(c)] = world[node] * world[static_cast<size_t>(c)];
            stack.push_back(c);
        }
    }
    std::vector<DrawnNode> drawn;
    std::vector<bool> visited(n, false);
    stack.assign(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
        size_t node = static_cast<size_t>(stack.back());
        stack.pop_back();
        if (visited[node]) continue;
        visited[node] = true;
        drawn.push_back(DrawnNode{static_cast<uint32_t>(node), world[node]});
        const std::vector<int>& children = gltf.nodes[node].children;
        for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back(*c);
    }
    return drawn;
}

bool isTriangleMode(int mode) {
    return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
           mode == TINYGLTF_MODE_TRIANGLE_FAN || mode == -1;
}

// Refuses a model above the limits from the declared counts, before anything is read.
Status checkLimits(const std::string& path, const tinygltf::Model& gltf,
                   const std::vector<DrawnNode>& drawn, const ModelOptions& options) {
    uint64_t vertices = 0, indices = 0;
    for (const DrawnNode& d : drawn) {
        int mesh = gltf.nodes[d.node].mesh;
        if (mesh < 0 || static_cast<size_t>(mesh) >= gltf.meshes.size()) continue;
        for (const tinygltf::Primitive& prim : gltf.meshes[static_cast<size_t>(mesh)].primitives) {
            if (!isTriangleMode(prim.mode)) continue;
            auto position = prim.attributes.find("POSITION");
            uint64_t count = position == prim.attributes.end() ? 0 : accessorCount(gltf, position->second);
            vertices += count;
            indices += prim.indices >= 0 ? accessorCount(gltf, prim.indices) : count;
        }
    }
    if (vertices > options.maxVertices)
        return Error{path + ": " + std::to_string(vertices) + " vertices, more than the limit of " +
                     std::to_string(options.maxVertices)};
    if (indices > options.maxIndices)
        return Error{path + ": " + std::to_string(indices) + " indices, more than the limit of " +
                     std::to_string(options.maxIndices)};
    return {};
}

// ---- primitives ----

// glTF 2.0 section 3.7.2.1: strips alternate winding, fans pivot on the first vertex.
std::vector<uint32_t> triangleList(int mode, const std::vector<uint32_t>& in) {
    if (mode == TINYGLTF_MODE_TRIANGLES || mode == -1) {
        std::vector<uint32_t> out(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(in.size() / 3 * 3));
        return out;
    }
    std::vector<uint32_t> out;
    for (size_t i = 0; i + 2 < in.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN)
            out.insert(out.end(), {in[i + 1], in[i + 2], in[0]});
        else if (i % 2 == 0)
            out.insert(out.end(), {in[i], in[i + 1], in[i + 2]});
        else
            out.insert(out.end(), {in[i], in[i + 2], in[i + 1]});
    }
    return out;
}

std::vector<glm::vec3> smoothNormals(const std::vector<glm::vec3>& positions,
                                     const std::vector<uint32_t>& indices) {
    std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        glm::vec3 a = positions[indices[t]], b = positions[indices[t + 1]], c = positions[indices[t + 2]];
        glm::vec3 n = glm::cross(b - a, c - a);  // length is twice the area: area-weighted
        for (size_t k = 0; k < 3; ++k) normals[indices[t + k]] += n;
    }
    for (glm::vec3& n : normals) {
        float len = glm::length(n);
        n = len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0, 1, 0);
    }
    return normals;
}

struct PrimitiveContext {
    const std::string& path;
    const tinygltf::Model& gltf;
    const std::vector<MaterialUse>& uses;
    SourceModel& out;
    int defaultMaterial = -1;
};

struct RawAttributes {
    FloatArray positions, normals, uvs, colors;
    std::vector<uint32_t> triangles;  // indices into the primitive's vertices
};

Result<RawAttributes> readAttributes(PrimitiveContext& ctx, const tinygltf::Primitive& prim,
                                     const std::string& where, int texCoord, bool textured) {
    RawAttributes raw;
    auto attribute = [&](const char* name) {
        auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -2 : it->second;
    };
    int position = attribute("POSITION");
    if (position == -2) return Error{ctx.path + ": " + where + " has no POSITION attribute"};
    std::string usage = std::string("POSITION of ") + where;
    Result<FloatArray> p = readFloatAccessor(ctx.path, ctx.gltf, position,
                                             {usage, {TINYGLTF_TYPE_VEC3}, {TINYGLTF_COMPONENT_TYPE_FLOAT}});
    if (!p) return Error{p.error()};
    for (size_t i = 0; i < p->values.size(); ++i)
        if (!std::isfinite(p->values[i]))
            return Error{ctx.path + ": accessors[" + std::to_string(position) + "] (" + usage + "): vertex " +
                         std::to_string(i / 3) + " is not finite (" + std::to_string(p->values[i]) + ")"};
    raw.positions = std::move(*p);
    size_t count = raw.positions.count;
    std::vector<uint32_t> indices(count);
    std::iota(indices.begin(), indices.end(), 0u);
    if (prim.indices >= 0) {
        Result<std::vector<uint32_t>> read =
            readIndexAccessor(ctx.path, ctx.gltf, prim.indices, "indices of " + where);
        if (!read) return Error{read.error()};
        indices = std::move(*read);
        for (size_t i = 0; i < indices.size(); ++i)
            if (indices[i] >= count)
                return Error{ctx.path + ": accessors[" + std::to_string(prim.indices) + "] (indices of " +
                             where + "): index " + std::to_string(indices[i]) + " at " + std::to_string(i) +
                             " is out of range (" + std::to_string(count) + " vertices)"};
    }
    raw.triangles = triangleList(prim.mode, indices);
    const std::vector<int> normalized = {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
    struct Optional {
        const std::string name;
        std::vector<int> types, components;
        FloatArray* into;
    };
    Optional optional[] = {
        {"NORMAL", {TINYGLTF_TYPE_VEC3}, {TINYGLTF_COMPONENT_TYPE_FLOAT}, &raw.normals},
        {"TEXCOORD_" + std::to_string(texCoord), {TINYGLTF_TYPE_VEC2}, normalized, &raw.uvs},
        {"COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, normalized, &raw.colors}};
    if (textured && attribute(optional[1].name.c_str()) == -2)
        return Error{ctx.path + ": " + where + " has no " + optional[1].name + ", which " +
                     at("materials", size_t(prim.material)) +
                     ".pbrMetallicRoughness.baseColorTexture.texCoord names"};
    for (const Optional& o : optional) {
        int index = attribute(o.name.c_str());
        if (index == -2) continue;
        Result<FloatArray> a = readFloatAccessor(ctx.path, ctx.gltf, index,
                                                 {o.name + " of " + where, o.types, o.components, count});
        if (!a) return Error{a.error()};
        *o.into = std::move(*a);
    }
    return raw;
}

// The used vertices of a primitive, transformed to model space, as a SourcePart.
SourcePart makeSourcePart(const RawAttributes& raw, const glm::mat4& world, glm::vec4 baseColor) {
    SourcePart part;
    std::vector<uint32_t> remap(raw.positions.count, UINT32_MAX);
    std::vector<uint32_t> used;
    for (uint32_t v : raw.triangles) {
        if (remap[v] == UINT32_MAX) {
            remap[v] = static_cast<uint32_t>(used.size());
            used.push_back(v);
        }
        part.indices.push_back(remap[v]);
    }
    glm::mat3 normalMatrix = glm::inverseTranspose(glm::mat3(world));
    if (glm::determinant(glm::mat3(world)) < 0.0f)  // a mirroring transform turns faces inside out
        for (size_t t = 0; t + 2 < part.indices.size(); t += 3)
            std::swap(part.indices[t + 1], part.indices[t + 2]);
    auto vec = [](const FloatArray& a, uint32_t v, size_t k) {
        return a.values[v * size_t(a.components) + k];
    };
    for (uint32_t v : used) {
        glm::vec3 p(vec(raw.positions, v, 0), vec(raw.positions, v, 1), vec(raw.positions, v, 2));
        part.positions.push_back(glm::vec3(world * glm::vec4(p, 1.0f)));
        part.uvs.push_back(raw.uvs.count ? glm::vec2(vec(raw.uvs, v, 0), vec(raw.uvs, v, 1))
                                         : glm::vec2(0.0f));
        glm::vec4 c(1.0f);
        for (size_t k = 0; k < size_t(raw.colors.components); ++k) c[int(k)] = vec(raw.colors, v, k);
        part.colors.push_back(baseColor * c);
    }
    std::vector<glm::vec3> computed = smoothNormals(part.positions, part.indices);
    part.normals = computed;
    if (raw.normals.count)
        for (size_t i = 0; i < used.size(); ++i) {
            glm::vec3 n(vec(raw.normals, used[i], 0), vec(raw.normals, used[i], 1),
                        vec(raw.normals, used[i], 2));
            n = normalMatrix * n;
            float len = glm::length(n);
            if (len > 1e-12f && std::isfinite(len)) part.normals[i] = n / len;
        }
    return part;
}

int materialFor(PrimitiveContext& ctx, int material) {
    if (material >= 0 && static_cast<size_t>(material) < ctx.gltf.materials.size()) return material;
    if (ctx.defaultMaterial < 0) {
        ctx.defaultMaterial = static_cast<int>(ctx.out.materials.size());
        ctx.out.materials.push_back(ModelMaterial{.name = "(default)"});
    }
    return ctx.defaultMaterial;
}

Status readPrimitive(PrimitiveContext& ctx, const DrawnNode& drawn, uint32_t meshIndex, uint32_t p) {
    const tinygltf::Mesh& mesh = ctx.gltf.meshes[meshIndex];
    const tinygltf::Primitive& prim = mesh.primitives[p];
    std::string where = at("meshes", meshIndex) + "." + at("primitives", p);
    if (prim.mode < -1 || prim.mode > TINYGLTF_MODE_TRIANGLE_FAN)
        return Error{ctx.path + ": " + where + ".mode " + std::to_string(prim.mode) + " is not a glTF mode"};
    if (!isTriangleMode(prim.mode)) {
        ctx.out.warnings.push_back(where + ": points or lines (mode " + std::to_string(prim.mode) +
                                   ") are not drawn");
        return {};
    }
    if (prim.material >= static_cast<int>(ctx.gltf.materials.size()))
        return Error{ctx.path + ": " + where + ".material " + std::to_string(prim.material) +
                     " is not below the " + std::to_string(ctx.gltf.materials.size()) + " materials"};
    int material = materialFor(ctx, prim.material);
    const MaterialUse use = prim.material >= 0 ? ctx.uses[static_cast<size_t>(prim.material)] : MaterialUse{};
    Result<RawAttributes> raw = readAttributes(ctx, prim, where, use.texCoord, use.textured);
    if (!raw) return Error{raw.error()};
    if (raw->triangles.empty()) {
        ctx.out.warnings.push_back(where + ": no triangles");
        return {};
    }
    SourcePart part =
        makeSourcePart(*raw, drawn.world, ctx.out.materials[static_cast<size_t>(material)].baseColorFactor);
    for (const glm::vec3& v : part.positions)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            return Error{ctx.path + ": " + at("nodes", drawn.node) + " transforms POSITION of " + where +
                         " beyond float range"};
    const tinygltf::Node& node = ctx.gltf.nodes[drawn.node];
    part.node = drawn.node;
    part.mesh = meshIndex;
    part.primitive = p;
    part.material = material;
    part.nodeName = node.name;
    part.meshName = mesh.name;
    part.materialName = prim.material >= 0 ? ctx.gltf.materials[static_cast<size_t>(prim.material)].name : "";
    part.name = !node.name.empty() ? node.name : !mesh.name.empty() ? mesh.name : at("nodes", drawn.node);
    if (mesh.primitives.size() > 1)
        part.name += ":" + (part.materialName.empty() ? at("primitives", p) : part.materialName);
    Status extras = applyExtras(ctx.path, ctx.gltf, part, prim.material);
    if (!extras) return Error{extras.error()};
    ctx.out.parts.push_back(std::move(part));
    return {};
}

}  // namespace

Result<SourceModel> readGltf(const std::string& path, const ModelOptions& options) {
    SourceModel out;
    Result<tinygltf::Model> gltf = parseFile(path, options, out.warnings);
    if (!gltf) return Error{gltf.error()};
    std::vector<MaterialUse> uses;
    Status materials = readMaterials(path, *gltf, out, uses);
    if (!materials) return Error{materials.error()};
    Result<std::vector<DrawnNode>> drawn = drawnNodes(path, *gltf);
    if (!drawn) return Error{drawn.error()};
    Status limits = checkLimits(path, *gltf, *drawn, options);
    if (!limits) return Error{limits.error()};
    PrimitiveContext ctx{path, *gltf, uses, out};
    size_t primitives = 0;
    for (const DrawnNode& d : *drawn) {
        int mesh = gltf->nodes[d.node].mesh;
        if (mesh < 0) continue;
        if (static_cast<size_t>(mesh) >= gltf->meshes.size())
            return Error{path + ": " + at("nodes", d.node) + ".mesh " + std::to_string(mesh) +
                         " is not below the " + std::to_string(gltf->meshes.size()) + " meshes"};
        if (std::abs(glm::determinant(glm::mat3(d.world))) < 1e-30f) {
            out.warnings.push_back(at("nodes", d.node) + ": transform scales to nothing, not drawn");
            continue;
        }
        const tinygltf::Mesh& m = gltf->meshes[static_cast<size_t>(mesh)];
        for (size_t p = 0; p < m.primitives.size(); ++p, ++primitives) {
            Status read = readPrimitive(ctx, d, static_cast<uint32_t>(mesh), static_cast<uint32_t>(p));
            if (!read) return Error{read.error()};
        }
    }
    if (out.parts.empty())
        return Error{path + ": no triangles to draw (primitives in the scene: " + std::to_string(primitives) +
                     ", with triangles: 0)"};
    return out;
}

}  // namespace frond
