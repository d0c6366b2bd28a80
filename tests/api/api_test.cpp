// The public API (include/frond/frond.hpp) as a host sees it, through frond::motion alone: a
// field stepped by the host moves as frond's trace of the same plant, its matrices and rest
// data mean what the header says, and bad input is an Error, never a throw.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <frond/frond.h>
#include <frond/frond.hpp>

namespace {

using namespace frond::api;

// Two rows equal to the bit in every column.
void expectSameRow(const TraceRow& a, const TraceRow& b, size_t step) {
    auto same3 = [](Vec3 x, Vec3 y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    EXPECT_EQ(a.t, b.t) << "step " << step;
    EXPECT_TRUE(same3(a.wind, b.wind)) << "wind, step " << step;
    EXPECT_TRUE(same3(a.stemTip, b.stemTip)) << "stem tip, step " << step;
    EXPECT_TRUE(same3(a.leafTip, b.leafTip)) << "leaf tip, step " << step;
    EXPECT_TRUE(same3(a.leafNormal, b.leafNormal)) << "leaf normal, step " << step;
    EXPECT_EQ(a.restoring, b.restoring) << "step " << step;
    EXPECT_EQ(a.oscillating, b.oscillating) << "step " << step;
    EXPECT_TRUE(same3(a.push, b.push)) << "push, step " << step;
    EXPECT_EQ(a.maxPenetration, b.maxPenetration) << "step " << step;
    EXPECT_EQ(a.maxPenetrationAfter, b.maxPenetrationAfter) << "step " << step;
}

// Four plants, a push on one and a sphere through the field: what FieldDesc carries.
FieldDesc forcedField() {
    FieldDesc d = defaultFieldDesc();
    d.plants = 4;
    d.segments = 8;
    d.wind = {0.7f, 0.0f, 0.2f};
    d.pushes.push_back(Push{0.2, 0.5, {0.0f, 0.3f, 0.0f}, {0.0f, 0.0f, 2.0f}});
    d.spheres.push_back(Sphere{{{0.0, {-0.6f, 0.35f, 0.0f}}, {1.0, {0.6f, 0.35f, 0.0f}}}, 0.08f});
    return d;
}

Field create(const FieldDesc& d) {
    Expected<Field> field = Field::create(d);
    EXPECT_TRUE(field) << field.error().message;
    return std::move(*field);
}

TEST(Api, AFieldSteppedByTheHostMovesAsTheTraceOfEachPlant) {
    const FieldDesc d = forcedField();
    for (int plant : {0, 3}) {
        Expected<std::vector<TraceRow>> rows = trace(d, 1.0, plant);
        ASSERT_TRUE(rows) << rows.error().message;
        Field field = create(d);
        expectSameRow(*field.sample(size_t(plant)), (*rows)[0], 0);
        for (size_t k = 1; k < rows->size(); ++k) {
            ASSERT_TRUE(field.step(1));
            expectSameRow(*field.sample(size_t(plant)), (*rows)[k], k);
        }
        EXPECT_GT((*rows)[60].push.z + (*rows)[100].maxPenetration, 0.0f) << "the forces reached no plant";
    }
}

TEST(Api, AGrammarPlantFromItsFileMovesAsItsTrace) {
    FieldDesc d = defaultFieldDesc();
    d.plantFile = FROND_PLANTS_DIR "/herb.lsys";
    d.segments = 6;
    d.wind = {0.9f, 0.0f, 0.0f};
    Expected<std::vector<TraceRow>> rows = trace(d, 0.25, 0);
    ASSERT_TRUE(rows) << rows.error().message;
    Field field = create(d);
    ASSERT_TRUE(field.step(int(rows->size()) - 1));
    expectSameRow(*field.sample(0), rows->back(), rows->size() - 1);
}

// The matrix of the first stem's last segment carries its rest tip to where the motion's own
// frames put the stem tip, placed: the matrices and the rest data are what a skinning shader
// needs. Two float paths (the tracker's matrices, the state's frames) over 8 segments.
TEST(Api, AStemTipThroughItsMatrixIsTheTracedTipPlaced) {
    constexpr float kTwoPathsM = 1e-5f;  // float rounding of two chains of 8 rotations, 0.4 m long
    FieldDesc d = forcedField();
    Field field = create(d);
    ASSERT_TRUE(field.step(90));
    const size_t plant = 2;
    std::vector<SegmentRest> rest = *field.rest(plant);
    size_t tip = 0;
    for (size_t s = 0; s < rest.size(); ++s)
        if (rest[s].kind == PartKind::Stem && (tip == 0 || rest[s].part == rest[tip].part)) tip = s;
    ASSERT_GT(tip, 0u);
    std::vector<SegmentMatrix> matrices(field.segmentCount());
    ASSERT_TRUE(field.readMatrices(matrices.data(), matrices.size()));
    const SegmentMatrix& m = matrices[*field.segmentBase(plant) + tip];
    const SegmentRest& r = rest[tip];
    const float x = r.frame[0], y = r.frame[1], z = r.frame[2], w = r.frame[3], l = r.length;
    const float p[4] = {r.origin.x + 2 * (x * z + w * y) * l, r.origin.y + 2 * (y * z - w * x) * l,
                        r.origin.z + (1 - 2 * (x * x + y * y)) * l, 1.0f};
    const std::array<float, 16> place = *field.placement(plant);
    const TraceRow row = *field.sample(plant);
    const float model[4] = {row.stemTip.x, row.stemTip.y, row.stemTip.z, 1.0f};
    for (int i = 0; i < 3; ++i) {
        float world = 0.0f, placed = 0.0f;
        for (int j = 0; j < 4; ++j) {
            world += m.rows[i][j] * p[j];
            placed += place[size_t(j * 4 + i)] * model[j];  // column-major
        }
        EXPECT_NEAR(world, placed, kTwoPathsM) << "axis " << i;
    }
}

TEST(Api, RestDataHasParentsFirstAndRigidityOnEveryMovingSegment) {
    Field field = create(defaultFieldDesc());
    std::vector<SegmentRest> rest = *field.rest(0);
    ASSERT_EQ(rest.size(), *field.plantSegments(0));
    EXPECT_EQ(rest[0].parent, -1);
    EXPECT_EQ(rest[0].kind, PartKind::Static);
    EXPECT_EQ(rest[0].rigidity.x, 0.0f) << "the anchor does not bend";
    for (size_t s = 1; s < rest.size(); ++s) {
        EXPECT_GE(rest[s].parent, 0);
        EXPECT_LT(rest[s].parent, int(s)) << "segment " << s;
        EXPECT_NE(rest[s].kind, PartKind::Static);
        EXPECT_GT(rest[s].rigidity.x, 0.0f);
        EXPECT_GT(rest[s].length, 0.0f);
        const float* q = rest[s].frame;
        EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-5f);  // float quaternion
    }
}

// The mesh is what the matrices skin: every vertex tagged with one of its plant's segments,
// indices inside it, and the pot's vertices (the anchor's) moved by the placement alone.
TEST(Api, TheMeshSkinnedByTheMatricesStandsOnItsPlacement) {
    constexpr float kPlacedM = 1e-5f;  // float rounding of one affine map against another, within 1 m
    FieldDesc d = defaultFieldDesc();
    d.plants = 3;
    Field field = create(d);
    ASSERT_TRUE(field.step(20));
    const size_t plant = 1;
    const Mesh mesh = *field.mesh(plant);
    const size_t n = mesh.segments.size(), segments = *field.plantSegments(plant);
    ASSERT_GT(n, 0u);
    ASSERT_EQ(mesh.positions.size(), 3 * n);
    ASSERT_EQ(mesh.normals.size(), 3 * n);
    ASSERT_EQ(mesh.colors.size(), n);
    for (uint32_t tag : mesh.segments) ASSERT_LT(tag, segments);
    for (uint32_t i : mesh.indices) ASSERT_LT(i, n);
    std::vector<SegmentMatrix> matrices(field.segmentCount());
    ASSERT_TRUE(field.readMatrices(matrices.data(), matrices.size()));
    const std::array<float, 16> place = *field.placement(plant);
    size_t anchored = 0;
    for (size_t v = 0; v < n; ++v) {
        if (mesh.segments[v] != 0) continue;
        ++anchored;
        const SegmentMatrix& m = matrices[*field.segmentBase(plant)];
        const float p[4] = {mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2], 1.0f};
        for (int i = 0; i < 3; ++i) {
            float skinned = 0.0f, placed = 0.0f;
            for (int j = 0; j < 4; ++j) {
                skinned += m.rows[i][j] * p[j];
                placed += place[size_t(j * 4 + i)] * p[j];
            }
            ASSERT_NEAR(skinned, placed, kPlacedM) << "vertex " << v << " axis " << i;
        }
    }
    EXPECT_GT(anchored, 100u) << "the generated plant's pot";
}

TEST(Api, BadInputIsAnErrorNamingIt) {
    FieldDesc d = defaultFieldDesc();
    d.plantFile = "/nonexistent/frond.glb";
    Expected<Field> missing = Field::create(d);
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().code, ErrorCode::Input);
    EXPECT_NE(missing.error().message.find("/nonexistent/frond.glb"), std::string::npos) << missing.error().message;

    d = defaultFieldDesc();
    d.wind.z = NAN;
    Expected<Field> nan = Field::create(d);
    ASSERT_FALSE(nan);
    EXPECT_EQ(nan.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(nan.error().message.find("wind.vector.z"), std::string::npos) << nan.error().message;

    d = defaultFieldDesc();
    d.spheres.push_back(Sphere{{{0.0, {0, 0, 0}}}, -1.0f});
    EXPECT_EQ(Field::create(d).error().code, ErrorCode::InvalidArgument);

    Field field = create(defaultFieldDesc());
    EXPECT_EQ(field.sample(1).error().code, ErrorCode::InvalidArgument);
    EXPECT_EQ(field.step(-2).error().code, ErrorCode::InvalidArgument);
    std::vector<SegmentMatrix> shortArray(field.segmentCount() - 1);
    EXPECT_EQ(field.readMatrices(shortArray.data(), shortArray.size()).error().code, ErrorCode::BufferTooSmall);
    EXPECT_EQ(trace(defaultFieldDesc(), -1.0).error().code, ErrorCode::InvalidArgument);
}

// A NaN wind refused by setWind leaves the field as it was: it then moves as one never given it.
TEST(Api, ARefusedWindChangesNothing) {
    FieldDesc d = defaultFieldDesc();
    d.wind = {0.5f, 0.0f, 0.0f};
    Field a = create(d), b = create(d);
    ASSERT_TRUE(a.step(30));
    ASSERT_TRUE(b.step(30));
    EXPECT_FALSE(b.setWind({NAN, 0.0f, 0.0f}));
    ASSERT_TRUE(a.step(30));
    ASSERT_TRUE(b.step(30));
    std::vector<SegmentMatrix> ma(a.segmentCount()), mb(b.segmentCount());
    ASSERT_TRUE(a.readMatrices(ma.data(), ma.size()));
    ASSERT_TRUE(b.readMatrices(mb.data(), mb.size()));
    EXPECT_EQ(std::memcmp(ma.data(), mb.data(), ma.size() * sizeof(SegmentMatrix)), 0);
}

// A wind that overflows in a plant's frame stops the motion (frond's refused step), for good.
TEST(Api, AnOverflowingWindStopsTheFieldWithAnError) {
    FieldDesc d = defaultFieldDesc();
    d.plants = 4;
    d.gustStrength = 1.0f;
    d.wind = {3e38f, 0.0f, 3e38f};
    Field field = create(d);
    Expected<void> stepped = field.step(240);
    ASSERT_FALSE(stepped);
    EXPECT_EQ(stepped.error().code, ErrorCode::MotionStopped);
    EXPECT_NE(stepped.error().message.find("not finite"), std::string::npos) << stepped.error().message;
    EXPECT_EQ(field.step(1).error().code, ErrorCode::MotionStopped);
}

// Each wind and force option of FieldDesc that frond trace has as a flag, with the flags.
struct WindOption {
    const char* name;
    void (*apply)(FieldDesc&);
    const char* flags;
};
const WindOption kWindOptions[] = {
    {"randomWind", [](FieldDesc& d) { d.randomWind = true, d.windSeed = 7; }, "--random-wind --wind-seed 7"},
    {"cutAt", [](FieldDesc& d) { d.cutAt = 0.4; }, "--cut-at 0.4"},
    {"rainRate", [](FieldDesc& d) { d.rainRate = 3000.0f; }, "--rain 3000"},
};

FieldDesc breeze() {
    FieldDesc d = defaultFieldDesc();
    d.wind = {0.8f, 0.0f, 0.2f};
    return d;
}

bool sameRows(const std::vector<TraceRow>& a, const std::vector<TraceRow>& b) {
    if (a.size() != b.size()) return false;
    for (size_t k = 0; k < a.size(); ++k)
        if (std::memcmp(&a[k].wind, &b[k].wind, sizeof(Vec3)) != 0 ||
            std::memcmp(&a[k].stemTip, &b[k].stemTip, sizeof(Vec3)) != 0 || a[k].rainHits != b[k].rainHits)
            return false;
    return true;
}

// A field the host steps with each option moves as the trace with it, which is not the trace
// without it (the option is not dropped on the way to the stage).
TEST(Api, AFieldWithEachWindAndForceOptionMovesAsItsTrace) {
    Expected<std::vector<TraceRow>> plain = trace(breeze(), 0.6, 0);
    ASSERT_TRUE(plain) << plain.error().message;
    for (const WindOption& option : kWindOptions) {
        FieldDesc d = breeze();
        option.apply(d);
        Expected<std::vector<TraceRow>> rows = trace(d, 0.6, 0);
        ASSERT_TRUE(rows) << option.name << ": " << rows.error().message;
        EXPECT_FALSE(sameRows(*rows, *plain)) << option.name;
        Field field = create(d);
        expectSameRow(*field.sample(0), (*rows)[0], 0);
        for (size_t k = 1; k < rows->size(); ++k) {
            ASSERT_TRUE(field.step(1));
            expectSameRow(*field.sample(0), (*rows)[k], k);
            EXPECT_EQ(field.sample(0)->rainHits, (*rows)[k].rainHits) << option.name << ", step " << k;
        }
    }
}

#ifdef FROND_BIN
// frond trace --csv's rows: its 21 columns as text.
std::vector<std::vector<std::string>> cliTrace(const std::string& flags) {
    const std::string path = ::testing::TempDir() + "frond_api_trace.csv";
    const std::string command = std::string(FROND_BIN) + " trace --seconds 0.6 --wind 0.8,0,0.2 " + flags +
                                " --csv " + path + " > /dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
        std::stringstream cells(line);
        rows.emplace_back();
        for (std::string cell; std::getline(cells, cell, ',');) rows.back().push_back(cell);
    }
    return rows;
}

// The CSV prints floats and t to 9 significant digits, which read back to the same float: a
// row's every column printed so equals the CSV's text, bit for bit rather than within a tolerance.
std::vector<std::string> printed(const TraceRow& r) {
    std::vector<std::string> out;
    auto number = [&](double v) {
        char text[32];
        std::snprintf(text, sizeof text, "%.9g", v);
        out.push_back(text);
    };
    number(r.t);
    for (Vec3 v : {r.wind, r.stemTip, r.leafTip, r.leafNormal}) number(v.x), number(v.y), number(v.z);
    out.push_back(std::to_string(r.restoring));
    out.push_back(std::to_string(r.oscillating));
    number(r.push.x), number(r.push.y), number(r.push.z);
    number(r.maxPenetration), number(r.maxPenetrationAfter);
    out.push_back(std::to_string(r.rainHits));
    return out;
}

TEST(Api, TheTraceWithEachWindAndForceOptionIsFrondTraceWithItsFlag) {
    for (const WindOption& option : kWindOptions) {
        FieldDesc d = breeze();
        option.apply(d);
        Expected<std::vector<TraceRow>> rows = trace(d, 0.6);
        ASSERT_TRUE(rows) << option.name << ": " << rows.error().message;
        const std::vector<std::vector<std::string>> csv = cliTrace(option.flags);
        ASSERT_EQ(csv.size(), rows->size()) << option.name;
        for (size_t k = 0; k < csv.size(); ++k) ASSERT_EQ(printed((*rows)[k]), csv[k]) << option.name << ", row " << k;
    }
}
#endif

TEST(Api, ABadWindOrForceOptionIsAnErrorNamingIt) {
    const struct {
        const char* member;
        void (*apply)(FieldDesc&);
    } bad[] = {
        {"windSeed", [](FieldDesc& d) { d.windSeed = 2147483648u; }},
        {"cutAt", [](FieldDesc& d) { d.cutAt = NAN; }},
        {"cutAt", [](FieldDesc& d) { d.cutAt = -0.5; }},  // only -1 means never
        {"cutAt", [](FieldDesc& d) { d.cutAt = 2e6; }},
        {"rainRate", [](FieldDesc& d) { d.rainRate = NAN; }},
        {"rainRate", [](FieldDesc& d) { d.rainRate = -1.0f; }},
        {"rainRate", [](FieldDesc& d) { d.rainRate = 2e5f; }},
    };
    for (const auto& b : bad) {
        FieldDesc d = breeze();
        b.apply(d);
        Expected<Field> field = Field::create(d);
        ASSERT_FALSE(field) << b.member;
        EXPECT_EQ(field.error().code, ErrorCode::InvalidArgument);
        EXPECT_NE(field.error().message.find(b.member), std::string::npos) << field.error().message;
        EXPECT_EQ(trace(d, 0.1).error().code, ErrorCode::InvalidArgument) << b.member;
    }
    FieldDesc never = breeze();
    never.cutAt = -1.0;
    EXPECT_TRUE(Field::create(never)) << "-1: no cut";
}

// frond.h's desc carries the options to the same trace, and a bad one is a status and message.
TEST(Api, TheCDescCarriesTheWindAndForceOptions) {
    frond_field_desc c;
    ASSERT_EQ(frond_field_desc_default(&c), FROND_OK);
    const FieldDesc defaults = defaultFieldDesc();
    EXPECT_EQ(c.random_wind != 0, defaults.randomWind);
    EXPECT_EQ(c.wind_seed, defaults.windSeed);
    EXPECT_EQ(c.cut_at, -1.0);
    EXPECT_EQ(c.rain_rate, 0.0f);
    c.wind = {0.8f, 0.0f, 0.2f};
    c.random_wind = 1;
    c.wind_seed = 7;
    c.cut_at = 0.4;
    c.rain_rate = 3000.0f;
    std::vector<frond_trace_row> rows(200);
    size_t written = 0;
    ASSERT_EQ(frond_trace(&c, 0.6, 0, rows.data(), rows.size(), &written), FROND_OK) << frond_last_error();
    FieldDesc d = breeze();
    for (const WindOption& option : kWindOptions) option.apply(d);
    Expected<std::vector<TraceRow>> expected = trace(d, 0.6, 0);
    ASSERT_TRUE(expected) << expected.error().message;
    ASSERT_EQ(written, expected->size());
    for (size_t k = 0; k < written; ++k) {
        EXPECT_EQ(std::memcmp(&rows[k].stem_tip, &(*expected)[k].stemTip, sizeof(Vec3)), 0) << "row " << k;
        EXPECT_EQ(rows[k].rain_hits, (*expected)[k].rainHits) << "row " << k;
    }
    c.rain_rate = NAN;
    frond_field* field = nullptr;
    EXPECT_EQ(frond_field_create(&c, &field), FROND_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(field, nullptr);
    EXPECT_NE(std::string(frond_last_error()).find("rainRate"), std::string::npos) << frond_last_error();
}

TEST(Api, VersionIsTheProjects) { EXPECT_STREQ(version(), FROND_EXPECTED_VERSION); }

}  // namespace
