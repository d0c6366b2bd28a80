// Reading glTF accessors into plain arrays, with every offset, stride, count and type checked
// against the buffers before a byte is read. Used by gltf.cpp only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/result.h"
#include "engine/model/tinygltf_include.h"

namespace frond {

// Which accessors an attribute accepts. componentTypes: TINYGLTF_COMPONENT_TYPE_* values;
// integer types other than for indices are read as normalized ([0,1] or [-1,1]).
struct AccessorSpec {
    std::string usage;                // e.g. "POSITION of meshes[0].primitives[1]", for messages
    std::vector<int> types;           // TINYGLTF_TYPE_*
    std::vector<int> componentTypes;  // TINYGLTF_COMPONENT_TYPE_*
    size_t expectedCount = 0;         // 0: any
};

// The accessor's elements as floats, `components` per element (the type's width), sparse
// substitution applied. Errors are "<path>: accessors[i] (<usage>): <what is wrong>".
struct FloatArray {
    std::vector<float> values;
    int components = 0;
    size_t count = 0;
};
Result<FloatArray> readFloatAccessor(const std::string& path, const tinygltf::Model& gltf, int accessor,
                                     const AccessorSpec& spec);

// A SCALAR accessor of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT as uint32.
Result<std::vector<uint32_t>> readIndexAccessor(const std::string& path, const tinygltf::Model& gltf,
                                                int accessor, const std::string& usage);

// The accessor's declared count, or 0 when the index is out of range (reading will report it).
size_t accessorCount(const tinygltf::Model& gltf, int accessor);

}  // namespace frond
