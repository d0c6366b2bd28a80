// Small skeletons built by hand and the generated default plant, for the motion model's tests,
// and the paths they step on.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/plant/plant.h"
#include "engine/sim/batch.h"
#include "engine/sim/sim.h"
#include "engine/sim/trace.h"
#include "engine/sim/wind.h"
#include "engine/stage/stage.h"

namespace frond::test {

// The length of the long stability runs (rain, the random walk): 100,000 steps, a tenth of that
// under AddressSanitizer. A step costs about 15 times as much there (the two rain runs took 567 s
// of the sanitizer suite's 960 s of test time); the sanitizers look for memory and undefined-
// behaviour faults in the code a run executes, and a tenth of the run executes the same step,
// rain and random-walk code. The full length, and the bounds after it, are held by the release
// suite, which runs every one of these tests too.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr int kLongRunSteps = 10000;
#else
inline constexpr int kLongRunSteps = 100000;
#endif

// The CPU paths every behaviour test of the motion model runs on: a suite derived from
// OnEveryCpuPath and instantiated with FROND_ON_EVERY_CPU_PATH runs each of its tests once per
// path, and the helpers below (settleUnder, stepper, PathStepper, tracePath, StageStepper) step
// on the test's path. The closed-form laws (sim_laws.inc) also run on the compute path, in the
// GPU test binary, which installs computePath() (tests/gpu/sim_laws_device_test.cpp); the other
// suites' compute-path check is tests/gpu/sim_compute_test.cpp (every segment of every figure
// and force scene against the scalar path).
inline SimPath& currentPath() {
    static SimPath path = SimPath::Scalar;
    return path;
}

class OnEveryCpuPath : public ::testing::TestWithParam<SimPath> {
protected:
    void SetUp() override { currentPath() = GetParam(); }
    void TearDown() override { currentPath() = SimPath::Scalar; }
};

inline std::string pathName(const ::testing::TestParamInfo<SimPath>& info) {
    return info.param == SimPath::Scalar ? "Scalar" : info.param == SimPath::Batched ? "Batched" : "Compute";
}

#define FROND_ON_EVERY_CPU_PATH(Suite) \
    INSTANTIATE_TEST_SUITE_P(Paths, Suite, ::testing::Values(SimPath::Scalar, SimPath::Batched), test::pathName)

// Steps `state` on the current test's path.
inline PlantStepper stepper(SimState& state) { return PlantStepper(state, currentPath()); }

// The compute path as the GPU test binary steps it: one plant's state (its skeleton's, stepped
// at def.dt) or a started stage's plants (their own winds, the stage's clock moved), each step
// dispatched, waited for and read back into the SimState, so that a test reads the state after
// every step as on a CPU path. Empty in the unit binary, which has no device.
class DevicePlant {
public:
    virtual ~DevicePlant() = default;
    virtual bool step(glm::vec3 wind, float dt) = 0;  // as PlantStepper::step
};
class DeviceStage {
public:
    virtual ~DeviceStage() = default;
    virtual bool step() = 0;  // as stepStage then syncPlantStates
};
struct ComputePath {
    std::function<std::unique_ptr<DevicePlant>(SimState&, const Skeleton&, const SimDef&)> plant;
    std::function<std::unique_ptr<DeviceStage>(Stage&)> stage;
};
inline ComputePath& computePath() {
    static ComputePath path;
    return path;
}

inline void requireComputePath() {
    if (!computePath().plant || !computePath().stage)
        throw std::logic_error("the compute path runs only in frond_gpu_tests, which installs test::computePath()");
}

// One plant stepped on the current test's path, the compute path included; `state` must
// outlive it, and changes made to it between steps are not seen (as PlantStepper's).
class PathStepper {
public:
    PathStepper(SimState& state, const Skeleton& skeleton, const SimDef& def) {
        if (currentPath() != SimPath::Compute) {
            cpu_.emplace(state, currentPath());
            return;
        }
        requireComputePath();
        device_ = computePath().plant(state, skeleton, def);
    }
    bool step(glm::vec3 wind, float dt) { return device_ ? device_->step(wind, dt) : cpu_->step(wind, dt); }

private:
    std::optional<PlantStepper> cpu_;
    std::unique_ptr<DevicePlant> device_;
};

// A started stage stepped one fixed step at a time on the current test's path, its plants'
// states (StageMotion::sims) brought up to date after every step.
class StageStepper {
public:
    explicit StageStepper(Stage& stage) : stage_(&stage) {
        if (currentPath() != SimPath::Compute) return;
        requireComputePath();
        device_ = computePath().stage(stage);
    }
    bool step() {
        if (device_) return device_->step();
        if (!stepStage(*stage_)) return false;
        syncPlantStates(*stage_);
        return true;
    }

private:
    Stage* stage_;
    std::unique_ptr<DeviceStage> device_;
};

// One part of `count` segments of `length` metres from the origin along `direction`, with
// surface normal `normal` (perpendicular to direction), hanging from the anchor.
struct Chain {
    std::vector<Part> parts;
    Skeleton skeleton;
};

inline Chain makeChain(PartKind kind, glm::vec3 direction, glm::vec3 normal, int count = 20, float length = 0.2f) {
    Chain chain;
    Part part;
    part.kind = kind;
    part.axisStart = glm::vec3(0.0f);
    part.axisEnd = direction * length;
    part.normal = normal;
    chain.parts.push_back(part);
    chain.skeleton.segmentsPerPart = count;
    chain.skeleton.partFirstSegment = {1};
    chain.skeleton.segments.push_back(Segment{});
    glm::vec3 x = glm::cross(normal, direction);
    glm::quat frame = glm::normalize(glm::quat_cast(glm::mat3(x, normal, direction)));
    float segmentLength = length / static_cast<float>(count);
    for (int i = 0; i < count; ++i) {
        Segment s;
        s.parent = i == 0 ? 0 : i;
        s.part = 0;
        s.indexInPart = i;
        s.origin = direction * (segmentLength * static_cast<float>(i));
        s.frame = frame;
        s.length = segmentLength;
        s.distance = s.distanceInPart = segmentLength * static_cast<float>(i);
        chain.skeleton.segments.push_back(s);
    }
    return chain;
}

// The paper's test plant: generatePlant(defaultPlantDef()) cut into 20 segments per part.
struct DefaultPlant {
    PlantMesh mesh;
    Skeleton skeleton;
};

inline const DefaultPlant& defaultPlant() {
    static const DefaultPlant plant = [] {
        DefaultPlant p;
        p.mesh = generatePlant(defaultPlantDef());
        p.skeleton = segmentPlant(p.mesh, 20);
        return p;
    }();
    return plant;
}

// The default scene as a field of `plants` under the wind `wind`, steady or (randomised) walking
// about it: where the stage tests' scenes start.
inline Scene fieldScene(int plants, glm::vec3 wind, bool randomised = false) {
    Scene scene = defaultScene();
    scene.field.plants = plants;
    scene.wind.vector = wind;
    scene.wind.randomised = randomised;
    return scene;
}

// Runs `steps` steps under a constant wind and returns the state.
inline SimState settleUnder(const Skeleton& skeleton, const std::vector<Part>& parts, const SimDef& def,
                            glm::vec3 wind, int steps) {
    SimState state = *createSim(skeleton, parts, def);
    PathStepper step(state, skeleton, def);
    for (int i = 0; i < steps; ++i) step.step(wind, def.dt);
    return state;
}

// traceSim on the current test's path (no forces). On the compute path its loop, with the
// device stepping: the same step count, winds (stepWind at each step's start) and rows.
inline std::vector<TraceRow> tracePath(const Skeleton& skeleton, std::span<const Part> parts, const SimDef& def,
                                       const WindDef& windDef, double seconds, int probe = -1) {
    if (currentPath() != SimPath::Compute) {
        Result<std::vector<TraceRow>> rows = traceSim(skeleton, parts, def, windDef, seconds, probe, currentPath());
        EXPECT_TRUE(rows) << rows.error();
        return rows ? *rows : std::vector<TraceRow>{};
    }
    SimState state = *createSim(skeleton, parts, def);
    Wind wind = createWind(windDef);
    PathStepper stepper(state, skeleton, def);
    const auto steps = static_cast<int64_t>(std::ceil(seconds / double(def.dt) * (1.0 - 1e-7) - 1e-9));
    std::vector<TraceRow> rows{traceRow(state, sampleWind(wind, 0.0), probe)};
    for (int64_t k = 0; k < steps; ++k) {
        const glm::vec3 w = stepWind(wind, stepStartTime(k, def.dt), def.dt);
        EXPECT_TRUE(stepper.step(w, def.dt));
        state.time = stepStartTime(k + 1, def.dt);
        rows.push_back(traceRow(state, w, probe));
    }
    return rows;
}

// FNV-1a over every field of every row (field by field: a TraceRow has padding bytes, whose
// values are not part of the row).
inline void hashBytes(uint64_t& h, const void* data, size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ULL;
}

inline uint64_t hashRows(const std::vector<TraceRow>& rows) {
    uint64_t h = 1469598103934665603ULL;
    for (const TraceRow& row : rows) {
        hashBytes(h, &row.t, sizeof row.t);
        for (const glm::vec3* v : {&row.wind, &row.stemTip, &row.leafTip, &row.leafNormal, &row.probe})
            hashBytes(h, v, sizeof *v);
        hashBytes(h, &row.restoring, sizeof row.restoring);
        hashBytes(h, &row.oscillating, sizeof row.oscillating);
        hashBytes(h, row.probeMode.data(), sizeof row.probeMode);
        hashBytes(h, &row.push, sizeof row.push);
        hashBytes(h, &row.maxPenetration, sizeof row.maxPenetration);
        hashBytes(h, &row.rainHits, sizeof row.rainHits);
    }
    return h;
}

}  // namespace frond::test
