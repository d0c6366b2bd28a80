// A host that steps a field of frond's plants and reads back what it would skin with: a field
// of 9 generated plants (or of the plant in a .gltf, .glb or .lsys file) in a steady wind for
// 2 s of fixed steps, then the middle plant's stem tip and leaf tip as `frond trace --plant 4`
// writes them, and the stem tip carried to the world by its segment's matrix.
//   cpp_host [WIND_X WIND_Y WIND_Z [PLANT_FILE]]     (default wind 0.8 0 0.3)
// Exit 0, or 2 with frond's one-line error on stderr.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <frond/frond.hpp>

namespace {

int fail(const frond::api::Error& e) {
    std::fprintf(stderr, "cpp_host: %s\n", e.message.c_str());
    return 2;
}

// The rest position of a segment's far end: origin + frame * (0, 0, length).
frond::api::Vec3 restTip(const frond::api::SegmentRest& s) {
    const float x = s.frame[0], y = s.frame[1], z = s.frame[2], w = s.frame[3], l = s.length;
    return {s.origin.x + 2.0f * (x * z + w * y) * l, s.origin.y + 2.0f * (y * z - w * x) * l,
            s.origin.z + (1.0f - 2.0f * (x * x + y * y)) * l};
}

}  // namespace

int main(int argc, char** argv) {
    frond::api::FieldDesc desc = frond::api::defaultFieldDesc();
    desc.plants = 9;
    desc.wind = {0.8f, 0.0f, 0.3f};
    if (argc >= 4) desc.wind = {std::strtof(argv[1], nullptr), std::strtof(argv[2], nullptr), std::strtof(argv[3], nullptr)};
    if (argc >= 5) desc.plantFile = argv[4];

    frond::api::Expected<frond::api::Field> field = frond::api::Field::create(desc);
    if (!field) return fail(field.error());
    const int steps = int(2.0 / double(field->dt()) + 0.5);
    if (frond::api::Expected<void> ok = field->step(steps); !ok) return fail(ok.error());

    const size_t plant = 4;
    frond::api::Expected<frond::api::TraceRow> row = field->sample(plant);
    if (!row) return fail(row.error());
    std::printf("frond %s: %zu plants, %zu segments, %lld steps\n", frond::api::version(), field->plantCount(),
                field->segmentCount(), static_cast<long long>(field->steps()));
    std::printf("plant %zu t %.9g stem_tip %.9g %.9g %.9g leaf_tip %.9g %.9g %.9g\n", plant, row->t,
                double(row->stemTip.x), double(row->stemTip.y), double(row->stemTip.z), double(row->leafTip.x),
                double(row->leafTip.y), double(row->leafTip.z));

    // The first stem's last segment, and its far end through the matrix a skinning shader reads.
    frond::api::Expected<std::vector<frond::api::SegmentRest>> rest = field->rest(plant);
    if (!rest) return fail(rest.error());
    size_t tip = 0;
    for (size_t s = 0; s < rest->size(); ++s)
        if ((*rest)[s].kind == frond::api::PartKind::Stem && (tip == 0 || (*rest)[s].part == (*rest)[tip].part)) tip = s;
    std::vector<frond::api::SegmentMatrix> matrices(field->segmentCount());
    if (frond::api::Expected<void> ok = field->readMatrices(matrices.data(), matrices.size()); !ok) return fail(ok.error());
    const frond::api::SegmentMatrix& m = matrices[*field->segmentBase(plant) + tip];
    const frond::api::Vec3 p = restTip((*rest)[tip]);
    float world[3];
    for (int r = 0; r < 3; ++r) world[r] = m.rows[r][0] * p.x + m.rows[r][1] * p.y + m.rows[r][2] * p.z + m.rows[r][3];
    std::printf("segment %zu rigidity %.9g %.9g %.9g world_tip %.9g %.9g %.9g\n", tip, double((*rest)[tip].rigidity.x),
                double((*rest)[tip].rigidity.y), double((*rest)[tip].rigidity.z), double(world[0]), double(world[1]),
                double(world[2]));
    return 0;
}
