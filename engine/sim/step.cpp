// The kernels of step.h: step-inl.h's law run over a plant's SimState (one lane) and over a
// SimBatch (a lane a plant), compiled once per instruction set (foreach_target.h re-includes
// this file) with HWY_DYNAMIC_DISPATCH calling the best the CPU has. Fused multiply-adds are off
// for this file (engine/CMakeLists.txt): GCC would form them from Highway's separate Mul and Add
// on some targets and not others, and in one loop and not another.
#include <algorithm>
#include <cstring>

#include "engine/sim/batch.h"
#include "engine/sim/sim.h"
#include "engine/sim/step.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/sim/step.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "engine/sim/step-inl.h"

HWY_BEFORE_NAMESPACE();
namespace frond::HWY_NAMESPACE {
namespace {

using namespace frond::sim_layout;
using One = hn::CappedTag<float, 1>;

glm::quat toGlm(One, const Quat<One>& q) {
    return glm::quat(hn::GetLane(q.w), hn::GetLane(q.x), hn::GetLane(q.y), hn::GetLane(q.z));
}

// A plant's SimState as the step's storage, one lane: each field of sim_layout is a float of
// SimState's arrays (the modes and flags converted).
struct PlantStore {
    SimState& st;

    size_t parent(size_t s) const { return size_t(st.parent[s]); }
    bool isLeaf(size_t s) const { return st.isLeaf[s] != 0; }
    glm::quat relativeFrame(size_t s) const { return st.relativeFrame[s]; }
    glm::vec3 inverseRigidity(size_t s) const { return st.inverseRigidity[s]; }
    glm::vec3 rest(size_t s) const { return st.restDeflection[s]; }
    glm::vec3 restGravity(size_t s) const { return st.restGravity[s]; }
    float windGain(size_t s) const { return st.windGain[s]; }
    glm::vec4 flutterPhase(size_t s) const { return st.flutterPhase[s]; }

    float* at(size_t s, size_t field) {
        const int a = int(field % 3);
        switch (field / 3) {
        case kDeflection / 3: return &st.deflection[s][a];
        case kShown / 3: return &st.shown[s][a];
        case kTimer / 3: return &st.timer[s][a];
        default: return &st.force[s][a];
        }
    }
    Vec<One> load(One d, size_t s, size_t field) {
        if (field >= kMode) return hn::Set(d, float(int(st.mode[s][field - kMode])));
        return hn::LoadU(d, at(s, field));
    }
    void store(One d, size_t s, size_t field, Vec<One> v) {
        if (field >= kMode) st.mode[s][field - kMode] = AxisMode(int(hn::GetLane(v)));
        else hn::StoreU(v, d, at(s, field));
    }
    Vec<One> loadForce(One d, size_t s, size_t field) {
        switch (field) {
        case kRide: return hn::Set(d, float(st.ride[s]));
        case kContact: return hn::Set(d, float(st.contact[s]));
        case kHeldExternal: return hn::Set(d, st.heldExternal[s]);
        default: return hn::Set(d, st.external[s][int(field - kExternal)]);
        }
    }
    void storeForce(One, size_t s, size_t field, Vec<One> v) {
        if (field == kContact) st.contact[s] = hn::GetLane(v) > 0.0f ? 1 : 0;
        else st.heldExternal[s] = hn::GetLane(v);  // the step writes no other force field
    }

    // The frames of the previous step stay in worldFrame until the forward pass (StepPlant), so
    // the tracker is formed from them: the product a batch's forward pass kept.
    Quat<One> tracker(One d, size_t s) const {
        return mul(broadcast(d, st.worldFrame[size_t(st.parent[s])]), broadcast(d, st.relativeFrame[s]));
    }
    void finishSegment(One d, size_t s, const Quat<One>& q, const Quat<One>& relative) {
        st.local[s] = toGlm(d, q);
        st.chainRotation[s] = toGlm(d, mul(relative, q));
    }
};

// A SimBatch's chunk of lanes from `lane` as the step's storage: field f of segment s is the
// row of W floats at (s * kStateFloats + f) W, one a lane (batch.h). The forward pass is fused
// with the per-segment work: a segment's tracker for the next step, W_parent C_s from its
// parent's new frame, is kept in the scratch (kTracker) as the forward pass forms it
// (advanceFrame), so each segment pays for it once; loadLane forms it for a lane loaded.
template <size_t W>
struct LaneStore {
    using D = hn::CappedTag<float, W>;
    const BatchVariant& v;
    float* state;
    float* scratch;
    float* forces;
    size_t lane;

    const float* constants(size_t s) const { return v.constants.data() + s * kVariantFloats; }
    glm::vec3 vec3At(size_t s, size_t field) const {
        const float* c = constants(s) + field;
        return glm::vec3(c[0], c[1], c[2]);
    }
    size_t parent(size_t s) const { return size_t(v.parent[s]); }
    bool isLeaf(size_t s) const { return v.isLeaf[s] != 0; }
    glm::quat relativeFrame(size_t s) const {
        const float* c = constants(s) + kRelativeFrame;
        return glm::quat(c[0], c[1], c[2], c[3]);
    }
    glm::vec3 inverseRigidity(size_t s) const { return vec3At(s, kInverseRigidity); }
    glm::vec3 rest(size_t s) const { return vec3At(s, kRest); }
    glm::vec3 restGravity(size_t s) const { return vec3At(s, kRestGravity); }
    float windGain(size_t s) const { return constants(s)[kWindGain]; }
    glm::vec4 flutterPhase(size_t s) const {
        const float* c = constants(s) + kFlutterPhase;
        return glm::vec4(c[0], c[1], c[2], c[3]);
    }

    float* at(size_t s, size_t field) const { return state + (s * kStateFloats + field) * W + lane; }
    float* trackerAt(size_t s) const { return scratch + (s * kScratchFloats + kTracker) * W + lane; }
    float* forceAt(size_t s, size_t field) const { return forces + (s * kForceFloats + field) * W + lane; }
    Vec<D> load(D d, size_t s, size_t field) const { return hn::LoadU(d, at(s, field)); }
    void store(D d, size_t s, size_t field, Vec<D> x) const { hn::StoreU(x, d, at(s, field)); }
    Vec<D> loadForce(D d, size_t s, size_t field) const { return hn::LoadU(d, forceAt(s, field)); }
    void storeForce(D d, size_t s, size_t field, Vec<D> x) const { hn::StoreU(x, d, forceAt(s, field)); }

    static Quat<D> loadQuat(D d, const float* p) {
        return {hn::LoadU(d, p), hn::LoadU(d, p + W), hn::LoadU(d, p + 2 * W), hn::LoadU(d, p + 3 * W)};
    }
    static void storeQuat(D d, const Quat<D>& q, float* p) {
        hn::StoreU(q.w, d, p);
        hn::StoreU(q.x, d, p + W);
        hn::StoreU(q.y, d, p + 2 * W);
        hn::StoreU(q.z, d, p + 3 * W);
    }
    Quat<D> tracker(D d, size_t s) const { return loadQuat(d, trackerAt(s)); }
    void finishSegment(D d, size_t s, const Quat<D>& q, const Quat<D>& relative) const {
        const Quat<D> next = mul(loadQuat(d, at(parent(s), kFrame)), relative);
        storeQuat(d, next, trackerAt(s));
        storeQuat(d, advanceFrame(d, next, q), at(s, kFrame));
    }
};

template <bool kForced, class D, class Store>
HWY_INLINE void stepSegments(D d, Store& st, size_t segments, const StepConstants& law, float alpha, float dt,
                             const Vec<D> wind[3], const Vec<D> wave[4], Mask<D> dropped) {
    for (size_t s = 1; s < segments; ++s) {
        if (st.isLeaf(s)) stepSegment<kForced, true>(d, st, law, alpha, dt, s, wind, wave, dropped);
        else stepSegment<kForced, false>(d, st, law, alpha, dt, s, wind, wave, dropped);
    }
}

// stepSim: pass 1 (stepSegment) from the frames of the previous step, then the forward pass,
// parents before children.
void StepPlant(SimState& st, glm::vec3 wind, float dt, float alpha) {
    const One d;
    const StepConstants law = stepConstants(st);
    const Vec<One> w[3] = {hn::Set(d, wind.x), hn::Set(d, wind.y), hn::Set(d, wind.z)};
    Vec<One> held = hn::Set(d, st.heldWind);
    const Mask<One> dropped = detectDrop(d, held, length<One>(w), alpha, law.restorationWindDrop);
    st.heldWind = hn::GetLane(held);
    PlantStore store{st};
    const size_t n = st.parent.size();
    const glm::vec4 now = law.flutter != 0.0f ? flutterWave(st.time, st.flutterOffset) : glm::vec4(0.0f);
    const Vec<One> wave[4] = {hn::Set(d, now.x), hn::Set(d, now.y), hn::Set(d, now.z), hn::Set(d, now.w)};
    if (st.forced) stepSegments<true>(d, store, n, law, alpha, dt, w, wave, dropped);
    else stepSegments<false>(d, store, n, law, alpha, dt, w, wave, dropped);
    for (size_t s = 1; s < n; ++s) {
        // Parents come first, so store.tracker(s) now reads the parent's new frame.
        st.worldFrame[s] = toGlm(d, advanceFrame(d, store.tracker(d, s), broadcast(d, st.local[s])));
    }
}

// The rest shape (2.3): the forward pass with no wind, each segment taking its target at once.
// Parents come first, so each tracker already carries the parents' droop.
void RestShape(SimState& st) {
    const One d;
    const Vec<One> still[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
    for (size_t s = 1; s < st.parent.size(); ++s) {
        const Quat<One> parentFrame = broadcast(d, st.worldFrame[size_t(st.parent[s])]);
        const Quat<One> relative = broadcast(d, st.relativeFrame[s]);
        const Quat<One> tracker = mul(parentFrame, relative);
        const Mat3<One> r = toMatrix(d, tracker);
        Vec<One> gravity[3], target[3];
        effectiveGravity(d, r, st.gravity, st.inverseRigidity[s], gravity);
        computeTargets(d, r, still, gravity, st.segmentFraction, st.inverseRigidity[s], st.isLeaf[s] != 0, target);
        for (int i = 0; i < 3; ++i) {
            st.restGravity[s][i] = hn::GetLane(gravity[i]);
            st.restDeflection[s][i] = hn::GetLane(target[i]);
        }
        const Quat<One> q = rotationFromDeflection(d, target[0], target[1], target[2]);
        const Quat<One> chain = mul(relative, q);
        st.local[s] = toGlm(d, q);
        st.chainRotation[s] = toGlm(d, chain);
        st.worldFrame[s] = toGlm(d, advanceFrame(d, tracker, q));
    }
}

void LocalRotations(SimState& st) {
    const One d;
    for (size_t s = 1; s < st.parent.size(); ++s) {
        const glm::vec3 c = st.shown[s];
        const Quat<One> q = rotationFromDeflection(d, hn::Set(d, c.x), hn::Set(d, c.y), hn::Set(d, c.z));
        st.local[s] = toGlm(d, q);
        st.chainRotation[s] = toGlm(d, mul(broadcast(d, st.relativeFrame[s]), q));
    }
}

glm::quat DeflectionRotation(glm::vec3 c) {
    const One d;
    return toGlm(d, rotationFromDeflection(d, hn::Set(d, c.x), hn::Set(d, c.y), hn::Set(d, c.z)));
}

glm::quat Tracker(glm::quat parentFrame, glm::quat relativeFrame) {
    const One d;
    return toGlm(d, mul(broadcast(d, parentFrame), broadcast(d, relativeFrame)));
}

glm::vec2 DeflectionToward(glm::vec3 direction) {
    const One d;
    const Vec<One> v[3] = {hn::Set(d, direction.x), hn::Set(d, direction.y), hn::Set(d, direction.z)};
    Vec<One> x, y;
    pitchYawTarget(d, v, x, y);
    return glm::vec2(hn::GetLane(x), hn::GetLane(y));
}

// stepBatch: every chunk of lanes down the whole chain (LaneStore fuses the forward pass).
template <size_t W>
void StepLanesOf(const StepArgs& a) {
    using D = typename LaneStore<W>::D;
    const D d;
    const size_t n = hn::Lanes(d);
    const BatchVariant& v = *a.variant;
    for (size_t lane = 0; lane < a.lanes; lane += n) {
        const LaneStore<W> st{v, a.state, a.scratch, a.forces, lane};
        const Vec<D> wind[3] = {hn::LoadU(d, a.wind + lane), hn::LoadU(d, a.wind + W + lane),
                                hn::LoadU(d, a.wind + 2 * W + lane)};
        Vec<D> held = hn::LoadU(d, a.heldWind + lane);
        const Mask<D> dropped = detectDrop(d, held, length<D>(wind), a.alpha, v.law.restorationWindDrop);
        hn::StoreU(held, d, a.heldWind + lane);
        const Vec<D> wave[4] = {hn::LoadU(d, a.wave + lane), hn::LoadU(d, a.wave + W + lane),
                                hn::LoadU(d, a.wave + 2 * W + lane), hn::LoadU(d, a.wave + 3 * W + lane)};
        if (a.forces) stepSegments<true>(d, st, v.segments, v.law, a.alpha, a.dt, wind, wave, dropped);
        else stepSegments<false>(d, st, v.segments, v.law, a.alpha, a.dt, wind, wave, dropped);
    }
}

void StepLanes(const StepArgs& a) {
    if (a.width == 1) StepLanesOf<1>(a);
    else StepLanesOf<kBatchLanes>(a);
}

// p_s = p_parent + W_parent C-offset, D_s = W_s F_s^-1, then placement (p_s + D_s (x - o_s)).
template <size_t W>
void MatrixLanesOf(const MatrixArgs& a) {
    using hn::Add, hn::Mul, hn::Sub;
    using D = typename LaneStore<W>::D;
    const D d;
    const size_t n = hn::Lanes(d);
    const BatchVariant& v = *a.variant;
    HWY_ALIGN float rows[12 * W];
    for (size_t lane = 0; lane < a.lanes; lane += n) {
        Vec<D> place[12];
        for (size_t i = 0; i < 12; ++i) place[i] = hn::LoadU(d, a.placement + i * W + lane);
        for (size_t s = 0; s < v.segments; ++s) {
            const float* c = v.constants.data() + s * kVariantFloats;
            float* posed = a.scratch + (s * kScratchFloats + kPosedOrigin) * W + lane;
            Vec<D> p[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
            Mat3<D> r;
            if (s == 0) {  // the anchor: D = 1, p = o
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) r.m[i][j] = hn::Set(d, i == j ? 1.0f : 0.0f);
            } else {
                const size_t parent = size_t(v.parent[s]);
                const Quat<D> parentFrame = LaneStore<W>::loadQuat(d, a.state + (parent * kStateFloats + kFrame) * W + lane);
                const float* parentPosed = a.scratch + (parent * kScratchFloats + kPosedOrigin) * W + lane;
                const Vec<D> offset[3] = {hn::Set(d, c[kRelativeOffset]), hn::Set(d, c[kRelativeOffset + 1]),
                                          hn::Set(d, c[kRelativeOffset + 2])};
                Vec<D> turned[3];
                rotate(d, parentFrame, offset, turned);
                for (size_t i = 0; i < 3; ++i)
                    p[i] = parent == 0 ? turned[i] : Add(hn::LoadU(d, parentPosed + i * W), turned[i]);
                const Quat<D> frame = LaneStore<W>::loadQuat(d, a.state + (s * kStateFloats + kFrame) * W + lane);
                const float* conjugate = c + kFrameConjugate;
                r = toMatrix(d, mul(frame, broadcast(d, glm::quat(conjugate[0], conjugate[1], conjugate[2], conjugate[3]))));
            }
            for (size_t i = 0; i < 3; ++i) hn::StoreU(p[i], d, posed + i * W);
            // t = p - R o (zero for the anchor), then rows of placement * [R | t].
            Vec<D> t[3];
            for (int i = 0; i < 3; ++i) {
                const Vec<D> ro = Add(Add(Mul(r.m[0][i], hn::Set(d, c[kOrigin])), Mul(r.m[1][i], hn::Set(d, c[kOrigin + 1]))),
                                      Mul(r.m[2][i], hn::Set(d, c[kOrigin + 2])));
                t[i] = s == 0 ? hn::Zero(d) : Sub(p[i], ro);
            }
            for (size_t i = 0; i < 3; ++i) {
                const Vec<D> a0 = place[i * 4], a1 = place[i * 4 + 1], a2 = place[i * 4 + 2], a3 = place[i * 4 + 3];
                Vec<D> row[4];
                for (size_t j = 0; j < 3; ++j) row[j] = Add(Add(Mul(a0, r.m[j][0]), Mul(a1, r.m[j][1])), Mul(a2, r.m[j][2]));
                row[3] = Add(Add(Add(Mul(a0, t[0]), Mul(a1, t[1])), Mul(a2, t[2])), a3);
                if constexpr (W == 1) {
                    float* out = a.out[lane] + 12 * s + 4 * i;
                    for (size_t j = 0; j < 4; ++j) out[j] = hn::GetLane(row[j]);
                } else {
                    // Row i of lane l is rows[i][l][0..3], so each lane's rows leave as 16-byte copies.
                    hn::StoreInterleaved4(row[0], row[1], row[2], row[3], d, rows + i * 4 * W);
                }
            }
            if constexpr (W > 1) {
                const size_t end = std::min<size_t>(n, a.lanes - lane);
                for (size_t l = 0; l < end; ++l) {
                    float* out = a.out[lane + l] + 12 * s;
                    for (size_t i = 0; i < 3; ++i) std::memcpy(out + 4 * i, rows + (i * W + l) * 4, 16);
                }
            }
        }
    }
}

void MatrixLanes(const MatrixArgs& a) {
    if (a.width == 1) MatrixLanesOf<1>(a);
    else MatrixLanesOf<kBatchLanes>(a);
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace
}  // namespace frond::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace frond {

HWY_EXPORT(StepPlant);
HWY_EXPORT(RestShape);
HWY_EXPORT(LocalRotations);
HWY_EXPORT(DeflectionRotation);
HWY_EXPORT(Tracker);
HWY_EXPORT(DeflectionToward);
HWY_EXPORT(StepLanes);
HWY_EXPORT(MatrixLanes);
HWY_EXPORT(TargetName);

namespace kernel {
void stepPlant(SimState& state, glm::vec3 wind, float dt, float alpha) {
    HWY_DYNAMIC_DISPATCH(StepPlant)(state, wind, dt, alpha);
}
void restShape(SimState& state) { HWY_DYNAMIC_DISPATCH(RestShape)(state); }
void localRotations(SimState& state) { HWY_DYNAMIC_DISPATCH(LocalRotations)(state); }
glm::quat deflectionRotation(glm::vec3 c) { return HWY_DYNAMIC_DISPATCH(DeflectionRotation)(c); }
glm::quat tracker(glm::quat parentFrame, glm::quat relativeFrame) {
    return HWY_DYNAMIC_DISPATCH(Tracker)(parentFrame, relativeFrame);
}
glm::vec2 deflectionToward(glm::vec3 direction) { return HWY_DYNAMIC_DISPATCH(DeflectionToward)(direction); }
void stepLanes(const StepArgs& args) { HWY_DYNAMIC_DISPATCH(StepLanes)(args); }
void matrixLanes(const MatrixArgs& args) { HWY_DYNAMIC_DISPATCH(MatrixLanes)(args); }
const char* targetName() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

std::vector<int64_t> availableTargets() {
    static const std::vector<int64_t> all = hwy::SupportedAndGeneratedTargets();  // before any restriction
    return all;
}

const char* targetName(int64_t target) { return hwy::TargetName(target); }

void restrictTargets(int64_t target) {
    availableTargets();
    // Highway orders its target bits best first: every bit below `target`'s is a better target.
    hwy::DisableTargets(target == 0 ? 0 : target - 1);
}
}  // namespace kernel

}  // namespace frond
#endif  // HWY_ONCE
