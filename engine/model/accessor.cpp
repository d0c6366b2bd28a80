// glTF accessors read defensively: a user's file may claim any offset, stride or count, so every
// range is checked in 64-bit arithmetic against the bytes actually loaded before it is read.
#include "engine/model/accessor.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

namespace frond {

namespace {

std::string componentTypeName(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "DOUBLE";
    default: return "unknown (" + std::to_string(componentType) + ")";
    }
}

std::string typeName(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "unknown (" + std::to_string(type) + ")";
    }
}

template <class List>
std::string joinNames(const List& list, std::string (*name)(int)) {
    std::string out;
    for (int v : list) out += (out.empty() ? "" : " or ") + name(v);
    return out;
}

size_t componentSize(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

// glTF 2.0 section 3.11: normalized integers map to [0,1] (unsigned) or [-1,1] (signed).
float readComponent(const uint8_t* p, int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, p, 4);
        return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return static_cast<float>(p[0]) / 255.0f;
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t v;
        std::memcpy(&v, p, 1);
        return std::max(static_cast<float>(v) / 127.0f, -1.0f);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return static_cast<float>(v) / 65535.0f;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return std::max(static_cast<float>(v) / 32767.0f, -1.0f);
    }
    default: return 0.0f;
    }
}

uint32_t readIndex(const uint8_t* p, int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
    }
    default: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
    }
    }
}

// Where `count` elements of `elementSize` bytes, `stride` apart, starting `offset` bytes into
// buffer view `view` lie in memory; an error (without the file's name) when they do not fit.
struct Span {
    const uint8_t* data = nullptr;
    size_t stride = 0;
};

Result<Span> locate(const tinygltf::Model& gltf, int view, uint64_t offset, uint64_t count, uint64_t elementSize,
                    uint64_t strideWanted) {
    if (view < 0 || view >= static_cast<int>(gltf.bufferViews.size()))
        return Error{"refers to bufferView " + std::to_string(view) + ", but there are " +
                     std::to_string(gltf.bufferViews.size())};
    const tinygltf::BufferView& bv = gltf.bufferViews[static_cast<size_t>(view)];
    std::string viewName = "bufferViews[" + std::to_string(view) + "]";
    if (bv.buffer < 0 || bv.buffer >= static_cast<int>(gltf.buffers.size()))
        return Error{viewName + " refers to buffer " + std::to_string(bv.buffer) + ", but there are " +
                     std::to_string(gltf.buffers.size())};
    const std::vector<unsigned char>& bytes = gltf.buffers[static_cast<size_t>(bv.buffer)].data;
    if (uint64_t(bv.byteOffset) + uint64_t(bv.byteLength) > bytes.size())
        return Error{viewName + " (" + std::to_string(bv.byteLength) + " bytes at offset " +
                     std::to_string(bv.byteOffset) + ") runs past the end of buffers[" +
                     std::to_string(bv.buffer) + "] (" + std::to_string(bytes.size()) + " bytes loaded)"};
    uint64_t stride = strideWanted ? strideWanted : (bv.byteStride ? bv.byteStride : elementSize);
    if (stride < elementSize)
        return Error{viewName + " byteStride " + std::to_string(stride) + " is smaller than one element (" +
                     std::to_string(elementSize) + " bytes)"};
    if (count > 0) {
        uint64_t end = offset + stride * (count - 1) + elementSize;
        if (end > bv.byteLength)
            return Error{"out of bounds of " + viewName + ": " + std::to_string(count) + " elements of " +
                         std::to_string(elementSize) + " bytes at offset " + std::to_string(offset) + " need " +
                         std::to_string(end) + " bytes, the view has " + std::to_string(bv.byteLength)};
    }
    return Span{bytes.data() + bv.byteOffset + offset, static_cast<size_t>(stride)};
}

template <class T>
bool contains(const std::vector<T>& list, T v) {
    return std::find(list.begin(), list.end(), v) != list.end();
}

// Replaces elements listed by a sparse accessor (glTF 2.0 section 3.6.2.3).
Status applySparse(const tinygltf::Model& gltf, const tinygltf::Accessor& acc, FloatArray& out) {
    const auto& sparse = acc.sparse;
    if (sparse.count < 0 || static_cast<size_t>(sparse.count) > out.count)
        return Error{"sparse.count " + std::to_string(sparse.count) + " exceeds count " + std::to_string(out.count)};
    int indexType = sparse.indices.componentType;
    if (indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        return Error{"sparse.indices component type " + componentTypeName(indexType) + " is not an unsigned integer"};
    uint64_t n = static_cast<uint64_t>(sparse.count);
    size_t valueSize = componentSize(acc.componentType) * static_cast<size_t>(out.components);
    Result<Span> indices = locate(gltf, sparse.indices.bufferView, uint64_t(std::max(sparse.indices.byteOffset, 0)),
                                  n, componentSize(indexType), componentSize(indexType));
    if (!indices) return Error{"sparse: " + indices.error()};
    Result<Span> values =
        locate(gltf, sparse.values.bufferView, uint64_t(std::max(sparse.values.byteOffset, 0)), n, valueSize, valueSize);
    if (!values) return Error{"sparse: " + values.error()};
    size_t c = static_cast<size_t>(out.components), size = componentSize(acc.componentType);
    for (size_t i = 0; i < n; ++i) {
        uint32_t target = readIndex(indices->data + i * indices->stride, indexType);
        if (target >= out.count)
            return Error{"sparse index " + std::to_string(target) + " is not below count " + std::to_string(out.count)};
        for (size_t k = 0; k < c; ++k)
            out.values[target * c + k] =
                readComponent(values->data + i * values->stride + k * size, acc.componentType);
    }
    return {};
}

}  // namespace

size_t accessorCount(const tinygltf::Model& gltf, int accessor) {
    if (accessor < 0 || accessor >= static_cast<int>(gltf.accessors.size())) return 0;
    return gltf.accessors[static_cast<size_t>(accessor)].count;
}

Result<FloatArray> readFloatAccessor(const std::string& path, const tinygltf::Model& gltf, int accessor,
                                     const AccessorSpec& spec) {
    if (accessor < 0 || accessor >= static_cast<int>(gltf.accessors.size()))
        return Error{path + ": " + spec.usage + " refers to accessor " + std::to_string(accessor) +
                     ", but there are " + std::to_string(gltf.accessors.size())};
    const tinygltf::Accessor& acc = gltf.accessors[static_cast<size_t>(accessor)];
    std::string where = path + ": accessors[" + std::to_string(accessor) + "] (" + spec.usage + "): ";
    if (!contains(spec.types, acc.type))
        return Error{where + "type " + typeName(acc.type) + ", expected " + joinNames(spec.types, typeName)};
    if (!contains(spec.componentTypes, acc.componentType))
        return Error{where + "componentType " + componentTypeName(acc.componentType) + ", expected " +
                     joinNames(spec.componentTypes, componentTypeName)};
    if (spec.expectedCount && acc.count != spec.expectedCount)
        return Error{where + "count " + std::to_string(acc.count) + ", expected " +
                     std::to_string(spec.expectedCount) + " (the POSITION count)"};
    FloatArray out;
    out.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(acc.type));
    out.count = acc.count;
    size_t c = static_cast<size_t>(out.components), size = componentSize(acc.componentType);
    out.values.assign(out.count * c, 0.0f);
    if (acc.bufferView >= 0) {  // without a view the elements are zeros (before sparse)
        Result<Span> span = locate(gltf, acc.bufferView, acc.byteOffset, acc.count, c * size, 0);
        if (!span) return Error{where + span.error()};
        for (size_t i = 0; i < out.count; ++i)
            for (size_t k = 0; k < c; ++k)
                out.values[i * c + k] =
                    readComponent(span->data + i * span->stride + k * size, acc.componentType);
    }
    if (acc.sparse.isSparse) {
        if (Status sparse = applySparse(gltf, acc, out); !sparse) return Error{where + sparse.error()};
    }
    return out;
}

Result<std::vector<uint32_t>> readIndexAccessor(const std::string& path, const tinygltf::Model& gltf,
                                                int accessor, const std::string& usage) {
    if (accessor < 0 || accessor >= static_cast<int>(gltf.accessors.size()))
        return Error{path + ": " + usage + " refers to accessor " + std::to_string(accessor) +
                     ", but there are " + std::to_string(gltf.accessors.size())};
    const tinygltf::Accessor& acc = gltf.accessors[static_cast<size_t>(accessor)];
    std::string where = path + ": accessors[" + std::to_string(accessor) + "] (" + usage + "): ";
    if (acc.type != TINYGLTF_TYPE_SCALAR)
        return Error{where + "type " + typeName(acc.type) + ", expected SCALAR"};
    std::vector<int> allowed = {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT};
    if (!contains(allowed, acc.componentType))
        return Error{where + "componentType " + componentTypeName(acc.componentType) + ", expected " +
                     joinNames(allowed, componentTypeName)};
    if (acc.sparse.isSparse) return Error{where + "sparse index accessors are not supported"};
    if (acc.bufferView < 0) return Error{where + "has no bufferView"};
    size_t size = componentSize(acc.componentType);
    Result<Span> span = locate(gltf, acc.bufferView, acc.byteOffset, acc.count, size, 0);
    if (!span) return Error{where + span.error()};
    std::vector<uint32_t> out(acc.count);
    for (size_t i = 0; i < acc.count; ++i) out[i] = readIndex(span->data + i * span->stride, acc.componentType);
    return out;
}

}  // namespace frond
