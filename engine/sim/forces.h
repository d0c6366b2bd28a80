// Forces other than wind and gravity, which the paper leaves to future work (section 6: "other
// external forces such as rain" and "single point contact forces such as pushing the plant in
// the centre of the stem"): pushes, colliders and rain (issue 10). Each acts through the motion
// model as it stands rather than beside it:
//   - a push is a force in wind units on the segment nearest its point and on every segment
//     below it down the chain to the anchor; it enters each of them as wind does (through the
//     tracker, divided by the rigidity: Algorithms 1-3), and its end is a drop that starts
//     restoration and oscillation (section 4) on that chain alone. The segments above it ride
//     along at their rest angle to their parent (gravity through their rest tracker) from the
//     push's start until the chain has settled after it (docs/motion-model.md says why);
//   - a collider is a sphere on a keyframed path. After each step the sphere's path over the
//     step (the straight line from its place at the step's start to its place at the end, a
//     key inside the step cut across, so that the compute shader follows it from the two
//     places) is swept against the segments' motion over it, in sub-steps no farther apart than
//     kSweepSpacing of the combined radius: at each, every segment (a capsule of its own
//     radius, Segment::radius) that reaches into the sphere is turned about its origin, parents
//     first, by the least rotation that takes it out with its tip kContactMargin clear, part
//     of the displacement given to the segments below it on its part as a load there bends
//     them (kContactYield): a kinematic contact, not a force, so that a fast sphere cannot
//     pass through. The turns are
//     written into the segments' deflections, and the step after the sphere lets go they
//     restore and oscillate as after a cut wind;
//   - rain is seeded drops per plant at a rate per square metre of ground; a drop caught by a
//     leaf segment (as the leaf stands at the step) pushes it and the leaf's segments below it
//     down for kRainPulse seconds, a small push whose end the leaf takes up through restoration
//     and oscillation.
// A push's start and end take effect at their time: the step holding one is split there
// (eventShare, wind.h; stepInParts below), as a wind's cut is, so that its end is one drop at
// its time; a drop's pulse acts for the share of a step it covers (stepShare), so that its
// impulse does not depend on dt.
// Positions are world metres; each plant takes them into its model frame by its placement.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/base/result.h"
#include "engine/sim/sim.h"
#include "engine/sim/wind.h"

namespace frond {

struct PushDef {
    double t0 = 0.0, t1 = 0.0;   // s: acts from t0 to t1 (the step holding either is split there)
    glm::vec3 point{0.0f};       // world metres: the nearest segment of any plant (at rest) takes it
    glm::vec3 force{0.0f};       // wind units, world directions
};

struct ColliderKey {
    double t = 0.0;              // s
    glm::vec3 centre{0.0f};      // world metres
};

// A sphere moving in straight lines between its keys (times increasing), resting at the first
// key before it and at the last after it.
struct ColliderDef {
    std::vector<ColliderKey> path;
    float radius = 0.0f;         // metres
};

struct RainDef {
    float rate = 0.0f;           // drops per second per square metre of ground; 0: no rain
    float impulse = 0.1f;        // wind units times seconds per drop: the pulse's force times
                                 // kRainPulse
    uint32_t seed = 1;
};

struct ForcesDef {
    std::vector<PushDef> pushes;
    std::vector<ColliderDef> colliders;
    RainDef rain;
    bool empty() const { return pushes.empty() && colliders.empty() && rain.rate == 0.0f; }
};

inline constexpr float kRainPulse = 0.05f;       // s that a drop pushes its leaf
inline constexpr float kRainCatch = 0.012f;      // m: a drop lands on a leaf segment whose centre
                                                 // line it falls within this of (about half the
                                                 // default leaf's width)
inline constexpr float kContactMargin = 0.0005f; // m outside a sphere that a turned segment ends
inline constexpr float kSweepSpacing = 0.5f;     // sub-steps of a swept contact at most this
                                                 // fraction of sphere radius + segment radius apart
inline constexpr int kMaxSweepSteps = 128;       // sub-steps a step at most (a sphere under
                                                 // about 1 mm at 5 m/s and dt 1/30 goes coarser)
inline constexpr float kContactYield = 1.0f;     // how much of a contact's displacement the
                                                 // segments below the touched one on its part
                                                 // take, by compliance (1 / rigidity) times lever
                                                 // squared: 1 bends them as a load at the touch
                                                 // does, 0 kinks the touched segment alone
                                                 // (docs/motion-model.md)
inline constexpr uint32_t kMaxRainHits = 256;    // drops pushing one plant at once (more are dropped)
inline constexpr float kMaxForce = 1000.0f;      // wind units, the most a push may give
inline constexpr float kMaxRainRate = 100000.0f; // drops / s / m^2
inline constexpr float kMaxRainImpulse = 100.0f;
inline constexpr double kMaxForceTime = 1e6;     // s
inline constexpr float kMaxForceCoordinate = 1e4f; // m
inline constexpr size_t kMaxPushes = 1000, kMaxColliders = 1000, kMaxColliderKeys = 10000;

// The first bad value, named by its JSON path, e.g. "pushes[0].t1: must be >= t0 (2), got 1".
Status validateForcesDef(const ForcesDef& def);

// Where the collider is at time t.
glm::vec3 colliderCentre(const ColliderDef& def, double t);

// The sum of the pushes acting at the start of the step [t, t + dt) (actsFrom; world, wind units).
glm::vec3 pushSum(const ForcesDef& def, double t, float dt);

// What acts on one plant in one step, as records that applyRecords (or the compute shader)
// spreads over its segments: the force on a segment and every segment below it to the anchor
// (a push), or to the leaf's root (a drop), or the riders above a pushed segment.
// Sphere, Drop and Pulse records are the compute shader's alone (writePlantForces in stage.h):
// the CPU steps resolve colliders from the definitions and catch drops themselves.
enum class ForceKind : uint32_t { Chain = 0, LeafChain = 1, Riders = 2, Sphere = 3, Drop = 4, Pulse = 5 };
struct ForceRecord {
    glm::vec4 force{0.0f};       // xyz model-space force, wind units
    uint32_t info[4] = {};       // x the segment, y its ForceKind; Chain, LeafChain and Riders: w the
                                 // parts of the step it acts in (kFirstPart, kSecondPart)
    glm::vec4 start{0.0f};       // Sphere: xyz its centre at the step's start
};
// The parts of a step split at an event (stepInParts): the first is the whole step when it is
// not split.
inline constexpr uint32_t kFirstPart = 1u, kSecondPart = 2u, kBothParts = kFirstPart | kSecondPart;
inline constexpr uint32_t kMaxForceRecords = uint32_t(2 * kMaxPushes) + kMaxRainHits;  // per plant and step, at most

struct RainHit {
    int32_t segment = 0;
    double until = 0.0;          // s: pushes while t < until
};

// One plant's share of the forces and its scratch, sized once so that stepping allocates nothing.
struct PlantForces {
    glm::mat4 toModel{1.0f};     // world to model: its placement inverted
    glm::mat3 directionToModel{1.0f};
    float scale = 1.0f;          // model metres per world metre is 1 / scale
    float reach = 0.0f;          // model metres about the anchor that every segment stays within
    std::vector<int32_t> pushSegment;  // per push: the segment of this plant that takes it, or -1
    std::vector<RainHit> hits;   // capacity kMaxRainHits
    std::vector<ForceRecord> records;  // applyForces' scratch: two a push, kMaxRainHits in rain
    uint32_t recordCount = 0;          // how many of them the last applyForces wrote
    std::vector<float> radius;             // per segment: its capsule's radius (model metres,
                                           // Segment::radius; 0: its centre line)
    std::vector<float> compliance;         // per segment: 1 / rigidity, pitch and yaw averaged
    std::vector<int32_t> partRoot;         // per segment: the first segment of its part, down to
                                           // which a contact's turn yields
    float maxRadius = 0.0f, minRadius = 0.0f;  // over the segments (model metres)
    // The pose at the end of the last resolve (stepping starts from it) and when that was:
    // the start of the next step's sweep, valid when that step starts then.
    std::vector<glm::vec3> beforeShown;
    double beforeTime = -1.0;
    // resolveColliders' scratch, per segment: origins, frames and shown deflections at a
    // sub-step, whether a contact turned the segment in this step (or carried it, moved).
    std::vector<glm::vec3> origins, sweepShown;
    std::vector<glm::quat> sweepFrame;
    std::vector<uint8_t> moved, touched;
    std::vector<uint32_t> childFirst, children;  // per segment: its children, children[first[s]
                                                 // .. first[s + 1])
    std::vector<float> extent;             // per segment: how far from its origin it and the
                                           // points its children hang from reach
    std::vector<glm::vec4> spheres;        // per collider: its centre and radius in model space
                                           // at the end of the step that collidersNear was asked
    std::vector<glm::vec3> sphereStart;    // per collider: its centre at that step's start
    std::vector<glm::vec4> sweepSpheres;   // per collider: resolveColliders' scratch
    std::vector<glm::vec3> restCentres, restHalf;  // leaf segments' rest midpoints and half
                                                   // vectors (model), for the drops
    glm::vec2 rainMin{0.0f}, rainMax{0.0f};        // model x-z square the plant's drops fall on
    float maxPenetration = 0.0f; // m (world) in the last step: the deepest point of a segment's
                                 // capsule inside a sphere before the resolve (over its sweep)
    float maxPenetrationAfter = 0.0f;  // m (world): the same after the resolve
    int64_t rainHits = 0;        // drops landed so far
    uint32_t index = 0;          // the plant's number (its rain stream)
};

struct Forces {
    ForcesDef def;
    std::vector<PlantForces> plants;
    double settle = 0.0;         // s after a push ends that the riders keep riding (settleTime)
    bool active = false;
};

// Sets up `def` over plants whose states are `sims` (enableForces is called on each; their rest
// shapes are used, whatever their pose) and placements `placements` (model to world, uniform
// scale): each push goes to the segment nearest its point over all plants at rest. Inactive
// (nothing to do) when `def` is empty, unless `always` (the viewer adds forces as it runs).
// `skeletons`, one per plant (or empty), give each segment's capsule radius and part; without
// them segments meet spheres by their centre lines and a contact does not yield below.
// `def` must pass validateForcesDef.
Forces createForces(const ForcesDef& def, std::span<SimState> sims, std::span<const glm::mat4> placements,
                    const SimDef& simDef, bool always = false, std::span<const Skeleton* const> skeletons = {});

// Forces added and removed while the motion runs (the viewer); they allocate. addPush resolves
// its segment as createForces does and returns its index in def.pushes (end it by setting its
// t1); addCollider returns its index in def.colliders (move it by editing its path).
size_t addPush(Forces& forces, const PushDef& push);
size_t addCollider(Forces& forces, const ColliderDef& collider);
void removeCollider(Forces& forces, size_t index);

// Over every plant: the deepest point inside a sphere in the last step (m) after the resolve
// and before it, and the drops landed so far.
struct ForceTotals {
    float deepest = 0.0f, deepestBefore = 0.0f;
    int64_t drops = 0;
};
ForceTotals forceTotals(const Forces& forces);

// The segment whose rest centre line a world ray (origin, direction) passes nearest its origin
// within `radius` metres, and the point on it; plant -1 when the ray meets none.
struct SegmentPick {
    int32_t plant = -1, segment = -1;
    glm::vec3 point{0.0f};
};
SegmentPick pickSegment(const Forces& forces, glm::vec3 origin, glm::vec3 direction, float radius);

// Before plant `plant`'s step k (starting at t = stepStartTime(k, dt)): its external forces and
// riders for that step (for its first part when split at `share` < 1), with step k's drops
// (which depend only on the seed, the plant and k), caught by the leaves as `state` poses them.
// No allocation.
void applyForces(Forces& forces, size_t plant, SimState& state, int64_t step, float dt, float share = 1.0f);
// Between the two parts of a split step: the forces of its second part, from the records the
// last applyForces wrote (the drops stay the step's). No allocation.
void applySecondPart(Forces& forces, size_t plant, SimState& state);

// The share of plant `plant`'s step [t, t + dt) before the first start or end of a push on it
// that lies inside the step (eventShare), 1 when none does.
float pushShare(const Forces& forces, size_t plant, double t, float dt);

// One step of a plant, split at `share` (1: whole; the least of cutShare and pushShare): `step`
// (stepSim's signature, bool(glm::vec3 wind, float dt)) over share * dt with `wind`, then over
// the rest with `after` (the wind once the cut acts, stepWind) and the second part's forces. So
// the law steps a part as it steps any dt (followFactor, the timers and the oscillation's
// integral are exact at any dt), and the drop detector sees the event at its time. applyForces
// with the same share must have run for the step. False where `step` refused.
template <class Step>
bool stepInParts(Forces& forces, size_t plant, SimState& state, float dt, float share, glm::vec3 wind,
                 glm::vec3 after, Step&& step) {
    if (!(share < 1.0f)) return step(wind, dt);
    const float first = share * dt;
    if (!step(wind, first)) return false;
    applySecondPart(forces, plant, state);
    return step(after, dt - first);
}

// Whether drops fall on plant `plant` in step k (then applyForces reads the state's pose: a
// path whose state lags must bring it up first). No allocation.
bool rainFalls(const Forces& forces, size_t plant, int64_t step, float dt);

// Whether a collider over the step ending at t comes within reach of plant `plant`
// (resolveColliders has work); records its centres at the step's start and end.
bool collidersNear(Forces& forces, size_t plant, double t, float dt);

// The same as records: step k's on plant `plant`, into `out` (at most out.size() of them, in
// the order applyRecords sums them); returns how many. Advances the plant's rain to step k, so
// call it once per step, in order, instead of applyForces. No allocation.
uint32_t forceRecords(Forces& forces, size_t plant, const SimState& state, int64_t step, float dt,
                      std::span<ForceRecord> out, float share = 1.0f);
// Spreads the records that act in `part` of the step (kFirstPart or kSecondPart) over the segments.
void applyRecords(SimState& state, std::span<const ForceRecord> records, uint32_t part = kFirstPart);

// The compute shader's sphere records for the step ending at t (ForceKind::Sphere: centre at the
// step's end and radius in the plant's model frame, the centre at its start in `start`, the
// contact margin's float bits in info[2]), none when no sphere comes near the plant; at most
// out.size(). No allocation.
uint32_t sphereRecords(Forces& forces, size_t plant, double t, float dt, std::span<ForceRecord> out);

// After that step (of dt, ending at `t`): sweeps the colliders' paths over the step against the
// segments' motion over it (from the pose the last resolve left, when it ended the step before)
// and turns the segments out; records the deepest point inside any before and after. Returns
// true when it turned a segment (the state changed). No allocation.
bool resolveColliders(Forces& forces, size_t plant, SimState& state, double t, float dt);

// The compute shader's records of plant `plant`'s step k: its pushes as forceRecords gives them,
// then step k's drops (ForceKind::Drop: force.xy the model x-z point, force.z the catch radius),
// which the shader catches on the leaves as it poses them. Reads no state; at most out.size().
// No allocation.
uint32_t deviceForceRecords(Forces& forces, size_t plant, int64_t step, float dt, std::span<ForceRecord> out,
                            float share = 1.0f);

// Step k's pulse table, shared by every plant (none without rain): one ForceKind::Pulse record
// per age of a drop that still pushes in step k (0, the drop of step k, first), force.x the
// share of the step its pulse covers (stepShare), so a drop of age a pushes by that record's
// share times the plant's rainForce; at most out.size(). No allocation.
uint32_t pulseRecords(const Forces& forces, int64_t step, float dt, std::span<ForceRecord> out);

// A plant's push per drop at full share (model frame, wind units): what the pulses scale.
glm::vec3 rainForce(const Forces& forces, size_t plant);

}  // namespace frond
