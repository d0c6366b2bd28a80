// Reading the FROND_segments glTF extension (docs/gltf-frond-segments.md) back into the
// skeleton frond cut: internal to engine/model, called by readSkinnedGltf.
#pragma once

#include <string>

#include "engine/base/result.h"
#include "engine/model/skin_reader.h"
#include "engine/model/tinygltf_include.h"

namespace frond {

// `ext` is the extension's object; `where` names it in errors ("FILE: nodes[N].extensions.
// FROND_segments"); `joints` is the skin's joint count, which every segment's joint must be under.
Result<FrondSegments> readFrondSegments(const tinygltf::Value& ext, const std::string& where, size_t joints);

}  // namespace frond
