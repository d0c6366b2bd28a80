// The glTF fields tinygltf reports without saying where ("'count' property is not a positive
// integer") or passes over in silence (an attribute that is not an index is dropped, and the
// primitive is lost without a word): checked first, each error naming the JSON path and the
// value, as the glTF 2.0 schema states them. Only what tinygltf itself reads is checked, so a
// file tinygltf loads is not refused here for a field frond never looks at.
#include "engine/model/model_internal.h"

#include <initializer_list>

#include <nlohmann/json.hpp>

#include "engine/base/input_file.h"

namespace frond {

namespace {

using nlohmann::json;

// `v` for a message: its JSON, at most 40 characters.
std::string shown(const json& v) { return shownPrefix(v.dump(-1, ' ', false, json::error_handler_t::replace), 40); }

struct Schema {
    std::optional<std::string> error;

    bool fail(const std::string& where, const json& v, const char* expected) {
        if (!error) error = where + " is " + shown(v) + ", expected " + expected;
        return false;
    }

    // obj[key] when present must be an integer >= lo; `required` when it must be present.
    bool integer(const json& obj, const char* key, const std::string& where, long long lo, bool required = false) {
        const auto it = obj.find(key);
        if (it == obj.end()) {
            if (required && !error) error = where + "." + key + " is missing";
            return !required;
        }
        if (!it->is_number_integer() || it->get<long long>() < lo)
            return fail(where + "." + key, *it, lo == 0 ? "an index (an integer >= 0)" : "an integer >= 1");
        return true;
    }

    bool oneOf(const json& obj, const char* key, const std::string& where, std::initializer_list<long long> ints,
               const char* expected) {
        const auto it = obj.find(key);
        if (it == obj.end()) return true;
        if (it->is_number_integer())
            for (long long i : ints)
                if (it->get<long long>() == i) return true;
        return fail(where + "." + key, *it, expected);
    }

    // The array doc[key], each element an object, given to `each(element, "key[i]")`.
    template <class Each>
    bool objects(const json& doc, const char* key, Each each) {
        const auto it = doc.find(key);
        if (it == doc.end()) return true;
        if (!it->is_array()) return fail(key, *it, "an array");
        for (size_t i = 0; i < it->size(); ++i) {
            const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
            if (!(*it)[i].is_object()) return fail(where, (*it)[i], "an object");
            if (!each((*it)[i], where)) return false;
        }
        return true;
    }

    bool indexArray(const json& obj, const char* key, const std::string& where) {
        const auto it = obj.find(key);
        if (it == obj.end()) return true;
        if (!it->is_array()) return fail(where + "." + key, *it, "an array of indices");
        for (size_t i = 0; i < it->size(); ++i)
            if (!(*it)[i].is_number_integer() || (*it)[i].get<long long>() < 0)
                return fail(where + "." + key + "[" + std::to_string(i) + "]", (*it)[i], "an index (an integer >= 0)");
        return true;
    }

    bool accessor(const json& a, const std::string& where) {
        if (!integer(a, "bufferView", where, 0) || !integer(a, "byteOffset", where, 0) ||
            !integer(a, "count", where, 1, true) ||
            !oneOf(a, "componentType", where, {5120, 5121, 5122, 5123, 5125, 5126},
                   "a component type (5120 to 5123, 5125 or 5126)"))
            return false;
        if (!a.contains("componentType")) return integer(a, "componentType", where, 0, true);
        const auto type = a.find("type");
        if (type == a.end()) return integer(a, "type", where, 0, true);
        for (const char* t : {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"})
            if (*type == t) return true;
        return fail(where + ".type", *type, "\"SCALAR\", \"VEC2\", \"VEC3\", \"VEC4\", \"MAT2\", \"MAT3\" or \"MAT4\"");
    }

    bool bufferView(const json& v, const std::string& where) {
        if (!integer(v, "buffer", where, 0, true) || !integer(v, "byteOffset", where, 0) ||
            !integer(v, "byteLength", where, 1, true))
            return false;
        const auto stride = v.find("byteStride");
        if (stride != v.end() && (!stride->is_number_integer() || stride->get<long long>() < 4 ||
                                  stride->get<long long>() > 252 || stride->get<long long>() % 4 != 0))
            return fail(where + ".byteStride", *stride, "a multiple of 4 from 4 to 252");
        return true;
    }

    bool buffer(const json& b, const std::string& where) {
        if (!integer(b, "byteLength", where, 1, true)) return false;
        const auto uri = b.find("uri");
        return uri == b.end() || uri->is_string() || fail(where + ".uri", *uri, "a string");
    }

    bool primitive(const json& p, const std::string& where) {
        const auto attributes = p.find("attributes");
        if (attributes == p.end()) return integer(p, "attributes", where, 0, true);
        if (!attributes->is_object()) return fail(where + ".attributes", *attributes, "an object of accessor indices");
        for (auto it = attributes->begin(); it != attributes->end(); ++it)
            if (!it->is_number_integer() || it->get<long long>() < 0)
                return fail(where + ".attributes." + shownPrefix(it.key(), 40), *it, "an accessor index (an integer >= 0)");
        return integer(p, "indices", where, 0) && integer(p, "material", where, 0) &&
               oneOf(p, "mode", where, {0, 1, 2, 3, 4, 5, 6}, "a mode from 0 to 6");
    }

    bool mesh(const json& m, const std::string& where) {
        const auto primitives = m.find("primitives");
        if (primitives == m.end()) return integer(m, "primitives", where, 0, true);
        if (!primitives->is_array() || primitives->empty())
            return fail(where + ".primitives", *primitives, "a non-empty array of primitives");
        for (size_t i = 0; i < primitives->size(); ++i) {
            const std::string at = where + ".primitives[" + std::to_string(i) + "]";
            if (!(*primitives)[i].is_object()) return fail(at, (*primitives)[i], "an object");
            if (!primitive((*primitives)[i], at)) return false;
        }
        return true;
    }

    bool node(const json& n, const std::string& where) {
        return integer(n, "mesh", where, 0) && integer(n, "skin", where, 0) && integer(n, "camera", where, 0) &&
               indexArray(n, "children", where);
    }
};

}  // namespace

Status checkGltfSchema(std::string_view text) {
    const json doc = json::parse(text.begin(), text.end(), nullptr, false);
    if (doc.is_discarded()) return {};  // malformed: tinygltf's parse says where
    Schema s;
    if (!doc.is_object()) return Error{"the glTF JSON is " + shown(doc) + ", expected an object"};
    const auto asset = doc.find("asset");
    if (asset == doc.end()) return Error{"asset is missing (every glTF has \"asset\": {\"version\": \"2.0\"})"};
    if (!asset->is_object()) return Error{"asset is " + shown(*asset) + ", expected an object"};
    const auto version = asset->find("version");
    if (version == asset->end() || !version->is_string())
        return Error{"asset.version is " + (version == asset->end() ? std::string("missing") : shown(*version)) +
                     ", expected a string such as \"2.0\""};
    const bool ok =
        s.integer(doc, "scene", "$", 0) &&
        s.objects(doc, "accessors", [&](const json& a, const std::string& w) { return s.accessor(a, w); }) &&
        s.objects(doc, "bufferViews", [&](const json& v, const std::string& w) { return s.bufferView(v, w); }) &&
        s.objects(doc, "buffers", [&](const json& b, const std::string& w) { return s.buffer(b, w); }) &&
        s.objects(doc, "meshes", [&](const json& m, const std::string& w) { return s.mesh(m, w); }) &&
        s.objects(doc, "nodes", [&](const json& n, const std::string& w) { return s.node(n, w); }) &&
        s.objects(doc, "scenes", [&](const json& sc, const std::string& w) { return s.indexArray(sc, "nodes", w); }) &&
        s.objects(doc, "textures", [&](const json& t, const std::string& w) {
            return s.integer(t, "source", w, 0) && s.integer(t, "sampler", w, 0);
        });
    if (ok || !s.error) return {};
    if (s.error->rfind("$.", 0) == 0) return Error{s.error->substr(2)};
    return Error{*s.error};
}

}  // namespace frond
