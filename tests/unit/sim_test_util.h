// Small skeletons built by hand and the generated default plant, for the motion model's tests.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/plant/plant.h"
#include "engine/sim/batch.h"
#include "engine/sim/sim.h"
#include "engine/sim/trace.h"

namespace frond::test {

// The CPU paths every behaviour test of the motion model runs on: a suite derived from
// OnEveryCpuPath and instantiated with FROND_ON_EVERY_CPU_PATH runs each of its tests once per
// path, and the helpers below (settleUnder, stepper, path) step on the test's path. The compute
// path is held to these by tests/gpu/sim_compute_test.cpp: its tips match the scalar path's
// within 1e-4 m over randomised wind, cuts, gusts, 600 s and every figure scene, rather than
// each suite being run again on the device (a submission and a readback a step).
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
    return info.param == SimPath::Scalar ? "Scalar" : "Batched";
}

#define FROND_ON_EVERY_CPU_PATH(Suite) \
    INSTANTIATE_TEST_SUITE_P(Paths, Suite, ::testing::Values(SimPath::Scalar, SimPath::Batched), test::pathName)

// Steps `state` on the current test's path.
inline PlantStepper stepper(SimState& state) { return PlantStepper(state, currentPath()); }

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

// Runs `steps` steps under a constant wind and returns the state.
inline SimState settleUnder(const Skeleton& skeleton, const std::vector<Part>& parts, const SimDef& def,
                            glm::vec3 wind, int steps) {
    SimState state = *createSim(skeleton, parts, def);
    PlantStepper step(state, currentPath());
    for (int i = 0; i < steps; ++i) step.step(wind, def.dt);
    return state;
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
