// From a grammar to a frond plant: derive the string (grammar.h), walk the turtle over it
// (turtle.h) and mesh what it drew into the same ModelMesh a glTF file gives (engine/model),
// so that the run-time cut (segmentPlant) rigs it like any other plant. Every branch axis (the
// F's from the root, or between a '[' and its ']') becomes one stem part, a tapered tube
// along the turtle's path (Part::curve), hanging from the stem it branched from; every
// surface (~leaf, ~petal, ~blade) and polygon ({ . }) becomes a leaf part hanging from the
// stem it grows from. A stem's Part::stiffness grows with its width (docs/motion-model.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/result.h"
#include "engine/lsys/grammar.h"
#include "engine/model/model.h"

namespace frond::lsys {

struct GrowLimits {
    DeriveLimits derive;
    uint64_t maxSegments = 200'000;  // parts x segmentsPerPart of one plant
    uint64_t maxVertices = 4'000'000;
};

struct GrownPlant {
    ModelMesh model;         // parts, one material per colour index, per-vertex colours, no
                             // images; uvs all zero
    std::vector<int> depth;  // per part: a stem's branch depth (0 the main axis, 1 its branches,
                             // ...); a leaf one past the stem it grows from, 0 on the anchor
    uint64_t modules = 0;    // of the derived string
    double deriveMs = 0.0, meshMs = 0.0;  // wall time of derive() and of turtle plus meshing
};

// Derives `grammar` with `seed` and grows the plant. segmentsPerPart is only used for the
// maxSegments limit. An Error names the file and what is wrong (a step of the derivation, a
// turtle module, a limit with its value).
Result<GrownPlant> growPlant(const Grammar& grammar, uint32_t seed, int segmentsPerPart,
                             const GrowLimits& limits = {});

// The same for a string already derived (tests, frond info --string).
Result<GrownPlant> growPlant(const Grammar& grammar, const ModuleString& string, int segmentsPerPart,
                             const GrowLimits& limits = {});

}  // namespace frond::lsys
