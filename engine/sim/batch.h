// The motion model stepped for many plants at once (SimPath::Batched): plants of one variant
// share a skeleton, so up to kBatchLanes of them are stepped together, one SIMD lane a plant.
// The variant's constants (relative frames, rigidities, rest shape, timings) are stored once in
// a BatchVariant; a SimBatch holds only what differs per plant, structure-of-arrays, so that
// one vector instruction advances the same segment-axis of every plant. Highway picks the
// widest instruction set the CPU has at run time (AVX-512, AVX2, SSE4, ...); no -march is needed.
//
// The step is stepSim's own code (engine/sim/step-inl.h, written once over a Highway lane type):
// stepSim runs it with one lane on a SimState, stepBatch with a lane a plant, on the same
// instruction set, so a lane equals the plant stepped by stepSim bit for bit
// (tests/unit/sim_batch_test.cpp). docs/motion-model.md has the layout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/plant/plant.h"
#include "engine/sim/sim.h"
#include "engine/sim/step.h"

namespace frond {

inline constexpr uint32_t kBatchLanes = 16;

// What every plant of one variant shares, once: createSim's constants and the skeleton's rest
// frames and origins (for the segment matrices), in flat per-segment arrays.
struct BatchVariant {
    size_t segments = 0;
    std::vector<int32_t> parent;
    std::vector<uint8_t> isLeaf;
    std::vector<float> constants;  // kVariantFloats per segment (step.h's sim_layout names them)
    StepConstants law;
    float windResponseTime = 0.1f;
};

// `prototype` is createSim's state for `skeleton` (its constants are copied, its state is not).
// Without the skeleton the rest frames and origins are rebuilt from the prototype's relative
// ones (equal to float rounding).
BatchVariant createBatchVariant(const SimState& prototype, const Skeleton* skeleton = nullptr);

// Up to kBatchLanes plants of one variant. State per segment is [field][lane]: deflection,
// shown, timer, force and mode per axis, and the segment's frame W_s (sim.h), `width` floats a
// field. A batch of one plant is one lane wide, so its 19 fields lie in 76 contiguous bytes (as
// a SimState's do) and its step pays for one lane, not kBatchLanes; any other is kBatchLanes wide.
struct SimBatch {
    std::shared_ptr<const BatchVariant> variant;  // shared by the variant's batches
    uint32_t lanes = 0;              // lanes in use, 1 .. width; the rest step at rest
    uint32_t width = kBatchLanes;    // lanes stored per field: 1 or kBatchLanes
    std::vector<float> state;        // [segment][kStateFloats][width]
    std::vector<float> scratch;      // [segment][7][width]: trackers (the next step's), posed origins
    std::vector<float> placement;    // [12][width]: rows 0-2 of each lane's placement
    std::vector<float> forces;       // [segment][6][width]: SimState's external, ride, contact
                                     // and heldExternal; empty until a lane has forces
    float heldWind[kBatchLanes] = {};
    double time[kBatchLanes] = {};          // each lane's SimState::time, advanced by stepBatch
    float flutterOffset[kBatchLanes] = {};  // each lane's SimState::flutterOffset
};

// A batch of `lanes` plants of `variant`, each in `prototype`'s state (createSim's: at rest)
// and placed by the identity until setLanePlacement. One lane wide for lanes == 1.
SimBatch createBatch(std::shared_ptr<const BatchVariant> variant, const SimState& prototype, uint32_t lanes);
// Lane may lie beyond a one-lane batch's width: the batch then widens to kBatchLanes (allocates).
void setLanePlacement(SimBatch& batch, uint32_t lane, const glm::mat4& placement);

// Copies a plant's state into a lane, or a lane's state out into a SimState made by createSim
// for the same variant (its local rotations recomputed from the shown deflections, chainRotation
// from those, by stepSim's code). Neither allocates, except loadLane into a lane beyond a
// one-lane batch's width, which widens it to kBatchLanes first.
// A state with forces (SimState::forced) carries them into and out of the lane as well; from
// then on every step of the batch reads the forces of every lane (zero in the others).
void loadLane(SimBatch& batch, uint32_t lane, const SimState& state);
void storeLane(const SimBatch& batch, uint32_t lane, SimState& state);
// Only what forces.h's applyForces sets (external and ride), before a step; the lane keeps its
// own contact flags and held magnitudes. Allocates the first time.
void loadLaneForces(SimBatch& batch, uint32_t lane, const SimState& state);

// One step of every lane in use, lane l blowing with winds[l] (its model frame); what stepSim
// does to each plant. Returns -1, or the first lane whose wind is not finite (or, for any
// lane, dt outside (0, kMaxDt]), in which case nothing was stepped. No allocation.
int stepBatch(SimBatch& batch, std::span<const glm::vec3> winds, float dt);

// The segment matrices of every lane in use from the frames the step left (no second walk of
// the rotations): lane l's segment s goes to out[l] + 12 s, the three rows of the affine map
// from rest model space to world space, as SegmentMatrix (engine/skin/skin.h) lays them out.
void batchMatrices(SimBatch& batch, std::span<float* const> out);

// Segment-axes in restoration and in oscillation over the lanes in use.
ModeCounts countBatchModes(const SimBatch& batch);

// One plant stepped on a CPU path: Scalar steps `state` with stepSim; Batched steps it as lane 0
// of a one-plant batch, loaded from `state` when the stepper is made, and copies the lane back
// into `state` after every step, so that readers of a SimState (traces, the behaviour tests run
// on every path) see the batched step's result; changes made to `state` in between are not
// seen. Allocates only when constructed; `state` must outlive the stepper.
class PlantStepper {
public:
    PlantStepper(SimState& state, SimPath path);
    bool step(glm::vec3 wind, float dt);  // as stepSim (with the state's forces, if any)
    void reload();                        // after `state` was changed (resolveColliders)
    SimState& state() { return *state_; }

private:
    SimState* state_;
    SimPath path_;
    SimBatch batch_;
};

// The name of the instruction set Highway dispatches to on this CPU ("AVX3", "AVX2", ...).
const char* batchTargetName();

// The instruction sets the steps can run on this CPU, best first, as Highway names them in
// lower case ("avx3_zen4", "avx3", "avx2", "sse4", ...): what --simd accepts besides "best".
std::vector<std::string> simdTargetNames();

// Makes every step (scalar and batched: they share one kernel) dispatch to the named instruction
// set, or with "best" to the best this CPU has; process-wide. On an AVX-512 machine "avx2" runs
// the code an AVX2 machine runs (not its speed: the cores, caches and memory stay this
// machine's). An unknown or unavailable name is an Error listing the choices.
Status chooseSimdTarget(const std::string& name);

}  // namespace frond
