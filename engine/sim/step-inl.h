// The motion model's law per segment, written once over a Highway lane type D: Algorithms 1-3
// of the paper, the restoration and oscillation modes of section 4 per axis, the local rotation
// and the forward pass. A one-lane D (hn::CappedTag<float, 1>) steps a plant's SimState
// (stepSim, createSim); a wide one steps a SimBatch, one lane a plant. Both run these functions
// on the same instruction set, so they agree bit for bit. The modes are masks and selects, and
// whole vectors skip the work no lane needs, which changes no result.
//
// Highway's per-target convention: engine/sim/step.cpp includes this file once per instruction
// set through foreach_target.h; the guard below toggles with each.
#if defined(FROND_SIM_STEP_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FROND_SIM_STEP_INL_H_
#undef FROND_SIM_STEP_INL_H_
#else
#define FROND_SIM_STEP_INL_H_
#endif

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/sim/step.h"
#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace frond::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

template <class D>
using Vec = hn::Vec<D>;
template <class D>
using Mask = hn::Mask<D>;

template <class D>
struct Quat {
    Vec<D> w, x, y, z;
};

template <class D>
HWY_INLINE Quat<D> broadcast(D d, const glm::quat& q) {
    return {hn::Set(d, q.w), hn::Set(d, q.x), hn::Set(d, q.y), hn::Set(d, q.z)};
}

// glm's quaternion product, term for term.
template <class D>
HWY_INLINE Quat<D> mul(const Quat<D>& p, const Quat<D>& q) {
    using hn::Add, hn::Mul, hn::Sub;
    return {Sub(Sub(Sub(Mul(p.w, q.w), Mul(p.x, q.x)), Mul(p.y, q.y)), Mul(p.z, q.z)),
            Sub(Add(Add(Mul(p.w, q.x), Mul(p.x, q.w)), Mul(p.y, q.z)), Mul(p.z, q.y)),
            Sub(Add(Add(Mul(p.w, q.y), Mul(p.y, q.w)), Mul(p.z, q.x)), Mul(p.x, q.z)),
            Sub(Add(Add(Mul(p.w, q.z), Mul(p.z, q.w)), Mul(p.x, q.y)), Mul(p.y, q.x))};
}

// One Newton step toward unit length, q (3 - |q|^2) / 2: exact to float rounding for the
// near-unit products here, and without the sqrt and division that would lengthen the chain of
// dependent work from parent to child.
template <class D>
HWY_INLINE Quat<D> renormalise(D d, const Quat<D>& q) {
    using hn::Add, hn::Mul;
    const Vec<D> n2 = Add(Add(Add(Mul(q.w, q.w), Mul(q.x, q.x)), Mul(q.y, q.y)), Mul(q.z, q.z));
    const Vec<D> k = hn::Sub(hn::Set(d, 1.5f), Mul(hn::Set(d, 0.5f), n2));
    return {Mul(q.w, k), Mul(q.x, k), Mul(q.y, k), Mul(q.z, k)};
}

// The forward pass: W_s = (W_parent C_s) q_s. The product in brackets is the segment's tracker
// for the next step (its rest frame carried by the parents as they now stand), so a batch keeps
// it (LaneStore's tracker) rather than forming it again at the next step's start.
template <class D>
HWY_INLINE Quat<D> advanceFrame(D d, const Quat<D>& nextTracker, const Quat<D>& q) {
    return renormalise(d, mul(nextTracker, q));
}

// glm's mat3_cast, the nine entries as m[column][row].
template <class D>
struct Mat3 {
    Vec<D> m[3][3];
};
template <class D>
HWY_INLINE Mat3<D> toMatrix(D d, const Quat<D>& q) {
    using hn::Add, hn::Mul, hn::Sub;
    const Vec<D> one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
    const Vec<D> xx = Mul(q.x, q.x), yy = Mul(q.y, q.y), zz = Mul(q.z, q.z);
    const Vec<D> xz = Mul(q.x, q.z), xy = Mul(q.x, q.y), yz = Mul(q.y, q.z);
    const Vec<D> wx = Mul(q.w, q.x), wy = Mul(q.w, q.y), wz = Mul(q.w, q.z);
    Mat3<D> r;
    r.m[0][0] = Sub(one, Mul(two, Add(yy, zz)));
    r.m[0][1] = Mul(two, Add(xy, wz));
    r.m[0][2] = Mul(two, Sub(xz, wy));
    r.m[1][0] = Mul(two, Sub(xy, wz));
    r.m[1][1] = Sub(one, Mul(two, Add(xx, zz)));
    r.m[1][2] = Mul(two, Add(yz, wx));
    r.m[2][0] = Mul(two, Add(xz, wy));
    r.m[2][1] = Mul(two, Sub(yz, wx));
    r.m[2][2] = Sub(one, Mul(two, Add(xx, yy)));
    return r;
}

// glm's quat * vec3: v + 2 (w (u x v) + u x (u x v)).
template <class D>
HWY_INLINE void rotate(D d, const Quat<D>& q, const Vec<D> v[3], Vec<D> out[3]) {
    using hn::Add, hn::Mul, hn::Sub;
    const Vec<D> uv[3] = {Sub(Mul(q.y, v[2]), Mul(v[1], q.z)), Sub(Mul(q.z, v[0]), Mul(v[2], q.x)),
                          Sub(Mul(q.x, v[1]), Mul(v[0], q.y))};
    const Vec<D> uuv[3] = {Sub(Mul(q.y, uv[2]), Mul(uv[1], q.z)), Sub(Mul(q.z, uv[0]), Mul(uv[2], q.x)),
                           Sub(Mul(q.x, uv[1]), Mul(uv[0], q.y))};
    const Vec<D> two = hn::Set(d, 2.0f);
    for (int i = 0; i < 3; ++i) out[i] = Add(v[i], Mul(Add(Mul(uv[i], q.w), uuv[i]), two));
}

template <class D>
HWY_INLINE Vec<D> length(const Vec<D> v[3]) {
    using hn::Add, hn::Mul;
    return hn::Sqrt(Add(Add(Mul(v[0], v[0]), Mul(v[1], v[1])), Mul(v[2], v[2])));
}

// Restoration mode "is activated when an external force (such as wind) is cut off" (4.1) or
// reduced. `held` is the magnitude being followed (a plant's wind, a segment's external
// force): it rises with the magnitude at once and falls with the plant's response time; one
// falling faster than that, by more than restorationWindDrop, is a drop. Judged on the
// magnitude over time rather than per step, the same gust is a drop or not at every dt.
template <class D>
HWY_INLINE Mask<D> detectDrop(D d, Vec<D>& held, Vec<D> magnitude, float alpha, float windDrop) {
    const Vec<D> follows =
        hn::Max(hn::Add(held, hn::Mul(hn::Sub(magnitude, held), hn::Set(d, alpha))), magnitude);
    const Mask<D> dropped = hn::Gt(hn::Sub(follows, magnitude), hn::Set(d, windDrop));
    held = hn::IfThenElse(dropped, magnitude, follows);
    return dropped;
}

// Algorithm 2 (pitch and yaw) in chord coordinates. The rotation from the target axis (local +z)
// to the rotated target v is the half-way quaternion q = normalize(|v| + v.z, z x v), whose
// vector part (-v.y, v.x, 0) / N with N = sqrt(2 |v| (|v| + v.z)) is the normalised cross
// product times sin(rho / 2); rho = acos(z . v / |v|) as the paper has it, without the acos.
// A target pointing straight back (|v| + v.z ~ 0) has no defined axis: no rotation.
template <class D>
HWY_INLINE void pitchYawTarget(D d, const Vec<D> v[3], Vec<D>& outX, Vec<D>& outY) {
    using hn::Add, hn::Mul;
    const Vec<D> len = length<D>(v);
    const Vec<D> h = Add(len, v[2]);
    const Mask<D> defined = hn::Gt(h, Mul(hn::Set(d, 1e-6f), len));
    const Vec<D> scale = hn::Div(hn::Set(d, 2.0f), hn::Sqrt(Mul(Mul(hn::Set(d, 2.0f), len), h)));
    outX = hn::IfThenElseZero(defined, Mul(v[0], scale));
    outY = hn::IfThenElseZero(defined, Mul(v[1], scale));
}

// Algorithm 3 (roll, leaves only): drop the wind's z; the target axis is the surface normal
// (+y) when the effective wind has a positive y, else -y; the rotation takes it toward
// target + wind, about local z. With sigma = +-1 the half-way quaternion's z part is
// -sigma u.x / N, and sigma u.y = 1 + |w.y| > 0 keeps N away from zero.
template <class D>
HWY_INLINE Vec<D> rollTarget(D d, Vec<D> wx, Vec<D> wy) {
    using hn::Add, hn::Mul;
    const Vec<D> sigma = hn::IfThenElse(hn::Gt(wy, hn::Zero(d)), hn::Set(d, 1.0f), hn::Set(d, -1.0f));
    const Vec<D> uy = Add(sigma, wy);
    const Vec<D> len = hn::Sqrt(Add(Mul(wx, wx), Mul(uy, uy)));
    const Vec<D> n = hn::Sqrt(Mul(Mul(hn::Set(d, 2.0f), len), Add(len, Mul(sigma, uy))));
    return hn::Div(Mul(Mul(hn::Set(d, -2.0f), sigma), wx), n);
}

// Local rotation from chord deflections: the pitch/yaw quaternion times the roll quaternion
// (3.1.3), renormalised. Deflections beyond a half turn are clamped to keep w real.
template <class D>
HWY_INLINE Quat<D> rotationFromDeflection(D d, Vec<D> cx, Vec<D> cy, Vec<D> cz) {
    using hn::Add, hn::Mul, hn::Sub;
    const Vec<D> zero = hn::Zero(d), half = hn::Set(d, 0.5f), quarter = hn::Set(d, 0.25f), one = hn::Set(d, 1.0f);
    const Vec<D> four = hn::Set(d, 4.0f), two = hn::Set(d, 2.0f);
    Vec<D> swing2 = Add(Mul(cx, cx), Mul(cy, cy));
    const Mask<D> wide = hn::Gt(swing2, four);
    if (!hn::AllFalse(d, wide)) {  // beyond a half turn: rare, so its sqrt and division only then
        const Vec<D> clampScale = hn::Div(two, hn::Sqrt(swing2));
        cx = hn::IfThenElse(wide, Mul(cx, clampScale), cx);
        cy = hn::IfThenElse(wide, Mul(cy, clampScale), cy);
        swing2 = hn::IfThenElse(wide, four, swing2);
    }
    const Vec<D> roll = hn::Min(hn::Max(cz, hn::Neg(two)), two);
    // (w1, x1, y1, 0) * (w2, 0, 0, z2) written out.
    const Vec<D> w1 = hn::Sqrt(hn::Max(zero, Sub(one, Mul(quarter, swing2))));
    const Vec<D> x1 = Mul(hn::Set(d, -0.5f), cy), y1 = Mul(half, cx);
    const Vec<D> w2 = hn::Sqrt(hn::Max(zero, Sub(one, Mul(Mul(quarter, roll), roll))));
    const Vec<D> z2 = Mul(half, roll);
    return renormalise(d, Quat<D>{Mul(w1, w2), Add(Mul(x1, w2), Mul(y1, z2)), Sub(Mul(y1, w2), Mul(x1, z2)),
                                  Mul(w1, z2)});
}

// Gravity (0, -g, 0) through a tracker whose matrix is r, divided by the rigidity (2.3): R^T g
// needs only R's row 1.
template <class D>
HWY_INLINE void effectiveGravity(D d, const Mat3<D>& r, float gravity, glm::vec3 invRigidity, Vec<D> out[3]) {
    const Vec<D> minusGravity = hn::Set(d, -gravity);
    for (int i = 0; i < 3; ++i) out[i] = hn::Mul(hn::Mul(r.m[i][1], minusGravity), hn::Set(d, invRigidity[i]));
}

// Algorithm 1 and the targets of Algorithms 2 and 3 for a segment whose tracker (its rest frame
// carried by the parents' accumulated rotation) has the matrix r.
//
// Effective wind: w_local = tracker^-1 * wind = R^T wind, divided by the rigidity per axis.
// Gravity enters the same way (2.3) and bends through pitch and yaw only, not roll; a segment
// that rides a push (SimState::ride) takes it through its rest tracker instead (restGravity).
// The target axis is (0, 0, L/2) to the segment's middle; the rotated target is that plus the
// effective force scaled by (L/2) * f, f = L / part length. frond departs from the paper in the
// factor f, which keeps the bend of a whole part independent of the segment count
// (docs/motion-model.md). After dividing by L/2: v = (0, 0, 1) + f * (effectiveWind + gravity).
// `windSize`, when given, receives |f * effectiveWind| (what flutter scales with).
template <class D>
HWY_INLINE void computeTargets(D d, const Mat3<D>& r, const Vec<D> wind[3], const Vec<D> gravity[3], float fraction,
                               glm::vec3 invRigidity, bool leaf, Vec<D> target[3], Vec<D>* windSize = nullptr) {
    using hn::Add, hn::Mul;
    Vec<D> ew[3], rotated[3];
    const Vec<D> f = hn::Set(d, fraction);
    for (int i = 0; i < 3; ++i) {
        ew[i] = Mul(Add(Add(Mul(r.m[i][0], wind[0]), Mul(r.m[i][1], wind[1])), Mul(r.m[i][2], wind[2])),
                    hn::Set(d, invRigidity[i]));
        rotated[i] = Mul(f, Add(ew[i], gravity[i]));
    }
    rotated[2] = Add(hn::Set(d, 1.0f), rotated[2]);
    pitchYawTarget(d, rotated, target[0], target[1]);
    target[2] = leaf ? rollTarget(d, Mul(f, ew[0]), Mul(f, ew[1])) : hn::Zero(d);
    if (windSize) {
        const Vec<D> scaled[3] = {Mul(f, ew[0]), Mul(f, ew[1]), Mul(f, ew[2])};
        *windSize = length<D>(scaled);
    }
}

// Flutter (frond's, issue 18; the paper's leaves freeze in a steady wind): the leaf segment's
// pitch (y) and roll (z) targets gain flutter * |f * effectiveWind| times
//   n_pitch = (sin(a1 + p1) + sin(a2 + p2)) / 2,   n_roll = (cos(a1 + p1) + cos(a2 + p2)) / 2,
// a_k = 2 pi kFlutterHz[k] (time + the plant's offset), p_k the leaf's phases. `wave` is
// (sin a1, cos a1, sin a2, cos a2), once per lane and step; `phase` (cos p1, sin p1, cos p2,
// sin p2), the leaf's constant; so a segment pays a few multiply-adds and no sine.
template <class D>
HWY_INLINE void addFlutter(D d, const Vec<D> wave[4], glm::vec4 phase, Vec<D> amplitude, Vec<D> target[3]) {
    using hn::Add, hn::Mul, hn::Sub;
    const Vec<D> c1 = hn::Set(d, phase.x), s1 = hn::Set(d, phase.y), c2 = hn::Set(d, phase.z), s2 = hn::Set(d, phase.w);
    const Vec<D> half = hn::Set(d, 0.5f);
    const Vec<D> pitch = Mul(half, Add(Add(Mul(wave[0], c1), Mul(wave[1], s1)), Add(Mul(wave[2], c2), Mul(wave[3], s2))));
    const Vec<D> roll = Mul(half, Add(Sub(Mul(wave[1], c1), Mul(wave[0], s1)), Sub(Mul(wave[3], c2), Mul(wave[2], s2))));
    target[1] = Add(target[1], Mul(amplitude, pitch));
    target[2] = Add(target[2], Mul(amplitude, roll));
}

// The paper's damped cosine oF = (rF - t rF / T) cos(t / speed) read as the axis's angular
// velocity; its integral from the switch is the offset from the followed deflection:
//   rF w [(1 - t/T) sin(t/w) + (w/T)(1 - cos(t/w))],
// zero with zero velocity at t = T because T is a whole number of periods 2 pi w.
template <class D>
HWY_INLINE Vec<D> oscillationOffset(D d, Vec<D> rF, Vec<D> t, Vec<D> speed, Vec<D> totalTime) {
    using hn::Add, hn::Mul, hn::Sub, hn::Div;
    const Vec<D> one = hn::Set(d, 1.0f);
    const Vec<D> phase = Div(t, speed);
    return Mul(Mul(rF, speed), Add(Mul(Sub(one, Div(t, totalTime)), hn::Sin(d, phase)),
                                   Mul(Div(speed, totalTime), Sub(one, hn::Cos(d, phase)))));
}

template <class D>
struct AxisK {
    Vec<D> threshold, start, growth, restoreTime, speed, totalTime, alpha, dt;
};

// One segment-axis: its mode (as a float, AxisMode's value), followed deflection, timer and force.
template <class D>
struct Axis {
    Vec<D> mode, base, timer, force;
};

// Restoration mode (4.1) for the lanes in `restoring`; the others are left as they are. The
// restoration speed starts at start * |d0| (d0 the deflection the previous wind left, so it
// scales with that wind) and grows linearly:
//   speed(t) = |d0| (start + growth t),  growth = restorationGrowth * rigidity.
// Moving by its exact integral each step keeps it independent of dt; the step in which the
// deflection reaches the target is split at the crossing time tc, the root of
//   (growth / 2) tc^2 + (start + growth t) tc = remaining / |d0|,
// and the rest of the step is spent in oscillation mode with rF = the speed at tc (4.2).
// A target that moved past the segment was reached at the step's start (tc = 0), so the whole
// step oscillates, as the limit of an arrival with tc -> 0 does: were it to oscillate from the
// next step instead, a rounding that moves the crossing across a step's start would delay the
// whole oscillation by one dt (the compute path's leaf 9 lagged 0.034 rad for 2.7 s in
// sphere_through_plant from exactly this). A still target is reached at
// restoreTime. A target that the parents' motion carries away is followed for what it moved
// beyond the schedule: the gap the restoration would leave after the step if the target had
// stood still since the switch is |d0| (1 - t1 (start + growth t1 / 2)), t1 = timer + dt, and
// any of the remaining gap beyond that closes by alpha as following would (frond's, issue 18:
// otherwise an axis that switched with a gap near the threshold stood all but still for its
// restoreTime while its target was carried away, and a rounding of 1e-7 rad that decided the
// switch parted two paths by 0.045 rad in sphere_through_field). It is not chased for longer
// either: at restoreTime the axis oscillates anyway and its followed deflection closes the rest
// of the gap, which bounds the settle time.
template <class D>
HWY_INLINE void restoreAxis(D d, Axis<D>& a, Vec<D> target, const AxisK<D>& k, Mask<D> restoring) {
    using hn::Add, hn::Mul, hn::Sub, hn::Div, hn::IfThenElse;
    const Vec<D> zero = hn::Zero(d), one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
    const Vec<D> d0 = hn::Abs(a.force);
    const Vec<D> sign = IfThenElse(hn::Ge(a.force, zero), one, hn::Set(d, -1.0f));
    const Vec<D> remaining = Mul(Sub(target, a.base), sign);
    const Vec<D> speed = Add(k.start, Mul(k.growth, a.timer));
    const Mask<D> reached = hn::Le(remaining, zero);
    const Vec<D> span = hn::Min(hn::Max(Sub(k.restoreTime, a.timer), zero), k.dt);
    const Vec<D> move = Mul(Mul(d0, span), Add(speed, Mul(Mul(hn::Set(d, 0.5f), k.growth), span)));
    const Mask<D> goesOn = hn::And(hn::Lt(move, remaining),
                                   hn::And(hn::Eq(span, k.dt), hn::Lt(Add(a.timer, k.dt), k.restoreTime)));
    const Mask<D> arrives = hn::Ge(move, remaining);
    // reached: tc = 0, the base stays; arriving: tc at the crossing, the base at the target.
    // The crossing's root (two divisions and a square root) only when a restoring lane arrives
    // in this step, once in its restoration; tc is read for no other lane.
    Vec<D> tc = IfThenElse(reached, zero, span);
    if (!hn::AllFalse(d, hn::And(hn::AndNot(reached, arrives), restoring))) {
        const Vec<D> q = Div(remaining, d0);
        const Vec<D> tcArrive = hn::Min(
            Div(Mul(two, q), Add(speed, hn::Sqrt(Add(Mul(speed, speed), Mul(Mul(two, k.growth), q))))), span);
        tc = IfThenElse(reached, zero, IfThenElse(arrives, tcArrive, span));
    }
    const Vec<D> moved = Add(a.base, Mul(sign, move));
    const Vec<D> base = IfThenElse(reached, a.base, IfThenElse(arrives, target, moved));
    const Mask<D> switches = hn::AndNot(goesOn, restoring);  // restoring lanes that leave restoration
    const Mask<D> continues = hn::And(hn::AndNot(reached, goesOn), restoring);
    // A continuing lane's span is dt: the schedule's gap after the step, and what lies beyond it.
    const Vec<D> t1 = Add(a.timer, k.dt);
    const Vec<D> scheduled = Mul(d0, Sub(one, Mul(t1, Add(k.start, Mul(Mul(hn::Set(d, 0.5f), k.growth), t1)))));
    const Vec<D> carried = hn::Max(Sub(Sub(remaining, move), scheduled), zero);
    const Vec<D> goesOnTo = Add(moved, Mul(sign, Mul(carried, k.alpha)));
    a.base = IfThenElse(continues, goesOnTo, IfThenElse(switches, base, a.base));
    a.force = IfThenElse(switches, Mul(Mul(sign, d0), Add(speed, Mul(k.growth, tc))), a.force);
    a.timer = IfThenElse(continues, Add(a.timer, k.dt), IfThenElse(switches, hn::Max(Sub(k.dt, tc), zero), a.timer));
    a.mode = IfThenElse(switches, two, a.mode);
}

// One axis; returns the deflection to show. Outside restoration the followed deflection `base`
// approaches the target exponentially, base += (target - base) alpha with alpha = followFactor.
// Restoration starts in the step where the wind dropped for the axes whose target now lies
// toward rest by more than the threshold, from what is shown, so the motion stays continuous.
// The threshold is a numerical floor (1e-4 rad over a part by default), not a switch: it also
// floors the start force |d0| only so that the crossing time's remaining / |d0| stays finite,
// so a small drop restores and oscillates in proportion to its size (issue 18).
// Targets that move because the parents move are only followed: a parent's swing must not
// restart its children, or restoration would cascade down the chain without end.
template <class D>
HWY_INLINE Vec<D> updateAxis(D d, Axis<D>& a, Vec<D> target, Vec<D> rest, const AxisK<D>& k, Mask<D> dropped) {
    using hn::Add, hn::Mul, hn::Sub, hn::IfThenElse;
    const Vec<D> zero = hn::Zero(d), one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
    Mask<D> restoring = hn::Eq(a.mode, one);
    const Mask<D> oscillating = hn::Eq(a.mode, two);
    const Vec<D> gap = Sub(target, a.base);
    const Mask<D> enters = hn::AndNot(
        restoring, hn::And(dropped, hn::And(hn::Gt(hn::Abs(gap), k.threshold),
                                            hn::Lt(Mul(gap, Sub(a.base, rest)), zero))));
    if (!hn::AllFalse(d, enters)) {
        Vec<D> shown = a.base;
        const Mask<D> fromOscillation = hn::And(enters, oscillating);
        if (!hn::AllFalse(d, fromOscillation))
            shown = IfThenElse(fromOscillation,
                               Add(a.base, oscillationOffset(d, a.force, a.timer, k.speed, k.totalTime)), a.base);
        const Vec<D> d0 = Sub(target, shown);
        const Vec<D> force = IfThenElse(hn::Lt(d0, zero), hn::Neg(hn::Max(hn::Neg(d0), k.threshold)),
                                        hn::Max(d0, k.threshold));
        a.base = IfThenElse(enters, shown, a.base);
        a.force = IfThenElse(enters, force, a.force);
        a.timer = IfThenElse(enters, zero, a.timer);
        a.mode = IfThenElse(enters, one, a.mode);
        restoring = hn::Or(restoring, enters);
    }
    // Following, with an oscillation riding on it until its totalTime is over.
    const Mask<D> follows = hn::Not(restoring);
    const Mask<D> stillOscillating = hn::And(follows, oscillating);
    const Vec<D> timer = Add(a.timer, k.dt);
    const Mask<D> ends = hn::And(stillOscillating, hn::Ge(timer, k.totalTime));
    a.base = IfThenElse(follows, Add(a.base, Mul(gap, k.alpha)), a.base);
    a.timer = IfThenElse(stillOscillating, hn::IfThenZeroElse(ends, timer), a.timer);
    a.force = hn::IfThenZeroElse(ends, a.force);
    a.mode = hn::IfThenZeroElse(ends, a.mode);
    if (!hn::AllFalse(d, restoring)) restoreAxis(d, a, target, k, restoring);
    // The offset is zero by construction at the switch (timer 0), so it is added only after.
    const Mask<D> shows = hn::And(hn::Eq(a.mode, two), hn::Gt(a.timer, zero));
    if (hn::AllFalse(d, shows)) return a.base;
    return IfThenElse(shows, Add(a.base, oscillationOffset(d, a.force, a.timer, k.speed, k.totalTime)), a.base);
}

// One segment s for the lanes of `st`, a storage adapter (step.cpp has one for a SimState and one
// for a SimBatch) that loads and stores the fields of sim_layout (load/store the state's,
// loadForce/storeForce the forces') and holds the per-segment constants:
//   tracker_s = W_parent C_s      the rest frame carried by the parents, of the previous step (3.2):
//                                 st.tracker, formed by the previous step's forward pass
//   effective wind, targets       Algorithms 1-3 (computeTargets)
//   shown_s,a = updateAxis(...)   following, restoration or oscillation per axis
//   q_s = pitchYaw(shown.xy) * roll(shown.z)                                             (3.1.3)
// and hands q_s and C_s to the adapter, which advances the frame (advanceFrame). Taking the
// tracker from the previous step (a lag of one dt, docs/motion-model.md) leaves the forward
// pass as the only chain of dependent work. With forces (kForced) a segment blows with the wind
// plus its own external force, detects a drop of that force as the plant does of the wind,
// takes a collider's release as a drop too, and a segment riding a push takes gravity at rest.
//
// kLeaf is st.isLeaf(s), as a template argument so that the axis loops unroll and the leaf's
// roll and flutter are settled at compile time (stepSegments dispatches on it).
template <bool kForced, bool kLeaf, class D, class Store>
HWY_INLINE void stepSegment(D d, Store& st, const StepConstants& law, float alpha, float dt, size_t s,
                            const Vec<D> windIn[3], const Vec<D> wave[4], Mask<D> dropped) {
    using namespace sim_layout;
    const glm::quat relativeFrame = st.relativeFrame(s);
    const Quat<D> relative = broadcast(d, relativeFrame);
    const Mat3<D> r = toMatrix(d, st.tracker(d, s));
    const glm::vec3 invRigidity = st.inverseRigidity(s);
    constexpr bool leaf = kLeaf;
    // The plant's wind times the leaf load the segment carries (1 on leaves and bare stems:
    // exact), before any force of the segment's own is added.
    const Vec<D> gain = hn::Set(d, st.windGain(s));
    Vec<D> wind[3] = {hn::Mul(windIn[0], gain), hn::Mul(windIn[1], gain), hn::Mul(windIn[2], gain)};
    Vec<D> gravity[3];
    effectiveGravity(d, r, law.gravity, invRigidity, gravity);
    if constexpr (kForced) {
        const Vec<D> external[3] = {st.loadForce(d, s, kExternal), st.loadForce(d, s, kExternal + 1),
                                    st.loadForce(d, s, kExternal + 2)};
        Vec<D> held = st.loadForce(d, s, kHeldExternal);
        const Mask<D> externalDropped = detectDrop(d, held, length<D>(external), alpha, law.restorationWindDrop);
        st.storeForce(d, s, kHeldExternal, held);
        const Mask<D> contact = hn::Gt(st.loadForce(d, s, kContact), hn::Zero(d));
        st.storeForce(d, s, kContact, hn::Zero(d));
        dropped = hn::Or(dropped, hn::Or(externalDropped, contact));
        for (int i = 0; i < 3; ++i) wind[i] = hn::Add(wind[i], external[i]);
        const Mask<D> ride = hn::Gt(st.loadForce(d, s, kRide), hn::Zero(d));
        if (!hn::AllFalse(d, ride)) {
            const glm::vec3 restGravity = st.restGravity(s);
            for (int i = 0; i < 3; ++i) gravity[i] = hn::IfThenElse(ride, hn::Set(d, restGravity[i]), gravity[i]);
        }
    }
    Vec<D> target[3];
    if (kLeaf && law.flutter != 0.0f) {
        Vec<D> windSize;
        computeTargets(d, r, wind, gravity, law.segmentFraction, invRigidity, leaf, target, &windSize);
        addFlutter(d, wave, st.flutterPhase(s), hn::Mul(hn::Set(d, law.flutter), windSize), target);
    } else {
        computeTargets(d, r, wind, gravity, law.segmentFraction, invRigidity, leaf, target);
    }

    constexpr int kind = kLeaf ? 1 : 0;
    constexpr int axes = kLeaf ? 3 : 2;  // stems do not roll
    Vec<D> shown[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
    // An axis on which every lane follows, when none dropped (in a steady breeze, every axis),
    // only follows: updateAxis's selects would pick exactly this, so skipping the modes'
    // bookkeeping changes no bit. Taken per axis: a plant that oscillates after a drop does so
    // on some of its axes, and the others stay on this path.
    const bool anyDropped = !hn::AllFalse(d, dropped);
    const Vec<D> follow = hn::Set(d, alpha);
    for (int i = 0; i < axes; ++i) {
        const size_t o = size_t(i);
        const Vec<D> mode = st.load(d, s, kMode + o);
        if (!anyDropped && hn::AllFalse(d, hn::Gt(mode, hn::Zero(d)))) {
            const Vec<D> base = st.load(d, s, kDeflection + o);
            shown[i] = hn::Add(base, hn::Mul(hn::Sub(target[i], base), follow));
            st.store(d, s, kDeflection + o, shown[i]);
        } else {
            const glm::vec3 rest = st.rest(s);
            const AxisK<D> k{hn::Set(d, law.restorationThreshold), hn::Set(d, law.restorationStart),
                             hn::Set(d, law.growth[kind][i]),      hn::Set(d, law.restoreTime[kind][i]),
                             hn::Set(d, law.speed[kind][i]),       hn::Set(d, law.totalTime[kind][i]),
                             hn::Set(d, alpha),                    hn::Set(d, dt)};
            Axis<D> axis{mode, st.load(d, s, kDeflection + o), st.load(d, s, kTimer + o), st.load(d, s, kForce + o)};
            shown[i] = updateAxis(d, axis, target[i], hn::Set(d, rest[i]), k, dropped);
            st.store(d, s, kMode + o, axis.mode);
            st.store(d, s, kDeflection + o, axis.base);
            st.store(d, s, kTimer + o, axis.timer);
            st.store(d, s, kForce + o, axis.force);
        }
    }
    for (size_t i = 0; i < 3; ++i) st.store(d, s, kShown + i, shown[i]);
    const Quat<D> q = rotationFromDeflection(d, shown[0], shown[1], shown[2]);
    st.finishSegment(d, s, q, relative);
}

}  // namespace frond::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // FROND_SIM_STEP_INL_H_
