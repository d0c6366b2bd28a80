// The motion model of Wong & Datta (paper sections 2.2 to 4.2): rigidity and gravity give the
// drooped rest shape; the wind, taken into each segment's frame through its tracker and divided
// by its rigidity, sets a pitch/yaw and (for leaves) a roll rotation per segment; when the wind
// drops each segment-axis restores toward its rest and then oscillates about it. The state is a
// set of flat arrays, one entry per skeleton segment, stepped at a fixed dt without allocation.
// Choices the paper leaves open are documented in docs/motion-model.md.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/base/result.h"
#include "engine/plant/plant.h"
#include "engine/sim/rigidity.h"

namespace frond {

// Documented timestep range: within it the motion is the same within the tolerances that
// tests/unit/sim_motion_test.cpp states. validateSimDef rejects dt outside (0, kMaxDt].
inline constexpr float kMinTestedDt = 1.0f / 240.0f;
inline constexpr float kMaxDt = 1.0f / 30.0f;

struct SimDef {
    RigidityDef stem = defaultRigidityDef(PartKind::Stem);
    RigidityDef leaf = defaultRigidityDef(PartKind::Leaf);
    float gravity = 1.0f;               // wind units, along model -Y on every segment (2.3)
    float windResponseTime = 0.1f;      // s: time constant with which a segment follows its target
    float restorationWindDrop = 0.03f;  // wind units: a wind falling faster than the plant
                                        // follows (windResponseTime), by more than this, is cut;
                                        // small, so that a cut of 0.05 restores and the overshoot
                                        // grows with the drop (docs/motion-model.md)
    float restorationThreshold = 1e-4f; // rad over a whole part: on a drop, the axes whose target
                                        // moved toward rest by more than this (per segment:
                                        // times 1 / segmentsPerPart) enter restoration mode; a
                                        // numerical floor only (it also floors |d0|, which the
                                        // crossing time divides by)
    float restorationStart = 1.0f;      // 1/s: initial restoration speed per unit of deflection
    float restorationGrowth = 20.0f;    // 1/s^2 per unit rigidity: linear growth of that speed
    float oscillationSpeed = 0.078f;    // s * sqrt(rigidity): `speed` = this / sqrt(rigidity)
    int oscillationCycles = 3;          // totalTime = cycles * 2 pi * speed (ends at rest)
    float flutter = 0.5f;               // leaf flutter in steady wind: a torsion (roll) and pitch
                                        // jitter on each leaf segment's target of this times the
                                        // segment's scaled effective wind (docs/motion-model.md,
                                        // "Flutter"); 0: none, bit for bit
    float leafLoad = 0.1f;              // per metre of leaf carried: a stem segment's effective wind
                                        // is the wind times 1 + leafLoad * (length of leaf, m,
                                        // hanging from it or from any segment above it), so the
                                        // stem takes some of the wind its leaves catch; 0: none
    float dt = 1.0f / 120.0f;           // s, fixed timestep
};

SimDef defaultSimDef();

// Names the first bad field and its value, e.g. "sim.leaf.rigidity.y: must be a finite number
// > 0, got -1". Rejects non-positive or non-finite rigidity, dt outside (0, kMaxDt], and so on.
Status validateSimDef(const SimDef& def);

// Seconds after a cut within which every segment-axis has left restoration and oscillation mode
// and the plant is back at its rest shape: the longest restoration plus oscillation of any
// part-axis, plus 10 response times (docs/motion-model.md).
float settleTime(const SimDef& def);

enum class AxisMode : uint8_t { None, Restoration, Oscillation };

// Flutter's two sinusoids (Hz), incommensurate so that their sum does not repeat within a scene.
inline constexpr double kFlutterHz[2] = {1.7, 2.9};
// (sin a1, cos a1, sin a2, cos a2) with a_k = 2 pi kFlutterHz[k] (time + offset), in double
// before rounding, so that a plant's flutter is a function of simulated time alone.
glm::vec4 flutterWave(double time, float offset);

// Which implementation steps the motion model (--sim, scene key motion.sim). All three compute
// the same motion: Scalar is stepSim, one plant and one segment at a time; Batched steps plants
// of one variant together in SIMD lanes (engine/sim/batch.h). Both run the one CPU kernel
// (engine/sim/step-inl.h), with one lane and with a lane a plant, so they agree bit for bit
// (tests/unit/sim_batch_test.cpp). Compute runs the step in a compute shader on the device
// (engine/gpu/sim_pass.h); tests/gpu/sim_compute_test.cpp pins how closely it follows.
enum class SimPath : uint8_t { Scalar, Batched, Compute };
const char* simPathName(SimPath path);  // "scalar", "cpu", "gpu": the names --sim takes
bool parseSimPath(const std::string& name, SimPath& out);

// Restoration and oscillation timing of one kind of part, per axis (x, y, z = roll).
struct AxisTiming {
    glm::vec3 growth{0.0f};       // 1/s^2, restorationGrowth * rigidity
    glm::vec3 restoreTime{1.0f};  // s, restoration of a still deflection to a still target
    glm::vec3 speed{1.0f};        // s, the paper's `speed` in cos(t / speed)
    glm::vec3 totalTime{1.0f};    // s, the paper's totalTime
};

// Per-segment flat arrays (index = skeleton segment; [0] the anchor, never moved). Deflections
// are "chord" coordinates per axis: 2 sin(angle / 2) of the rotation that tips the segment
// toward its local +x (yaw), +y (pitch), and of its roll about z; about the angle in radians.
struct SimState {
    // Constant after createSim.
    std::vector<int32_t> parent;
    std::vector<uint8_t> isLeaf;            // leaves roll (3.1.2); stems do not
    std::vector<glm::quat> relativeFrame;   // C_s = F_parent^-1 F_s, rest frame in the parent's
    std::vector<glm::vec3> relativeOffset;  // F_parent^-1 (o_s - o_parent), F and o as in plant.h
    std::vector<float> length;
    std::vector<glm::vec3> inverseRigidity; // 1 / rigidity per local axis (2.2)
    std::vector<glm::vec3> restDeflection;  // the gravity-drooped rest shape (2.3)
    std::vector<float> windGain;            // 1 + leafLoad * leaf length carried (stems), 1 (leaves)
    std::vector<glm::vec4> flutterPhase;    // leaves: (cos p1, sin p1, cos p2, sin p2) of the leaf's
                                            // phases, a hash of its part; zero on stems
    // Advanced by stepSim.
    std::vector<glm::vec3> deflection;      // what restoration and following move (no oscillation)
    std::vector<glm::vec3> shown;           // the deflection shown this step: `deflection` plus
                                            // any oscillation offset; what `local` is built from
    std::vector<std::array<AxisMode, 3>> mode;
    std::vector<glm::vec3> timer;           // s in the current mode
    std::vector<glm::vec3> force;           // restoration: signed start deflection; oscillation: rF
    std::vector<glm::quat> local;           // output: local rotation per segment, anchor identity
    std::vector<glm::quat> chainRotation;   // C_s q_s
    std::vector<glm::quat> worldFrame;      // W_s = D_s F_s: the segment's current frame in model
                                            // space (D_s as in skin.h); +y its normal, +z along it
    // Constants.
    AxisTiming timing[2];                   // [0] stems, [1] leaves
    float segmentFraction = 1.0f;           // 1 / segmentsPerPart
    float gravity = 0.0f, windResponseTime = 0.1f, restorationThreshold = 0.0f;
    float restorationStart = 0.0f, restorationWindDrop = 0.1f;
    float heldWind = 0.0f;                  // wind magnitude the plant follows (drop detection)
    float flutter = 0.0f;                   // SimDef::flutter
    float flutterOffset = 0.0f;             // s added to `time` for this plant's flutter clock
    double time = 0.0;                      // s simulated
    int stemTip = -1, leafTip = -1;         // probe segments: the first stem's and leaf 0's tips
    // Forces other than wind and gravity (issue 10: pushes, colliders, rain), which
    // engine/sim/forces.h sets between steps. stepSim reads them only while `forced` is set, so
    // a plant that nothing touches steps exactly as before.
    bool forced = false;
    std::vector<glm::vec3> external;        // model-space force on the segment this step, in wind
                                            // units: added to the wind of this segment alone
    std::vector<float> heldExternal;        // the magnitude of `external` the segment follows,
                                            // per segment as heldWind is per plant (drop detection)
    std::vector<uint8_t> ride;              // 1: gravity through the rest tracker (restGravity), so
                                            // that the segment keeps its rest angle to its parent
                                            // while a push bends the chain below it
    std::vector<uint8_t> contact;           // 1: a collider turned the segment in the last step;
                                            // its next step treats that as a drop (restoration)
    std::vector<glm::vec3> restGravity;     // effective gravity through the rest tracker
};

// Builds the state for `skeleton`, whose segments' `part` index `parts` (PlantMesh::parts), and
// computes the rest shape from gravity and rigidity alone. The pose starts at rest.
Result<SimState> createSim(const Skeleton& skeleton, std::span<const Part> parts, const SimDef& def);

// Gives plant `plant` of a field its own flutter clock (SimState::flutterOffset, a hash of the
// index), so that clones of one variant do not flutter in step. createSim's is plant 0's.
void setFlutterClock(SimState& state, uint32_t plant);

// Advances by dt seconds under `wind` (model space): the CPU kernel with one lane, on the
// instruction set Highway picks. Returns false and leaves the state untouched when wind is not
// finite or dt is outside (0, kMaxDt]. No allocation.
bool stepSim(SimState& state, glm::vec3 wind, float dt);

// The motion model's one clock, used by traceSim and the stage alike: step k (k = 0, 1, ...)
// advances from stepStartTime(k, dt) to stepStartTime(k + 1, dt) and blows with the wind sampled
// at its start. Time is the step count times dt, never a running sum, so it cannot drift.
inline double stepStartTime(int64_t step, float dt) { return static_cast<double>(step) * static_cast<double>(dt); }

// Turns on reading SimState's external, ride and contact arrays in stepSim (and clears them).
void enableForces(SimState& state);

// The local rotation of chord deflection c (pitch/yaw times roll): stepSim's own function, so
// the result equals the step's bit for bit.
glm::quat deflectionRotation(glm::vec3 c);
// The pitch/yaw chord deflection that turns local +z onto `direction` (any length > 0):
// Algorithm 2's target, as the step computes it.
glm::vec2 deflectionToward(glm::vec3 direction);

// Current positions and normals (model space) computed from worldFrame by walking up the
// chain; O(depth), no allocation. Segment index must be valid.
glm::vec3 segmentTipPosition(const SimState& state, int segment);
glm::vec3 segmentNormal(const SimState& state, int segment);  // unit, the frame's +y

struct ModeCounts {
    int restoring = 0, oscillating = 0;  // segment-axes in each mode
};
ModeCounts countModes(const SimState& state);

}  // namespace frond
