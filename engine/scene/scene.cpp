#include "engine/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/base/input_file.h"

namespace frond {

using nlohmann::json;

namespace {

// How much of a value or key a message shows: a wrong-typed 20 MB array is one short line.
constexpr size_t kShownChars = 48;

// `text` cut to kShownChars; a key may hold a newline, shown as '?'.
std::string cut(const std::string& text) { return shownPrefix(text, kShownChars); }

// Appends `v` as JSON (dump()'s compact form) until `out` is longer than the shown prefix, so
// that no more of a large value is ever serialised. The depth is bounded by kMaxJsonDepth.
void appendBrief(const json& v, std::string& out) {
    if (out.size() > kShownChars) return;
    if (v.is_array() || v.is_object()) {
        out += v.is_array() ? '[' : '{';
        bool first = true;
        for (auto it = v.begin(); it != v.end() && out.size() <= kShownChars; ++it, first = false) {
            if (!first) out += ',';
            if (v.is_object()) out += json(cut(it.key())).dump(-1, ' ', false, json::error_handler_t::replace) + ":";
            appendBrief(*it, out);
        }
        if (out.size() <= kShownChars) out += v.is_array() ? ']' : '}';
    } else if (v.is_string()) {
        out += json(cut(v.get_ref<const std::string&>())).dump(-1, ' ', false, json::error_handler_t::replace);
    } else {
        out += v.dump();
    }
}

// `v` for a message: its JSON, cut to a short prefix.
std::string brief(const json& v) {
    std::string out;
    appendBrief(v, out);
    return cut(out);
}

// Reads fields of one JSON document, remembering the first error with its JSON path.
struct Reader {
    std::string file;
    std::string error;

    bool fail(const std::string& path, const std::string& what) {
        if (error.empty()) error = file + ": " + path + ": " + what;
        return false;
    }

    // `j` must be an object whose keys are all in `keys`.
    bool object(const json& j, const std::string& path, std::initializer_list<const char*> keys) {
        if (!j.is_object()) return fail(path, "expected an object, got " + brief(j));
        for (auto it = j.begin(); it != j.end(); ++it) {
            bool known = false;
            for (const char* k : keys) known = known || it.key() == k;
            if (!known) {
                std::string list;
                for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
                return fail(path + "." + cut(it.key()), "unknown key (expected one of: " + list + ")");
            }
        }
        return true;
    }

    bool number(const json& j, const char* key, const std::string& path, float& out, double lo,
                double hi) {
        if (!j.contains(key)) return true;
        const json& v = j[key];
        const std::string where = path + "." + key;
        if (!v.is_number()) return fail(where, "expected a number, got " + brief(v));
        const double d = v.get<double>();
        if (!std::isfinite(d) || d < lo || d > hi)
            return fail(where, "expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got " + brief(v));
        out = float(d);
        return true;
    }

    bool integer(const json& j, const char* key, const std::string& path, int& out, int lo, int hi) {
        if (!j.contains(key)) return true;
        const json& v = j[key];
        const std::string where = path + "." + key;
        if (!v.is_number_integer()) return fail(where, "expected an integer, got " + brief(v));
        const long long i = v.get<long long>();
        if (i < lo || i > hi)
            return fail(where, "expected an integer in [" + std::to_string(lo) + ", " +
                                   std::to_string(hi) + "], got " + brief(v));
        out = int(i);
        return true;
    }

    bool boolean(const json& j, const char* key, const std::string& path, bool& out) {
        if (!j.contains(key)) return true;
        if (!j[key].is_boolean())
            return fail(path + "." + key, "expected true or false, got " + brief(j[key]));
        out = j[key].get<bool>();
        return true;
    }

    // [x, y, z], each finite and within [lo, hi].
    bool vec3(const json& j, const char* key, const std::string& path, glm::vec3& out, double lo,
              double hi) {
        if (!j.contains(key)) return true;
        const json& v = j[key];
        const std::string where = path + "." + key;
        if (!v.is_array() || v.size() != 3)
            return fail(where, "expected [x, y, z], got " + brief(v));
        for (int i = 0; i < 3; ++i) {
            if (!v[size_t(i)].is_number() || !std::isfinite(v[size_t(i)].get<double>()) ||
                v[size_t(i)].get<double>() < lo || v[size_t(i)].get<double>() > hi)
                return fail(where + "[" + std::to_string(i) + "]",
                            "expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got " +
                                brief(v[size_t(i)]));
            out[i] = v[size_t(i)].get<float>();
        }
        return true;
    }

    static std::string fmt(double d) {
        std::ostringstream s;
        s << d;
        return s.str();
    }
};

// The generated plant's keys at JSON path p into d; `segments` null where the key is not
// allowed (a species' plant: the segments are the scene's).
bool readPlantDef(Reader& r, const json& j, const std::string& p, PlantDef& d, int* segments) {
    if (!(segments ? r.object(j, p, {"seed", "leaves", "segments", "stem_height", "stem_radius", "leaf_length",
                                     "leaf_width", "pot_height", "pot_radius", "leaf_start"})
                   : r.object(j, p, {"seed", "leaves", "stem_height", "stem_radius", "leaf_length", "leaf_width",
                                     "pot_height", "pot_radius", "leaf_start"})))
        return false;
    int seed = int(d.seed);
    bool ok = r.integer(j, "seed", p, seed, 0, 2147483647) &&
              r.integer(j, "leaves", p, d.leafCount, 0, kMaxLeaves) &&
              (!segments || r.integer(j, "segments", p, *segments, 1, kMaxSegments)) &&
              r.number(j, "stem_height", p, d.stemHeight, 1e-3, 100.0) &&
              r.number(j, "stem_radius", p, d.stemRadius, 1e-5, 10.0) &&
              r.number(j, "leaf_length", p, d.leafLength, 1e-4, 100.0) &&
              r.number(j, "leaf_width", p, d.leafWidth, 1e-5, 100.0) &&
              r.number(j, "pot_height", p, d.potHeight, 0.0, 100.0) &&
              r.number(j, "pot_radius", p, d.potRadius, 1e-4, 100.0) &&
              r.number(j, "leaf_start", p, d.leafStart, 0.0, 1.0);
    d.seed = uint32_t(seed);
    return ok;
}

bool readPlant(Reader& r, const json& j, Scene& scene) {
    return readPlantDef(r, j, "plant", scene.plant, &scene.segments);
}

// camera.path: keys {t, position, target}, at least two, times increasing, a position never on
// its target.
bool readCameraPath(Reader& r, const json& path, CameraDef& c) {
    const std::string p = "camera.path";
    if (!path.is_array() || path.size() < 2)
        return r.fail(p, "expected a list of at least 2 keys {\"t\": s, \"position\": [x, y, z], \"target\": [x, y, z]}, got " +
                             (path.is_array() ? std::to_string(path.size()) + " key(s)" : brief(path)));
    for (size_t k = 0; k < path.size(); ++k) {
        const std::string kp = p + "[" + std::to_string(k) + "]";
        CameraKey key;
        float t = 0.0f;
        if (!r.object(path[k], kp, {"t", "position", "target"})) return false;
        if (!path[k].contains("t") || !path[k].contains("position") || !path[k].contains("target"))
            return r.fail(kp, "a key needs t, position and target");
        if (!(r.number(path[k], "t", kp, t, 0.0, 1e6) && r.vec3(path[k], "position", kp, key.position, -1e5, 1e5) &&
              r.vec3(path[k], "target", kp, key.target, -1e5, 1e5)))
            return false;
        key.t = double(t);
        if (k > 0 && !(key.t > c.path.back().t))
            return r.fail(kp + ".t", "must be after the key before it (" + Reader::fmt(c.path.back().t) + "), got " + Reader::fmt(key.t));
        if (glm::length(key.position - key.target) < 1e-3f)
            return r.fail(kp + ".target", "must be at least 1 mm from the position");
        c.path.push_back(key);
    }
    return true;
}

bool readCamera(Reader& r, const json& j, Scene& scene) {
    const std::string p = "camera";
    CameraDef& c = scene.camera;
    return r.object(j, p, {"yaw_degrees", "pitch_degrees", "fov_degrees", "margin", "path"}) &&
           r.number(j, "yaw_degrees", p, c.yawDegrees, -360.0, 360.0) &&
           r.number(j, "pitch_degrees", p, c.pitchDegrees, -89.0, 89.0) &&
           r.number(j, "fov_degrees", p, c.fovDegrees, 1.0, 170.0) &&
           r.number(j, "margin", p, c.margin, 0.1, 100.0) &&
           (!j.contains("path") || readCameraPath(r, j["path"], c));
}

}  // namespace

bool parseLod(const std::string& text, int& out) {
    static const char* const kNames[] = {"auto", "off", "0", "1", "2", "3"};
    static const int kValues[] = {-1, 0, 0, 1, 2, 3};
    for (size_t i = 0; i < std::size(kNames); ++i)
        if (text == kNames[i]) {
            out = kValues[i];
            return true;
        }
    return false;
}

const char* lodName(int lod) {
    switch (lod) {
    case -1: return "auto";
    case 0: return "off";
    case 1: return "1";
    case 2: return "2";
    case 3: return "3";
    }
    return "?";
}

namespace {

bool readRender(Reader& r, const json& j, Scene& scene) {
    const std::string p = "render";
    RenderDef& d = scene.render;
    if (!(r.object(j, p, {"width", "height", "frames", "fps", "samples", "lod", "lod_pixels", "cull", "shadows",
                           "impostors", "impostor_pixels"}) &&
          r.integer(j, "width", p, d.width, 1, kMaxImageSide) &&
          r.integer(j, "height", p, d.height, 1, kMaxImageSide) &&
          r.integer(j, "frames", p, d.frames, 1, kMaxFrames) &&
          r.number(j, "fps", p, d.fps, 0.1, 1000.0) &&
          r.number(j, "lod_pixels", p, d.lodPixels, 0.01, 1000.0) &&
          r.number(j, "impostor_pixels", p, d.impostorPixels, 0.01, 1000.0)))
        return false;
    if (j.contains("cull")) {
        if (!j["cull"].is_boolean()) return r.fail(p + ".cull", "expected true or false, got " + brief(j["cull"]));
        d.cull = j["cull"].get<bool>();
    }
    if (j.contains("shadows")) {
        if (!j["shadows"].is_boolean())
            return r.fail(p + ".shadows", "expected true or false, got " + brief(j["shadows"]));
        d.shadows = j["shadows"].get<bool>() ? 1 : 0;
    }
    if (j.contains("impostors")) {
        if (!j["impostors"].is_boolean())
            return r.fail(p + ".impostors", "expected true or false, got " + brief(j["impostors"]));
        d.impostors = j["impostors"].get<bool>();
    }
    if (j.contains("lod")) {
        const json& l = j["lod"];
        if (!(l.is_string() && parseLod(l.get<std::string>(), d.lod)) &&
            !(l.is_number_integer() && parseLod(l.dump(), d.lod)))
            return r.fail(p + ".lod", "expected \"auto\", \"off\" or a level 0 to 3, got " + brief(l));
    }
    if (!j.contains("samples")) return true;
    const json& s = j["samples"];
    if (!s.is_number_integer() || !(s == 1 || s == 2 || s == 4 || s == 8))
        return r.fail(p + ".samples", "expected 1, 2, 4 or 8, got " + brief(s));
    d.samples = s.get<int>();
    return true;
}

bool readPose(Reader& r, const json& j, Scene& scene) {
    const std::string p = "pose";
    PoseDef& d = scene.pose;
    if (!r.object(j, p, {"kind", "bend_degrees", "sway_period"})) return false;
    if (j.contains("kind")) {
        const json& k = j["kind"];
        if (k == "sim") d.kind = PoseKind::Sim;
        else if (k == "rest") d.kind = PoseKind::Rest;
        else if (k == "bend") d.kind = PoseKind::Bend;
        else if (k == "sway") d.kind = PoseKind::Sway;
        else return r.fail(p + ".kind", "expected \"sim\", \"rest\", \"bend\" or \"sway\", got " + brief(k));
    }
    return r.number(j, "bend_degrees", p, d.bendDegrees, -90.0, 90.0) &&
           r.number(j, "sway_period", p, d.swayPeriod, 0.01, 1000.0);
}

// A path a scene names, relative to the scene's folder unless absolute.
std::string scenePath(const std::string& sceneDir, const std::string& name) {
    const std::filesystem::path file = name;
    return file.is_absolute() || sceneDir.empty() ? file.string() : (std::filesystem::path(sceneDir) / file).string();
}

// j[key], a greyscale PNG's path (`where` its JSON path, `what` its name in errors), resolved
// into `path` and read into `map` (readGreyPng: a user's input file, its size checked).
bool readGreyMap(Reader& r, const json& j, const char* key, const std::string& where, const std::string& sceneDir,
                 const char* what, std::string& path, std::shared_ptr<const ImageGrey16>& map) {
    if (!j[key].is_string() || j[key].get<std::string>().empty())
        return r.fail(where, "expected a path to a greyscale PNG, got " + brief(j[key]));
    path = scenePath(sceneDir, j[key].get<std::string>());
    Result<ImageGrey16> read = readGreyPng(path, what);
    if (!read) return r.fail(where, read.error());
    map = std::make_shared<const ImageGrey16>(std::move(*read));
    return true;
}

// A model's keys at JSON path p into m (scene.model, or a species' model).
bool readModelDef(Reader& r, const json& j, const std::string& p, const std::string& sceneDir, ModelDef& m) {
    if (!r.object(j, p, {"file", "parts"})) return false;
    if (j.contains("file")) {
        if (!j["file"].is_string() || j["file"].get<std::string>().empty())
            return r.fail(p + ".file", "expected a path to a .gltf or .glb file, got " + brief(j["file"]));
        m.file = scenePath(sceneDir, j["file"].get<std::string>());
    }
    if (j.contains("parts")) {
        const json& parts = j["parts"];
        if (!parts.is_object())
            return r.fail(p + ".parts", "expected an object of name: \"stem\" | \"leaf\" | \"static\"");
        for (auto it = parts.begin(); it != parts.end(); ++it) {
            const std::string where = p + ".parts." + cut(it.key());
            PartKind kind;
            if (*it == "stem") kind = PartKind::Stem;
            else if (*it == "leaf") kind = PartKind::Leaf;
            else if (*it == "static") kind = PartKind::Static;
            else return r.fail(where, "expected \"stem\", \"leaf\" or \"static\", got " + brief(*it));
            m.parts.emplace_back(it.key(), kind);
        }
    }
    return true;
}

bool readModel(Reader& r, const json& j, Scene& scene, const std::string& sceneDir) {
    return readModelDef(r, j, "model", sceneDir, scene.model);
}

// field.density: the map read now (a missing or corrupt PNG is the scene's error), and refused
// when black everywhere, where no plant could be kept.
bool readDensity(Reader& r, const json& j, FieldDef& f, const std::string& sceneDir) {
    const std::string where = "field.density";
    if (!readGreyMap(r, j, "density", where, sceneDir, "density map", f.density, f.densityMap)) return false;
    if (std::all_of(f.densityMap->values.begin(), f.densityMap->values.end(), [](uint16_t v) { return v == 0; }))
        return r.fail(where, f.density + ": black everywhere: no plant could stand (white is full density)");
    return true;
}

// field.slope_max_degrees and field.height_range limit where a plant stands on the ground: with
// no ground there is nothing to measure, and a grid places every plant, so both refuse them.
bool readFieldLimits(Reader& r, const json& j, FieldDef& f, bool ground) {
    const std::string p = "field";
    for (const char* key : {"density", "slope_max_degrees", "height_range"}) {
        if (!j.contains(key)) continue;
        if (f.layout != FieldLayout::Scatter)
            return r.fail(p + "." + key, "limits a scatter only (set field.layout to \"scatter\")");
        if (!ground && std::string(key) != "density")
            return r.fail(p + "." + key, "limits plants on a ground; the scene has none (add a ground)");
    }
    if (!r.number(j, "slope_max_degrees", p, f.slopeMaxDegrees, 0.0, 90.0)) return false;
    if (!j.contains("height_range")) return true;
    const json& v = j["height_range"];
    const std::string where = p + ".height_range";
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
        !std::isfinite(v[0].get<double>()) || !std::isfinite(v[1].get<double>()))
        return r.fail(where, "expected [lo, hi] in metres of the ground's height, got " + brief(v));
    if (v[0].get<double>() > v[1].get<double>())
        return r.fail(where, "lo must not be above hi, got " + brief(v));
    f.heightLo = v[0].get<float>();
    f.heightHi = v[1].get<float>();
    return true;
}

// field.species[i]: its model (a file that must exist: a missing one is the scene's error, not a
// late one when the stage is built) or its generated plant over the scene's, weight, spacing,
// scale range, variants and pot.
bool readSpecies(Reader& r, const json& j, const std::string& p, const Scene& scene, const std::string& sceneDir,
                 SpeciesDef& s) {
    if (!r.object(j, p, {"model", "plant", "weight", "spacing", "scale", "variants", "pot"})) return false;
    s.plant = scene.plant;
    if (j.contains("model") && !readModelDef(r, j["model"], p + ".model", sceneDir, s.model)) return false;
    if (j.contains("model") && s.model.file.empty()) return r.fail(p + ".model.file", "missing (a path to a .gltf, .glb or .lsys file)");
    if (!s.model.file.empty()) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(s.model.file, ec))
            return r.fail(p + ".model.file", "no such file: " + cut(s.model.file));
        if (j.contains("plant") && !r.object(j["plant"], p + ".plant", {"seed"})) return false;  // a grammar's seed
    }
    if (j.contains("plant") && !readPlantDef(r, j["plant"], p + ".plant", s.plant, nullptr)) return false;
    if (!(r.number(j, "weight", p, s.weight, 0.0, 1e6) && r.integer(j, "variants", p, s.variants, 1, kMaxVariants) &&
          r.boolean(j, "pot", p, s.pot)))
        return false;
    if (j.contains("spacing")) {
        const json& v = j["spacing"];
        if (!v.is_number() || !std::isfinite(v.get<double>()) || !(v.get<double>() > 0.0) || v.get<double>() > 1000.0)
            return r.fail(p + ".spacing", "expected the least distance in metres between two plants of the species, "
                                          "more than 0 and at most 1000, got " + brief(v));
        s.spacing = v.get<float>();
    }
    if (!s.model.file.empty() && j.contains("pot") && s.pot)
        return r.fail(p + ".pot", "only the generated plant has a pot to keep (a model's pot is its own geometry)");
    if (!j.contains("scale")) return true;
    const json& v = j["scale"];
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
        return r.fail(p + ".scale", "expected [lo, hi], got " + brief(v));
    const double lo = v[0].get<double>(), hi = v[1].get<double>();
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0.0 && hi <= 100.0 && lo <= hi))
        return r.fail(p + ".scale", "expected [lo, hi] with 0 < lo <= hi <= 100, got " + brief(v));
    s.scaleLo = float(lo);
    s.scaleHi = float(hi);
    return true;
}

// field.species: a list of at least one species whose weights sum to more than 0; it mixes a
// scatter, so the layout is "scatter" unless a grid was asked for, which is refused.
bool readSpeciesList(Reader& r, const json& j, Scene& scene, const std::string& sceneDir) {
    const std::string p = "field.species";
    const json& list = j["species"];
    if (!list.is_array() || list.empty()) return r.fail(p, "expected a list of species {model or plant, weight, spacing, scale, variants, pot}, got " + brief(list));
    if (list.size() > size_t(kMaxVariants)) return r.fail(p, "at most " + std::to_string(kMaxVariants) + " species, got " + std::to_string(list.size()));
    FieldDef& f = scene.field;
    if (j.contains("layout") && f.layout != FieldLayout::Scatter)
        return r.fail("field.layout", "field.species mixes a scatter only (set field.layout to \"scatter\" or leave it out)");
    f.layout = FieldLayout::Scatter;
    // Each species has its own variants; a field-wide count would be ignored, so it is refused.
    if (j.contains("variants"))
        return r.fail("field.variants", "field.species sets each species' own variants (field.species[i].variants); "
                                        "remove field.variants");
    double sum = 0.0;
    std::string weights;
    for (size_t i = 0; i < list.size(); ++i) {
        SpeciesDef s;
        if (!readSpecies(r, list[i], p + "[" + std::to_string(i) + "]", scene, sceneDir, s)) return false;
        sum += double(s.weight);
        weights += (weights.empty() ? "" : ", ") + Reader::fmt(double(s.weight));
        f.species.push_back(std::move(s));
    }
    if (!(sum > 0.0)) return r.fail(p + "[*].weight", "the weights must sum to more than 0, got " + cut(weights));
    return true;
}

bool readField(Reader& r, const json& j, Scene& scene, const std::string& sceneDir, bool ground) {
    const std::string p = "field";
    FieldDef& f = scene.field;
    int seed = int(f.seed);
    if (!r.object(j, p, {"layout", "plants", "variants", "spacing", "jitter", "scale_jitter", "yaw_degrees",
                         "seed", "density", "slope_max_degrees", "height_range", "species"}))
        return false;
    if (j.contains("layout")) {
        const json& k = j["layout"];
        if (k == "grid") f.layout = FieldLayout::Grid;
        else if (k == "scatter") f.layout = FieldLayout::Scatter;
        else return r.fail(p + ".layout", "expected \"grid\" or \"scatter\", got " + brief(k));
    }
    bool ok = r.integer(j, "plants", p, f.plants, 1, kMaxPlants) &&
              r.integer(j, "variants", p, f.variants, 1, kMaxVariants) &&
              r.number(j, "spacing", p, f.spacing, 0.0, 1000.0) &&
              r.number(j, "jitter", p, f.jitter, 0.0, 0.5) &&
              r.number(j, "scale_jitter", p, f.scaleJitter, 0.0, 0.9) &&
              r.number(j, "yaw_degrees", p, f.yawDegrees, 0.0, 360.0) &&
              r.integer(j, "seed", p, seed, 0, 2147483647);
    f.seed = uint32_t(seed);
    // A grid's 0 means "from the plant's size"; a scatter given a spacing means it as the least
    // distance between two plants, which 0 cannot be.
    if (ok && f.layout == FieldLayout::Scatter && j.contains("spacing") && !(f.spacing > 0.0f))
        return r.fail(p + ".spacing", "a scatter's minimum distance between plants must be more than 0 m, got " +
                                          brief(j["spacing"]) + " (leave it out for one from the plant's size)");
    if (ok && j.contains("species") && !readSpeciesList(r, j, scene, sceneDir)) return false;
    return ok && readFieldLimits(r, j, f, ground) && (!j.contains("density") || readDensity(r, j, f, sceneDir));
}

bool readGround(Reader& r, const json& j, Scene& scene, const std::string& sceneDir) {
    const std::string p = "ground";
    GroundDef& g = scene.ground;
    g.present = true;
    int seed = int(g.seed);
    if (!r.object(j, p, {"size", "height", "scale", "roughness", "octaves", "seed", "heightmap"})) return false;
    if (j.contains("heightmap") && !readGreyMap(r, j, "heightmap", p + ".heightmap", sceneDir, "heightmap", g.heightmap, g.map))
        return false;
    bool ok = r.number(j, "size", p, g.size, 0.0, 10000.0) &&
              r.number(j, "height", p, g.height, 0.0, 1000.0) &&
              r.number(j, "scale", p, g.scale, 0.01, 10000.0) &&
              r.number(j, "roughness", p, g.roughness, 0.0, 1.0) &&
              r.integer(j, "octaves", p, g.octaves, 1, 8) &&
              r.integer(j, "seed", p, seed, 0, 2147483647);
    g.seed = uint32_t(seed);
    return ok;
}

bool readRigidity(Reader& r, const json& j, const std::string& p, RigidityDef& d) {
    if (!r.object(j, p, {"rigidity", "profile", "root_ratio"})) return false;
    if (j.contains("profile")) {
        const json& k = j["profile"];
        if (k == "inverse_distance") d.profile = RigidityProfile::InverseDistance;
        else if (k == "linear") d.profile = RigidityProfile::Linear;
        else if (k == "constant") d.profile = RigidityProfile::Constant;
        else return r.fail(p + ".profile", "expected \"inverse_distance\", \"linear\" or "
                                           "\"constant\", got " + brief(k));
    }
    return r.vec3(j, "rigidity", p, d.rigidity, 1e-6, 1e6) &&
           r.number(j, "root_ratio", p, d.rootRatio, 1.0, 1000.0);
}

bool readMotion(Reader& r, const json& j, Scene& scene) {
    const std::string p = "motion";
    SimDef& d = scene.motion;
    if (!r.object(j, p, {"stem", "leaf", "gravity", "dt", "response_time", "oscillation_cycles", "sim",
                       "leaf_load", "flutter"}))
        return false;
    if (j.contains("sim")) {
        const json& k = j["sim"];
        if (!k.is_string() || !parseSimPath(k.get<std::string>(), scene.sim))
            return r.fail(p + ".sim", "expected \"cpu\", \"gpu\" or \"scalar\", got " + brief(k));
    }
    return (!j.contains("stem") || readRigidity(r, j["stem"], p + ".stem", d.stem)) &&
           (!j.contains("leaf") || readRigidity(r, j["leaf"], p + ".leaf", d.leaf)) &&
           r.number(j, "gravity", p, d.gravity, 0.0, 1000.0) &&
           r.number(j, "dt", p, d.dt, 1e-5, double(kMaxDt)) &&
           r.number(j, "response_time", p, d.windResponseTime, 1e-4, 100.0) &&
           r.integer(j, "oscillation_cycles", p, d.oscillationCycles, 1, 100) &&
           r.number(j, "leaf_load", p, d.leafLoad, 0.0, 100.0) &&
           r.number(j, "flutter", p, d.flutter, 0.0, 10.0);
}

// wind.field (WindFieldDef): it replaces wind.gust, so a scene cannot give both.
bool readWindField(Reader& r, const json& wind, WindFieldDef& f) {
    const std::string p = "wind.field";
    const json& j = wind["field"];
    if (wind.contains("gust"))
        return r.fail("wind.gust", "not with wind.field (whose gusts are wind.field.gusts)");
    int seed = int(f.seed);
    bool ok = r.object(j, p, {"scale", "speed", "turbulence", "gusts", "seed"}) &&
              r.number(j, "scale", p, f.scale, 1e-3, 1e4) && r.number(j, "speed", p, f.speed, 1e-3, 1000.0) &&
              r.number(j, "turbulence", p, f.turbulence, 0.0, 1.0) && r.integer(j, "seed", p, seed, 0, 2147483647);
    f.seed = uint32_t(seed);
    f.present = true;
    if (!ok || !j.contains("gusts")) return ok;
    const json& gj = j["gusts"];
    const std::string gp = p + ".gusts";
    ok = r.object(gj, gp, {"strength", "speed", "spacing", "width"}) &&
         r.number(gj, "strength", gp, f.gustStrength, 0.0, 4.0) &&
         r.number(gj, "speed", gp, f.gustSpeed, 1e-3, 1000.0) &&
         r.number(gj, "spacing", gp, f.gustSpacing, 1e-3, 1e4) &&
         r.number(gj, "width", gp, f.gustWidth, 1e-3, 1e4);
    if (ok && !gj.contains("width")) f.gustWidth = std::min(f.gustWidth, f.gustSpacing);  // the default fits
    if (ok && f.gustWidth > f.gustSpacing)
        return r.fail(gp + ".width", "expected at most gusts.spacing (" + Reader::fmt(double(f.gustSpacing)) +
                                         " m), got " + brief(gj["width"]));
    return ok;
}

bool readWind(Reader& r, const json& j, Scene& scene) {
    const std::string p = "wind";
    WindDef& w = scene.wind;
    GustDef& g = scene.gust;
    int seed = int(w.seed);
    float cutAt = float(w.cutAt), rampSeconds = float(w.rampSeconds);
    bool ok = r.object(j, p, {"vector", "randomised", "seed", "step", "range", "tick_rate",
                              "cut_at", "ramp_to", "ramp_seconds", "gust", "field"}) &&
              r.vec3(j, "vector", p, w.vector, -100.0, 100.0) &&
              r.boolean(j, "randomised", p, w.randomised) &&
              r.integer(j, "seed", p, seed, 0, 2147483647) &&
              r.number(j, "step", p, w.randomStep, 0.0, 10.0) &&
              r.number(j, "range", p, w.randomRange, 0.0, 100.0) &&
              r.number(j, "tick_rate", p, w.tickRate, 0.1, 10000.0) &&
              r.number(j, "cut_at", p, cutAt, -1.0, 1e6) &&
              r.vec3(j, "ramp_to", p, w.rampTo, -100.0, 100.0) &&
              r.number(j, "ramp_seconds", p, rampSeconds, 0.0, 1e6);
    w.seed = uint64_t(seed);
    w.cutAt = double(cutAt);
    w.rampSeconds = double(rampSeconds);
    if (ok && j.contains("gust")) {
        const json& gj = j["gust"];
        const std::string gp = p + ".gust";
        ok = r.object(gj, gp, {"strength", "speed", "period"}) &&
             r.number(gj, "strength", gp, g.strength, 0.0, 1.0) &&
             r.number(gj, "speed", gp, g.speed, 1e-3, 1000.0) &&
             r.number(gj, "period", gp, g.period, 1e-3, 1000.0);
    }
    if (ok && j.contains("field")) ok = readWindField(r, j, scene.windField);
    return ok;
}

// pushes, colliders and rain (engine/sim/forces.h); validateForcesDef checks what ranges cannot
// (t1 after t0, keys in order), with the same JSON paths.
bool readPushes(Reader& r, const json& j, Scene& scene) {
    if (!j.is_array()) return r.fail("pushes", "expected a list of pushes, got " + brief(j));
    for (size_t i = 0; i < j.size(); ++i) {
        const std::string p = "pushes[" + std::to_string(i) + "]";
        PushDef push;
        float t0 = 0.0f, t1 = 0.0f;
        if (!r.object(j[i], p, {"t0", "t1", "point", "force"})) return false;
        for (const char* key : {"t0", "t1", "point", "force"})
            if (!j[i].contains(key)) return r.fail(p + "." + key, "missing (a push needs t0, t1, point and force)");
        if (!(r.number(j[i], "t0", p, t0, 0.0, kMaxForceTime) && r.number(j[i], "t1", p, t1, 0.0, kMaxForceTime) &&
              r.vec3(j[i], "point", p, push.point, -kMaxForceCoordinate, kMaxForceCoordinate) &&
              r.vec3(j[i], "force", p, push.force, -kMaxForce, kMaxForce)))
            return false;
        push.t0 = double(t0);
        push.t1 = double(t1);
        scene.forces.pushes.push_back(push);
    }
    return true;
}

bool readColliders(Reader& r, const json& j, Scene& scene) {
    if (!j.is_array()) return r.fail("colliders", "expected a list of colliders, got " + brief(j));
    for (size_t i = 0; i < j.size(); ++i) {
        const std::string p = "colliders[" + std::to_string(i) + "]";
        ColliderDef c;
        if (!r.object(j[i], p, {"radius", "path"})) return false;
        if (!j[i].contains("radius")) return r.fail(p + ".radius", "missing (metres)");
        if (!j[i].contains("path") || !j[i]["path"].is_array() || j[i]["path"].empty())
            return r.fail(p + ".path", "expected a list of keys {\"t\": s, \"centre\": [x, y, z]}");
        if (!r.number(j[i], "radius", p, c.radius, 0.0, 1000.0)) return false;
        const json& path = j[i]["path"];
        for (size_t k = 0; k < path.size(); ++k) {
            const std::string kp = p + ".path[" + std::to_string(k) + "]";
            ColliderKey key;
            float t = 0.0f;
            if (!r.object(path[k], kp, {"t", "centre"})) return false;
            if (!path[k].contains("t") || !path[k].contains("centre"))
                return r.fail(kp, "a key needs t and centre");
            if (!(r.number(path[k], "t", kp, t, 0.0, kMaxForceTime) &&
                  r.vec3(path[k], "centre", kp, key.centre, -kMaxForceCoordinate, kMaxForceCoordinate)))
                return false;
            key.t = double(t);
            c.path.push_back(key);
        }
        scene.forces.colliders.push_back(std::move(c));
    }
    return true;
}

bool readRain(Reader& r, const json& j, Scene& scene) {
    RainDef& rain = scene.forces.rain;
    int seed = int(rain.seed);
    const bool ok = r.object(j, "rain", {"rate", "impulse", "seed"}) &&
                    r.number(j, "rate", "rain", rain.rate, 0.0, kMaxRainRate) &&
                    r.number(j, "impulse", "rain", rain.impulse, 0.0, kMaxRainImpulse) &&
                    r.integer(j, "seed", "rain", seed, 0, 2147483647);
    rain.seed = uint32_t(seed);
    return ok;
}

}  // namespace

Scene defaultScene() { return Scene{}; }

bool fieldHasLimits(const FieldDef& field) {
    return field.densityMap || field.slopeMaxDegrees < 90.0f || std::isfinite(field.heightLo) ||
           std::isfinite(field.heightHi);
}

Result<Scene> parseScene(const std::string& text, const std::string& name) {
    const std::string sceneDir = std::filesystem::path(name).parent_path().string();
    // nlohmann's parser would stop at a NUL and ignore the rest; its printer and destructor
    // recurse, so the depth is bounded before it runs.
    if (const size_t nul = text.find('\0'); nul != std::string::npos)
        return Error{name + ": a NUL byte at byte " + std::to_string(nul) + " (a scene file is JSON text)"};
    if (std::optional<size_t> deep = findTooDeep(text)) return Error{name + ": " + tooDeepMessage(*deep)};
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::parse_error& e) {
        return Error{name + ": malformed JSON at byte " + std::to_string(e.byte) + ": " +
                     std::string(e.what()).substr(std::string(e.what()).find(':') + 2)};
    } catch (const json::exception& e) {
        // For example a number too large for a double (found by tests/fuzz/fuzz_scene.cpp).
        return Error{name + ": malformed JSON: " + std::string(e.what()).substr(std::string(e.what()).find(' ') + 1)};
    }
    Reader r{name, {}};
    Scene scene = defaultScene();
    bool ok = r.object(doc, "$", {"plant", "camera", "render", "pose", "field", "ground", "motion", "wind",
                                  "model", "pushes", "colliders", "rain", "$schema", "description"});
    for (const char* key : {"description", "$schema"})
        if (ok && doc.contains(key) && !doc[key].is_string())
            ok = r.fail(key, "expected a string, got " + brief(doc[key]));
    if (ok && doc.contains("plant")) ok = readPlant(r, doc["plant"], scene);
    if (ok && doc.contains("camera")) ok = readCamera(r, doc["camera"], scene);
    if (ok && doc.contains("render")) ok = readRender(r, doc["render"], scene);
    if (ok && doc.contains("pose")) ok = readPose(r, doc["pose"], scene);
    if (ok && doc.contains("field")) ok = readField(r, doc["field"], scene, sceneDir, doc.contains("ground"));
    if (ok && doc.contains("ground")) ok = readGround(r, doc["ground"], scene, sceneDir);
    if (ok && doc.contains("model")) ok = readModel(r, doc["model"], scene, sceneDir);
    if (ok && doc.contains("motion")) ok = readMotion(r, doc["motion"], scene);
    if (ok && doc.contains("wind")) ok = readWind(r, doc["wind"], scene);
    if (ok && doc.contains("pushes")) ok = readPushes(r, doc["pushes"], scene);
    if (ok && doc.contains("colliders")) ok = readColliders(r, doc["colliders"], scene);
    if (ok && doc.contains("rain")) ok = readRain(r, doc["rain"], scene);
    if (!ok) return Error{r.error};
    if (Status s = validateForcesDef(scene.forces); !s) return Error{name + ": " + s.error()};
    return scene;
}

Result<Scene> loadScene(const std::string& path) {
    Result<std::string> text = readInputFile(path, kMaxSceneBytes, "scene file");
    if (!text) return Error{text.error()};
    return parseScene(*text, path);
}

}  // namespace frond
