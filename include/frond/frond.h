/* frond's C API (frond::motion): the C++ API of frond/frond.hpp for C99 and for languages that
 * call C. A field is an opaque handle; every call returns a frond_status, FROND_OK or an error
 * whose one-line message frond_last_error() gives on the same thread. Arrays are the caller's:
 * it passes the array and its length, and a length too short is FROND_ERROR_BUFFER_TOO_SMALL
 * with nothing written. A null handle or pointer, a value out of range or not finite and a file
 * that cannot be read are errors, never a crash; nothing throws or aborts into the caller.
 * docs/embedding.md walks through it. */
#ifndef FROND_FROND_H
#define FROND_FROND_H

#include <stddef.h>
#include <stdint.h>

#ifndef FROND_API
#define FROND_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef enum frond_status {
    FROND_OK = 0,
    FROND_ERROR_INVALID_ARGUMENT = 1, /* a null handle or pointer, a value out of range or not finite */
    FROND_ERROR_INPUT = 2,            /* a file that cannot be read or is not a plant */
    FROND_ERROR_OUT_OF_MEMORY = 3,
    FROND_ERROR_MOTION_STOPPED = 4,   /* a step was refused; the field stays stopped */
    FROND_ERROR_BUFFER_TOO_SMALL = 5,
    FROND_ERROR_INTERNAL = 6,
    FROND_ERROR_SYSTEM = 7            /* the machine failed (a Vulkan call): the renderer's; never the motion's */
} frond_status;

typedef struct frond_field frond_field;

typedef struct frond_vec3 {
    float x, y, z;
} frond_vec3;

/* From t0 to t1 (s) the segment nearest `point` (world metres, at rest) is pushed by `force`
 * (wind units, world directions): frond's --push. */
typedef struct frond_push {
    double t0, t1;
    frond_vec3 point, force;
} frond_push;

/* A sphere of `radius` m moving in a straight line from centre0 at t0 to centre1 at t1 (s,
 * world metres), standing at its ends before and after; t1 <= t0: it stands at centre0. */
typedef struct frond_sphere {
    float radius;
    double t0, t1;
    frond_vec3 centre0, centre1;
} frond_sphere;

/* What a field is made of; fill it with frond_field_desc_default and change what you need.
 * Units, ranges and meanings as frond::api::FieldDesc (frond/frond.hpp). */
typedef struct frond_field_desc {
    const char* plant_file; /* a .gltf, .glb or .lsys file; NULL or "": the generated plant */
    uint32_t plant_seed;
    int leaves;
    float stem_height, stem_radius, leaf_length, leaf_width, pot_height, pot_radius, leaf_start;
    int segments;     /* per stem or leaf part, 1 .. 256 */
    int plants;       /* 1 .. 100000 */
    int layout;       /* 0 grid, 1 scatter */
    float spacing;    /* m; 0: from the plant's size */
    uint32_t field_seed;
    float dt;         /* the fixed timestep, s */
    frond_vec3 wind;  /* the steady wind from t = 0, wind units */
    float gust_strength;
    int scalar;       /* nonzero: step plant by plant rather than in SIMD batches */
    const frond_push* pushes;
    size_t push_count;
    const frond_sphere* spheres;
    size_t sphere_count;
    /* Appended after the first release's members, so that those keep their offsets. The struct
     * still grew: a host built against an older frond.h passes a shorter desc, which this
     * library would read past; rebuild the host with the library's own header (frond_version()
     * names it). */
    int random_wind;    /* nonzero: a seeded random walk around `wind` (paper 5.1.1) */
    uint32_t wind_seed; /* the random walk's seed, 0 .. 2147483647 */
    double cut_at;      /* s: the wind is zero from then on, 0 .. 1e6; -1: never */
    float rain_rate;    /* drops per second per square metre of ground, 0 .. 100000; 0: none */
} frond_field_desc;

/* The first three rows of a segment's affine 4x4, row-major: rest model space to world. */
typedef struct frond_segment_matrix {
    float rows[3][4];
} frond_segment_matrix;

typedef enum frond_part_kind { FROND_PART_STEM = 0, FROND_PART_LEAF = 1, FROND_PART_STATIC = 2 } frond_part_kind;

typedef struct frond_segment_rest {
    int parent;        /* within its plant; -1: the anchor (segment 0) */
    int part;          /* -1 for the anchor */
    int kind;          /* frond_part_kind */
    int index_in_part;
    frond_vec3 origin; /* model metres, +Y up */
    float frame[4];    /* rest frame, unit quaternion x, y, z, w */
    float length, radius; /* m */
    frond_vec3 rigidity;  /* per local axis x, y, z; 0 for the anchor */
} frond_segment_rest;

/* The columns of `frond trace --csv`, in the plant's model frame. */
typedef struct frond_trace_row {
    double t;
    frond_vec3 wind, stem_tip, leaf_tip, leaf_normal;
    int restoring, oscillating;
    frond_vec3 push;
    float max_penetration, max_penetration_after;
    int64_t rain_hits;
} frond_trace_row;

/* The message of this thread's last call that failed (one line; "" if none has). Valid until
 * this thread's next failing call. */
FROND_API const char* frond_last_error(void);
FROND_API const char* frond_status_name(frond_status status); /* "FROND_OK", ... */
FROND_API const char* frond_version(void);                     /* "MAJOR.MINOR.PATCH" */

FROND_API frond_status frond_field_desc_default(frond_field_desc* out);

/* Loads or grows the plant, lays out the field and starts its motion at rest. *out receives
 * the handle (NULL on error); free it with frond_field_destroy. */
FROND_API frond_status frond_field_create(const frond_field_desc* desc, frond_field** out);
FROND_API void frond_field_destroy(frond_field* field); /* NULL: nothing */

FROND_API frond_status frond_field_plant_count(const frond_field* field, size_t* out);
/* Over all plants: the length frond_field_matrices needs. */
FROND_API frond_status frond_field_segment_count(const frond_field* field, size_t* out);
/* Plant `plant`'s first segment in the matrices and its number of segments. */
FROND_API frond_status frond_field_plant_segments(const frond_field* field, size_t plant, size_t* base, size_t* count);
/* Plant `plant`'s model-to-world placement, a column-major 4x4 into out[16]. */
FROND_API frond_status frond_field_placement(const frond_field* field, size_t plant, float* out);
FROND_API frond_status frond_field_time(const frond_field* field, double* seconds, int64_t* steps);

/* The steady wind from the next step on; not finite: an error, the wind unchanged. */
FROND_API frond_status frond_field_set_wind(frond_field* field, frond_vec3 wind);
/* `steps` fixed steps (>= 0), then every segment's matrix. */
FROND_API frond_status frond_field_step(frond_field* field, int steps);

/* Every segment's matrix into out[0 .. segment count); `count` is out's length. */
FROND_API frond_status frond_field_matrices(const frond_field* field, frond_segment_matrix* out, size_t count);
/* Plant `plant`'s segments at rest into out[0 .. its segment count). */
FROND_API frond_status frond_field_rest(const frond_field* field, size_t plant, frond_segment_rest* out, size_t count);
/* Plant `plant`'s mesh at rest (model metres), to skin with the matrices: its vertex and index
 * counts, then the arrays, each of which may be NULL to skip it: positions and normals 3 floats
 * a vertex, segments 1 a vertex (the plant's segment that moves it; add its base for the
 * matrices), colors 1 a vertex (linear RGBA8, red in the low byte), indices a triangle list.
 * `vertices` and `indices_count` are the arrays' lengths in vertices and indices. */
FROND_API frond_status frond_field_mesh_size(const frond_field* field, size_t plant, size_t* vertices, size_t* indices);
FROND_API frond_status frond_field_mesh(const frond_field* field, size_t plant, float* positions, float* normals,
                                        uint32_t* segments, uint32_t* colors, size_t vertices, uint32_t* indices,
                                        size_t indices_count);
/* Plant `plant` now, as `frond trace --plant` writes its row. */
FROND_API frond_status frond_field_sample(const frond_field* field, size_t plant, frond_trace_row* out);

/* What `frond trace` writes for `desc` over `seconds` (plant < 0: the plant alone at the
 * origin; else plant `plant` of the field): *written receives the rows' count, and when it is
 * more than `capacity` the call is FROND_ERROR_BUFFER_TOO_SMALL with nothing written (rows may
 * then be NULL with capacity 0, to ask for the count). */
FROND_API frond_status frond_trace(const frond_field_desc* desc, double seconds, int plant, frond_trace_row* rows,
                                   size_t capacity, size_t* written);

#ifdef __cplusplus
}
#endif

#endif
