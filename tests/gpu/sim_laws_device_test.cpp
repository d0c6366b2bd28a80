// The paper's closed-form laws (tests/unit/sim_laws.inc) on the compute path: the unit binary's
// test bodies, with their expectations and tolerances, stepped by shaders/sim.comp on the
// device. Each step is one submission and a readback of the whole state (engine/gpu/sim_pass.h,
// as engine/app/trace_device.cpp steps a trace), so that a test reads the state after every
// step as it does on the CPU paths.
#include <algorithm>
#include <cmath>
#include <memory>
#include <span>

#include "engine/gpu/sim_pass.h"
#include "gpu_test.h"
#include "tests/unit/sim_test_util.h"

namespace frond {
namespace {

// A started stage on the device: its own sim pass and an unread buffer of matrices.
class DeviceRun {
public:
    DeviceRun(const gpu::Context& ctx, Stage& stage) : ctx_(&ctx), stage_(&stage) {
        matrices_ = gpu::createBuffer(ctx, std::max<size_t>(stage.matrices.size(), 1) * sizeof(SegmentMatrix),
                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::Device);
        pass_ = gpu::createSimPass(ctx, stage, {&matrices_, 1}, 1);
    }
    ~DeviceRun() {
        gpu::destroySimPass(*ctx_, pass_);
        gpu::destroyBuffer(*ctx_, matrices_);
    }
    DeviceRun(const DeviceRun&) = delete;
    DeviceRun& operator=(const DeviceRun&) = delete;

    // One step with the winds the caller writes (plant p's at [p]), then the state read back
    // (its time the stage's clock, which `moveClock` moves past the step).
    template <class WriteWinds, class MoveClock>
    bool step(WriteWinds&& writeWinds, MoveClock&& moveClock) {
        if (!writeWinds(gpu::prepareSimFrame(pass_, 0, 1))) return false;
        writePlantForces(*stage_, 1, gpu::simSteps(pass_, 0), gpu::simForceRecords(pass_, 0));
        gpu::runSimPass(*ctx_, pass_, 0);
        moveClock();
        gpu::readSimState(*ctx_, pass_, *stage_);
        return true;
    }

private:
    const gpu::Context* ctx_;
    Stage* stage_;
    gpu::Buffer matrices_;
    gpu::SimPass pass_;
};

// One plant's state as a one-plant stage (its skeleton, placed at the origin unturned, no
// forces), stepped under the winds the test gives.
class DevicePlantOf : public test::DevicePlant {
public:
    DevicePlantOf(const gpu::Context& ctx, SimState& state, const Skeleton& skeleton, const SimDef& def)
        : state_(&state) {
        stage_.variants.resize(1);
        stage_.variants[0].skeleton = skeleton;
        stage_.plants.resize(1);
        stage_.matrices.resize(skeleton.segments.size());
        StageMotion& m = stage_.motion;
        m.active = true;
        m.path = SimPath::Compute;
        m.def = def;
        m.sims = {state};
        m.time = state.time;  // flutter's clock starts there (uploadSimState)
        run_ = std::make_unique<DeviceRun>(ctx, stage_);
    }
    bool step(glm::vec3 wind, float dt) override {
        // The pass steps at the def's dt only; and it refuses nothing, so refuse as stepSim does.
        if (dt != stage_.motion.def.dt) {
            ADD_FAILURE() << "the device plant steps at dt " << stage_.motion.def.dt << " only, asked for " << dt;
            return false;
        }
        if (!(std::isfinite(wind.x) && std::isfinite(wind.y) && std::isfinite(wind.z))) return false;
        run_->step(
            [&](std::span<glm::vec4> winds) {
                winds[0] = glm::vec4(wind, 0.0f);
                return true;
            },
            [&] { stage_.motion.time = state_->time + double(dt); });  // as stepSim moves it
        *state_ = stage_.motion.sims[0];
        return true;
    }

private:
    SimState* state_;
    Stage stage_;
    std::unique_ptr<DeviceRun> run_;
};

class DeviceStageOf : public test::DeviceStage {
public:
    DeviceStageOf(const gpu::Context& ctx, Stage& stage) : stage_(&stage), run_(ctx, stage) {}
    bool step() override {
        return run_.step([&](std::span<glm::vec4> winds) { return writePlantWinds(*stage_, 1, winds); },
                         [&] { advanceClock(*stage_, 1); });
    }

private:
    Stage* stage_;
    DeviceRun run_;
};

// The compute path for a suite of sim_laws.inc: a validated device per test (GpuTest), on which
// test::PathStepper and test::StageStepper step.
class OnComputePath : public test::GpuTest, public ::testing::WithParamInterface<SimPath> {
protected:
    void SetUp() override {
        test::GpuTest::SetUp();
        if (HasFatalFailure()) return;
        test::currentPath() = SimPath::Compute;
        const gpu::Context* device = &ctx;
        test::computePath().plant = [device](SimState& state, const Skeleton& skeleton, const SimDef& def) {
            return std::unique_ptr<test::DevicePlant>(new DevicePlantOf(*device, state, skeleton, def));
        };
        test::computePath().stage = [device](Stage& stage) {
            return std::unique_ptr<test::DeviceStage>(new DeviceStageOf(*device, stage));
        };
    }
    void TearDown() override {
        test::computePath() = {};
        test::currentPath() = SimPath::Scalar;
        test::GpuTest::TearDown();
    }
};

using SimLawsPaths = OnComputePath;

}  // namespace
}  // namespace frond

#include "tests/unit/sim_laws.inc"
#include "tests/unit/wind_field_laws.inc"

namespace frond {
namespace {
INSTANTIATE_TEST_SUITE_P(Device, SimLaws, ::testing::Values(SimPath::Compute), test::pathName);
INSTANTIATE_TEST_SUITE_P(Device, WindFieldLaws, ::testing::Values(SimPath::Compute), test::pathName);
}  // namespace
}  // namespace frond
