// include/frond/frond.hpp over engine/stage (the field, its motion, its matrices) and
// engine/app's trace (what `frond trace` runs): the API builds a Scene from a FieldDesc and
// hands it to the code the frond program runs, so that a host's plant moves exactly as
// frond's. Every entry point catches what the engine may throw (OutOfMemory, bad_alloc) and
// returns it as an Error: nothing crosses into the host.
#include <cmath>
#include <cstring>
#include <exception>
#include <new>

#include "engine/api/convert.h"
#include "engine/api/field_impl.h"
#include "engine/api/guard.h"
#include "engine/app/trace_files.h"
#include "engine/stage/stage.h"

namespace frond::api {

namespace {

Error invalid(std::string message) { return Error{ErrorCode::InvalidArgument, std::move(message)}; }

Error outOfRange(const char* what, size_t index, size_t count) {
    return invalid(std::string(what) + ": " + std::to_string(index) + " is past the field's " +
                   std::to_string(count) + " plant(s)");
}

}  // namespace

FieldDesc defaultFieldDesc() {
    const Scene scene = defaultScene();
    const PlantDef& p = scene.plant;
    FieldDesc d;
    d.plant = GeneratedPlant{p.seed, p.leafCount, p.stemHeight, p.stemRadius, p.leafLength,
                             p.leafWidth, p.potHeight, p.potRadius, p.leafStart};
    d.segments = scene.segments;
    d.plants = scene.field.plants;
    d.layout = scene.field.layout == FieldLayout::Scatter ? Layout::Scatter : Layout::Grid;
    d.spacing = scene.field.spacing;
    d.fieldSeed = scene.field.seed;
    d.dt = scene.motion.dt;
    d.wind = fromGlm(scene.wind.vector);
    d.randomWind = scene.wind.randomised;
    d.windSeed = uint32_t(scene.wind.seed);
    d.cutAt = scene.wind.cutAt;
    d.gustStrength = scene.gust.strength;
    d.scalar = scene.sim == SimPath::Scalar;
    d.rainRate = scene.forces.rain.rate;
    return d;
}

Field::Field(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Field::Field(Field&&) noexcept = default;
Field& Field::operator=(Field&&) noexcept = default;
Field::~Field() = default;

Expected<Field> Field::create(const FieldDesc& desc) {
    return guarded([&]() -> Expected<Field> {
        Expected<Scene> scene = sceneOf(desc);
        if (!scene) return scene.error();
        auto impl = std::make_unique<Impl>();
        impl->scene = std::move(*scene);
        Result<Stage> stage = buildStage(impl->scene);
        if (!stage) return Error{ErrorCode::Input, stage.error()};
        impl->stage = std::move(*stage);
        if (Status ok = startMotion(impl->stage, impl->scene); !ok) return invalid(ok.error());
        return Field(std::move(impl));
    });
}

size_t Field::plantCount() const { return impl_->stage.plants.size(); }
size_t Field::segmentCount() const { return impl_->stage.matrices.size(); }

Expected<size_t> Field::segmentBase(size_t plant) const {
    if (plant >= plantCount()) return outOfRange("plant", plant, plantCount());
    return size_t(impl_->stage.plants[plant].segmentBase);
}

Expected<size_t> Field::plantSegments(size_t plant) const {
    if (plant >= plantCount()) return outOfRange("plant", plant, plantCount());
    const Stage& s = impl_->stage;
    return s.variants[s.plants[plant].variant].skeleton.segments.size();
}

Expected<std::array<float, 16>> Field::placement(size_t plant) const {
    if (plant >= plantCount()) return outOfRange("plant", plant, plantCount());
    std::array<float, 16> out;
    std::memcpy(out.data(), &impl_->stage.plants[plant].placement[0][0], sizeof out);
    return out;
}

float Field::dt() const { return impl_->stage.motion.def.dt; }
int64_t Field::steps() const { return impl_->stage.motion.steps; }
double Field::time() const { return impl_->stage.motion.time; }

Expected<void> Field::setWind(Vec3 wind) {
    return guarded([&]() -> Expected<void> {
        WindDef def = impl_->stage.motion.windDef;
        def.vector = toGlm(wind);
        if (Status s = validateWindDef(def); !s) return invalid(s.error());
        setStageWind(impl_->stage, def);
        impl_->windSince = impl_->stage.motion.steps;
        return {};
    });
}

Expected<void> Field::step(int count) {
    if (count < 0) return invalid("steps: must be >= 0, got " + std::to_string(count));
    return guarded([&]() -> Expected<void> {
        Stage& s = impl_->stage;
        for (int i = 0; i < count; ++i) {
            if (!s.motion.active) return Error{ErrorCode::MotionStopped, s.motion.error};
            if (Status ok = stepStage(s); !ok) return Error{ErrorCode::MotionStopped, ok.error()};
        }
        updateMatrices(s);
        return {};
    });
}

Expected<void> Field::readMatrices(SegmentMatrix* out, size_t count) const {
    const std::vector<frond::SegmentMatrix>& m = impl_->stage.matrices;
    if (out == nullptr) return invalid("matrices: the array is null");
    if (count < m.size())
        return Error{ErrorCode::BufferTooSmall, "matrices: the array holds " + std::to_string(count) +
                                                    " matrices; the field has " + std::to_string(m.size())};
    static_assert(sizeof(SegmentMatrix) == sizeof(frond::SegmentMatrix));
    std::memcpy(out, m.data(), m.size() * sizeof(SegmentMatrix));
    return {};
}

Expected<std::vector<SegmentRest>> Field::rest(size_t plant) const {
    if (plant >= plantCount()) return outOfRange("plant", plant, plantCount());
    return guarded([&]() -> Expected<std::vector<SegmentRest>> {
        Stage& s = impl_->stage;
        syncPlantStates(s);
        const PlantVariant& variant = s.variants[s.plants[plant].variant];
        return restOf(variant.skeleton, variant.mesh.parts, s.motion.sims[plant]);
    });
}

Expected<Mesh> Field::mesh(size_t plant) const {
    if (plant >= plantCount()) return outOfRange("plant", plant, plantCount());
    return guarded([&]() -> Expected<Mesh> {
        const Stage& s = impl_->stage;
        const PlantVariant& v = s.variants[s.plants[plant].variant];
        Mesh out;
        auto flat = [](const std::vector<glm::vec3>& from, std::vector<float>& to) {
            to.resize(from.size() * 3);
            std::memcpy(to.data(), from.data(), to.size() * sizeof(float));
        };
        flat(v.mesh.positions, out.positions);
        flat(v.mesh.normals, out.normals);
        out.segments = v.tags;
        out.colors = v.colors;
        out.indices = v.mesh.indices;
        // Every array a vertex long, whatever a model left out (C copies n of each).
        const size_t n = v.mesh.positions.size();
        out.normals.resize(n * 3, 0.0f);
        out.segments.resize(n, 0u);
        out.colors.resize(n, 0xffffffffu);
        return out;
    });
}

Expected<TraceRow> Field::sample(size_t plant) const {
    if (plant >= plantCount()) return outOfRange("plant", plant, plantCount());
    return guarded([&]() -> Expected<TraceRow> {
        Stage& s = impl_->stage;
        syncPlantStates(s);
        StageMotion& m = s.motion;
        // The last step's wind, as a trace row carries; before the first (or since the wind was
        // last set) the next step's. Sampling a step the stage has sampled is allowed (wind.h:
        // times non-decreasing).
        const int64_t last = std::max(m.steps - 1, impl_->windSince);
        frond::TraceRow row = traceRow(m.sims[plant], plantWind(s, plant, last));
        if (m.steps > 0) traceForces(row, m.forces, stepStartTime(m.steps - 1, m.def.dt), m.def.dt, plant);
        return fromTraceRow(row);
    });
}

Expected<std::vector<TraceRow>> trace(const FieldDesc& desc, double seconds, int plant) {
    return guarded([&]() -> Expected<std::vector<TraceRow>> {
        Expected<Scene> scene = sceneOf(desc);
        if (!scene) return scene.error();
        if (!(std::isfinite(seconds) && seconds >= 0.0 && seconds <= app::kMaxTraceSeconds))
            return invalid("seconds: must be in [0, " + std::to_string(int(app::kMaxTraceSeconds)) + "], got " +
                           std::to_string(seconds));
        if (Status s = app::checkTraceLength(*scene, seconds); !s) return invalid(s.error());
        if (plant >= desc.plants) return outOfRange("plant", size_t(plant), size_t(desc.plants));
        Result<app::SceneTrace> traced = plant < 0 ? app::traceScene(*scene, seconds)
                                                   : app::traceFieldPlant(*scene, seconds, plant);
        if (!traced) return Error{ErrorCode::Input, traced.error()};
        std::vector<TraceRow> rows;
        rows.reserve(traced->rows.size());
        for (const frond::TraceRow& r : traced->rows) rows.push_back(fromTraceRow(r));
        return rows;
    });
}

const char* version() { return FROND_VERSION; }

}  // namespace frond::api
