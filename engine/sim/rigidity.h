// Rigidity (paper section 2.2): how strongly a segment resists a force, per axis of its local
// frame (x across, y the surface normal, z along the segment), falling off with the segment's
// distance from the root of its part (the plant's root for the stem, the stem for a leaf).
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "engine/plant/plant.h"

namespace frond {

enum class RigidityProfile : uint8_t {
    InverseDistance,  // rigidity / u, the paper's Figure 2 (1 / distance)
    Linear,           // from rootRatio * rigidity at the root down to rigidity at the tip
    Constant,         // rigidity everywhere
};

const char* rigidityProfileName(RigidityProfile profile);

// Rigidity of one kind of part. `rigidity` is the value at the part's tip end (u = 1) per local
// axis, in wind units per unit of effective wind (see docs/motion-model.md); it is also the
// part's rigidity that sets its restoration and oscillation timing.
struct RigidityDef {
    glm::vec3 rigidity{1.0f};
    RigidityProfile profile = RigidityProfile::InverseDistance;
    float rootRatio = 5.0f;  // Linear only: rigidity at the root over rigidity at the tip
};

// Stems are stiffer than leaves on every axis; y (the surface normal) is the softest bending
// axis, so wind along y has the larger effect (paper Figure 12), and z (along the segment) the
// stiffest.
RigidityDef defaultRigidityDef(PartKind kind);

// Rigidity at fraction u (0 <= u <= 1, clamped below to 1e-3) of a part's length from its root.
glm::vec3 rigidityAt(const RigidityDef& def, float u);

}  // namespace frond
