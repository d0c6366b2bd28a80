/* The C twin of examples/cpp_host: a field of 9 generated plants (or of the plant in a .gltf,
 * .glb or .lsys file) in a steady wind for 2 s of fixed steps, then the middle plant's stem tip
 * and leaf tip as `frond trace --plant 4` writes them, and the stem tip carried to the world by
 * its segment's matrix. Prints what cpp_host prints, to the bit.
 *   c_host [WIND_X WIND_Y WIND_Z [PLANT_FILE]]     (default wind 0.8 0 0.3)
 * Exit 0, or 2 with frond's one-line error on stderr. */
#include <stdio.h>
#include <stdlib.h>

#include <frond/frond.h>

static int fail(frond_status status) {
    fprintf(stderr, "c_host: %s\n", frond_last_error());
    return status == FROND_OK ? 0 : 2;
}

/* The rest position of a segment's far end: origin + frame * (0, 0, length). */
static frond_vec3 rest_tip(const frond_segment_rest* s) {
    const float x = s->frame[0], y = s->frame[1], z = s->frame[2], w = s->frame[3], l = s->length;
    frond_vec3 p;
    p.x = s->origin.x + 2.0f * (x * z + w * y) * l;
    p.y = s->origin.y + 2.0f * (y * z - w * x) * l;
    p.z = s->origin.z + (1.0f - 2.0f * (x * x + y * y)) * l;
    return p;
}

int main(int argc, char** argv) {
    frond_field_desc desc;
    frond_field* field = NULL;
    frond_trace_row row;
    frond_segment_rest* rest = NULL;
    frond_segment_matrix* matrices = NULL;
    size_t plants = 0, segments = 0, base = 0, count = 0, tip = 0, s;
    int64_t steps = 0;
    float dt_seconds;
    const size_t plant = 4;
    frond_status status;
    int code = 2;

    frond_field_desc_default(&desc);
    desc.plants = 9;
    desc.wind.x = 0.8f;
    desc.wind.y = 0.0f;
    desc.wind.z = 0.3f;
    if (argc >= 4) {
        desc.wind.x = strtof(argv[1], NULL);
        desc.wind.y = strtof(argv[2], NULL);
        desc.wind.z = strtof(argv[3], NULL);
    }
    if (argc >= 5) desc.plant_file = argv[4];

    if ((status = frond_field_create(&desc, &field)) != FROND_OK) return fail(status);
    dt_seconds = desc.dt;
    if ((status = frond_field_step(field, (int)(2.0 / (double)dt_seconds + 0.5))) != FROND_OK) goto done;
    if ((status = frond_field_sample(field, plant, &row)) != FROND_OK) goto done;
    frond_field_plant_count(field, &plants);
    frond_field_segment_count(field, &segments);
    frond_field_time(field, NULL, &steps);
    printf("frond %s: %zu plants, %zu segments, %lld steps\n", frond_version(), plants, segments, (long long)steps);
    printf("plant %zu t %.9g stem_tip %.9g %.9g %.9g leaf_tip %.9g %.9g %.9g\n", plant, row.t, (double)row.stem_tip.x,
           (double)row.stem_tip.y, (double)row.stem_tip.z, (double)row.leaf_tip.x, (double)row.leaf_tip.y,
           (double)row.leaf_tip.z);

    /* The first stem's last segment, and its far end through the matrix a skinning shader reads. */
    if ((status = frond_field_plant_segments(field, plant, &base, &count)) != FROND_OK) goto done;
    rest = malloc(count * sizeof *rest);
    matrices = malloc(segments * sizeof *matrices);
    if (!rest || !matrices) {
        fprintf(stderr, "c_host: out of memory\n");
        goto done;
    }
    if ((status = frond_field_rest(field, plant, rest, count)) != FROND_OK) goto done;
    if ((status = frond_field_matrices(field, matrices, segments)) != FROND_OK) goto done;
    for (s = 0; s < count; ++s)
        if (rest[s].kind == FROND_PART_STEM && (tip == 0 || rest[s].part == rest[tip].part)) tip = s;
    {
        const frond_segment_matrix* m = &matrices[base + tip];
        const frond_vec3 p = rest_tip(&rest[tip]);
        float world[3];
        int r;
        for (r = 0; r < 3; ++r) world[r] = m->rows[r][0] * p.x + m->rows[r][1] * p.y + m->rows[r][2] * p.z + m->rows[r][3];
        printf("segment %zu rigidity %.9g %.9g %.9g world_tip %.9g %.9g %.9g\n", tip, (double)rest[tip].rigidity.x,
               (double)rest[tip].rigidity.y, (double)rest[tip].rigidity.z, (double)world[0], (double)world[1],
               (double)world[2]);
    }
    code = 0;
done:
    if (code != 0 && status != FROND_OK) fail(status);
    free(rest);
    free(matrices);
    frond_field_destroy(field);
    return code;
}
