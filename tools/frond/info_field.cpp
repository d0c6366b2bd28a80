// frond info --field (or --scene FILE without a model): the scene's field as frond lays it out,
// each plant's index, variant, root position, turn and scale, and the ground under it, so that a
// user can find plant K of a field (frond trace --plant K) and see where the roots stand.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "info.h"
#include "engine/stage/stage.h"

namespace frond::cli {

namespace {

struct Placed {
    glm::vec3 position;
    float yawDegrees, scale;
};

// The placement is translate * turn about +Y * uniform scale (engine/stage/placement.h).
Placed placedOf(const glm::mat4& m) {
    const glm::vec3 x(m[0]);
    float yaw = std::atan2(-x.z, x.x) * 180.0f / std::numbers::pi_v<float>;
    if (yaw < 0.0f) yaw += 360.0f;
    return {glm::vec3(m[3]), yaw, glm::length(x)};
}

nlohmann::json groundJson(const Ground& g) {
    if (!g.present) return nullptr;
    return {{"size", g.size}, {"cells", g.cells}, {"min_height", g.minHeight}, {"max_height", g.maxHeight}};
}

// The field's species by name: field.species', or the one plant's (its model file, or the
// generated plant).
std::vector<std::string> speciesNames(const Scene& scene, const Stage& stage) {
    if (!stage.species.empty()) return stage.species;
    return {scene.model.file.empty() ? "generated" : scene.model.file};
}

}  // namespace

nlohmann::json fieldInfoJson(const std::string& source, const Scene& scene, const Stage& stage) {
    nlohmann::json doc = {{"scene", source}, {"plants", nlohmann::json::array()},
                          {"variants", stage.variants.size()},
                          {"model", scene.model.file.empty() ? nlohmann::json(nullptr) : nlohmann::json(scene.model.file)},
                          {"species", speciesNames(scene, stage)}, {"ground", groundJson(stage.ground)}};
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        const Placed p = placedOf(stage.plants[i].placement);
        doc["plants"].push_back({{"index", i}, {"variant", stage.plants[i].variant},
                                 {"species", stage.variants[stage.plants[i].variant].species},
                                 {"position", {p.position.x, p.position.y, p.position.z}},
                                 {"yaw_degrees", p.yawDegrees}, {"scale", p.scale}});
    }
    return doc;
}

void printFieldTable(const std::string& source, const Scene& scene, const Stage& stage) {
    const std::string what = !stage.species.empty() ? std::to_string(stage.species.size()) + " species"
                             : scene.model.file.empty() ? "the generated plant" : scene.model.file;
    std::printf("%s: %zu plant(s) of %zu variant(s) (%s)\n", source.c_str(), stage.plants.size(), stage.variants.size(),
                what.c_str());
    const std::vector<std::string> names = speciesNames(scene, stage);
    if (!stage.species.empty())
        for (size_t k = 0; k < names.size(); ++k) std::printf("species %zu: %s\n", k, names[k].c_str());
    const Ground& g = stage.ground;
    if (g.present)
        std::printf("ground: %.2f m square, %d x %d cells, heights %.3f to %.3f m\n", double(g.size), g.cells, g.cells,
                    double(g.minHeight), double(g.maxHeight));
    else
        std::printf("ground: none\n");
    std::printf("\n%8s  %7s  %7s  %9s  %9s  %9s  %9s  %6s\n", "plant", "species", "variant", "x (m)", "y (m)", "z (m)",
                "yaw (deg)", "scale");
    for (size_t i = 0; i < stage.plants.size(); ++i) {
        const Placed p = placedOf(stage.plants[i].placement);
        const uint32_t v = stage.plants[i].variant;
        std::printf("%8zu  %7u  %7u  %9.3f  %9.3f  %9.3f  %9.1f  %6.3f\n", i, stage.variants[v].species, v,
                    double(p.position.x), double(p.position.y), double(p.position.z), double(p.yawDegrees),
                    double(p.scale));
    }
}

}  // namespace frond::cli
