// include/frond/frond.h over the C++ API (frond/frond.hpp): handles, statuses and the caller's
// arrays. The C++ API already returns every failure as an Error; this layer adds the checks
// C needs (null pointers, short arrays) and keeps the last message per thread.
#include "frond/frond.h"

#include <cstring>
#include <exception>
#include <string>

#include "frond/frond.hpp"

namespace api = frond::api;

struct frond_field {
    api::Field field;
};

namespace {

thread_local std::string lastError;

frond_status fail(frond_status status, std::string message) {
    lastError = std::move(message);
    return status;
}

frond_status fail(const api::Error& e) { return fail(frond_status(int(e.code)), e.message); }

frond_status nullArgument(const char* function, const char* argument) {
    return fail(FROND_ERROR_INVALID_ARGUMENT, std::string(function) + ": " + argument + " is NULL");
}

api::Vec3 toApi(frond_vec3 v) { return {v.x, v.y, v.z}; }
frond_vec3 toC(api::Vec3 v) { return {v.x, v.y, v.z}; }

api::FieldDesc toApi(const frond_field_desc& d) {
    api::FieldDesc out = api::defaultFieldDesc();
    out.plantFile = d.plant_file ? d.plant_file : "";
    out.plant = api::GeneratedPlant{d.plant_seed, d.leaves, d.stem_height, d.stem_radius, d.leaf_length,
                                    d.leaf_width, d.pot_height, d.pot_radius, d.leaf_start};
    out.segments = d.segments;
    out.plants = d.plants;
    out.layout = api::Layout(d.layout);
    out.spacing = d.spacing;
    out.fieldSeed = d.field_seed;
    out.dt = d.dt;
    out.wind = toApi(d.wind);
    out.gustStrength = d.gust_strength;
    out.scalar = d.scalar != 0;
    for (size_t i = 0; i < d.push_count; ++i) {
        const frond_push& p = d.pushes[i];
        out.pushes.push_back(api::Push{p.t0, p.t1, toApi(p.point), toApi(p.force)});
    }
    for (size_t i = 0; i < d.sphere_count; ++i) {
        const frond_sphere& s = d.spheres[i];
        api::Sphere sphere{{{s.t0, toApi(s.centre0)}}, s.radius};
        if (s.t1 > s.t0) sphere.path.push_back({s.t1, toApi(s.centre1)});
        out.spheres.push_back(std::move(sphere));
    }
    out.randomWind = d.random_wind != 0;
    out.windSeed = d.wind_seed;
    out.cutAt = d.cut_at;
    out.rainRate = d.rain_rate;
    return out;
}

// A desc's own pointers: a count without its array is the caller's mistake, not a crash.
frond_status checkDesc(const char* function, const frond_field_desc* desc) {
    if (!desc) return nullArgument(function, "desc");
    if (desc->push_count > 0 && !desc->pushes) return nullArgument(function, "desc->pushes");
    if (desc->sphere_count > 0 && !desc->spheres) return nullArgument(function, "desc->spheres");
    return FROND_OK;
}

frond_trace_row toC(const api::TraceRow& r) {
    return frond_trace_row{r.t,         toC(r.wind),        toC(r.stemTip),     toC(r.leafTip),
                           toC(r.leafNormal), r.restoring,  r.oscillating,      toC(r.push),
                           r.maxPenetration,  r.maxPenetrationAfter, r.rainHits};
}

// Runs `body` (which returns a frond_status), turning anything thrown into FROND_ERROR_INTERNAL
// or FROND_ERROR_OUT_OF_MEMORY: the C++ API catches what the engine throws, but copying a desc
// here allocates.
template <class F>
frond_status guarded(F&& body) {
    try {
        return body();
    } catch (const std::bad_alloc&) {
        return fail(FROND_ERROR_OUT_OF_MEMORY, "out of memory");
    } catch (const std::exception& e) {
        return fail(FROND_ERROR_INTERNAL, std::string("internal error: ") + e.what());
    } catch (...) {
        return fail(FROND_ERROR_INTERNAL, "internal error: an unknown exception");
    }
}

}  // namespace

extern "C" {

const char* frond_last_error(void) { return lastError.c_str(); }

const char* frond_status_name(frond_status status) {
    switch (status) {
        case FROND_OK: return "FROND_OK";
        case FROND_ERROR_INVALID_ARGUMENT: return "FROND_ERROR_INVALID_ARGUMENT";
        case FROND_ERROR_INPUT: return "FROND_ERROR_INPUT";
        case FROND_ERROR_OUT_OF_MEMORY: return "FROND_ERROR_OUT_OF_MEMORY";
        case FROND_ERROR_MOTION_STOPPED: return "FROND_ERROR_MOTION_STOPPED";
        case FROND_ERROR_BUFFER_TOO_SMALL: return "FROND_ERROR_BUFFER_TOO_SMALL";
        case FROND_ERROR_INTERNAL: return "FROND_ERROR_INTERNAL";
        case FROND_ERROR_SYSTEM: return "FROND_ERROR_SYSTEM";
    }
    return "(not a frond_status)";
}

const char* frond_version(void) { return api::version(); }

frond_status frond_field_desc_default(frond_field_desc* out) {
    if (!out) return nullArgument("frond_field_desc_default", "out");
    const api::FieldDesc d = api::defaultFieldDesc();
    const api::GeneratedPlant& p = d.plant;
    *out = frond_field_desc{nullptr,      p.seed,       p.leaves,       p.stemHeight,  p.stemRadius,
                            p.leafLength, p.leafWidth,  p.potHeight,    p.potRadius,   p.leafStart,
                            d.segments,   d.plants,     int(d.layout),  d.spacing,     d.fieldSeed,
                            d.dt,         toC(d.wind),  d.gustStrength, d.scalar ? 1 : 0,
                            nullptr,      0,            nullptr,        0,
                            d.randomWind ? 1 : 0,       d.windSeed,     d.cutAt,       d.rainRate};
    return FROND_OK;
}

frond_status frond_field_create(const frond_field_desc* desc, frond_field** out) {
    if (!out) return nullArgument("frond_field_create", "out");
    *out = nullptr;
    if (frond_status s = checkDesc("frond_field_create", desc)) return s;
    return guarded([&] {
        api::Expected<api::Field> field = api::Field::create(toApi(*desc));
        if (!field) return fail(field.error());
        *out = new frond_field{std::move(*field)};
        return FROND_OK;
    });
}

void frond_field_destroy(frond_field* field) { delete field; }

frond_status frond_field_plant_count(const frond_field* field, size_t* out) {
    if (!field) return nullArgument("frond_field_plant_count", "field");
    if (!out) return nullArgument("frond_field_plant_count", "out");
    *out = field->field.plantCount();
    return FROND_OK;
}

frond_status frond_field_segment_count(const frond_field* field, size_t* out) {
    if (!field) return nullArgument("frond_field_segment_count", "field");
    if (!out) return nullArgument("frond_field_segment_count", "out");
    *out = field->field.segmentCount();
    return FROND_OK;
}

frond_status frond_field_plant_segments(const frond_field* field, size_t plant, size_t* base, size_t* count) {
    if (!field) return nullArgument("frond_field_plant_segments", "field");
    if (!base || !count) return nullArgument("frond_field_plant_segments", base ? "count" : "base");
    api::Expected<size_t> first = field->field.segmentBase(plant);
    if (!first) return fail(first.error());
    *base = *first;
    *count = *field->field.plantSegments(plant);  // the same plant: in range
    return FROND_OK;
}

frond_status frond_field_placement(const frond_field* field, size_t plant, float* out) {
    if (!field) return nullArgument("frond_field_placement", "field");
    if (!out) return nullArgument("frond_field_placement", "out");
    api::Expected<std::array<float, 16>> m = field->field.placement(plant);
    if (!m) return fail(m.error());
    std::memcpy(out, m->data(), sizeof(float) * 16);
    return FROND_OK;
}

frond_status frond_field_time(const frond_field* field, double* seconds, int64_t* steps) {
    if (!field) return nullArgument("frond_field_time", "field");
    if (seconds) *seconds = field->field.time();
    if (steps) *steps = field->field.steps();
    return FROND_OK;
}

frond_status frond_field_set_wind(frond_field* field, frond_vec3 wind) {
    if (!field) return nullArgument("frond_field_set_wind", "field");
    api::Expected<void> ok = field->field.setWind(toApi(wind));
    return ok ? FROND_OK : fail(ok.error());
}

frond_status frond_field_step(frond_field* field, int steps) {
    if (!field) return nullArgument("frond_field_step", "field");
    api::Expected<void> ok = field->field.step(steps);
    return ok ? FROND_OK : fail(ok.error());
}

frond_status frond_field_matrices(const frond_field* field, frond_segment_matrix* out, size_t count) {
    if (!field) return nullArgument("frond_field_matrices", "field");
    static_assert(sizeof(frond_segment_matrix) == sizeof(api::SegmentMatrix));
    api::Expected<void> ok = field->field.readMatrices(reinterpret_cast<api::SegmentMatrix*>(out), count);
    return ok ? FROND_OK : fail(ok.error());
}

frond_status frond_field_rest(const frond_field* field, size_t plant, frond_segment_rest* out, size_t count) {
    if (!field) return nullArgument("frond_field_rest", "field");
    if (!out) return nullArgument("frond_field_rest", "out");
    return guarded([&] {
        api::Expected<std::vector<api::SegmentRest>> rest = field->field.rest(plant);
        if (!rest) return fail(rest.error());
        if (count < rest->size())
            return fail(FROND_ERROR_BUFFER_TOO_SMALL, "frond_field_rest: the array holds " + std::to_string(count) +
                                                          " segments; plant " + std::to_string(plant) + " has " +
                                                          std::to_string(rest->size()));
        for (size_t i = 0; i < rest->size(); ++i) {
            const api::SegmentRest& r = (*rest)[i];
            out[i] = frond_segment_rest{r.parent,  r.part,   int(r.kind),
                                        r.indexInPart,
                                        toC(r.origin),
                                        {r.frame[0], r.frame[1], r.frame[2], r.frame[3]},
                                        r.length,  r.radius, toC(r.rigidity)};
        }
        return FROND_OK;
    });
}

frond_status frond_field_mesh_size(const frond_field* field, size_t plant, size_t* vertices, size_t* indices) {
    if (!field) return nullArgument("frond_field_mesh_size", "field");
    if (!vertices || !indices) return nullArgument("frond_field_mesh_size", vertices ? "indices" : "vertices");
    return guarded([&] {
        api::Expected<api::Mesh> mesh = field->field.mesh(plant);
        if (!mesh) return fail(mesh.error());
        *vertices = mesh->segments.size();
        *indices = mesh->indices.size();
        return FROND_OK;
    });
}

frond_status frond_field_mesh(const frond_field* field, size_t plant, float* positions, float* normals,
                              uint32_t* segments, uint32_t* colors, size_t vertices, uint32_t* indices,
                              size_t indicesCount) {
    if (!field) return nullArgument("frond_field_mesh", "field");
    return guarded([&] {
        api::Expected<api::Mesh> mesh = field->field.mesh(plant);
        if (!mesh) return fail(mesh.error());
        const size_t n = mesh->segments.size(), m = mesh->indices.size();
        if ((positions || normals || segments || colors) && vertices < n)
            return fail(FROND_ERROR_BUFFER_TOO_SMALL, "frond_field_mesh: the arrays hold " + std::to_string(vertices) +
                                                          " vertices; plant " + std::to_string(plant) + " has " +
                                                          std::to_string(n));
        if (indices && indicesCount < m)
            return fail(FROND_ERROR_BUFFER_TOO_SMALL, "frond_field_mesh: the index array holds " +
                                                          std::to_string(indicesCount) + "; plant " +
                                                          std::to_string(plant) + " has " + std::to_string(m));
        if (positions) std::memcpy(positions, mesh->positions.data(), n * 3 * sizeof(float));
        if (normals) std::memcpy(normals, mesh->normals.data(), n * 3 * sizeof(float));
        if (segments) std::memcpy(segments, mesh->segments.data(), n * sizeof(uint32_t));
        if (colors) std::memcpy(colors, mesh->colors.data(), n * sizeof(uint32_t));
        if (indices) std::memcpy(indices, mesh->indices.data(), m * sizeof(uint32_t));
        return FROND_OK;
    });
}

frond_status frond_field_sample(const frond_field* field, size_t plant, frond_trace_row* out) {
    if (!field) return nullArgument("frond_field_sample", "field");
    if (!out) return nullArgument("frond_field_sample", "out");
    api::Expected<api::TraceRow> row = field->field.sample(plant);
    if (!row) return fail(row.error());
    *out = toC(*row);
    return FROND_OK;
}

frond_status frond_trace(const frond_field_desc* desc, double seconds, int plant, frond_trace_row* rows,
                         size_t capacity, size_t* written) {
    if (!written) return nullArgument("frond_trace", "written");
    *written = 0;
    if (frond_status s = checkDesc("frond_trace", desc)) return s;
    if (capacity > 0 && !rows) return nullArgument("frond_trace", "rows");
    return guarded([&] {
        api::Expected<std::vector<api::TraceRow>> traced = api::trace(toApi(*desc), seconds, plant);
        if (!traced) return fail(traced.error());
        *written = traced->size();
        if (capacity < traced->size())
            return fail(FROND_ERROR_BUFFER_TOO_SMALL, "frond_trace: the array holds " + std::to_string(capacity) +
                                                          " rows; the trace has " + std::to_string(traced->size()));
        for (size_t i = 0; i < traced->size(); ++i) rows[i] = toC((*traced)[i]);
        return FROND_OK;
    });
}

}  // extern "C"
