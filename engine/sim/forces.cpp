// Pushes, colliders and rain (forces.h). Everything here works in one plant's model frame: the
// definitions are in world metres and each plant takes them through its placement inverted.
#include "engine/sim/forces.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/plant/random.h"

namespace frond {

namespace {

Error bad(const std::string& field, const char* rule, double value) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, "%s: must be %s, got %g", field.c_str(), rule, value);
    return Error{buffer};
}

Status checkVec(const std::string& field, glm::vec3 v, float limit, const char* rule) {
    for (int i = 0; i < 3; ++i)
        if (!(std::isfinite(v[i]) && std::fabs(v[i]) <= limit))
            return bad(field + "[" + std::to_string(i) + "]", rule, v[i]);
    return {};
}

bool timeOk(double t) { return std::isfinite(t) && t >= 0.0 && t <= kMaxForceTime; }

Status validatePush(const PushDef& p, const std::string& at) {
    if (!timeOk(p.t0)) return bad(at + ".t0", "seconds in 0..1e6", p.t0);
    if (!timeOk(p.t1)) return bad(at + ".t1", "seconds in 0..1e6", p.t1);
    if (!(p.t1 > p.t0)) {
        char rule[64];
        std::snprintf(rule, sizeof rule, "after t0 (%g)", p.t0);
        return bad(at + ".t1", rule, p.t1);
    }
    if (Status s = checkVec(at + ".point", p.point, kMaxForceCoordinate, "a finite number of metres within 1e4"); !s) return s;
    return checkVec(at + ".force", p.force, kMaxForce, "a finite number within 1000");
}

Status validateCollider(const ColliderDef& c, const std::string& at) {
    if (!(std::isfinite(c.radius) && c.radius > 0.0f && c.radius <= 1000.0f))
        return bad(at + ".radius", "a number of metres in (0, 1000]", c.radius);
    if (c.path.empty() || c.path.size() > kMaxColliderKeys)
        return bad(at + ".path", "a list of 1..10000 keys; its length", double(c.path.size()));
    for (size_t k = 0; k < c.path.size(); ++k) {
        const std::string key = at + ".path[" + std::to_string(k) + "]";
        if (!timeOk(c.path[k].t)) return bad(key + ".t", "seconds in 0..1e6", c.path[k].t);
        if (k > 0 && !(c.path[k].t > c.path[k - 1].t)) {
            char rule[80];
            std::snprintf(rule, sizeof rule, "after the previous key's t (%g)", c.path[k - 1].t);
            return bad(key + ".t", rule, c.path[k].t);
        }
        if (Status s = checkVec(key + ".centre", c.path[k].centre, kMaxForceCoordinate,
                                "a finite number of metres within 1e4"); !s)
            return s;
    }
    return {};
}

// Distance in the x-z plane from point q to the segment centre +- half.
float groundDistance(glm::vec2 q, glm::vec3 centre, glm::vec3 half, float& along) {
    const glm::vec2 c(centre.x, centre.z), h(half.x, half.z);
    const float h2 = glm::dot(h, h);
    along = h2 > 0.0f ? std::clamp(glm::dot(q - c, h) / h2, -1.0f, 1.0f) : 0.0f;
    return glm::length(q - (c + along * h));
}

// Poisson-distributed count with mean `mean`: Knuth's product of uniforms for small means, a
// rounded normal (Box-Muller) above 64, where the two agree closely enough for rain.
uint32_t poisson(Rng& rng, double mean) {
    if (mean <= 0.0) return 0;
    if (mean > 64.0) {
        const double u1 = std::max(double(rng.nextFloat()), 1e-7), u2 = double(rng.nextFloat());
        const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
        return uint32_t(std::max(0.0, std::round(mean + std::sqrt(mean) * g)));
    }
    const double limit = std::exp(-mean);
    uint32_t k = 0;
    for (double p = rng.nextFloat(); p > limit; p *= rng.nextFloat()) ++k;
    return k;
}

// Step k's drop generator and count on a plant: they depend on the seed, the plant and k only,
// the same on every path, for any grouping of steps into frames, in any thread order.
uint32_t dropCount(const PlantForces& pf, const RainDef& rain, int64_t step, float dt, Rng& rng) {
    const glm::vec2 extent = pf.rainMax - pf.rainMin;
    const double area = double(extent.x) * double(extent.y) * double(pf.scale) * double(pf.scale);
    rng = Rng(uint64_t(step), (uint64_t(rain.seed) << 32) | pf.index);
    return area > 0.0 ? poisson(rng, double(rain.rate) * area * double(dt)) : 0u;
}

// Every segment's origin as `st` poses it (model space), into pf.origins.
void poseOrigins(PlantForces& pf, const SimState& st) {
    pf.origins[0] = glm::vec3(0.0f);
    for (size_t s = 1; s < st.parent.size(); ++s) {
        const size_t p = size_t(st.parent[s]);
        pf.origins[s] = pf.origins[p] + st.worldFrame[p] * st.relativeOffset[s];
    }
}

// The leaf segment a drop falling at model (x, z) lands on: the highest one whose centre line,
// as the leaf stands now (pf.origins and the state's frames), passes within `catchRadius` in
// the ground plane; -1 when the drop misses the plant.
int32_t catchDrop(const PlantForces& pf, const SimState& st, glm::vec2 q, float catchRadius) {
    int32_t best = -1;
    float bestHeight = -1e30f;
    for (size_t s = 1; s < st.parent.size(); ++s) {
        if (!st.isLeaf[s]) continue;
        const glm::vec3 half = st.worldFrame[s] * glm::vec3(0.0f, 0.0f, 0.5f * st.length[s]);
        const glm::vec3 centre = pf.origins[s] + half;
        float along = 0.0f;
        if (groundDistance(q, centre, half, along) > catchRadius) continue;
        const float height = centre.y + along * half.y;
        if (height > bestHeight) {
            bestHeight = height;
            best = int32_t(s);
        }
    }
    return best;
}

void rainStep(PlantForces& pf, const RainDef& rain, const SimState& st, int64_t step, float dt, double t) {
    size_t kept = 0;
    for (const RainHit& h : pf.hits)
        if (h.until > t) pf.hits[kept++] = h;
    pf.hits.resize(kept);
    Rng rng(0);
    const uint32_t count = dropCount(pf, rain, step, dt, rng);
    if (count == 0) return;
    poseOrigins(pf, st);
    for (uint32_t i = 0; i < count; ++i) {
        const glm::vec2 q(rng.uniform(pf.rainMin.x, pf.rainMax.x), rng.uniform(pf.rainMin.y, pf.rainMax.y));
        const int32_t s = catchDrop(pf, st, q, kRainCatch / pf.scale);
        if (s < 0 || pf.hits.size() >= kMaxRainHits) continue;
        pf.hits.push_back({s, t + double(kRainPulse)});  // within the reserved capacity
        ++pf.rainHits;
    }
}

// The rest geometry that pushes find their segment on: every segment's midpoint and half vector
// in the rest pose (rebuilt from the rest deflections, so that a plant already in motion gives
// the same).
void restGeometry(PlantForces& pf, const SimState& st) {
    const size_t n = st.parent.size();
    std::vector<glm::quat> frames(n, glm::quat(1, 0, 0, 0));
    pf.origins.assign(n, glm::vec3(0.0f));
    for (size_t s = 1; s < n; ++s) {
        const size_t p = size_t(st.parent[s]);
        frames[s] = glm::normalize(frames[p] * (st.relativeFrame[s] * deflectionRotation(st.restDeflection[s])));
        pf.origins[s] = pf.origins[p] + frames[p] * st.relativeOffset[s];
    }
    pf.restCentres.assign(n, glm::vec3(0.0f));
    pf.restHalf.assign(n, glm::vec3(0.0f));
    for (size_t s = 1; s < n; ++s) {
        const glm::vec3 half = frames[s] * glm::vec3(0.0f, 0.0f, 0.5f * st.length[s]);
        pf.restCentres[s] = pf.origins[s] + half;
        pf.restHalf[s] = half;
    }
}

// Each segment's capsule radius, compliance and part root, from its skeleton when there is one.
void segmentShapes(PlantForces& pf, const SimState& st, const Skeleton* skeleton) {
    const size_t n = st.parent.size();
    const bool known = skeleton && skeleton->segments.size() == n;
    pf.radius.assign(n, 0.0f);
    pf.compliance.assign(n, 0.0f);
    pf.partRoot.assign(n, 0);
    pf.maxRadius = 0.0f;
    pf.minRadius = 1e30f;
    for (size_t s = 1; s < n; ++s) {
        pf.partRoot[s] = int32_t(s);
        if (known) {
            const Segment& seg = skeleton->segments[s];
            pf.radius[s] = seg.radius;
            const size_t part = size_t(seg.part);
            if (part < skeleton->partFirstSegment.size() && skeleton->partFirstSegment[part] > 0)
                pf.partRoot[s] = skeleton->partFirstSegment[part];
        }
        pf.compliance[s] = 0.5f * (st.inverseRigidity[s].x + st.inverseRigidity[s].y);
        pf.maxRadius = std::max(pf.maxRadius, pf.radius[s]);
        pf.minRadius = std::min(pf.minRadius, pf.radius[s]);
    }
    if (n < 2) pf.minRadius = 0.0f;
}

// Every segment's children (where they hang from it) and how far from its origin they reach.
void childLists(PlantForces& pf, const SimState& st) {
    const size_t n = st.parent.size();
    pf.childFirst.assign(n + 1, 0);
    pf.extent.assign(n, 0.0f);
    for (size_t s = 1; s < n; ++s) ++pf.childFirst[size_t(st.parent[s]) + 1];
    for (size_t s = 0; s < n; ++s) pf.childFirst[s + 1] += pf.childFirst[s];
    pf.children.assign(n > 0 ? n - 1 : 0, 0);
    std::vector<uint32_t> fill(pf.childFirst.begin(), pf.childFirst.end() - 1);
    for (size_t s = 1; s < n; ++s) {
        const size_t p = size_t(st.parent[s]);
        pf.children[fill[p]++] = uint32_t(s);
        pf.extent[p] = std::max(pf.extent[p], glm::length(st.relativeOffset[s]));
    }
    for (size_t s = 0; s < n; ++s) pf.extent[s] = std::max(pf.extent[s], st.length[s]);
}

float segmentDistance(glm::vec3 c, glm::vec3 origin, glm::vec3 dir, float length) {
    const float along = std::clamp(glm::dot(c - origin, dir), 0.0f, length);
    return glm::length(c - (origin + along * dir));
}

// The least turn of unit `dir` about `origin` that keeps the segment of `length` clear of the
// sphere (c, surface), `surface` the sphere's radius plus the segment's, and puts its tip at
// least r (surface plus the contact margin) from c; false (dir unchanged) when it is clear
// already. The least angle from the direction u to the centre is the larger of two bounds:
// the body's (the tangent to `surface` when the segment reaches past it, else its tip on
// `surface`) and the tip's (on r). Why two radii: a turned segment's tip, where its child
// hangs, lands on r, and the tangent from a point at distance d off a sphere of radius q turns
// as sqrt(d - q), without bound as d comes down to q. With one radius every child of a turned
// segment started within rounding of that point, and the resolve amplified a difference of
// rounding between two paths (or a 1e-7 rad perturbation) about 1.3 times a step in contact
// (docs/motion-model.md). Against `surface`, a child's origin on r is a margin off it, where
// the turn is Lipschitz. An origin inside `surface` takes its body bound from the tangent plane
// (the limit at d = surface), so the rule is continuous everywhere; the chain below moves such
// an origin out (Sweep::clear). The angle is carried as its cosine and sine from square roots
// and quotients, never asin or acos: the compute shader runs these lines, and a device's asin
// and acos may be much coarser than float (Mesa's are polynomials good to about 1e-4 rad).
bool turnOut(glm::vec3 origin, glm::vec3& dir, float length, glm::vec3 c, float r, float surface, glm::vec3 sideways) {
    const glm::vec3 toCentre = c - origin;
    const float d = glm::length(toCentre);
    if (!(d > 0.0f) || length <= 0.0f) return false;
    const glm::vec3 u = toCentre / d;
    const float off = (d - surface) * (d + surface), twice = 2.0f * d * length;
    float body = 0.0f;  // the tangent plane, for an origin on or inside `surface`
    if (d > surface) body = length * length >= off ? std::sqrt(off) / d : (off + length * length) / twice;
    const float tip = ((d - r) * (d + r) + length * length) / twice;
    const float cosLeast = std::clamp(std::min(body, tip), -1.0f, 1.0f);
    const float sinLeast = std::sqrt(std::max(0.0f, 1.0f - cosLeast * cosLeast));
    const float along = std::clamp(glm::dot(dir, u), -1.0f, 1.0f);
    if (along <= cosLeast) return false;
    glm::vec3 e = dir - along * u;
    if (glm::dot(e, e) < 1e-12f) e = sideways - glm::dot(sideways, u) * u;
    if (glm::dot(e, e) < 1e-12f) e = glm::abs(u.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    e = glm::normalize(e - glm::dot(e, u) * u);
    dir = cosLeast * u + sinLeast * e;
    return true;
}

// The least turn about `origin` that takes the point origin + arm out of the sphere (c, r), or
// false when it is outside already. An origin inside the sphere turns the arm as far out as
// it reaches (straight away from c when it cannot reach r), so that the rule is continuous as
// the origin crosses r (it gave up there before, and a child's point stayed inside by up to
// the difference of the two capsules' radii). As turnOut, no inverse trigonometry: the turn is
// the half-way quaternion from arm to its target.
bool turnPointOut(glm::vec3 origin, glm::vec3 arm, glm::vec3 c, float r, glm::quat& turn) {
    const glm::vec3 toCentre = c - origin;
    const float d = glm::length(toCentre), rho = glm::length(arm);
    if (!(d > 0.0f) || !(rho > 1e-7f) || glm::length(origin + arm - c) >= r) return false;
    const glm::vec3 u = toCentre / d, a = arm / rho;
    const float cosLeast = std::clamp(((d - r) * (d + r) + rho * rho) / (2.0f * d * rho), -1.0f, 1.0f);
    const float sinLeast = std::sqrt(std::max(0.0f, 1.0f - cosLeast * cosLeast));
    const float along = std::clamp(glm::dot(a, u), -1.0f, 1.0f);
    glm::vec3 e = a - along * u;
    if (glm::dot(e, e) < 1e-12f) e = glm::abs(u.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    e = glm::normalize(e - glm::dot(e, u) * u);
    const glm::vec3 target = cosLeast * u + sinLeast * e;
    const glm::vec3 axis = glm::cross(a, target);
    if (!(glm::length(axis) > 1e-9f)) return false;
    turn = glm::normalize(glm::quat(1.0f + glm::dot(a, target), axis.x, axis.y, axis.z));
    return true;
}

void resolvePush(Forces& f, size_t j);

// A plant's drops and records as the definitions need them: nothing for rain until it falls,
// two records a push. Allocates only when the need grows (createForces, and the viewer's live
// pushes and rain).
void reserveDrops(const Forces& f, PlantForces& pf) {
    if (f.def.rain.rate > 0.0f && pf.hits.capacity() < kMaxRainHits) pf.hits.reserve(kMaxRainHits);
}

void sizeScratch(const Forces& f, PlantForces& pf) {
    const bool rain = f.def.rain.rate > 0.0f;
    reserveDrops(f, pf);
    const size_t need = 2 * f.def.pushes.size() + (rain ? kMaxRainHits : 0);
    if (pf.records.size() < need) pf.records.resize(need);
}

}  // namespace

Status validateForcesDef(const ForcesDef& def) {
    if (def.pushes.size() > kMaxPushes) return bad("pushes", "a list of at most 1000; its length", double(def.pushes.size()));
    for (size_t i = 0; i < def.pushes.size(); ++i)
        if (Status s = validatePush(def.pushes[i], "pushes[" + std::to_string(i) + "]"); !s) return s;
    if (def.colliders.size() > kMaxColliders)
        return bad("colliders", "a list of at most 1000; its length", double(def.colliders.size()));
    for (size_t i = 0; i < def.colliders.size(); ++i)
        if (Status s = validateCollider(def.colliders[i], "colliders[" + std::to_string(i) + "]"); !s) return s;
    if (!(std::isfinite(def.rain.rate) && def.rain.rate >= 0.0f && def.rain.rate <= kMaxRainRate))
        return bad("rain.rate", "drops per second per square metre in 0..100000", def.rain.rate);
    if (!(std::isfinite(def.rain.impulse) && def.rain.impulse > 0.0f && def.rain.impulse <= kMaxRainImpulse))
        return bad("rain.impulse", "a number in (0, 100]", def.rain.impulse);
    return {};
}

glm::vec3 colliderCentre(const ColliderDef& c, double t) {
    if (c.path.empty()) return glm::vec3(0.0f);
    if (t <= c.path.front().t) return c.path.front().centre;
    if (t >= c.path.back().t) return c.path.back().centre;
    const auto next = std::upper_bound(c.path.begin(), c.path.end(), t,
                                       [](double v, const ColliderKey& k) { return v < k.t; });
    const ColliderKey& a = *(next - 1);
    const ColliderKey& b = *next;
    const float u = float((t - a.t) / (b.t - a.t));
    return a.centre + (b.centre - a.centre) * u;
}

glm::vec3 pushSum(const ForcesDef& def, double t, float dt) {
    glm::vec3 sum(0.0f);
    for (const PushDef& p : def.pushes)
        if (actsFrom(t, dt, 0.0f, p.t0, p.t1)) sum += p.force;
    return sum;
}

float pushShare(const Forces& f, size_t plant, double t, float dt) {
    if (!f.active) return 1.0f;
    const PlantForces& pf = f.plants[plant];
    float share = 1.0f;
    for (size_t j = 0; j < f.def.pushes.size() && j < pf.pushSegment.size(); ++j) {
        if (pf.pushSegment[j] < 0) continue;
        share = std::min({share, eventShare(t, dt, f.def.pushes[j].t0), eventShare(t, dt, f.def.pushes[j].t1)});
    }
    return share;
}

Forces createForces(const ForcesDef& def, std::span<SimState> sims, std::span<const glm::mat4> placements,
                    const SimDef& simDef, bool always, std::span<const Skeleton* const> skeletons) {
    Forces f;
    f.def = def;
    f.active = always || !def.empty();
    f.settle = double(settleTime(simDef));
    if (!f.active) return f;
    f.plants.resize(sims.size());
    for (size_t i = 0; i < sims.size(); ++i) {
        SimState& st = sims[i];
        PlantForces& pf = f.plants[i];
        enableForces(st);
        pf.index = uint32_t(i);
        pf.scale = glm::length(glm::vec3(placements[i][0]));
        pf.toModel = glm::inverse(placements[i]);
        pf.directionToModel = glm::mat3(pf.toModel) * pf.scale;
        restGeometry(pf, st);
        segmentShapes(pf, st, i < skeletons.size() ? skeletons[i] : nullptr);
        // Every segment stays within the sum of the offsets and lengths down its chain.
        std::vector<float> chain(st.parent.size(), 0.0f);
        for (size_t s = 1; s < st.parent.size(); ++s) {
            chain[s] = chain[size_t(st.parent[s])] + glm::length(st.relativeOffset[s]);
            pf.reach = std::max(pf.reach, chain[s] + st.length[s]);
        }
        // Drops fall on the ground the leaves can reach in any pose, so that a leaf blown or
        // pushed aside catches them where it is (they are caught by the current pose).
        bool leaves = false;
        for (size_t s = 1; s < st.parent.size(); ++s) leaves = leaves || st.isLeaf[s] != 0;
        if (leaves) {
            pf.rainMin = glm::vec2(-pf.reach - kRainCatch / pf.scale);
            pf.rainMax = -pf.rainMin;
        }
        sizeScratch(f, pf);
        pf.pushSegment.assign(def.pushes.size(), -1);
        pf.spheres.assign(def.colliders.size(), glm::vec4(0.0f));
        pf.sphereStart.assign(def.colliders.size(), glm::vec3(0.0f));
        pf.sweepSpheres.assign(def.colliders.size(), glm::vec4(0.0f));
        const size_t n = st.parent.size();
        pf.moved.assign(n, 0);
        pf.touched.assign(n, 0);
        pf.sweepShown.assign(n, glm::vec3(0.0f));
        pf.sweepFrame.assign(n, glm::quat(1, 0, 0, 0));
        pf.beforeShown.assign(n, glm::vec3(0.0f));
        childLists(pf, st);
    }
    for (size_t j = 0; j < def.pushes.size(); ++j) resolvePush(f, j);
    return f;
}

namespace {

// Push j goes to the nearest segment of any plant at rest, in world metres.
void resolvePush(Forces& f, size_t j) {
    float best = 1e30f;
    size_t bestPlant = 0;
    int32_t bestSegment = -1;
    for (size_t i = 0; i < f.plants.size(); ++i) {
        PlantForces& pf = f.plants[i];
        pf.pushSegment.resize(f.def.pushes.size(), -1);
        const glm::vec3 q = glm::vec3(pf.toModel * glm::vec4(f.def.pushes[j].point, 1.0f));
        for (size_t s = 1; s < pf.restCentres.size(); ++s) {
            const glm::vec3 half = pf.restHalf[s];
            const float length = 2.0f * glm::length(half);
            const glm::vec3 dir = length > 0.0f ? half * (2.0f / length) : glm::vec3(0, 0, 1);
            const float d = segmentDistance(q, pf.restCentres[s] - half, dir, length) * pf.scale;
            if (d < best) {
                best = d;
                bestPlant = i;
                bestSegment = int32_t(s);
            }
        }
    }
    if (bestSegment >= 0) f.plants[bestPlant].pushSegment[j] = bestSegment;
}

}  // namespace

size_t addPush(Forces& f, const PushDef& push) {
    f.def.pushes.push_back(push);
    resolvePush(f, f.def.pushes.size() - 1);
    return f.def.pushes.size() - 1;
}

size_t addCollider(Forces& f, const ColliderDef& collider) {
    f.def.colliders.push_back(collider);
    for (PlantForces& pf : f.plants) {
        pf.spheres.resize(f.def.colliders.size(), glm::vec4(0.0f));
        pf.sphereStart.resize(f.def.colliders.size(), glm::vec3(0.0f));
        pf.sweepSpheres.resize(f.def.colliders.size(), glm::vec4(0.0f));
    }
    return f.def.colliders.size() - 1;
}

void removeCollider(Forces& f, size_t index) {
    f.def.colliders.erase(f.def.colliders.begin() + std::ptrdiff_t(index));
    for (PlantForces& pf : f.plants) {
        pf.spheres.resize(f.def.colliders.size());
        pf.sphereStart.resize(f.def.colliders.size());
        pf.sweepSpheres.resize(f.def.colliders.size());
        if (f.def.colliders.empty()) pf.maxPenetration = pf.maxPenetrationAfter = 0.0f;
    }
}

ForceTotals forceTotals(const Forces& f) {
    ForceTotals t;
    for (const PlantForces& pf : f.plants) {
        t.deepest = std::max(t.deepest, pf.maxPenetrationAfter);
        t.deepestBefore = std::max(t.deepestBefore, pf.maxPenetration);
        t.drops += pf.rainHits;
    }
    return t;
}

SegmentPick pickSegment(const Forces& f, glm::vec3 origin, glm::vec3 direction, float radius) {
    SegmentPick pick;
    float bestAlong = 1e30f;
    const glm::vec3 dir = glm::normalize(direction);
    for (size_t i = 0; i < f.plants.size(); ++i) {
        const PlantForces& pf = f.plants[i];
        const glm::vec3 o = glm::vec3(pf.toModel * glm::vec4(origin, 1.0f));
        const glm::vec3 d = glm::normalize(glm::mat3(pf.toModel) * dir);
        if (glm::length(glm::cross(-o, d)) > pf.reach + radius / pf.scale) continue;  // the ray misses it
        for (size_t s = 1; s < pf.restCentres.size(); ++s) {
            // The closest points of the ray and the segment's rest centre line.
            const glm::vec3 a = pf.restCentres[s] - pf.restHalf[s], u = 2.0f * pf.restHalf[s];
            const float uu = glm::dot(u, u), ud = glm::dot(u, d);
            const glm::vec3 w = a - o;
            const float denom = uu - ud * ud;
            float sPar = denom > 1e-12f ? std::clamp((ud * glm::dot(w, d) - glm::dot(w, u)) / denom, 0.0f, 1.0f) : 0.0f;
            const glm::vec3 onSegment = a + sPar * u;
            const float along = glm::dot(onSegment - o, d);
            if (along <= 0.0f) continue;
            const float miss = glm::length(onSegment - (o + along * d)) * pf.scale;
            if (miss > radius || along * pf.scale >= bestAlong) continue;
            bestAlong = along * pf.scale;
            pick.plant = int32_t(i);
            pick.segment = int32_t(s);
            pick.point = glm::vec3(glm::inverse(pf.toModel) * glm::vec4(onSegment, 1.0f));
        }
    }
    return pick;
}

namespace {

ForceRecord forceRecord(uint32_t segment, ForceKind kind, glm::vec3 force, uint32_t parts) {
    return {glm::vec4(force, 0.0f), {segment, uint32_t(kind), 0u, parts}};
}

// The parts of the step [t, t + dt), split at `share` (1: not split), in which [from, to) acts.
uint32_t partsActing(double t, float dt, float share, double from, double to) {
    const uint32_t first = actsFrom(t, dt, 0.0f, from, to) ? kFirstPart : 0u;
    return first | (share < 1.0f && actsFrom(t, dt, share, from, to) ? kSecondPart : 0u);
}

// The pushes' records of the step [t, t + dt) (forceRecords), from out[0]; returns how many.
uint32_t pushRecords(const Forces& f, const PlantForces& pf, double t, float dt, float share,
                     std::span<ForceRecord> out) {
    uint32_t n = 0;
    for (size_t j = 0; j < f.def.pushes.size() && j < pf.pushSegment.size(); ++j) {
        const int32_t pushed = pf.pushSegment[j];
        const PushDef& p = f.def.pushes[j];
        const uint32_t riding = partsActing(t, dt, share, p.t0, p.t1 + f.settle);
        if (pushed < 0 || riding == 0u) continue;
        const uint32_t pushing = partsActing(t, dt, share, p.t0, p.t1);
        if (pushing != 0u && n < out.size())
            out[n++] = forceRecord(uint32_t(pushed), ForceKind::Chain, pf.directionToModel * p.force, pushing);
        if (n < out.size()) out[n++] = forceRecord(uint32_t(pushed), ForceKind::Riders, glm::vec3(0.0f), riding);
    }
    return n;
}

}  // namespace

glm::vec3 rainForce(const Forces& f, size_t plant) {
    return f.plants[plant].directionToModel * glm::vec3(0.0f, -f.def.rain.impulse / kRainPulse, 0.0f);
}

uint32_t forceRecords(Forces& f, size_t plant, const SimState& st, int64_t step, float dt,
                      std::span<ForceRecord> out, float share) {
    if (!f.active) return 0;
    PlantForces& pf = f.plants[plant];
    reserveDrops(f, pf);
    const double t = stepStartTime(step, dt);
    uint32_t n = pushRecords(f, pf, t, dt, share, out);
    if (f.def.rain.rate > 0.0f) {
        rainStep(pf, f.def.rain, st, step, dt, t);
        const glm::vec3 down = rainForce(f, plant);
        // The pulse's last step pushes for the share of it the pulse covers: the same impulse
        // at every dt.
        for (const RainHit& h : pf.hits)
            if (n < out.size())
                out[n++] = forceRecord(uint32_t(h.segment), ForceKind::LeafChain,
                                       down * stepShare(t, dt, h.until - double(kRainPulse), h.until), kBothParts);
    }
    return n;
}

uint32_t deviceForceRecords(Forces& f, size_t plant, int64_t step, float dt, std::span<ForceRecord> out,
                            float share) {
    if (!f.active) return 0;
    const PlantForces& pf = f.plants[plant];
    uint32_t n = pushRecords(f, pf, stepStartTime(step, dt), dt, share, out);
    if (!(f.def.rain.rate > 0.0f)) return n;
    Rng rng(0);
    const uint32_t count = dropCount(pf, f.def.rain, step, dt, rng);  // rainStep's drops, in its order
    for (uint32_t i = 0; i < count && n < out.size(); ++i) {
        const glm::vec2 q(rng.uniform(pf.rainMin.x, pf.rainMax.x), rng.uniform(pf.rainMin.y, pf.rainMax.y));
        out[n++] = {glm::vec4(q.x, q.y, kRainCatch / pf.scale, 0.0f), {0u, uint32_t(ForceKind::Drop), 0u, 0u}};
    }
    return n;
}

uint32_t pulseRecords(const Forces& f, int64_t step, float dt, std::span<ForceRecord> out) {
    if (!f.active || !(f.def.rain.rate > 0.0f)) return 0;
    // rainStep keeps a drop of step k - a while its until, t_{k-a} + kRainPulse, lies past t_k,
    // and forceRecords weights it by the share of step k before its until: both here per age,
    // in the same double arithmetic, so the device's drops push as the CPU's do.
    const double t = stepStartTime(step, dt);
    uint32_t n = 0;
    for (int64_t age = 0; age <= step && n < out.size(); ++age) {
        const double until = stepStartTime(step - age, dt) + double(kRainPulse);
        if (!(until > t)) break;
        const float share = stepShare(t, dt, until - double(kRainPulse), until);
        out[n++] = {glm::vec4(share, 0.0f, 0.0f, 0.0f), {uint32_t(age), uint32_t(ForceKind::Pulse), 0u, 0u}};
    }
    return n;
}

void applyRecords(SimState& st, std::span<const ForceRecord> records, uint32_t part) {
    const size_t n = st.parent.size();
    std::fill(st.external.begin(), st.external.end(), glm::vec3(0.0f));
    std::fill(st.ride.begin(), st.ride.end(), uint8_t(0));
    for (const ForceRecord& r : records) {
        const auto segment = int32_t(r.info[0]);
        const glm::vec3 force(r.force);
        const auto kind = ForceKind(r.info[1]);
        if ((kind == ForceKind::Chain || kind == ForceKind::LeafChain || kind == ForceKind::Riders) &&
            (r.info[3] & part) == 0u)
            continue;
        switch (kind) {
        case ForceKind::Chain:
            for (int32_t k = segment; k > 0; k = st.parent[size_t(k)]) st.external[size_t(k)] += force;
            break;
        case ForceKind::LeafChain:
            for (int32_t k = segment; k > 0 && st.isLeaf[size_t(k)]; k = st.parent[size_t(k)])
                st.external[size_t(k)] += force;
            break;
        case ForceKind::Sphere: break;  // resolveColliders, after the step
        case ForceKind::Drop:
        case ForceKind::Pulse: break;   // the compute shader's: rainStep catches the CPU's drops
        case ForceKind::Riders:
            // Parents come before children: one pass marks every segment above the pushed one.
            for (size_t s = size_t(segment) + 1; s < n; ++s) {
                const int32_t up = st.parent[s];
                if (up == segment || (up > segment && st.ride[size_t(up)] != 0)) st.ride[s] = 1;
            }
            break;
        }
    }
}

bool rainFalls(const Forces& f, size_t plant, int64_t step, float dt) {
    if (!f.active || !(f.def.rain.rate > 0.0f)) return false;
    Rng rng(0);
    return dropCount(f.plants[plant], f.def.rain, step, dt, rng) > 0;
}

void applyForces(Forces& f, size_t plant, SimState& st, int64_t step, float dt, float share) {
    if (!f.active) return;
    PlantForces& pf = f.plants[plant];
    sizeScratch(f, pf);  // before forceRecords, which writes into pf.records
    pf.recordCount = forceRecords(f, plant, st, step, dt, pf.records, share);
    applyRecords(st, std::span<const ForceRecord>(pf.records.data(), pf.recordCount), kFirstPart);
}

void applySecondPart(Forces& f, size_t plant, SimState& st) {
    if (!f.active) return;
    const PlantForces& pf = f.plants[plant];
    applyRecords(st, std::span<const ForceRecord>(pf.records.data(), pf.recordCount), kSecondPart);
}

uint32_t sphereRecords(Forces& f, size_t plant, double t, float dt, std::span<ForceRecord> out) {
    if (!collidersNear(f, plant, t, dt)) return 0;
    const PlantForces& pf = f.plants[plant];
    const uint32_t margin = std::bit_cast<uint32_t>(kContactMargin / pf.scale);
    uint32_t n = 0;
    for (const glm::vec4& sphere : pf.spheres) {
        if (n >= out.size()) break;
        out[n] = {sphere, {0u, uint32_t(ForceKind::Sphere), margin, 0u}, glm::vec4(pf.sphereStart[n], 0.0f)};
        ++n;
    }
    return n;
}

namespace {

// Distance from the anchor (the model origin) to the segment a..b.
float distanceFromAnchor(glm::vec3 a, glm::vec3 b) {
    const glm::vec3 ab = b - a;
    const float ab2 = glm::dot(ab, ab);
    const float u = ab2 > 0.0f ? std::clamp(-glm::dot(a, ab) / ab2, 0.0f, 1.0f) : 0.0f;
    return glm::length(a + u * ab);
}

}  // namespace

bool collidersNear(Forces& f, size_t plant, double t, float dt) {
    if (!f.active || f.def.colliders.empty()) return false;
    PlantForces& pf = f.plants[plant];
    bool near = false;
    for (size_t i = 0; i < f.def.colliders.size(); ++i) {
        const ColliderDef& c = f.def.colliders[i];
        const glm::vec3 centre = glm::vec3(pf.toModel * glm::vec4(colliderCentre(c, t), 1.0f));
        const glm::vec3 start = glm::vec3(pf.toModel * glm::vec4(colliderCentre(c, t - double(dt)), 1.0f));
        pf.spheres[i] = glm::vec4(centre, c.radius / pf.scale);
        pf.sphereStart[i] = start;
        near = near || distanceFromAnchor(start, centre) < pf.reach + pf.maxRadius + pf.spheres[i].w;
    }
    if (!near) pf.maxPenetration = pf.maxPenetrationAfter = 0.0f;
    return near;
}

namespace {

// One step's swept contact on one plant (resolveColliders): the pose at sub-step u of the step
// is the step's start pose (`before`) moved toward its end pose (the state as stepped) by u,
// plus every turn that contacts gave in the sub-steps before; at each sub-step the spheres
// stand at their place at that time and every segment is cleared of them, parents first.
struct Sweep {
    PlantForces& pf;
    SimState& st;
    const std::span<const glm::vec3> before;  // per segment: shown at the step's start
    float margin = 0.0f;
    float u = 1.0f;                            // the sub-step's time, as a fraction of the step
    std::span<glm::vec4> spheres;              // at the sub-step: model centre and radius
    float deepest = 0.0f;                      // before the resolve, over the sub-steps

    // What the step alone gives segment s at u: the end pose for u = 1 exactly.
    glm::vec3 free(size_t s) const { return st.shown[s] - (1.0f - u) * (st.shown[s] - before[s]); }

    // Segment s's origin and frame at the sub-step from its parent's (computed already) and its
    // shown deflection there: the step's own motion, or where a contact turned it in this step
    // (it stays there unless turned again). At u = 1 a segment that no contact moved keeps the
    // state's own frame.
    void place(size_t s) {
        const size_t p = size_t(st.parent[s]);
        pf.origins[s] = pf.origins[p] + pf.sweepFrame[p] * st.relativeOffset[s];
        pf.moved[s] = uint8_t(pf.moved[p] | pf.touched[s]);
        if (!pf.touched[s]) pf.sweepShown[s] = free(s);
        if (u == 1.0f && !pf.moved[s]) {
            pf.sweepFrame[s] = st.worldFrame[s];
            return;
        }
        const glm::quat chain = pf.touched[s] || u != 1.0f
                                    ? st.relativeFrame[s] * deflectionRotation(pf.sweepShown[s])
                                    : st.chainRotation[s];
        pf.sweepFrame[s] = glm::normalize(pf.sweepFrame[p] * chain);
    }

    // Points segment s along `dir`: the pitch/yaw deflection that does it (roll kept), as
    // setDirection writes it into the state at the end.
    void point(size_t s, glm::vec3 dir) {
        const size_t p = size_t(st.parent[s]);
        const glm::quat tracker = pf.sweepFrame[p] * st.relativeFrame[s];
        const glm::vec2 swing = deflectionToward(glm::conjugate(tracker) * dir);
        pf.sweepShown[s].x = swing.x;
        pf.sweepShown[s].y = swing.y;
        pf.touched[s] = 1;
        pf.moved[s] = 1;
        pf.sweepFrame[s] = glm::normalize(pf.sweepFrame[p] * (st.relativeFrame[s] * deflectionRotation(pf.sweepShown[s])));
    }

    // The chain below s on its part yields to a contact at point p of s that must move by
    // `move`, as a load at p bends it (segment a by c_a l_a, c the compliance, l_a = |p - o_a|
    // its lever): each segment a below s turns about its origin so that p moves by the share
    // kContactYield c_a l_a^2 / sum(c l^2) of `move` (the sum over those segments and s's own
    // term `own`), its rotation vector that share times (p - o_a) x move / l_a^2, as a
    // normalised quaternion (no trigonometry). A share of the displacement, not of s's angle:
    // an angle shared down levers longer than s moved p by several times the turn's own
    // displacement, so a difference in s's turn came back larger at the next touch
    // (docs/motion-model.md). Then s is placed again on the moved chain.
    bool yieldBelow(size_t s, glm::vec3 p, glm::vec3 move, float own) {
        const auto root = size_t(pf.partRoot[s]);
        if (root >= s || kContactYield <= 0.0f) return false;
        float sum = own;
        for (size_t a = root; a < s; ++a) {
            const glm::vec3 lever = p - pf.origins[a];
            sum += pf.compliance[a] * glm::dot(lever, lever);
        }
        if (!(sum > 0.0f)) return false;
        for (size_t a = root; a < s; ++a) {  // a part's segments are contiguous, root first
            const glm::vec3 w = (kContactYield * pf.compliance[a] / sum) * glm::cross(p - pf.origins[a], move);
            place(a);
            const glm::quat q = glm::normalize(glm::quat(1.0f, 0.5f * w.x, 0.5f * w.y, 0.5f * w.z));
            point(a, q * (pf.sweepFrame[a] * glm::vec3(0, 0, 1)));
        }
        place(s);
        return true;
    }

    // Segment s's capsule out of `sphere`: the least turn, shared with the chain below when
    // `yield` and nothing has yielded yet, and then what is left taken from where the chain
    // put it. Returns whether it turned.
    bool clearCapsule(size_t s, glm::vec4 sphere, bool yield, bool& yielded) {
        const glm::vec3 centre(sphere);
        const float surface = sphere.w + pf.radius[s], length = st.length[s];
        glm::vec3 dir = pf.sweepFrame[s] * glm::vec3(0, 0, 1);
        if (!turnOut(pf.origins[s], dir, length, centre, surface + margin, surface, pf.sweepFrame[s] * glm::vec3(1, 0, 0)))
            return false;
        if (yield && !yielded) {
            const glm::vec3 from = pf.sweepFrame[s] * glm::vec3(0, 0, 1);
            const float own = pf.compliance[s] * length * length;
            // The chain is given the turn that puts the tip three margins past the contact
            // radius, so that it usually leaves s clear: a turn of s to the radius itself
            // follows the rounding of its origin over its own few millimetres (one step from
            // the same state parted the compute and scalar paths by 2.6e-5 rad that way).
            glm::vec3 past = from;
            turnOut(pf.origins[s], past, length, centre, surface + 4.0f * margin, surface, pf.sweepFrame[s] * glm::vec3(1, 0, 0));
            if (yieldBelow(s, pf.origins[s] + length * from, length * (past - from), own)) {
                yielded = true;
                dir = pf.sweepFrame[s] * glm::vec3(0, 0, 1);
                if (!turnOut(pf.origins[s], dir, length, centre, surface + margin, surface,
                             pf.sweepFrame[s] * glm::vec3(1, 0, 0)))
                    return true;
            }
        }
        point(s, dir);
        return true;
    }

    // The point child hangs from on s out of `sphere` (with the child's radius), as clearCapsule.
    bool clearChildPoint(size_t s, uint32_t child, glm::vec4 sphere, bool yield, bool& yielded) {
        const glm::vec3 centre(sphere);
        const float r = sphere.w + pf.radius[child] + margin;
        glm::vec3 arm = pf.sweepFrame[s] * st.relativeOffset[child];
        glm::quat q;
        if (!turnPointOut(pf.origins[s], arm, centre, r, q)) return false;
        if (yield && !yielded && yieldBelow(s, pf.origins[s] + arm, q * arm - arm, pf.compliance[s] * glm::dot(arm, arm))) {
            yielded = true;
            arm = pf.sweepFrame[s] * st.relativeOffset[child];
            if (!turnPointOut(pf.origins[s], arm, centre, r, q)) return true;
        }
        point(s, q * (pf.sweepFrame[s] * glm::vec3(0, 0, 1)));
        return true;
    }

    // Clears segment s (its capsule and the points its children hang from) of every sphere: a
    // few rounds of least turns (in practice one or two). With `yield`, the first turn is
    // shared with the chain below s, and an origin inside a sphere, which no turn of s can
    // help, is moved out to the sphere's surface by the chain below alone (before, it stayed
    // in: the field sphere at 8 segments a part left 9 mm inside). Returns whether the chain
    // below moved.
    bool clear(size_t s, bool yield) {
        bool yielded = false;
        for (int round = 0; round < 4; ++round) {
            bool turned = false;
            for (const glm::vec4& sphere : spheres) {
                const glm::vec3 centre(sphere);
                if (glm::length(centre - pf.origins[s]) > sphere.w + pf.maxRadius + margin + pf.extent[s]) continue;
                const glm::vec3 out = pf.origins[s] - centre;
                const float d = glm::length(out), surface = sphere.w + pf.radius[s];
                if (yield && d > 0.0f && d < surface && yieldBelow(s, pf.origins[s], out * ((surface - d) / d), 0.0f))
                    yielded = turned = true;
                turned = clearCapsule(s, sphere, yield, yielded) || turned;
                for (uint32_t k = pf.childFirst[s]; k < pf.childFirst[s + 1]; ++k)
                    turned = clearChildPoint(s, pf.children[k], sphere, yield, yielded) || turned;
            }
            if (!turned) break;
        }
        return yielded;
    }

    // The deepest point of any capsule inside a sphere at the sub-step, before any is cleared.
    void measure() {
        for (size_t s = 1; s < st.parent.size(); ++s) {
            place(s);
            const glm::vec3 dir = pf.sweepFrame[s] * glm::vec3(0, 0, 1);
            for (const glm::vec4& sphere : spheres)
                deepest = std::max(deepest, sphere.w + pf.radius[s] -
                                                segmentDistance(glm::vec3(sphere), pf.origins[s], dir, st.length[s]));
        }
    }

    void pass() {
        pf.origins[0] = glm::vec3(0.0f);
        pf.sweepFrame[0] = st.worldFrame[0];
        pf.moved[0] = 0;
        measure();
        // Parents first. Where the chain below s yielded it may have carried segments it had
        // cleared back into a sphere: they are cleared again, up to s, without yielding.
        for (size_t s = 1; s < st.parent.size(); ++s) {
            place(s);
            if (!clear(s, true)) continue;
            for (auto a = size_t(pf.partRoot[s]); a <= s; ++a) {
                place(a);
                clear(a, false);
            }
        }
    }
};

// How many sub-steps the sweep takes: the spheres' travel over the step plus the farthest any
// segment's tip moves over it, over kSweepSpacing of the smallest sphere's and segment's radii.
int sweepSteps(PlantForces& pf, const SimState& st, std::span<const glm::vec3> before, float margin) {
    float travel = 0.0f, smallest = 1e30f;
    for (size_t i = 0; i < pf.spheres.size(); ++i) {
        travel = std::max(travel, glm::length(glm::vec3(pf.spheres[i]) - pf.sphereStart[i]));
        smallest = std::min(smallest, pf.spheres[i].w);
    }
    float moved = 0.0f;
    if (before.data() != st.shown.data()) {  // the start pose's tips against the end pose's
        pf.origins[0] = glm::vec3(0.0f);
        pf.sweepFrame[0] = st.worldFrame[0];
        for (size_t s = 1; s < st.parent.size(); ++s) {
            const size_t p = size_t(st.parent[s]);
            pf.origins[s] = pf.origins[p] + pf.sweepFrame[p] * st.relativeOffset[s];
            pf.sweepFrame[s] = glm::normalize(pf.sweepFrame[p] * (st.relativeFrame[s] * deflectionRotation(before[s])));
            pf.sweepShown[s] = pf.origins[s] + pf.sweepFrame[s] * glm::vec3(0, 0, st.length[s]);  // scratch: tips
        }
        poseOrigins(pf, st);
        for (size_t s = 1; s < st.parent.size(); ++s) {
            const glm::vec3 tip = pf.origins[s] + st.worldFrame[s] * glm::vec3(0, 0, st.length[s]);
            moved = std::max(moved, glm::length(tip - pf.sweepShown[s]));
        }
    }
    const float spacing = kSweepSpacing * (smallest + std::max(pf.minRadius, margin));
    const float steps = std::ceil((travel + moved) / spacing);
    return steps > 1.0f ? int(std::min(steps, float(kMaxSweepSteps))) : 1;
}

}  // namespace

bool resolveColliders(Forces& f, size_t plant, SimState& st, double t, float dt) {
    if (!collidersNear(f, plant, t, dt)) return false;
    PlantForces& pf = f.plants[plant];
    const float margin = kContactMargin / pf.scale;
    const size_t n = st.parent.size();
    // The step began from the pose the last resolve left when that resolve ended it; otherwise
    // (the sphere just came near) the segments' motion over the step is not swept.
    const bool swept = std::fabs(pf.beforeTime - (t - double(dt))) <= 1e-9 * std::max(1.0, t);
    const std::span<const glm::vec3> before = swept ? std::span<const glm::vec3>(pf.beforeShown)
                                                    : std::span<const glm::vec3>(st.shown);
    const int steps = sweepSteps(pf, st, before, margin);
    std::fill(pf.touched.begin(), pf.touched.end(), uint8_t(0));
    // The spheres at each sub-step (pf.spheres keeps their places at the step's end): on the
    // straight line from their places at the step's start to its end (a key inside the step is
    // cut across), which the compute shader follows from the two places alone.
    const std::span<glm::vec4> at(pf.sweepSpheres);
    Sweep sweep{pf, st, before, margin, 1.0f, at};
    for (int j = 1; j <= steps; ++j) {
        sweep.u = j == steps ? 1.0f : float(j) / float(steps);
        for (size_t i = 0; i < pf.spheres.size(); ++i) {
            const glm::vec3 end(pf.spheres[i]);
            at[i] = j == steps ? pf.spheres[i]
                               : glm::vec4(pf.sphereStart[i] + (end - pf.sphereStart[i]) * sweep.u, pf.spheres[i].w);
        }
        sweep.pass();
    }
    // The end pose into the state: each turned segment's deflection, shown and followed alike,
    // its pitch and yaw back to following mode, and the frames of what it carries.
    bool changed = false;
    for (size_t s = 1; s < n; ++s) {
        if (pf.touched[s]) {
            for (int a = 0; a < 2; ++a) {
                st.shown[s][a] = pf.sweepShown[s][a];
                st.deflection[s][a] = pf.sweepShown[s][a];
                st.mode[s][size_t(a)] = AxisMode::None;
                st.timer[s][a] = 0.0f;
                st.force[s][a] = 0.0f;
            }
            st.local[s] = deflectionRotation(st.shown[s]);
            st.chainRotation[s] = st.relativeFrame[s] * st.local[s];
            st.contact[s] = 1;
            changed = true;
        }
        if (pf.moved[s]) st.worldFrame[s] = pf.sweepFrame[s];
    }
    float after = 0.0f;
    for (size_t s = 1; s < n; ++s) {
        const glm::vec3 dir = st.worldFrame[s] * glm::vec3(0, 0, 1);
        for (const glm::vec4& sphere : pf.spheres)
            after = std::max(after, sphere.w + pf.radius[s] - segmentDistance(glm::vec3(sphere), pf.origins[s], dir, st.length[s]));
    }
    std::copy(st.shown.begin(), st.shown.end(), pf.beforeShown.begin());
    pf.beforeTime = t;
    pf.maxPenetration = std::max(0.0f, sweep.deepest) * pf.scale;
    pf.maxPenetrationAfter = std::max(0.0f, after) * pf.scale;
    return changed;
}

}  // namespace frond
