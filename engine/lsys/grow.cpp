// Placeholder until the turtle and mesher land (issue 19).
#include "engine/lsys/grow.h"

namespace frond::lsys {

Result<GrownPlant> growPlant(const Grammar& g, uint32_t, int, const GrowLimits&) { return Error{g.file + ": not built yet"}; }
Result<GrownPlant> growPlant(const Grammar& g, const ModuleString&, int, const GrowLimits&) { return Error{g.file + ": not built yet"}; }

}  // namespace frond::lsys
