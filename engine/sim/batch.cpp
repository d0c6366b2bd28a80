// The batched step (batch.h). Highway compiles the kernels below once per instruction set
// (foreach_target.h re-includes this file) and HWY_DYNAMIC_DISPATCH calls the best one the CPU
// supports. Each kernel mirrors stepSim (sim.cpp) operation for operation, with selects where
// stepSim branches; the comments there explain the model, the ones here only the layout.
#include "engine/sim/batch.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#ifndef FROND_SIM_BATCH_LAYOUT
#define FROND_SIM_BATCH_LAYOUT
namespace frond::batch_layout {

// Per segment of a variant (BatchVariant::constants).
enum : size_t {
    kRelativeFrame = 0,   // C_s, w x y z
    kInverseRigidity = 4,
    kRest = 7,            // rest deflection
    kRelativeOffset = 10,
    kFrameConjugate = 13, // F_s^-1, w x y z
    kOrigin = 17,         // o_s
    kRestGravity = 20,    // SimState::restGravity
    kVariantFloats = 23,
};

// Per segment of a batch, each kBatchLanes floats (SimBatch::state).
enum : size_t {
    kDeflection = 0,
    kShown = 3,
    kTimer = 6,
    kForce = 9,
    kMode = 12,           // 0 following, 1 restoration, 2 oscillation (AxisMode as a float)
    kFrame = 15,          // W_s, w x y z
    kStateFloats = 19,
};

// Per segment of a batch's scratch.
enum : size_t { kPreviousFrame = 0, kPosedOrigin = 4, kScratchFloats = 7 };

// Per segment of a batch's forces (SimBatch::forces), each kBatchLanes floats: SimState's
// external, ride, contact and heldExternal.
enum : size_t { kExternal = 0, kRide = 3, kContact = 4, kHeldExternal = 5, kForceFloats = 6 };

struct StepArgs {
    const BatchVariant* variant;
    float* state;
    float* scratch;
    const float* wind;     // [3][kBatchLanes]
    const float* dropped;  // [kBatchLanes], 1 where the wind dropped this step
    float* forces;         // SimBatch::forces, or null when no lane has any
    uint32_t lanes;
    float alpha, dt;
};

struct MatrixArgs {
    const BatchVariant* variant;
    const float* state;
    float* scratch;
    const float* placement;  // [12][kBatchLanes]
    float* const* out;
    uint32_t lanes;
};

}  // namespace frond::batch_layout
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/sim/batch.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "hwy/contrib/math/math-inl.h"

HWY_BEFORE_NAMESPACE();
namespace frond::HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using namespace frond::batch_layout;
using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

struct Quat {
    V w, x, y, z;
};

HWY_INLINE Quat loadQuat(D d, const float* p) {
    return {hn::LoadU(d, p), hn::LoadU(d, p + kBatchLanes), hn::LoadU(d, p + 2 * kBatchLanes),
            hn::LoadU(d, p + 3 * kBatchLanes)};
}
HWY_INLINE void storeQuat(D d, const Quat& q, float* p) {
    hn::StoreU(q.w, d, p);
    hn::StoreU(q.x, d, p + kBatchLanes);
    hn::StoreU(q.y, d, p + 2 * kBatchLanes);
    hn::StoreU(q.z, d, p + 3 * kBatchLanes);
}
HWY_INLINE Quat broadcastQuat(D d, const float* c) {
    return {hn::Set(d, c[0]), hn::Set(d, c[1]), hn::Set(d, c[2]), hn::Set(d, c[3])};
}

// glm's quaternion product, term for term.
HWY_INLINE Quat mul(const Quat& p, const Quat& q) {
    using hn::Add, hn::Mul, hn::Sub;
    return {Sub(Sub(Sub(Mul(p.w, q.w), Mul(p.x, q.x)), Mul(p.y, q.y)), Mul(p.z, q.z)),
            Sub(Add(Add(Mul(p.w, q.x), Mul(p.x, q.w)), Mul(p.y, q.z)), Mul(p.z, q.y)),
            Sub(Add(Add(Mul(p.w, q.y), Mul(p.y, q.w)), Mul(p.z, q.x)), Mul(p.x, q.z)),
            Sub(Add(Add(Mul(p.w, q.z), Mul(p.z, q.w)), Mul(p.x, q.y)), Mul(p.y, q.x))};
}

// sim.cpp's renormalise.
HWY_INLINE Quat renormalise(D d, const Quat& q) {
    using hn::Add, hn::Mul;
    const V n2 = Add(Add(Add(Mul(q.w, q.w), Mul(q.x, q.x)), Mul(q.y, q.y)), Mul(q.z, q.z));
    const V k = hn::Sub(hn::Set(d, 1.5f), Mul(hn::Set(d, 0.5f), n2));
    return {Mul(q.w, k), Mul(q.x, k), Mul(q.y, k), Mul(q.z, k)};
}

// glm's mat3_cast, the nine entries as m[column][row].
struct Mat3 {
    V m[3][3];
};
HWY_INLINE Mat3 toMatrix(D d, const Quat& q) {
    using hn::Add, hn::Mul, hn::Sub;
    const V one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
    const V xx = Mul(q.x, q.x), yy = Mul(q.y, q.y), zz = Mul(q.z, q.z);
    const V xz = Mul(q.x, q.z), xy = Mul(q.x, q.y), yz = Mul(q.y, q.z);
    const V wx = Mul(q.w, q.x), wy = Mul(q.w, q.y), wz = Mul(q.w, q.z);
    Mat3 r;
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
HWY_INLINE void rotate(D d, const Quat& q, const V v[3], V out[3]) {
    using hn::Add, hn::Mul, hn::Sub;
    const V uv[3] = {Sub(Mul(q.y, v[2]), Mul(v[1], q.z)), Sub(Mul(q.z, v[0]), Mul(v[2], q.x)),
                     Sub(Mul(q.x, v[1]), Mul(v[0], q.y))};
    const V uuv[3] = {Sub(Mul(q.y, uv[2]), Mul(uv[1], q.z)), Sub(Mul(q.z, uv[0]), Mul(uv[2], q.x)),
                      Sub(Mul(q.x, uv[1]), Mul(uv[0], q.y))};
    const V two = hn::Set(d, 2.0f);
    for (int i = 0; i < 3; ++i) out[i] = Add(v[i], Mul(Add(Mul(uv[i], q.w), uuv[i]), two));
}

// sim.cpp's oscillationOffset.
HWY_INLINE V oscillationOffset(D d, V rF, V t, V speed, V totalTime) {
    using hn::Add, hn::Mul, hn::Sub, hn::Div;
    const V one = hn::Set(d, 1.0f);
    const V phase = Div(t, speed);
    return Mul(Mul(rF, speed), Add(Mul(Sub(one, Div(t, totalTime)), hn::Sin(d, phase)),
                                   Mul(Div(speed, totalTime), Sub(one, hn::Cos(d, phase)))));
}

struct AxisK {
    V threshold, start, growth, restoreTime, speed, totalTime, alpha, dt;
};

struct Axis {
    V mode, base, timer, force;
};

// sim.cpp's restoreAxis for the lanes in `restoring`; the others are left as they are.
HWY_INLINE void restoreAxis(D d, Axis& a, V target, const AxisK& k, M restoring) {
    using hn::Add, hn::Mul, hn::Sub, hn::Div, hn::IfThenElse;
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
    const V d0 = hn::Abs(a.force);
    const V sign = IfThenElse(hn::Ge(a.force, zero), one, hn::Set(d, -1.0f));
    const V remaining = Mul(Sub(target, a.base), sign);
    const V speed = Add(k.start, Mul(k.growth, a.timer));
    const M reached = hn::Le(remaining, zero);
    const V span = hn::Min(hn::Max(Sub(k.restoreTime, a.timer), zero), k.dt);
    const V move = Mul(Mul(d0, span), Add(speed, Mul(Mul(hn::Set(d, 0.5f), k.growth), span)));
    const M goesOn = hn::And(hn::Lt(move, remaining),
                             hn::And(hn::Eq(span, k.dt), hn::Lt(Add(a.timer, k.dt), k.restoreTime)));
    const M arrives = hn::Ge(move, remaining);
    const V q = Div(remaining, d0);
    const V tcArrive = hn::Min(
        Div(Mul(two, q), Add(speed, hn::Sqrt(Add(Mul(speed, speed), Mul(Mul(two, k.growth), q))))), span);
    // reached: tc = 0, the base stays; arriving: tc at the crossing, the base at the target.
    const V tc = IfThenElse(reached, zero, IfThenElse(arrives, tcArrive, span));
    const V moved = Add(a.base, Mul(sign, move));
    const V base = IfThenElse(reached, a.base, IfThenElse(arrives, target, moved));
    const M switches = hn::AndNot(goesOn, restoring);  // restoring lanes that leave restoration
    const M continues = hn::And(hn::AndNot(reached, goesOn), restoring);
    a.base = IfThenElse(continues, moved, IfThenElse(switches, base, a.base));
    a.force = IfThenElse(switches, Mul(Mul(sign, d0), Add(speed, Mul(k.growth, tc))), a.force);
    a.timer = IfThenElse(continues, Add(a.timer, k.dt),
                         IfThenElse(hn::And(reached, restoring), zero, IfThenElse(switches, hn::Max(Sub(k.dt, tc), zero), a.timer)));
    a.mode = IfThenElse(switches, two, a.mode);
}

// sim.cpp's updateAxis: returns the deflection to show.
HWY_INLINE V updateAxis(D d, Axis& a, V target, V rest, const AxisK& k, M dropped) {
    using hn::Add, hn::Mul, hn::Sub, hn::IfThenElse;
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
    M restoring = hn::Eq(a.mode, one);
    const M oscillating = hn::Eq(a.mode, two);
    const V gap = Sub(target, a.base);
    const M enters = hn::AndNot(
        restoring, hn::And(dropped, hn::And(hn::Gt(hn::Abs(gap), k.threshold),
                                            hn::Lt(Mul(gap, Sub(a.base, rest)), zero))));
    if (!hn::AllFalse(d, enters)) {
        V shown = a.base;
        const M fromOscillation = hn::And(enters, oscillating);
        if (!hn::AllFalse(d, fromOscillation))
            shown = IfThenElse(fromOscillation,
                               Add(a.base, oscillationOffset(d, a.force, a.timer, k.speed, k.totalTime)), a.base);
        const V d0 = Sub(target, shown);
        const V force = IfThenElse(hn::Lt(d0, zero), hn::Neg(hn::Max(hn::Neg(d0), k.threshold)),
                                   hn::Max(d0, k.threshold));
        a.base = IfThenElse(enters, shown, a.base);
        a.force = IfThenElse(enters, force, a.force);
        a.timer = IfThenElse(enters, zero, a.timer);
        a.mode = IfThenElse(enters, one, a.mode);
        restoring = hn::Or(restoring, enters);
    }
    // Following, with an oscillation riding on it until its totalTime is over.
    const M follows = hn::Not(restoring);
    const M stillOscillating = hn::And(follows, oscillating);
    const V timer = Add(a.timer, k.dt);
    const M ends = hn::And(stillOscillating, hn::Ge(timer, k.totalTime));
    a.base = IfThenElse(follows, Add(a.base, Mul(gap, k.alpha)), a.base);
    a.timer = IfThenElse(stillOscillating, hn::IfThenZeroElse(ends, timer), a.timer);
    a.force = hn::IfThenZeroElse(ends, a.force);
    a.mode = hn::IfThenZeroElse(ends, a.mode);
    if (!hn::AllFalse(d, restoring)) restoreAxis(d, a, target, k, restoring);
    // stepSim adds the offset only where it is not zero by construction (timer 0 is the switch).
    const M shows = hn::And(hn::Eq(a.mode, two), hn::Gt(a.timer, zero));
    if (hn::AllFalse(d, shows)) return a.base;
    return IfThenElse(shows, Add(a.base, oscillationOffset(d, a.force, a.timer, k.speed, k.totalTime)), a.base);
}

// sim.cpp's pitchYawTarget and rollTarget, the rotated target already divided by L/2.
HWY_INLINE void pitchYawTarget(D d, const V v[3], V& outX, V& outY) {
    using hn::Add, hn::Mul;
    const V len = hn::Sqrt(Add(Add(Mul(v[0], v[0]), Mul(v[1], v[1])), Mul(v[2], v[2])));
    const V h = Add(len, v[2]);
    const M defined = hn::Gt(h, Mul(hn::Set(d, 1e-6f), len));
    const V scale = hn::Div(hn::Set(d, 2.0f), hn::Sqrt(Mul(Mul(hn::Set(d, 2.0f), len), h)));
    outX = hn::IfThenElseZero(defined, Mul(v[0], scale));
    outY = hn::IfThenElseZero(defined, Mul(v[1], scale));
}

HWY_INLINE V rollTarget(D d, V wx, V wy) {
    using hn::Add, hn::Mul;
    const V sigma = hn::IfThenElse(hn::Gt(wy, hn::Zero(d)), hn::Set(d, 1.0f), hn::Set(d, -1.0f));
    const V uy = Add(sigma, wy);
    const V len = hn::Sqrt(Add(Mul(wx, wx), Mul(uy, uy)));
    const V n = hn::Sqrt(Mul(Mul(hn::Set(d, 2.0f), len), Add(len, Mul(sigma, uy))));
    return hn::Div(Mul(Mul(hn::Set(d, -2.0f), sigma), wx), n);
}

// sim.cpp's rotationFromDeflection.
HWY_INLINE Quat rotationFromDeflection(D d, V cx, V cy, V cz) {
    using hn::Add, hn::Mul, hn::Sub;
    const V zero = hn::Zero(d), half = hn::Set(d, 0.5f), quarter = hn::Set(d, 0.25f), one = hn::Set(d, 1.0f);
    const V four = hn::Set(d, 4.0f), two = hn::Set(d, 2.0f);
    V swing2 = Add(Mul(cx, cx), Mul(cy, cy));
    const M wide = hn::Gt(swing2, four);
    if (!hn::AllFalse(d, wide)) {  // beyond a half turn: rare, so its sqrt and division only then
        const V clampScale = hn::Div(two, hn::Sqrt(swing2));
        cx = hn::IfThenElse(wide, Mul(cx, clampScale), cx);
        cy = hn::IfThenElse(wide, Mul(cy, clampScale), cy);
        swing2 = hn::IfThenElse(wide, four, swing2);
    }
    const V roll = hn::Min(hn::Max(cz, hn::Neg(two)), two);
    const V w1 = hn::Sqrt(hn::Max(zero, Sub(one, Mul(quarter, swing2))));
    const V x1 = Mul(hn::Set(d, -0.5f), cy), y1 = Mul(half, cx);
    const V w2 = hn::Sqrt(hn::Max(zero, Sub(one, Mul(Mul(quarter, roll), roll))));
    const V z2 = Mul(half, roll);
    return renormalise(d, {Mul(w1, w2), Add(Mul(x1, w2), Mul(y1, z2)), Sub(Mul(y1, w2), Mul(x1, z2)), Mul(w1, z2)});
}

// One segment of one chunk of lanes: computeTargets, updateAxis per axis, the local rotation,
// and the segment's new frame W_s = W_parent C_s q_s from its parent's, already new.
template <bool kForced>
HWY_INLINE void stepSegment(D d, const StepArgs& a, size_t s, size_t lane, const V windIn[3], M dropped) {
    using hn::Add, hn::Mul;
    const BatchVariant& v = *a.variant;
    const float* c = v.constants.data() + s * kVariantFloats;
    float* st = a.state + s * kStateFloats * kBatchLanes + lane;
    float* previous = a.scratch + s * kScratchFloats * kBatchLanes + lane;
    const size_t p = size_t(v.parent[s]);
    const float* parentState = a.state + p * kStateFloats * kBatchLanes + lane;
    const float* parentPrevious = a.scratch + p * kScratchFloats * kBatchLanes + lane;
    const bool leaf = v.isLeaf[s] != 0;

    const Quat relative = broadcastQuat(d, c + kRelativeFrame);
    const Quat tracker = mul(loadQuat(d, parentPrevious + kPreviousFrame * kBatchLanes), relative);
    const Mat3 r = toMatrix(d, tracker);
    V wind[3] = {windIn[0], windIn[1], windIn[2]};
    M ride = hn::FirstN(d, 0);
    if constexpr (kForced) {
        // stepSim's forced segment: its own force added to the wind, its drop, its contact.
        float* fo = a.forces + s * kForceFloats * kBatchLanes + lane;
        const V ex = hn::LoadU(d, fo), ey = hn::LoadU(d, fo + kBatchLanes), ez = hn::LoadU(d, fo + 2 * kBatchLanes);
        const V magnitude = hn::Sqrt(Add(Add(Mul(ex, ex), Mul(ey, ey)), Mul(ez, ez)));
        const V before = hn::LoadU(d, fo + kHeldExternal * kBatchLanes);
        const V held = hn::Max(Add(before, Mul(hn::Sub(magnitude, before), hn::Set(d, a.alpha))), magnitude);
        const M externalDropped = hn::Gt(hn::Sub(held, magnitude), hn::Set(d, v.restorationWindDrop));
        hn::StoreU(hn::IfThenElse(externalDropped, magnitude, held), d, fo + kHeldExternal * kBatchLanes);
        const M contact = hn::Gt(hn::LoadU(d, fo + kContact * kBatchLanes), hn::Zero(d));
        hn::StoreU(hn::Zero(d), d, fo + kContact * kBatchLanes);
        dropped = hn::Or(dropped, hn::Or(externalDropped, contact));
        wind[0] = Add(wind[0], ex);
        wind[1] = Add(wind[1], ey);
        wind[2] = Add(wind[2], ez);
        ride = hn::Gt(hn::LoadU(d, fo + kRide * kBatchLanes), hn::Zero(d));
    }
    V ew[3], rotated[3];
    const V f = hn::Set(d, v.segmentFraction), minusGravity = hn::Set(d, -v.gravity);
    for (int i = 0; i < 3; ++i) {
        const V inverse = hn::Set(d, c[kInverseRigidity + size_t(i)]);
        ew[i] = Mul(Add(Add(Mul(r.m[i][0], wind[0]), Mul(r.m[i][1], wind[1])), Mul(r.m[i][2], wind[2])), inverse);
        V eg = Mul(Mul(r.m[i][1], minusGravity), inverse);
        if constexpr (kForced) eg = hn::IfThenElse(ride, hn::Set(d, c[kRestGravity + size_t(i)]), eg);
        rotated[i] = Mul(f, Add(ew[i], eg));
    }
    rotated[2] = Add(hn::Set(d, 1.0f), rotated[2]);
    V target[3];
    pitchYawTarget(d, rotated, target[0], target[1]);
    target[2] = leaf ? rollTarget(d, Mul(f, ew[0]), Mul(f, ew[1])) : hn::Zero(d);

    const float(*timing)[3] = v.timing[leaf ? 1 : 0];
    V shown[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
    const int axes = leaf ? 3 : 2;
    for (int i = 0; i < axes; ++i) {
        const size_t o = size_t(i) * kBatchLanes;
        const AxisK k{hn::Set(d, v.restorationThreshold), hn::Set(d, v.restorationStart),
                      hn::Set(d, timing[0][i]),           hn::Set(d, timing[1][i]),
                      hn::Set(d, timing[2][i]),           hn::Set(d, timing[3][i]),
                      hn::Set(d, a.alpha),                hn::Set(d, a.dt)};
        Axis axis{hn::LoadU(d, st + kMode * kBatchLanes + o), hn::LoadU(d, st + kDeflection * kBatchLanes + o),
                  hn::LoadU(d, st + kTimer * kBatchLanes + o), hn::LoadU(d, st + kForce * kBatchLanes + o)};
        shown[i] = updateAxis(d, axis, target[i], hn::Set(d, c[kRest + size_t(i)]), k, dropped);
        hn::StoreU(axis.mode, d, st + kMode * kBatchLanes + o);
        hn::StoreU(axis.base, d, st + kDeflection * kBatchLanes + o);
        hn::StoreU(axis.timer, d, st + kTimer * kBatchLanes + o);
        hn::StoreU(axis.force, d, st + kForce * kBatchLanes + o);
    }
    for (int i = 0; i < 3; ++i) hn::StoreU(shown[i], d, st + (kShown + size_t(i)) * kBatchLanes);
    const Quat chain = mul(relative, rotationFromDeflection(d, shown[0], shown[1], shown[2]));
    const Quat frame = loadQuat(d, st + kFrame * kBatchLanes);
    storeQuat(d, frame, previous + kPreviousFrame * kBatchLanes);
    storeQuat(d, renormalise(d, mul(loadQuat(d, parentState + kFrame * kBatchLanes), chain)), st + kFrame * kBatchLanes);
}

void StepLanes(const StepArgs& a) {
    const D d;
    const size_t n = hn::Lanes(d);
    const BatchVariant& v = *a.variant;
    for (size_t lane = 0; lane < a.lanes; lane += n) {
        // The anchor never moves: its previous frame is its frame.
        for (size_t i = 0; i < 4; ++i)
            hn::StoreU(hn::LoadU(d, a.state + (kFrame + i) * kBatchLanes + lane), d,
                       a.scratch + (kPreviousFrame + i) * kBatchLanes + lane);
        const V wind[3] = {hn::LoadU(d, a.wind + lane), hn::LoadU(d, a.wind + kBatchLanes + lane),
                           hn::LoadU(d, a.wind + 2 * kBatchLanes + lane)};
        const M dropped = hn::Gt(hn::LoadU(d, a.dropped + lane), hn::Zero(d));
        if (a.forces) {
            for (size_t s = 1; s < v.segments; ++s) stepSegment<true>(d, a, s, lane, wind, dropped);
        } else {
            for (size_t s = 1; s < v.segments; ++s) stepSegment<false>(d, a, s, lane, wind, dropped);
        }
    }
}

// p_s = p_parent + W_parent C-offset, D_s = W_s F_s^-1, then placement (p_s + D_s (x - o_s)).
void MatrixLanes(const MatrixArgs& a) {
    using hn::Add, hn::Mul, hn::Sub;
    const D d;
    const size_t n = hn::Lanes(d);
    const BatchVariant& v = *a.variant;
    HWY_ALIGN float rows[12 * kBatchLanes];
    for (size_t lane = 0; lane < a.lanes; lane += n) {
        V place[12];
        for (size_t i = 0; i < 12; ++i) place[i] = hn::LoadU(d, a.placement + i * kBatchLanes + lane);
        for (size_t s = 0; s < v.segments; ++s) {
            const float* c = v.constants.data() + s * kVariantFloats;
            float* posed = a.scratch + (s * kScratchFloats + kPosedOrigin) * kBatchLanes + lane;
            V p[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
            Mat3 r;
            if (s == 0) {  // the anchor: D = 1, p = o
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) r.m[i][j] = hn::Set(d, i == j ? 1.0f : 0.0f);
            } else {
                const size_t parent = size_t(v.parent[s]);
                const Quat parentFrame = loadQuat(d, a.state + (parent * kStateFloats + kFrame) * kBatchLanes + lane);
                const float* parentPosed = a.scratch + (parent * kScratchFloats + kPosedOrigin) * kBatchLanes + lane;
                const V offset[3] = {hn::Set(d, c[kRelativeOffset]), hn::Set(d, c[kRelativeOffset + 1]),
                                     hn::Set(d, c[kRelativeOffset + 2])};
                V turned[3];
                rotate(d, parentFrame, offset, turned);
                for (size_t i = 0; i < 3; ++i)
                    p[i] = parent == 0 ? turned[i] : Add(hn::LoadU(d, parentPosed + i * kBatchLanes), turned[i]);
                const Quat frame = loadQuat(d, a.state + (s * kStateFloats + kFrame) * kBatchLanes + lane);
                r = toMatrix(d, mul(frame, broadcastQuat(d, c + kFrameConjugate)));
            }
            for (size_t i = 0; i < 3; ++i) hn::StoreU(p[i], d, posed + i * kBatchLanes);
            // t = p - R o (zero for the anchor), then rows of placement * [R | t].
            V t[3];
            for (int i = 0; i < 3; ++i) {
                const V ro = Add(Add(Mul(r.m[0][i], hn::Set(d, c[kOrigin])), Mul(r.m[1][i], hn::Set(d, c[kOrigin + 1]))),
                                 Mul(r.m[2][i], hn::Set(d, c[kOrigin + 2])));
                t[i] = s == 0 ? hn::Zero(d) : Sub(p[i], ro);
            }
            // Row i of lane l is rows[i][l][0..3] (StoreInterleaved4), so each lane's three rows
            // leave as three 16-byte copies.
            for (size_t i = 0; i < 3; ++i) {
                const V a0 = place[i * 4], a1 = place[i * 4 + 1], a2 = place[i * 4 + 2], a3 = place[i * 4 + 3];
                V row[4];
                for (size_t j = 0; j < 3; ++j) row[j] = Add(Add(Mul(a0, r.m[j][0]), Mul(a1, r.m[j][1])), Mul(a2, r.m[j][2]));
                row[3] = Add(Add(Add(Mul(a0, t[0]), Mul(a1, t[1])), Mul(a2, t[2])), a3);
                hn::StoreInterleaved4(row[0], row[1], row[2], row[3], d, rows + i * 4 * kBatchLanes);
            }
            const size_t end = std::min<size_t>(n, a.lanes - lane);
            for (size_t l = 0; l < end; ++l) {
                float* out = a.out[lane + l] + 12 * s;
                for (size_t i = 0; i < 3; ++i) std::memcpy(out + 4 * i, rows + (i * kBatchLanes + l) * 4, 16);
            }
        }
    }
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace
}  // namespace frond::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace frond {

HWY_EXPORT(StepLanes);
HWY_EXPORT(MatrixLanes);
HWY_EXPORT(TargetName);

using namespace batch_layout;

namespace {

float* stateAt(SimBatch& b, size_t segment, size_t field) {
    return b.state.data() + (segment * kStateFloats + field) * kBatchLanes;
}
const float* stateAt(const SimBatch& b, size_t segment, size_t field) {
    return b.state.data() + (segment * kStateFloats + field) * kBatchLanes;
}

void putQuat(float* c, const glm::quat& q) {
    c[0] = q.w;
    c[1] = q.x;
    c[2] = q.y;
    c[3] = q.z;
}

}  // namespace

BatchVariant createBatchVariant(const SimState& proto, const Skeleton* skeleton) {
    BatchVariant v;
    v.segments = proto.parent.size();
    assert(!skeleton || skeleton->segments.size() == v.segments);
    v.parent = proto.parent;
    v.parent[0] = 0;
    v.isLeaf = proto.isLeaf;
    v.constants.assign(v.segments * kVariantFloats, 0.0f);
    // The rest frames F_s and origins o_s; the anchor's are the identity and zero, as createSim
    // takes them. Without the skeleton: F_s = F_parent C_s, o_s = o_parent + F_parent offset_s.
    std::vector<glm::quat> frame(v.segments, glm::quat(1, 0, 0, 0));
    std::vector<glm::vec3> origin(v.segments, glm::vec3(0.0f));
    for (size_t s = 1; s < v.segments; ++s) {
        const size_t p = size_t(proto.parent[s]);
        if (skeleton) {
            frame[s] = skeleton->segments[s].frame;
            origin[s] = skeleton->segments[s].origin;
        } else {
            frame[s] = glm::normalize(frame[p] * proto.relativeFrame[s]);
            origin[s] = origin[p] + frame[p] * proto.relativeOffset[s];
        }
    }
    for (size_t s = 0; s < v.segments; ++s) {
        float* c = v.constants.data() + s * kVariantFloats;
        putQuat(c + kRelativeFrame, proto.relativeFrame[s]);
        putQuat(c + kFrameConjugate, glm::conjugate(frame[s]));
        for (int i = 0; i < 3; ++i) {
            c[kInverseRigidity + size_t(i)] = proto.inverseRigidity[s][i];
            c[kRest + size_t(i)] = proto.restDeflection[s][i];
            c[kRelativeOffset + size_t(i)] = proto.relativeOffset[s][i];
            c[kOrigin + size_t(i)] = origin[s][i];
            c[kRestGravity + size_t(i)] = proto.restGravity[s][i];
        }
    }
    for (int kind = 0; kind < 2; ++kind) {
        const AxisTiming& t = proto.timing[kind];
        for (int i = 0; i < 3; ++i) {
            v.timing[kind][0][i] = t.growth[i];
            v.timing[kind][1][i] = t.restoreTime[i];
            v.timing[kind][2][i] = t.speed[i];
            v.timing[kind][3][i] = t.totalTime[i];
        }
    }
    v.segmentFraction = proto.segmentFraction;
    v.gravity = proto.gravity;
    v.windResponseTime = proto.windResponseTime;
    v.restorationThreshold = proto.restorationThreshold;
    v.restorationStart = proto.restorationStart;
    v.restorationWindDrop = proto.restorationWindDrop;
    return v;
}

SimBatch createBatch(std::shared_ptr<const BatchVariant> variant, const SimState& prototype, uint32_t lanes) {
    assert(lanes >= 1 && lanes <= kBatchLanes);
    SimBatch b;
    b.variant = std::move(variant);
    b.lanes = lanes;
    b.state.assign(b.variant->segments * kStateFloats * kBatchLanes, 0.0f);
    b.scratch.assign(b.variant->segments * kScratchFloats * kBatchLanes, 0.0f);
    b.placement.assign(12 * kBatchLanes, 0.0f);
    for (uint32_t l = 0; l < kBatchLanes; ++l) {
        loadLane(b, l, prototype);
        setLanePlacement(b, l, glm::mat4(1.0f));
    }
    return b;
}

void setLanePlacement(SimBatch& b, uint32_t lane, const glm::mat4& placement) {
    for (size_t i = 0; i < 3; ++i)
        for (size_t k = 0; k < 4; ++k) b.placement[(i * 4 + k) * kBatchLanes + lane] = placement[int(k)][int(i)];
}

void loadLane(SimBatch& b, uint32_t lane, const SimState& st) {
    for (size_t s = 0; s < b.variant->segments; ++s) {
        for (int i = 0; i < 3; ++i) {
            const size_t a = size_t(i);
            stateAt(b, s, kDeflection + a)[lane] = st.deflection[s][i];
            stateAt(b, s, kShown + a)[lane] = st.shown[s][i];
            stateAt(b, s, kTimer + a)[lane] = st.timer[s][i];
            stateAt(b, s, kForce + a)[lane] = st.force[s][i];
            stateAt(b, s, kMode + a)[lane] = float(int(st.mode[s][a]));
        }
        const glm::quat& w = st.worldFrame[s];
        stateAt(b, s, kFrame)[lane] = w.w;
        stateAt(b, s, kFrame + 1)[lane] = w.x;
        stateAt(b, s, kFrame + 2)[lane] = w.y;
        stateAt(b, s, kFrame + 3)[lane] = w.z;
    }
    b.heldWind[lane] = st.heldWind;
    if (!st.forced) return;
    loadLaneForces(b, lane, st);
    for (size_t s = 0; s < b.variant->segments; ++s) {
        float* fo = b.forces.data() + s * kForceFloats * kBatchLanes + lane;
        fo[kContact * kBatchLanes] = float(st.contact[s]);
        fo[kHeldExternal * kBatchLanes] = st.heldExternal[s];
    }
}

void loadLaneForces(SimBatch& b, uint32_t lane, const SimState& st) {
    if (b.forces.empty()) b.forces.assign(b.variant->segments * kForceFloats * kBatchLanes, 0.0f);
    for (size_t s = 0; s < b.variant->segments; ++s) {
        float* fo = b.forces.data() + s * kForceFloats * kBatchLanes + lane;
        for (size_t i = 0; i < 3; ++i) fo[(kExternal + i) * kBatchLanes] = st.external[s][int(i)];
        fo[kRide * kBatchLanes] = float(st.ride[s]);
    }
}

void storeLane(const SimBatch& b, uint32_t lane, SimState& st) {
    for (size_t s = 0; s < b.variant->segments; ++s) {
        for (int i = 0; i < 3; ++i) {
            const size_t a = size_t(i);
            st.deflection[s][i] = stateAt(b, s, kDeflection + a)[lane];
            st.shown[s][i] = stateAt(b, s, kShown + a)[lane];
            st.timer[s][i] = stateAt(b, s, kTimer + a)[lane];
            st.force[s][i] = stateAt(b, s, kForce + a)[lane];
            st.mode[s][a] = AxisMode(int(stateAt(b, s, kMode + a)[lane]));
        }
        st.worldFrame[s] = glm::quat(stateAt(b, s, kFrame)[lane], stateAt(b, s, kFrame + 1)[lane],
                                     stateAt(b, s, kFrame + 2)[lane], stateAt(b, s, kFrame + 3)[lane]);
        if (s == 0) continue;
        // What stepSim would have left in its outputs, from the shown deflection.
        const glm::vec3 c = st.shown[s];
        glm::vec2 swing(c.x, c.y);
        float swing2 = glm::dot(swing, swing);
        if (swing2 > 4.0f) {
            swing *= 2.0f / std::sqrt(swing2);
            swing2 = 4.0f;
        }
        const float roll = std::clamp(c.z, -2.0f, 2.0f);
        const float w1 = std::sqrt(std::max(0.0f, 1.0f - 0.25f * swing2)), x1 = -0.5f * swing.y, y1 = 0.5f * swing.x;
        const float w2 = std::sqrt(std::max(0.0f, 1.0f - 0.25f * roll * roll)), z2 = 0.5f * roll;
        glm::quat q(w1 * w2, x1 * w2 + y1 * z2, y1 * w2 - x1 * z2, w1 * z2);
        q *= 1.5f - 0.5f * (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
        st.local[s] = q;
        st.chainRotation[s] = st.relativeFrame[s] * q;
    }
    st.heldWind = b.heldWind[lane];
    if (!st.forced || b.forces.empty()) return;
    for (size_t s = 0; s < b.variant->segments; ++s) {
        const float* fo = b.forces.data() + s * kForceFloats * kBatchLanes + lane;
        st.contact[s] = uint8_t(fo[kContact * kBatchLanes] > 0.0f);
        st.heldExternal[s] = fo[kHeldExternal * kBatchLanes];
    }
}

int stepBatch(SimBatch& b, std::span<const glm::vec3> winds, float dt) {
    assert(winds.size() >= b.lanes);
    if (!(std::isfinite(dt) && dt > 0.0f && dt <= kMaxDt)) return 0;
    for (uint32_t l = 0; l < b.lanes; ++l) {
        const glm::vec3 w = winds[l];
        if (!(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z))) return int(l);
    }
    const BatchVariant& v = *b.variant;
    const float alpha = 1.0f - std::exp(-dt / v.windResponseTime);
    alignas(64) float wind[3 * kBatchLanes] = {};
    alignas(64) float dropped[kBatchLanes] = {};
    for (uint32_t l = 0; l < b.lanes; ++l) {
        for (int i = 0; i < 3; ++i) wind[size_t(i) * kBatchLanes + l] = winds[l][i];
        // sim.cpp's detectWindDrop, per lane.
        const float magnitude = glm::length(winds[l]);
        float held = b.heldWind[l] + (magnitude - b.heldWind[l]) * alpha;
        held = std::max(held, magnitude);
        const bool drop = held - magnitude > v.restorationWindDrop;
        b.heldWind[l] = drop ? magnitude : held;
        dropped[l] = drop ? 1.0f : 0.0f;
    }
    const StepArgs args{&v, b.state.data(), b.scratch.data(), wind, dropped,
                        b.forces.empty() ? nullptr : b.forces.data(), b.lanes, alpha, dt};
    HWY_DYNAMIC_DISPATCH(StepLanes)(args);
    return -1;
}

void batchMatrices(SimBatch& b, std::span<float* const> out) {
    assert(out.size() >= b.lanes);
    const MatrixArgs args{b.variant.get(), b.state.data(), b.scratch.data(), b.placement.data(), out.data(), b.lanes};
    HWY_DYNAMIC_DISPATCH(MatrixLanes)(args);
}

ModeCounts countBatchModes(const SimBatch& b) {
    ModeCounts counts;
    for (size_t s = 0; s < b.variant->segments; ++s) {
        for (size_t a = 0; a < 3; ++a) {
            const float* mode = stateAt(b, s, kMode + a);
            for (uint32_t l = 0; l < b.lanes; ++l) {
                counts.restoring += mode[l] == 1.0f ? 1 : 0;
                counts.oscillating += mode[l] == 2.0f ? 1 : 0;
            }
        }
    }
    return counts;
}

PlantStepper::PlantStepper(SimState& state, SimPath path) : state_(&state), path_(path) {
    if (path_ != SimPath::Batched) return;
    batch_ = createBatch(std::make_shared<const BatchVariant>(createBatchVariant(state)), state, 1);
}

bool PlantStepper::step(glm::vec3 wind, float dt) {
    if (path_ != SimPath::Batched) return stepSim(*state_, wind, dt);
    if (state_->forced) loadLaneForces(batch_, 0, *state_);
    if (stepBatch(batch_, std::span<const glm::vec3>(&wind, 1), dt) >= 0) return false;
    storeLane(batch_, 0, *state_);
    state_->time += double(dt);
    return true;
}

void PlantStepper::reload() {
    if (path_ == SimPath::Batched) loadLane(batch_, 0, *state_);
}

const char* batchTargetName() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace frond
#endif  // HWY_ONCE
