#include "engine/api/convert.h"

#include <cmath>
#include <cstdio>

namespace frond::api {

namespace {

Error invalid(const char* field, const char* range, double value) {
    char line[200];
    std::snprintf(line, sizeof line, "FieldDesc.%s: must be %s, got %g", field, range, value);
    return Error{ErrorCode::InvalidArgument, line};
}

// The scene format's ranges (engine/scene/scene.cpp readPlant and readField), so that a host
// gets the limits a scene file has.
Expected<void> checkDesc(const FieldDesc& d) {
    struct Range {
        const char* field;
        double value, lo, hi;
        const char* text;
    };
    const GeneratedPlant& p = d.plant;
    const Range ranges[] = {
        {"segments", double(d.segments), 1, double(kMaxSegments), "in [1, 256]"},
        {"plants", double(d.plants), 1, double(kMaxPlants), "in [1, 100000]"},
        {"plant.leaves", double(p.leaves), 0, double(kMaxLeaves), "in [0, 1000]"},
        {"plant.stemHeight", double(p.stemHeight), 1e-3, 100.0, "in [0.001, 100] m"},
        {"plant.stemRadius", double(p.stemRadius), 1e-5, 10.0, "in [1e-05, 10] m"},
        {"plant.leafLength", double(p.leafLength), 1e-4, 100.0, "in [0.0001, 100] m"},
        {"plant.leafWidth", double(p.leafWidth), 1e-5, 100.0, "in [1e-05, 100] m"},
        {"plant.potHeight", double(p.potHeight), 0.0, 100.0, "in [0, 100] m"},
        {"plant.potRadius", double(p.potRadius), 1e-4, 100.0, "in [0.0001, 100] m"},
        {"plant.leafStart", double(p.leafStart), 0.0, 1.0, "in [0, 1]"},
        {"spacing", double(d.spacing), 0.0, 1e4, "in [0, 10000] m"},
        {"gustStrength", double(d.gustStrength), 0.0, 1e3, "in [0, 1000]"},
        {"layout", double(int(d.layout)), 0, 1, "Grid (0) or Scatter (1)"},
        {"windSeed", double(d.windSeed), 0, 2147483647.0, "in [0, 2147483647]"},
        // The scene format's cut_at (-1: never), without its in-between negatives: a host
        // that asks for a cut at -0.5 s has made a mistake, not asked for none.
        {"cutAt", d.cutAt == -1.0 ? 0.0 : d.cutAt, 0.0, 1e6, "-1 (never) or in [0, 1e6] s"},
        {"rainRate", double(d.rainRate), 0.0, double(kMaxRainRate), "in [0, 100000] drops/s/m^2"},
    };
    for (const Range& r : ranges)
        if (!(r.value >= r.lo && r.value <= r.hi)) return invalid(r.field, r.text, r.value);
    if (p.seed > 2147483647u) return invalid("plant.seed", "in [0, 2147483647]", double(p.seed));
    return {};
}

}  // namespace

Expected<Scene> sceneOf(const FieldDesc& d) {
    if (Expected<void> ok = checkDesc(d); !ok) return ok.error();
    Scene s = defaultScene();
    const GeneratedPlant& p = d.plant;
    s.plant.seed = p.seed;
    s.plant.leafCount = p.leaves;
    s.plant.stemHeight = p.stemHeight;
    s.plant.stemRadius = p.stemRadius;
    s.plant.leafLength = p.leafLength;
    s.plant.leafWidth = p.leafWidth;
    s.plant.potHeight = p.potHeight;
    s.plant.potRadius = p.potRadius;
    s.plant.leafStart = p.leafStart;
    s.model.file = d.plantFile;
    s.segments = d.segments;
    s.field.plants = d.plants;
    s.field.layout = d.layout == Layout::Scatter ? FieldLayout::Scatter : FieldLayout::Grid;
    s.field.spacing = d.spacing;
    s.field.seed = d.fieldSeed;
    s.motion.dt = d.dt;
    s.wind.vector = toGlm(d.wind);
    s.wind.randomised = d.randomWind;
    s.wind.seed = d.windSeed;
    s.wind.cutAt = d.cutAt;
    s.gust.strength = d.gustStrength;
    s.sim = d.scalar ? SimPath::Scalar : SimPath::Batched;
    for (const Push& push : d.pushes)
        s.forces.pushes.push_back(PushDef{push.t0, push.t1, toGlm(push.point), toGlm(push.force)});
    for (const Sphere& sphere : d.spheres) {
        ColliderDef c;
        c.radius = sphere.radius;
        for (const SphereKey& key : sphere.path) c.path.push_back(ColliderKey{key.t, toGlm(key.centre)});
        s.forces.colliders.push_back(std::move(c));
    }
    s.forces.rain.rate = d.rainRate;  // as --rain: the rate alone, the drop's impulse and seed frond's
    // The engine's own checks name its fields (sim.dt, wind.vector.x, forces...): "FieldDesc:"
    // says whose they are.
    for (const Status& valid : {validateSimDef(s.motion), validateWindDef(s.wind), validateForcesDef(s.forces)})
        if (!valid) return Error{ErrorCode::InvalidArgument, "FieldDesc: " + valid.error()};
    return s;
}

TraceRow fromTraceRow(const frond::TraceRow& r) {
    TraceRow out;
    out.t = r.t;
    out.wind = fromGlm(r.wind);
    out.stemTip = fromGlm(r.stemTip);
    out.leafTip = fromGlm(r.leafTip);
    out.leafNormal = fromGlm(r.leafNormal);
    out.restoring = r.restoring;
    out.oscillating = r.oscillating;
    out.push = fromGlm(r.push);
    out.maxPenetration = r.maxPenetration;
    out.maxPenetrationAfter = r.maxPenetrationAfter;
    out.rainHits = r.rainHits;
    return out;
}

std::vector<SegmentRest> restOf(const Skeleton& skeleton, std::span<const Part> parts, const SimState& state) {
    std::vector<SegmentRest> out;
    out.reserve(skeleton.segments.size());
    for (size_t i = 0; i < skeleton.segments.size(); ++i) {
        const Segment& g = skeleton.segments[i];
        SegmentRest r;
        r.parent = g.parent;
        r.part = g.part;
        r.kind = g.part < 0 ? PartKind::Static : PartKind(int(parts[size_t(g.part)].kind));
        r.indexInPart = g.indexInPart;
        r.origin = fromGlm(g.origin);
        r.frame[0] = g.frame.x;
        r.frame[1] = g.frame.y;
        r.frame[2] = g.frame.z;
        r.frame[3] = g.frame.w;
        r.length = g.length;
        r.radius = g.radius;
        // The anchor does not bend: no rigidity (the state keeps a placeholder of 1 there).
        const glm::vec3 inverse = g.part >= 0 && i < state.inverseRigidity.size() ? state.inverseRigidity[i] : glm::vec3(0.0f);
        auto rigidity = [](float inv) { return inv > 0.0f ? 1.0f / inv : 0.0f; };
        r.rigidity = Vec3{rigidity(inverse.x), rigidity(inverse.y), rigidity(inverse.z)};
        out.push_back(r);
    }
    return out;
}

}  // namespace frond::api
