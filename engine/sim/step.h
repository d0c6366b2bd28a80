// The motion model's per-segment step, compiled once per instruction set (engine/sim/step.cpp
// over engine/sim/step-inl.h) and called here: one lane for a plant's SimState (stepSim,
// createSim's rest shape, deflectionRotation), a lane per plant for a SimBatch (stepBatch).
// Internal to engine/sim: sim.h and batch.h are the public contracts.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace frond {

struct SimState;
struct BatchVariant;

// What one plant's step reads besides its segments: createSim's constants from the SimDef.
struct StepConstants {
    float growth[2][3] = {};       // [stem, leaf][axis]: AxisTiming's four
    float restoreTime[2][3] = {};
    float speed[2][3] = {};
    float totalTime[2][3] = {};
    float segmentFraction = 1.0f, gravity = 0.0f;
    float restorationThreshold = 0.0f, restorationStart = 0.0f, restorationWindDrop = 0.1f;
    float flutter = 0.0f;
};
StepConstants stepConstants(const SimState& state);

// The factor with which a followed value closes its gap in one step: exact for a still target at
// any dt (docs/motion-model.md, "following").
inline float followFactor(float dt, float responseTime) { return 1.0f - std::exp(-dt / responseTime); }

namespace sim_layout {

// Per segment of a variant (BatchVariant::constants).
enum : size_t {
    kRelativeFrame = 0,    // C_s, w x y z
    kInverseRigidity = 4,
    kRest = 7,             // rest deflection
    kRelativeOffset = 10,
    kFrameConjugate = 13,  // F_s^-1, w x y z
    kOrigin = 17,          // o_s
    kRestGravity = 20,     // SimState::restGravity
    kWindGain = 23,        // SimState::windGain
    kFlutterPhase = 24,    // SimState::flutterPhase
    kVariantFloats = 28,
};

// Per segment of a batch, each SimBatch::width floats (SimBatch::state); the field names of the
// step's state, for SimState as for a batch.
enum : size_t {
    kDeflection = 0,
    kShown = 3,
    kTimer = 6,
    kForce = 9,
    kMode = 12,  // 0 following, 1 restoration, 2 oscillation (AxisMode as a float)
    kFrame = 15, // W_s, w x y z
    kStateFloats = 19,
};

// Per segment of a batch's scratch: the tracker W_parent C_s that the last forward pass formed
// (or loadLane), which the next step reads (w x y z), and the posed origin of the matrix pass.
enum : size_t { kTracker = 0, kPosedOrigin = 4, kScratchFloats = 7 };

// Per segment of a batch's forces (SimBatch::forces): SimState's external, ride, contact and
// heldExternal.
enum : size_t { kExternal = 0, kRide = 3, kContact = 4, kHeldExternal = 5, kForceFloats = 6 };

}  // namespace sim_layout

struct StepArgs {
    const BatchVariant* variant;
    float* state;
    float* scratch;
    const float* wind;  // [3][width]
    const float* wave;  // [4][width]: each lane's flutterWave for this step
    float* heldWind;    // [kBatchLanes], SimBatch::heldWind
    float* forces;      // SimBatch::forces, or null when no lane has any
    uint32_t lanes, width;
    float alpha, dt;
};

struct MatrixArgs {
    const BatchVariant* variant;
    const float* state;
    float* scratch;
    const float* placement;  // [12][width]
    float* const* out;
    uint32_t lanes, width;
};

// The best instruction set's kernels (HWY_DYNAMIC_DISPATCH).
namespace kernel {
void stepPlant(SimState& state, glm::vec3 wind, float dt, float alpha);  // stepSim after its checks (reads state.time)
void restShape(SimState& state);       // createSim's rest deflections, frames and restGravity
void localRotations(SimState& state);  // local and chainRotation from shown
glm::quat deflectionRotation(glm::vec3 c);
glm::quat tracker(glm::quat parentFrame, glm::quat relativeFrame);  // W_parent C_s as the step forms it
glm::vec2 deflectionToward(glm::vec3 direction);
void stepLanes(const StepArgs& args);
void matrixLanes(const MatrixArgs& args);
const char* targetName();
// Highway's targets that this build carries and this CPU runs, best first (bits of HWY_TARGETS),
// as they were before any restrictTargets.
std::vector<int64_t> availableTargets();
const char* targetName(int64_t target);  // Highway's name of one target bit, e.g. "AVX2"
// Dispatch to `target` (one of availableTargets()) or, with 0, to the best again; process-wide.
void restrictTargets(int64_t target);
}  // namespace kernel

}  // namespace frond
