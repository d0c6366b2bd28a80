// The wind that drives the motion model (paper 5.1 and 5.1.1): a user vector, optionally ramped
// linearly to a second vector (the paper's Figures 11 and 12 vary one component over time),
// optionally randomised as a seeded random walk of small bounded steps on each component, and
// optionally cut to zero at a given time (the closed window of section 4.1). Model space, +Y up.
#pragma once

#include <cstdint>
#include <optional>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/plant/random.h"

namespace frond {

struct WindDef {
    glm::vec3 vector{0.0f};    // wind units (the paper's Figure 11 uses 0.5 to 1.2)
    bool randomised = false;   // random walk around `vector`
    uint64_t seed = 1;
    float randomStep = 0.02f;  // largest change of one component per tick, wind units
    float randomRange = 0.6f;  // each component stays within vector +- randomRange
    float tickRate = 30.0f;    // random-walk ticks per second, independent of the sim's dt
    double cutAt = -1.0;       // seconds; the wind is zero from then on; negative: never
    // Ramp: when rampSeconds > 0 the base vector moves linearly from `vector` at t = 0 to
    // `rampTo` at t = rampSeconds and stays there; a random walk rides on the moving base.
    glm::vec3 rampTo{0.0f};    // wind units; ignored when rampSeconds is 0
    double rampSeconds = 0.0;  // seconds, >= 0; 0: no ramp
};

WindDef defaultWindDef();

// Names the first bad field and its value, e.g. "wind.vector.x: must be finite, got nan".
// Also rejects a non-finite rampTo and a negative or non-finite rampSeconds.
Status validateWindDef(const WindDef& def);

// A wind source. The random walk advances in fixed ticks and is interpolated linearly between
// them, so the wind at time t is the same for every simulation dt and every seed gives one
// sequence on every platform.
struct Wind {
    WindDef def;
    Rng rng;
    int64_t tick = 0;         // `previous` is the walk at tick / tickRate, `next` one tick later
    glm::vec3 previous{0.0f}, next{0.0f};
};

// def must have passed validateWindDef.
Wind createWind(const WindDef& def);

// A wind that starts blowing at time `start` (seconds >= 0), for a wind changed while a
// simulation runs (the viewer's controls): its random walk begins at def.vector at the tick of
// `start` instead of replaying every step since t = 0. Sample it only at t >= start.
Wind createWindAt(const WindDef& def, double start);

// Wind at time t (seconds, t >= 0): the ramped base plus the random walk's offset from
// `vector`, or zero from cutAt on. Calls must come with non-decreasing t; no allocation.
glm::vec3 sampleWind(Wind& wind, double t);

// The share of the step [t, t + dt) that lies in [from, to) (0..1): how much of a step a drop's
// pulse covers, so that its impulse is the same at every dt. An edge within a thousandth of a
// step of the step's edge falls on it (times on the nominal grid, k / 120, drift from the float
// dt's grid by about that much over a long run). No allocation.
float stepShare(double t, float dt, double from, double to);

// Events between steps (a wind's cut, a push's start and end) take effect at their time: the
// step holding one is split there, the plant stepping share * dt under what acted at the step's
// start and then the rest under what acts from the event on (docs/motion-model.md, "Between
// steps"), so that the drop detector (sim.h) sees one drop at the event's time. An event within a
// thousandth of a step of an edge falls on that edge, as in stepShare.
//
// The share of the step [t, t + dt) before `event` when it lies inside the step, else 1 (no
// split). No allocation.
float eventShare(double t, float dt, double event);

// Whether [from, to) acts in the part of the step [t, t + dt) that starts at t + share * dt (share
// 0: the step's start, or its first part), its edges snapped as eventShare's. No allocation.
bool actsFrom(double t, float dt, float share, double from, double to);

// eventShare of the wind's cut, 1 when it has none.
float cutShare(const Wind& wind, double t, float dt);

// The wind that the part of the step [t, t + dt) from t + share * dt blows with: the wind sampled
// at the step's start (one sample a step, whatever its split), or zero once the cut acts
// (actsFrom). Calls as sampleWind.
glm::vec3 stepWind(Wind& wind, double t, float dt, float share = 0.0f);

}  // namespace frond
