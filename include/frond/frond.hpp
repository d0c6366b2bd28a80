// frond's C++ API for a host program (frond::motion): load or grow a plant, cut it into
// segments, lay out a field of it, step the motion model (Wong & Datta) at a fixed timestep in
// a wind, and read back each segment's matrix, its rest data and the columns of `frond trace`.
// No Vulkan, no frond internals: only this header and the standard library. Nothing here
// throws: every call that can fail returns an Expected holding the value or an Error (a code
// and one line naming the field and value), and a failure leaves the field as it was.
// docs/embedding.md walks through it; include/frond/frond.h is the same API in C.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#ifndef FROND_API
#define FROND_API __attribute__((visibility("default")))
#endif

namespace frond::api {

// The same numbers as frond.h's frond_status.
enum class ErrorCode : int {
    InvalidArgument = 1,  // a value out of range or not finite, an index past the end
    Input = 2,            // a file that cannot be read or is not a plant
    OutOfMemory = 3,      // the field would not fit in the memory left
    MotionStopped = 4,    // a step was refused (a wind overflowed); the field stays stopped
    BufferTooSmall = 5,   // a caller's array shorter than the data
    Internal = 6,         // a bug in frond; the message says where
    System = 7,           // the machine failed under frond (a Vulkan call, a lost device);
                          // only the renderer (frond/renderer.hpp) meets it
};

struct Error {
    ErrorCode code = ErrorCode::Internal;
    std::string message;  // one line
};

// A value or the Error saying why there is none.
template <class T>
class [[nodiscard]] Expected {
public:
    Expected(T value) : value_(std::move(value)) {}
    Expected(Error error) : error_(std::move(error)) {}
    explicit operator bool() const { return value_.has_value(); }
    T& operator*() { return *value_; }
    const T& operator*() const { return *value_; }
    T* operator->() { return &*value_; }
    const T* operator->() const { return &*value_; }
    const Error& error() const { return error_; }

private:
    std::optional<T> value_;
    Error error_;
};

template <>
class [[nodiscard]] Expected<void> {
public:
    Expected() = default;
    Expected(Error error) : failed_(true), error_(std::move(error)) {}
    explicit operator bool() const { return !failed_; }
    const Error& error() const { return error_; }

private:
    bool failed_ = false;
    Error error_;
};

struct Vec3 {
    float x = 0.0f, y = 0.0f, z = 0.0f;
};

// The generated test plant of the paper's section 5 (a stem, leaves, a pot). Metres.
struct GeneratedPlant {
    uint32_t seed;
    int leaves;         // 0 .. 1000
    float stemHeight, stemRadius, leafLength, leafWidth, potHeight, potRadius;
    float leafStart;    // leaves attach between this fraction of the stem and its tip, 0 .. 1
};

// A push (frond's --push): from t0 to t1 (s) the segment nearest `point` (world metres, at
// rest) is pushed by `force` (wind units, world directions).
struct Push {
    double t0 = 0.0, t1 = 0.0;
    Vec3 point, force;
};

// A sphere (frond's --sphere) moving through its keys (t in s, centres in world metres; one key:
// standing still), pushing the segments out of it.
struct SphereKey {
    double t = 0.0;
    Vec3 centre;
};
struct Sphere {
    std::vector<SphereKey> path;
    float radius = 0.0f;  // m, > 0
};

enum class Layout : int { Grid = 0, Scatter = 1 };

// What a field is made of. Start from defaultFieldDesc(): its values are frond's defaults (the
// scene format's, docs/scene-format.md), so a field of one plant traces as `frond trace` does.
struct FieldDesc {
    std::string plantFile;  // a glTF (.gltf, .glb) or grammar (.lsys) file; empty: `plant`
    GeneratedPlant plant;
    int segments;           // per stem or leaf part, 1 .. 256 (paper section 2.1)
    int plants;             // 1 .. 100000
    Layout layout;
    float spacing;          // m between plants (a scatter's least distance); 0: from the plant's size
    uint32_t fieldSeed;     // the layout's turns, scales and jitter
    float dt;               // the fixed timestep, s, (0, 1/30]
    Vec3 wind;              // the wind from t = 0, wind units (the paper's 0.5 to 1.2): steady,
                            // or the centre of the random walk
    bool randomWind;        // a seeded random walk of small bounded steps around `wind` (paper
                            // 5.1.1; frond's --random-wind)
    uint32_t windSeed;      // the random walk's seed, 0 .. 2147483647 (--wind-seed)
    double cutAt;           // s: the wind is zero from then on (paper 4.1's closed window;
                            // --cut-at), 0 .. 1e6; -1: never
    float gustStrength;     // how much the gust front crossing a field of several plants varies
                            // the wind, 0 .. ; 0: every plant feels the same wind
    bool scalar;            // step plant by plant rather than in SIMD batches (the same motion
                            // to rounding: frond's --sim scalar)
    std::vector<Push> pushes;
    std::vector<Sphere> spheres;
    float rainRate;         // seeded drops per second per square metre of ground, 0 .. 100000;
                            // 0: no rain (--rain; a drop's impulse and seed are frond's defaults)
};

FROND_API FieldDesc defaultFieldDesc();

enum class PartKind : int { Stem = 0, Leaf = 1, Static = 2 };

// One segment's transform, as frond's skin.vert reads it: the first three rows of an affine
// 4x4, row-major, from the plant's rest model space to world space:
// world = (dot(rows[0], p), dot(rows[1], p), dot(rows[2], p)) with p = (rest position, 1).
struct SegmentMatrix {
    float rows[3][4];
};

// A segment at rest (paper 2.1). Segment 0 of every plant is its anchor: it does not move, and
// the plant's static parts (a pot) hang on it.
struct SegmentRest {
    int parent = -1;          // the segment it hangs from within its plant; -1: the anchor
    int part = -1;            // its part, -1 for the anchor
    PartKind kind = PartKind::Static;
    int indexInPart = 0;      // 0 at the part's root
    Vec3 origin;              // its bottom end, model metres, +Y up
    float frame[4] = {0, 0, 0, 1};  // its rest frame as a unit quaternion x, y, z, w: local z
                              // along the segment, y a leaf's surface normal
    float length = 0.0f;      // m
    float radius = 0.0f;      // m: its capsule, what spheres meet
    Vec3 rigidity;            // per local axis (x across, y normal, z along), wind units per unit
                              // of effective wind (paper 2.2); 0 for the anchor
};

// The columns of `frond trace --csv` (its --help documents each): model metres of the plant.
struct TraceRow {
    double t = 0.0;
    Vec3 wind, stemTip, leafTip, leafNormal;
    int restoring = 0, oscillating = 0;
    Vec3 push;
    float maxPenetration = 0.0f, maxPenetrationAfter = 0.0f;
    int64_t rainHits = 0;
};

// A plant's mesh at rest, to skin with the matrices: model metres, +Y up; vertex v moves with
// its plant's segment segments[v] (0: the anchor; add the plant's segmentBase for the matrices'
// index). Plants of one variant share one mesh.
struct Mesh {
    std::vector<float> positions;    // x, y, z per vertex
    std::vector<float> normals;      // x, y, z per vertex, unit
    std::vector<uint32_t> segments;  // per vertex
    std::vector<uint32_t> colors;    // per vertex: linear RGBA8, red in the low byte
    std::vector<uint32_t> indices;   // triangle list
};

// A field of plants running the motion model. Move-only; not thread-safe (one thread at a time).
class FROND_API Field {
public:
    // Loads or grows the plant, cuts it, lays out the field and starts the motion at rest (each
    // plant drooped by gravity). An Error names the field of `desc` or the file and what is wrong.
    static Expected<Field> create(const FieldDesc& desc);

    Field(Field&&) noexcept;
    Field& operator=(Field&&) noexcept;
    ~Field();

    size_t plantCount() const;
    size_t segmentCount() const;  // over all plants: the matrices' count
    // Plant `plant`'s first segment in the matrices and its number of segments.
    Expected<size_t> segmentBase(size_t plant) const;
    Expected<size_t> plantSegments(size_t plant) const;
    // Plant `plant`'s placement: model to world, a column-major 4x4 (position, turn, scale).
    Expected<std::array<float, 16>> placement(size_t plant) const;

    float dt() const;       // s
    int64_t steps() const;  // fixed steps taken
    double time() const;    // s: steps() * dt() as frond counts it

    // The wind from the next step on (wind units, world directions): steady, or the centre of
    // a random walk that starts there when the field's desc had randomWind; a cutAt still to
    // come stays. Not finite: an Error, and the wind stays as it was.
    Expected<void> setWind(Vec3 wind);
    // `count` fixed steps (>= 0), then every segment's matrix. No allocation. A step refused
    // (MotionStopped) stops the field for good.
    Expected<void> step(int count = 1);

    // Every segment's matrix into out[0 .. segmentCount()); `count` is out's length.
    Expected<void> readMatrices(SegmentMatrix* out, size_t count) const;
    // Plant `plant`'s segments at rest, segment 0 first; its rigidity as its motion uses it.
    Expected<std::vector<SegmentRest>> rest(size_t plant) const;
    // Plant `plant`'s mesh (its variant's).
    Expected<Mesh> mesh(size_t plant) const;
    // Plant `plant` now as `frond trace --plant` writes its row: in its model frame, the wind
    // and forces of the last step (the next step's before the first).
    Expected<TraceRow> sample(size_t plant) const;

private:
    friend class Renderer;  // frond/renderer.hpp draws the field's stage
    struct Impl;
    explicit Field(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// What `frond trace` writes for the plant of `desc` over `seconds`: plant `plant` of the field
// at its place (--plant), or for plant < 0 the plant alone at the origin; rows at t = 0 and
// after each of ceil(seconds / dt) steps.
FROND_API Expected<std::vector<TraceRow>> trace(const FieldDesc& desc, double seconds, int plant = -1);

// The library's version, "MAJOR.MINOR.PATCH": frond_VERSION of its package, `frond --version`.
FROND_API const char* version();

}  // namespace frond::api
