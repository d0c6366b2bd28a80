#include "engine/model/frond_segments.h"

#include <cmath>

namespace frond {

namespace {

// Reads fields of one JSON object of the extension; the first failure is kept, naming the
// field, and every later read is a no-op, so that a parse reads as a list of fields.
struct Fields {
    const tinygltf::Value& object;
    std::string where;
    std::string* error;

    bool ok() const { return error->empty(); }
    void fail(const std::string& key, const std::string& what) {
        if (ok()) *error = where + "." + key + ": " + what;
    }
    const tinygltf::Value* get(const char* key) {
        if (!ok()) return nullptr;
        if (!object.Has(key)) {
            fail(key, "missing");
            return nullptr;
        }
        return &object.Get(key);
    }
    int integer(const char* key, int lo, int hi) {
        const tinygltf::Value* v = get(key);
        if (!v) return lo;
        if (!v->IsInt() || v->GetNumberAsInt() < lo || v->GetNumberAsInt() > hi) {
            fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
            return lo;
        }
        return v->GetNumberAsInt();
    }
    float number(const char* key, float lo) {
        const tinygltf::Value* v = get(key);
        if (!v) return lo;
        const double d = v->IsNumber() ? v->GetNumberAsDouble() : NAN;
        if (!std::isfinite(d) || d < double(lo) || std::fabs(d) > 3.4e38) {
            fail(key, "must be a finite number >= " + std::to_string(lo));
            return lo;
        }
        return float(d);
    }
    template <int N>
    glm::vec<N, float> vector(const char* key) {
        glm::vec<N, float> out(0.0f);
        const tinygltf::Value* v = get(key);
        if (!v) return out;
        if (!v->IsArray() || v->ArrayLen() != size_t(N)) {
            fail(key, "must be an array of " + std::to_string(N) + " numbers");
            return out;
        }
        for (int i = 0; i < N; ++i) {
            const tinygltf::Value& x = v->Get(i);
            const double d = x.IsNumber() ? x.GetNumberAsDouble() : NAN;
            if (!std::isfinite(d) || std::fabs(d) > 3.4e38) {
                fail(std::string(key) + "[" + std::to_string(i) + "]", "must be a finite number");
                return out;
            }
            out[i] = float(d);
        }
        return out;
    }
    std::string text(const char* key) {
        const tinygltf::Value* v = get(key);
        if (!v) return {};
        if (!v->IsString()) fail(key, "must be a string");
        return v->IsString() ? v->Get<std::string>() : std::string();
    }
};

const tinygltf::Value* array(Fields& f, const char* key, size_t lo, size_t hi) {
    const tinygltf::Value* v = f.get(key);
    if (v && (!v->IsArray() || v->ArrayLen() < lo || v->ArrayLen() > hi)) {
        f.fail(key, "must be an array of " + std::to_string(lo) + " to " + std::to_string(hi) + " objects");
        return nullptr;
    }
    return v;
}

}  // namespace

Result<FrondSegments> readFrondSegments(const tinygltf::Value& ext, const std::string& where, size_t joints) {
    std::string error;
    if (!ext.IsObject()) return Error{where + ": must be an object"};
    Fields top{ext, where, &error};
    if (top.integer("version", 1, 1) != 1 || !top.ok()) return Error{error};
    FrondSegments out;
    out.skeleton.segmentsPerPart = top.integer("segmentsPerPart", 1, 4096);
    const tinygltf::Value* parts = array(top, "parts", 0, 1u << 20);
    const tinygltf::Value* segments = array(top, "segments", 1, joints);
    if (!top.ok()) return Error{error};
    const int partCount = int(parts->ArrayLen());
    for (int i = 0; i < partCount && error.empty(); ++i) {
        const tinygltf::Value& o = parts->Get(i);
        Fields f{o, where + ".parts[" + std::to_string(i) + "]", &error};
        if (!o.IsObject()) {
            error = f.where + ": must be an object";
            break;
        }
        Part part;
        const std::string kind = f.text("kind");
        if (kind == "stem") part.kind = PartKind::Stem;
        else if (kind == "leaf") part.kind = PartKind::Leaf;
        else if (kind == "static") part.kind = PartKind::Static;
        else f.fail("kind", "must be \"stem\", \"leaf\" or \"static\", got \"" + kind + "\"");
        part.parent = f.integer("parent", -1, partCount - 1);  // parts come in any order
        if (part.parent == i) f.fail("parent", "must not be the part itself");
        part.stiffness = f.number("stiffness", 0.0f);
        out.skeleton.partFirstSegment.push_back(f.integer("firstSegment", -1, int(segments->ArrayLen()) - 1));
        out.parts.push_back(std::move(part));
    }
    const int count = int(segments->ArrayLen());
    bool rigid = count > 0 && segments->Get(0).IsObject() && segments->Get(0).Has("rigidity");
    for (int s = 0; s < count && error.empty(); ++s) {
        const tinygltf::Value& o = segments->Get(s);
        Fields f{o, where + ".segments[" + std::to_string(s) + "]", &error};
        if (!o.IsObject()) {
            error = f.where + ": must be an object";
            break;
        }
        Segment g;
        if (f.integer("joint", 0, int(joints) - 1) != s) f.fail("joint", "must be " + std::to_string(s) + " (joints in segment order)");
        // Segment 0 is the anchor; every other hangs from one before it (createSim's one pass).
        g.parent = s == 0 ? f.integer("parent", -1, -1) : f.integer("parent", 0, s - 1);
        g.part = s == 0 ? f.integer("part", -1, -1) : f.integer("part", 0, partCount - 1);
        g.indexInPart = f.integer("indexInPart", 0, out.skeleton.segmentsPerPart - 1);
        g.origin = f.vector<3>("origin");
        const glm::vec4 q = f.vector<4>("frame");
        const float norm = glm::length(q);
        if (f.ok() && std::fabs(norm - 1.0f) > 1e-3f) f.fail("frame", "must be a unit quaternion, has length " + std::to_string(norm));
        g.frame = glm::quat(q.w, q.x, q.y, q.z);
        g.length = f.number("length", 0.0f);
        g.distance = f.number("distance", 0.0f);
        g.distanceInPart = f.number("distanceInPart", 0.0f);
        g.radius = f.number("radius", 0.0f);
        if (rigid) {
            const glm::vec3 r = f.vector<3>("rigidity");
            if (f.ok() && !(r.x > 0.0f && r.y > 0.0f && r.z > 0.0f)) f.fail("rigidity", "must be > 0 on every axis");
            out.rigidity.push_back(r);
        }
        if (f.ok() && g.part >= 0 && out.parts[size_t(g.part)].kind == PartKind::Static)
            f.fail("part", "names a static part, which has no segments");
        out.skeleton.segments.push_back(g);
    }
    if (!error.empty()) return Error{error};
    // Each part's segments are contiguous from its firstSegment, as the cut lays them out.
    std::vector<int> first(size_t(partCount), -1);
    for (int s = count - 1; s > 0; --s) first[size_t(out.skeleton.segments[size_t(s)].part)] = s;
    for (int i = 0; i < partCount; ++i)
        if (out.skeleton.partFirstSegment[size_t(i)] != first[size_t(i)])
            return Error{where + ".parts[" + std::to_string(i) + "].firstSegment: must be " + std::to_string(first[size_t(i)]) +
                         ", the first segment of the part, got " + std::to_string(out.skeleton.partFirstSegment[size_t(i)])};
    return out;
}

}  // namespace frond
