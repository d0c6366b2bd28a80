// A field the device cannot draw is refused before it is built (issue 22): its segment matrices
// must fit one storage buffer (maxStorageBufferRange) and, one copy per frame in flight, the
// device's memory. requireFieldOnDevice says so in one line (the commands run it as createStage's
// FieldCheck, tests/unit/field_check_test.cpp, before the field's arrays are allocated).
#include <cstdint>
#include <string>

#include "engine/base/memory.h"
#include "tests/gpu/gpu_test.h"

namespace frond {
namespace {

using test::GpuTest;

uint64_t segmentsInRange(const gpu::Context& ctx) {
    return uint64_t(ctx.properties.limits.maxStorageBufferRange) / sizeof(SegmentMatrix);
}

TEST_F(GpuTest, FieldWhoseMatricesFitOneStorageBufferIsLetThrough) {
    EXPECT_NO_THROW(gpu::requireFieldOnDevice(ctx, 100, 42100, 2));
    EXPECT_NO_THROW(gpu::requireFieldOnDevice(ctx, 1, segmentsInRange(ctx), 1));
}

TEST_F(GpuTest, FieldWhoseMatricesExceedOneStorageBufferIsRefusedNamingTheLimit) {
    try {
        gpu::requireFieldOnDevice(ctx, 7, segmentsInRange(ctx) + 1, 2);
        FAIL() << "a field over maxStorageBufferRange was let through";
    } catch (const OutOfMemory& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("drawing 7 plants"), std::string::npos) << what;
        EXPECT_NE(what.find(std::to_string(segmentsInRange(ctx) + 1) + " segments"), std::string::npos) << what;
        EXPECT_NE(what.find("maxStorageBufferRange"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace frond
