// frond info's two halves: a model's parts table (info.cpp) and a grammar's derivation
// (info_grammar.cpp), which prints the grown plant's table after its own figures.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/app/flags.h"
#include "engine/model/model.h"
#include "engine/plant/lod.h"
#include "engine/scene/scene.h"
#include "engine/stage/stage.h"

namespace frond::cli {

struct InfoArgs {
    app::SceneFlags flags;
    std::string file;
    bool json = false;
    bool string = false;  // --string: a grammar's derived string
    bool field = false;   // --field: the scene's field, not a model (info_field.cpp)
};

// Where a part hangs from: the plant's anchor (part -1), or segment `segment` (1-based) of part
// `part`.
struct Attachment {
    int part = -1;
    int segment = 0;
};
Attachment attachmentOf(const Skeleton& skeleton, size_t part);
const char* alphaName(AlphaMode mode);
// "no texture" or "image I (WxH)".
std::string textureText(const ModelMesh& m, const ModelMaterial& mat);
// The length the cut divides part i into segments: its rest curve's arc, or its axis.
double restLength(const Skeleton& skeleton, const Part& p, size_t i);

// The parts, bounds, levels of detail, materials and warnings of `m` cut as `skeleton`.
void printModelTable(const std::string& file, const ModelMesh& m, const Skeleton& skeleton,
                     const std::vector<MeshLod>& lods);
nlohmann::json modelInfoJson(const std::string& file, const ModelMesh& m, const Skeleton& skeleton,
                             const std::vector<MeshLod>& lods);

// The field `stage` laid out from `scene` (read from `source`): each plant's index, variant,
// root position, turn and scale, and the ground (info_field.cpp).
void printFieldTable(const std::string& source, const Scene& scene, const Stage& stage);
nlohmann::json fieldInfoJson(const std::string& source, const Scene& scene, const Stage& stage);

// frond info FILE.lsys: derives with scene.plant.seed, grows, cuts, and prints the figures and
// the parts (or the string with --string); returns the exit code.
int runGrammarInfo(const Scene& scene, const InfoArgs& args);

}  // namespace frond::cli
