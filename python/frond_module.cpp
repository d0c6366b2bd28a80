// The Python module `frond` (pybind11, numpy): include/frond/frond.hpp for a script or a
// notebook. Fields are stepped and read as numpy arrays; `trace` returns the columns of
// `frond trace --csv` as a structured array with the same field names, equal to the CSV for the
// same inputs. Every frond Error becomes frond.Error (a RuntimeError) with frond's one-line
// message and its code; nothing else is raised past argument conversion (pybind11's TypeError).
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <frond/frond.hpp>

namespace py = pybind11;
using namespace frond::api;

namespace {

PyObject* errorType = nullptr;  // frond.Error, made in the module's init

// Raises frond.Error with the message and sets its `code` (frond.h's frond_status).
[[noreturn]] void raise(const Error& e) {
    py::object type = py::reinterpret_borrow<py::object>(errorType);
    py::object instance = type(e.message);
    instance.attr("code") = int(e.code);
    PyErr_SetObject(errorType, instance.ptr());
    throw py::error_already_set();
}

template <class T>
T take(Expected<T> r) {
    if (!r) raise(r.error());
    return std::move(*r);
}
void take(Expected<void> r) {
    if (!r) raise(r.error());
}

Vec3 vec3(const std::vector<double>& v, const char* name) {
    if (v.size() != 3)
        raise(Error{ErrorCode::InvalidArgument,
                    std::string(name) + ": needs 3 numbers (x, y, z), got " + std::to_string(v.size())});
    return Vec3{float(v[0]), float(v[1]), float(v[2])};
}

// FieldDesc from keyword arguments over defaultFieldDesc(); an unknown keyword is an Error
// naming it (a typo must not be ignored).
FieldDesc describe(const py::kwargs& kw) {
    FieldDesc d = defaultFieldDesc();
    for (auto item : kw) {
        const std::string key = py::str(item.first);
        py::handle v = item.second;
        if (key == "plant_file") d.plantFile = v.cast<std::string>();
        else if (key == "segments") d.segments = v.cast<int>();
        else if (key == "plants") d.plants = v.cast<int>();
        else if (key == "layout") {
            const std::string s = v.cast<std::string>();
            if (s == "grid") d.layout = Layout::Grid;
            else if (s == "scatter") d.layout = Layout::Scatter;
            else raise(Error{ErrorCode::InvalidArgument, "layout: must be \"grid\" or \"scatter\", got \"" + s + "\""});
        } else if (key == "spacing") d.spacing = v.cast<float>();
        else if (key == "field_seed") d.fieldSeed = v.cast<uint32_t>();
        else if (key == "seed") d.plant.seed = v.cast<uint32_t>();
        else if (key == "leaves") d.plant.leaves = v.cast<int>();
        else if (key == "dt") d.dt = v.cast<float>();
        else if (key == "wind") d.wind = vec3(v.cast<std::vector<double>>(), "wind");
        else if (key == "gust_strength") d.gustStrength = v.cast<float>();
        else if (key == "scalar") d.scalar = v.cast<bool>();
        else if (key == "random_wind") d.randomWind = v.cast<bool>();
        else if (key == "wind_seed") {
            // Range-checked here: a negative int would not cast to uint32_t (a TypeError, not
            // frond's Error naming the keyword).
            const long long seed = v.cast<long long>();
            if (seed < 0 || seed > 2147483647)
                raise(Error{ErrorCode::InvalidArgument,
                            "wind_seed: must be in [0, 2147483647], got " + std::to_string(seed)});
            d.windSeed = uint32_t(seed);
        } else if (key == "cut_at") d.cutAt = v.cast<double>();
        else if (key == "rain_rate") d.rainRate = v.cast<float>();
        else if (key == "pushes") {
            for (py::handle p : v) {
                const auto t = p.cast<std::vector<double>>();
                if (t.size() != 8)
                    raise(Error{ErrorCode::InvalidArgument,
                                "pushes: each push is (t0, t1, x, y, z, fx, fy, fz), got " + std::to_string(t.size()) +
                                    " numbers"});
                d.pushes.push_back(Push{t[0], t[1], Vec3{float(t[2]), float(t[3]), float(t[4])},
                                        Vec3{float(t[5]), float(t[6]), float(t[7])}});
            }
        } else if (key == "spheres") {
            for (py::handle p : v) {
                const auto t = p.cast<std::vector<double>>();
                if (t.size() != 9)
                    raise(Error{ErrorCode::InvalidArgument,
                                "spheres: each sphere is (t0, x0, y0, z0, t1, x1, y1, z1, r), got " +
                                    std::to_string(t.size()) + " numbers"});
                Sphere s;
                s.path = {SphereKey{t[0], Vec3{float(t[1]), float(t[2]), float(t[3])}},
                          SphereKey{t[4], Vec3{float(t[5]), float(t[6]), float(t[7])}}};
                s.radius = float(t[8]);
                d.spheres.push_back(std::move(s));
            }
        } else {
            raise(Error{ErrorCode::InvalidArgument, "unknown keyword \"" + key +
                                                        "\" (frond.Field and frond.trace take: plant_file, "
                                                        "segments, plants, layout, spacing, field_seed, seed, "
                                                        "leaves, dt, wind, random_wind, wind_seed, cut_at, "
                                                        "gust_strength, scalar, pushes, spheres, rain_rate)"});
        }
    }
    return d;
}

// The trace's columns, named as `frond trace --csv` names them.
const char* const kTraceColumns[] = {
    "t",          "wind_x",     "wind_y",        "wind_z",     "stem_tip_x", "stem_tip_y", "stem_tip_z",
    "leaf_tip_x", "leaf_tip_y", "leaf_tip_z",    "leaf_normal_x", "leaf_normal_y", "leaf_normal_z",
    "restoring",  "oscillating", "push_fx",      "push_fy",    "push_fz",    "max_penetration",
    "max_penetration_after", "rain_hits"};

// The CSV's columns as numbers: t a double, the counts integers, the rest float32 (what the
// CSV prints to 9 significant digits: float32 round-trips through it exactly).
py::dtype traceDtype() {
    py::list fields;
    for (const char* name : kTraceColumns) {
        const std::string n = name;
        const char* type = n == "t" ? "<f8" : (n == "restoring" || n == "oscillating" || n == "rain_hits") ? "<i8" : "<f4";
        fields.append(py::make_tuple(n, type));
    }
    return py::dtype::from_args(fields);
}

#pragma pack(push, 1)
struct TraceRecord {
    double t;
    float wind[3], stemTip[3], leafTip[3], leafNormal[3];
    int64_t restoring, oscillating;
    float push[3];
    float maxPenetration, maxPenetrationAfter;
    int64_t rainHits;
};
#pragma pack(pop)

TraceRecord record(const TraceRow& r) {
    TraceRecord o;
    o.t = r.t;
    auto put = [](float* out, Vec3 v) { out[0] = v.x, out[1] = v.y, out[2] = v.z; };
    put(o.wind, r.wind);
    put(o.stemTip, r.stemTip);
    put(o.leafTip, r.leafTip);
    put(o.leafNormal, r.leafNormal);
    o.restoring = r.restoring;
    o.oscillating = r.oscillating;
    put(o.push, r.push);
    o.maxPenetration = r.maxPenetration;
    o.maxPenetrationAfter = r.maxPenetrationAfter;
    o.rainHits = r.rainHits;
    return o;
}

py::array traceArray(const std::vector<TraceRow>& rows) {
    py::dtype dtype = traceDtype();
    if (dtype.itemsize() != py::ssize_t(sizeof(TraceRecord))) throw std::logic_error("trace dtype size");
    py::array out(dtype, std::vector<py::ssize_t>{py::ssize_t(rows.size())});
    auto* data = static_cast<TraceRecord*>(out.mutable_data());
    for (size_t i = 0; i < rows.size(); ++i) data[i] = record(rows[i]);
    return out;
}

py::array restArray(const std::vector<SegmentRest>& rest) {
    py::list fields;
    fields.append(py::make_tuple("parent", "<i4"));
    fields.append(py::make_tuple("part", "<i4"));
    fields.append(py::make_tuple("kind", "<i4"));  // 0 stem, 1 leaf, 2 static (frond.STEM ...)
    fields.append(py::make_tuple("index_in_part", "<i4"));
    fields.append(py::make_tuple("origin", "<f4", py::make_tuple(3)));
    fields.append(py::make_tuple("frame", "<f4", py::make_tuple(4)));  // quaternion x, y, z, w
    fields.append(py::make_tuple("length", "<f4"));
    fields.append(py::make_tuple("radius", "<f4"));
    fields.append(py::make_tuple("rigidity", "<f4", py::make_tuple(3)));
    py::dtype dtype = py::dtype::from_args(fields);
    py::array out(dtype, std::vector<py::ssize_t>{py::ssize_t(rest.size())});
    auto* base = static_cast<char*>(out.mutable_data());
    for (size_t i = 0; i < rest.size(); ++i) {
        char* p = base + i * size_t(dtype.itemsize());
        const SegmentRest& r = rest[i];
        const int32_t ints[4] = {r.parent, r.part, int32_t(r.kind), r.indexInPart};
        const float floats[12] = {r.origin.x, r.origin.y, r.origin.z, r.frame[0], r.frame[1],   r.frame[2],
                                  r.frame[3], r.length,   r.radius,   r.rigidity.x, r.rigidity.y, r.rigidity.z};
        std::memcpy(p, ints, sizeof ints);
        std::memcpy(p + sizeof ints, floats, sizeof floats);
    }
    return out;
}

}  // namespace

PYBIND11_MODULE(frond, m) {
    m.doc() = "frond: Wong and Datta's motion model of small plants in wind (docs/embedding.md).";
    static py::exception<std::runtime_error> error(m, "Error", PyExc_RuntimeError);
    errorType = error.ptr();
    m.attr("__version__") = version();
    m.attr("STEM") = int(PartKind::Stem);
    m.attr("LEAF") = int(PartKind::Leaf);
    m.attr("STATIC") = int(PartKind::Static);
    m.attr("TRACE_COLUMNS") = py::cast(std::vector<std::string>(std::begin(kTraceColumns), std::end(kTraceColumns)));

    py::class_<Field>(m, "Field", "A field of plants running the motion model (frond::api::Field).")
        .def(py::init([](const py::kwargs& kw) { return take(Field::create(describe(kw))); }),
             "Field(**desc): grows or loads the plant, cuts it, lays out the field, starts the motion at rest.\n"
             "Keywords (frond's defaults otherwise): plant_file, segments, plants, layout ('grid' or 'scatter'),\n"
             "spacing, field_seed, seed, leaves, dt, wind (x, y, z), random_wind, wind_seed, cut_at (s; -1 never),\n"
             "gust_strength, scalar, pushes [(t0, t1, x, y, z, fx, fy, fz)],\n"
             "spheres [(t0, x0, y0, z0, t1, x1, y1, z1, r)], rain_rate (drops/s/m^2).")
        .def_property_readonly("plant_count", &Field::plantCount)
        .def_property_readonly("segment_count", &Field::segmentCount)
        .def_property_readonly("dt", &Field::dt)
        .def_property_readonly("steps", &Field::steps)
        .def_property_readonly("time", &Field::time)
        .def("segment_base", [](const Field& f, size_t plant) { return take(f.segmentBase(plant)); })
        .def("plant_segments", [](const Field& f, size_t plant) { return take(f.plantSegments(plant)); })
        .def("placement",
             [](const Field& f, size_t plant) {
                 const std::array<float, 16> c = take(f.placement(plant));
                 py::array_t<float> out({4, 4});
                 auto v = out.mutable_unchecked<2>();
                 for (int col = 0; col < 4; ++col)
                     for (int row = 0; row < 4; ++row) v(row, col) = c[size_t(col * 4 + row)];
                 return out;
             },
             "Plant's placement, model to world, as a 4x4 numpy array (row, column).")
        .def("set_wind", [](Field& f, const std::vector<double>& w) { take(f.setWind(vec3(w, "wind"))); },
             "The wind from the next step on (wind units, world directions): steady, or the centre of the\n"
             "random walk with random_wind.")
        .def("step", [](Field& f, int count) { take(f.step(count)); }, py::arg("count") = 1)
        .def("matrices",
             [](const Field& f) {
                 py::array_t<float> out({py::ssize_t(f.segmentCount()), py::ssize_t(3), py::ssize_t(4)});
                 take(f.readMatrices(reinterpret_cast<SegmentMatrix*>(out.mutable_data()), f.segmentCount()));
                 return out;
             },
             "Every segment's matrix, shape (segments, 3, 4): the rows of the affine transform from rest model\n"
             "space to world space that frond's skin.vert applies.")
        .def("rest", [](const Field& f, size_t plant) { return restArray(take(f.rest(plant))); },
             "Plant's segments at rest as a structured array (parent, part, kind, index_in_part, origin,\n"
             "frame, length, radius, rigidity).")
        .def("mesh",
             [](const Field& f, size_t plant) {
                 const Mesh mesh = take(f.mesh(plant));
                 const py::ssize_t n = py::ssize_t(mesh.segments.size());
                 auto copy = [](const auto& v, std::vector<py::ssize_t> shape) {
                     using T = typename std::decay_t<decltype(v)>::value_type;
                     py::array_t<T> out(shape);
                     std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(T));
                     return out;
                 };
                 py::dict out;
                 out["positions"] = copy(mesh.positions, {n, 3});
                 out["normals"] = copy(mesh.normals, {n, 3});
                 out["segments"] = copy(mesh.segments, {n});
                 out["colors"] = copy(mesh.colors, {n});
                 out["indices"] = copy(mesh.indices, {py::ssize_t(mesh.indices.size() / 3), 3});
                 return out;
             },
             "Plant's mesh at rest as a dict of arrays: positions and normals (vertices, 3) float32, segments\n"
             "(vertices,) uint32 (the plant's segment that moves each vertex: add segment_base(plant) for the\n"
             "matrices' row), colors (vertices,) uint32 linear RGBA8, indices (triangles, 3) uint32.")
        .def("sample",
             [](const Field& f, size_t plant) {
                 py::array row = traceArray({take(f.sample(plant))});
                 return py::object(row.attr("__getitem__")(0));
             },
             "Plant now, as one row of frond trace (a numpy record with the CSV's column names).");

    m.def(
        "trace",
        [](double seconds, int plant, const py::kwargs& kw) { return traceArray(take(trace(describe(kw), seconds, plant))); },
        py::arg("seconds"), py::arg("plant") = -1,
        "trace(seconds, plant=-1, **desc): what `frond trace --csv` writes, as a structured numpy array\n"
        "whose fields are the CSV's columns (frond.TRACE_COLUMNS). plant < 0: the plant alone at the origin.");
}
