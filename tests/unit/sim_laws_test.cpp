// The paper's closed-form laws (sim_laws.inc) on the CPU paths, scalar and batched;
// tests/gpu/sim_laws_device_test.cpp runs the same tests on the compute path.
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {
using SimLawsPaths = test::OnEveryCpuPath;
}  // namespace
}  // namespace frond

#include "tests/unit/sim_laws.inc"
#include "tests/unit/wind_field_laws.inc"

namespace frond {
namespace {
FROND_ON_EVERY_CPU_PATH(SimLaws);
FROND_ON_EVERY_CPU_PATH(WindFieldLaws);
}  // namespace
}  // namespace frond
