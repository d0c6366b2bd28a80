/* Bad input across frond.h: each call must return its error status and a message naming what
 * was wrong, write nothing it should not, and never crash (run under AddressSanitizer by
 * tests/install/install_ok.sh). Prints one line per failed expectation; exit 1 if any. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <frond/frond.h>

static int failures = 0;

/* `got` must be `want` and frond_last_error() must contain `text`. */
static void expect(const char* what, frond_status got, frond_status want, const char* text) {
    if (got != want) {
        printf("FAIL %s: %s, expected %s (%s)\n", what, frond_status_name(got), frond_status_name(want),
               frond_last_error());
        ++failures;
    } else if (want != FROND_OK && !strstr(frond_last_error(), text)) {
        printf("FAIL %s: the message \"%s\" does not name \"%s\"\n", what, frond_last_error(), text);
        ++failures;
    }
}

int main(void) {
    frond_field_desc desc, bad;
    frond_field* field = NULL;
    frond_field* none = (frond_field*)&desc; /* overwritten with NULL by a failed create */
    frond_segment_matrix matrices[8];
    frond_segment_rest rest[8];
    uint32_t base_tags[4];
    frond_trace_row row;
    frond_vec3 nan_wind;
    size_t count = 0, written = 99, base = 0, segments = 0;

    expect("desc_default(NULL)", frond_field_desc_default(NULL), FROND_ERROR_INVALID_ARGUMENT, "out is NULL");
    frond_field_desc_default(&desc);
    desc.segments = 4;
    desc.leaves = 3;

    /* Null handles and pointers. */
    expect("step(NULL)", frond_field_step(NULL, 1), FROND_ERROR_INVALID_ARGUMENT, "field is NULL");
    expect("sample(NULL)", frond_field_sample(NULL, 0, &row), FROND_ERROR_INVALID_ARGUMENT, "field is NULL");
    expect("matrices(NULL)", frond_field_matrices(NULL, matrices, 8), FROND_ERROR_INVALID_ARGUMENT, "field is NULL");
    expect("segment_count(NULL)", frond_field_segment_count(NULL, &count), FROND_ERROR_INVALID_ARGUMENT, "field is NULL");
    expect("create(NULL desc)", frond_field_create(NULL, &field), FROND_ERROR_INVALID_ARGUMENT, "desc is NULL");
    expect("create(NULL out)", frond_field_create(&desc, NULL), FROND_ERROR_INVALID_ARGUMENT, "out is NULL");
    frond_field_destroy(NULL);

    /* A missing file, a NaN wind, values out of range: no field, *out NULL. */
    bad = desc;
    bad.plant_file = "/nonexistent/frond-plant.glb";
    expect("create(missing file)", frond_field_create(&bad, &none), FROND_ERROR_INPUT, "/nonexistent/frond-plant.glb");
    if (none != NULL) {
        printf("FAIL create(missing file) left *out set\n");
        ++failures;
    }
    bad = desc;
    bad.wind.x = NAN;
    expect("create(NaN wind)", frond_field_create(&bad, &field), FROND_ERROR_INVALID_ARGUMENT, "wind.vector.x");
    bad = desc;
    bad.segments = 0;
    expect("create(segments 0)", frond_field_create(&bad, &field), FROND_ERROR_INVALID_ARGUMENT, "FieldDesc.segments");
    bad = desc;
    bad.dt = -1.0f;
    expect("create(dt -1)", frond_field_create(&bad, &field), FROND_ERROR_INVALID_ARGUMENT, "dt");
    bad = desc;
    bad.push_count = 2;
    expect("create(pushes NULL)", frond_field_create(&bad, &field), FROND_ERROR_INVALID_ARGUMENT, "desc->pushes");
    expect("trace(pushes NULL)", frond_trace(&bad, 0.1, -1, NULL, 0, &written), FROND_ERROR_INVALID_ARGUMENT,
           "desc->pushes");

    /* A field, then bad calls on it; each leaves it working. */
    expect("create", frond_field_create(&desc, &field), FROND_OK, "");
    if (!field) return 1;
    frond_field_segment_count(field, &segments);
    nan_wind.x = 0.5f;
    nan_wind.y = NAN;
    nan_wind.z = 0.0f;
    expect("set_wind(NaN)", frond_field_set_wind(field, nan_wind), FROND_ERROR_INVALID_ARGUMENT, "wind.vector.y");
    expect("step(-1)", frond_field_step(field, -1), FROND_ERROR_INVALID_ARGUMENT, "steps");
    expect("step(12)", frond_field_step(field, 12), FROND_OK, "");
    expect("matrices(short)", frond_field_matrices(field, matrices, segments - 1), FROND_ERROR_BUFFER_TOO_SMALL,
           "the array holds");
    expect("matrices(out NULL)", frond_field_matrices(field, NULL, segments), FROND_ERROR_INVALID_ARGUMENT, "null");
    expect("rest(short)", frond_field_rest(field, 0, rest, 2), FROND_ERROR_BUFFER_TOO_SMALL, "the array holds 2");
    expect("rest(plant 1 of 1)", frond_field_rest(field, 1, rest, 8), FROND_ERROR_INVALID_ARGUMENT, "plant");
    expect("sample(plant 5 of 1)", frond_field_sample(field, 5, &row), FROND_ERROR_INVALID_ARGUMENT, "plant");
    expect("mesh_size(plant 1 of 1)", frond_field_mesh_size(field, 1, &count, &count), FROND_ERROR_INVALID_ARGUMENT,
           "plant");
    expect("mesh(short)", frond_field_mesh(field, 0, NULL, NULL, base_tags, NULL, 4, NULL, 0),
           FROND_ERROR_BUFFER_TOO_SMALL, "the arrays hold 4");
    expect("plant_segments(base NULL)", frond_field_plant_segments(field, 0, NULL, &count),
           FROND_ERROR_INVALID_ARGUMENT, "base is NULL");
    expect("plant_segments", frond_field_plant_segments(field, 0, &base, &count), FROND_OK, "");
    if (segments > 8 || count > 8) {
        expect("rest", frond_field_rest(field, 0, rest, 8), FROND_ERROR_BUFFER_TOO_SMALL, "the array holds 8");
    }

    /* The trace: asked with no array, the count and BUFFER_TOO_SMALL; a short array likewise. */
    expect("trace(no array)", frond_trace(&desc, 0.1, -1, NULL, 0, &written), FROND_ERROR_BUFFER_TOO_SMALL, "rows");
    if (written != 13) {
        printf("FAIL trace(no array): %zu rows, expected 13 (0.1 s at 1/120 s and the rest row)\n", written);
        ++failures;
    }
    expect("trace(rows NULL)", frond_trace(&desc, 0.1, -1, NULL, 5, &written), FROND_ERROR_INVALID_ARGUMENT, "rows is NULL");
    expect("trace(NaN seconds)", frond_trace(&desc, (double)NAN, -1, &row, 1, &written), FROND_ERROR_INVALID_ARGUMENT,
           "seconds");
    expect("trace(plant 3 of 1)", frond_trace(&desc, 0.1, 3, &row, 1, &written), FROND_ERROR_INVALID_ARGUMENT,
           "past the field's 1 plant");
    frond_field_destroy(field);
    if (failures == 0) printf("bad_input: every bad call returned its error\n");
    return failures == 0 ? 0 : 1;
}
