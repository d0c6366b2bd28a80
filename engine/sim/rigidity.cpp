// Rigidity falloff profiles. The distance is measured as a fraction of the part's length, so that
// the profile does not change with the segment count (paper 2.1: the count sets only the detail
// of the movement); sim.cpp samples it at each segment's origin. u = 0 (the part's root) is
// clamped to 1e-3, so 1/distance stays finite.
#include "engine/sim/rigidity.h"

#include <algorithm>

namespace frond {

const char* rigidityProfileName(RigidityProfile profile) {
    switch (profile) {
    case RigidityProfile::InverseDistance: return "inverse-distance";
    case RigidityProfile::Linear: return "linear";
    case RigidityProfile::Constant: return "constant";
    }
    return "unknown";
}

RigidityDef defaultRigidityDef(PartKind kind) {
    RigidityDef def;
    def.profile = RigidityProfile::InverseDistance;
    if (kind == PartKind::Stem) {
        // Round: the same across model X and model Z (the stem's x and y, segment.cpp), so the
        // stem bends alike for wind from any side; stiff along itself.
        def.rigidity = glm::vec3(0.85f, 0.85f, 8.0f);
    } else {
        // A leaf blade bends easily through its surface (y) and hardly in its own plane (x).
        def.rigidity = glm::vec3(0.8f, 0.3f, 4.0f);
    }
    return def;
}

glm::vec3 rigidityAt(const RigidityDef& def, float u) {
    // Guard a degenerate u (a zero-length part) rather than divide by zero.
    float clamped = std::clamp(u, 1e-3f, 1.0f);
    switch (def.profile) {
    case RigidityProfile::InverseDistance: return def.rigidity / clamped;
    case RigidityProfile::Linear: return def.rigidity * (def.rootRatio + (1.0f - def.rootRatio) * clamped);
    case RigidityProfile::Constant: return def.rigidity;
    }
    return def.rigidity;
}

}  // namespace frond
