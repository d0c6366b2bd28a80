#include "engine/stage/stage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/base/memory.h"
#include "engine/lsys/grow.h"
#include "engine/model/model.h"
#include "engine/stage/placement.h"
#include "engine/camera/camera.h"

namespace frond {

uint32_t packColor(glm::vec3 c) {
    const glm::vec3 q = glm::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f;
    return uint32_t(q.r) | (uint32_t(q.g) << 8) | (uint32_t(q.b) << 16) | (255u << 24);
}

namespace {

uint32_t packRgba(glm::vec4 c) {
    const glm::vec4 q = glm::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f;
    return uint32_t(q.r) | (uint32_t(q.g) << 8) | (uint32_t(q.b) << 16) | (uint32_t(q.a) << 24);
}

PlantVariant createVariant(PlantDef def) {
    PlantVariant v;
    v.mesh = generatePlant(def);
    v.colors.resize(v.mesh.positions.size());
    for (const Part& part : v.mesh.parts)
        for (uint32_t i = part.firstVertex; i < part.firstVertex + part.vertexCount; ++i)
            v.colors[i] = packColor(part.color);
    return v;
}

// The field's places (engine/stage/placement.h), each plant set down by its variant's
// footprint: a model whose geometry lies away from its own origin stands where it is placed.
// A field limited by density, slope or height is laid out on its ground, built here first.
float variantWidth(const PlantVariant& v) {
    const Bounds b = computeBounds(v.mesh.positions);
    return std::max(b.max.x - b.min.x, b.max.z - b.min.z);
}

// field.species as the placement takes them: each species' spacing (its own, or 1.2 times its
// first variant's width, as a field of one plant's), scale range and run of variants.
std::vector<SpeciesPlacing> speciesPlacings(const Stage& s, const FieldDef& field) {
    std::vector<SpeciesPlacing> out(field.species.size());
    for (size_t k = 0; k < out.size(); ++k) {
        const SpeciesDef& def = field.species[k];
        SpeciesPlacing& p = out[k];
        p.weight = def.weight;
        const bool ranged = def.scaleLo > 0.0f;
        p.scaleLo = ranged ? def.scaleLo : 1.0f - field.scaleJitter;
        p.scaleHi = ranged ? def.scaleHi : 1.0f + field.scaleJitter;
        p.variants = 0;
        for (uint32_t v = 0; v < s.variants.size(); ++v) {
            if (s.variants[v].species != k) continue;
            if (p.variants++ == 0) p.firstVariant = v;
        }
        p.spacing = def.spacing > 0.0f ? def.spacing : 1.2f * variantWidth(s.variants[p.firstVariant]);
        p.spacing = std::max(p.spacing, 1e-3f);  // a plant of no width still scatters
    }
    return out;
}

void layOutField(Stage& s, const Scene& scene, float defaultSpacing, float plantWidth) {
    const FieldDef& field = scene.field;
    const float spacing = field.spacing > 0.0f ? field.spacing : defaultSpacing;
    std::vector<glm::vec3> feet;
    for (const PlantVariant& v : s.variants) feet.push_back(meshFootprint(v.mesh));
    FieldPlaces laid = s.species.empty()
                           ? placeFieldOnGround(field, scene.ground, spacing, uint32_t(s.variants.size()), plantWidth)
                           : placeSpecies(field, scene.ground, speciesPlacings(s, field), plantWidth);
    for (const PlantPlace& p : laid.places) s.plants.push_back({p.variant, 0, placementMatrix(p, feet[p.variant])});
    s.ground = std::move(laid.ground);
}

void computeStageBounds(Stage& s) {
    bool first = true;
    for (const PlantInstance& p : s.plants) {
        const Bounds b = computeBounds(s.variants[p.variant].mesh.positions);
        for (int i = 0; i < 8; ++i) {
            const glm::vec3 corner(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y,
                                   i & 4 ? b.max.z : b.min.z);
            const glm::vec3 w = glm::vec3(p.placement * glm::vec4(corner, 1.0f));
            s.bounds.min = first ? w : glm::min(s.bounds.min, w);
            s.bounds.max = first ? w : glm::max(s.bounds.max, w);
            first = false;
        }
    }
}


// The ground under the laid-out field, and each plant's root lowered or raised onto it: the
// placement's origin (the plant's root) moves to the ground's height at its place. The plants
// stand upright (leaning with the slope is for a species to ask; issue 20).
void standOnGround(Stage& s, const GroundDef& def, float plantWidth) {
    if (!def.present) return;
    if (!s.ground.present) {  // a field laid out by its limits stands on the ground it was judged on
        float half = 0.5f * plantWidth;
        for (const PlantInstance& p : s.plants)
            half = std::max({half, std::abs(p.placement[3].x) + 0.5f * plantWidth, std::abs(p.placement[3].z) + 0.5f * plantWidth});
        s.ground = createGround(def, half);
    }
    // The root is the variant's footprint (placement.h), which is the model's origin only when
    // the model is centred on it.
    std::vector<glm::vec4> feet;
    for (const PlantVariant& v : s.variants) feet.push_back(glm::vec4(meshFootprint(v.mesh), 1.0f));
    for (PlantInstance& p : s.plants) {
        const glm::vec3 root(p.placement * feet[p.variant]);
        p.placement[3].y += groundHeight(s.ground, root.x, root.z);
    }
}

// Lays out the field over the variants already in the stage, cuts and tags them.
void finishStage(Stage& s, const Scene& scene, const FieldCheck& check) {
    float width = variantWidth(s.variants[0]);
    const float spacing = 1.2f * width;
    if (!s.species.empty())  // the widest species' plants set the ground's margin
        for (const PlantVariant& v : s.variants) width = std::max(width, variantWidth(v));
    layOutField(s, scene, spacing, width);
    standOnGround(s, scene.ground, width);
    resegmentStage(s, scene.segments, check);  // no motion yet: cannot fail (but may throw)
    computeStageBounds(s);
}

}  // namespace

Stage createStage(const Scene& scene, const FieldCheck& check) {
    if (!scene.field.species.empty()) {
        // A species' file that cannot be read is the user's error, which buildStage (or
        // loadStageModel, then createModelStage) returns; here it can only be a caller that
        // skipped them, a bug in frond, not input.
        Result<StageModel> model = loadStageModel(scene);
        if (!model) throw std::logic_error("createStage: a field of species is built by buildStage, which reports: " + model.error());
        return createModelStage(scene, *model, check);
    }
    Stage s;
    const int variants = fieldVariants(scene.field, false);  // at most field.plants
    for (int v = 0; v < variants; ++v) {
        PlantDef def = scene.plant;
        def.seed = scene.plant.seed + uint32_t(v);
        s.variants.push_back(createVariant(def));
    }
    finishStage(s, scene, check);
    return s;
}

bool isGrammarFile(const std::string& path) {
    return path.size() > 5 && path.compare(path.size() - 5, 5, ".lsys") == 0;
}

int fieldVariants(const FieldDef& field, bool grammar) {
    const int wanted = field.variants > 0 ? field.variants : grammar ? 16 : 8;
    return std::max(1, std::min(wanted, field.plants));
}

int speciesVariants(const FieldDef& field, const SpeciesDef& species) {
    if (!species.model.file.empty() && !isGrammarFile(species.model.file)) return 1;
    FieldDef own = field;
    own.variants = species.variants;
    return fieldVariants(own, !species.model.file.empty());
}

namespace {

// Each variant v of a grammar's field is its own derivation from seed plant.seed + v; the
// variants grow in parallel (each derivation is independent and deterministic in its seed).
Result<StageModel> growStageModel(const Scene& scene) {
    if (!scene.model.parts.empty())
        return Error{scene.model.file + ": model.parts maps glTF node, mesh and material names; a grammar's "
                     "parts come from its turtle (remove model.parts)"};
    Result<lsys::Grammar> grammar = lsys::loadGrammar(scene.model.file);
    if (!grammar) return Error{grammar.error()};
    const int count = fieldVariants(scene.field, true);
    std::vector<std::optional<Result<lsys::GrownPlant>>> grown(static_cast<size_t>(count));
    ThreadPool pool(std::min(unsigned(count), std::max(1u, std::thread::hardware_concurrency())));
    auto grow = [&](size_t first, size_t last) {
        for (size_t v = first; v < last; ++v)
            grown[v].emplace(lsys::growPlant(*grammar, scene.plant.seed + uint32_t(v), scene.segments));
    };
    pool.parallelFor(grown.size(), grow, 1);
    StageModel model;
    model.grammar = true;
    for (std::optional<Result<lsys::GrownPlant>>& g : grown) {
        if (!*g) return Error{g->error()};
        model.variants.push_back(std::make_shared<const ModelMesh>(std::move((*g)->model)));
    }
    return model;
}

PlantVariant modelVariant(std::shared_ptr<const ModelMesh> model) {
    PlantVariant v;
    v.mesh = model->plant;
    v.colors.resize(model->colors.size());
    for (size_t i = 0; i < model->colors.size(); ++i) v.colors[i] = packRgba(model->colors[i]);
    v.model = std::move(model);
    return v;
}

}  // namespace

namespace {

// The scene one species of a field builds its variants from: its model (or none) and plant,
// its variants as the field's, and no species.
Scene speciesScene(const Scene& scene, size_t k) {
    Scene own = scene;
    const SpeciesDef& def = scene.field.species[k];
    own.model = def.model;
    own.plant = def.plant;
    own.field.variants = def.variants;
    own.field.species.clear();
    return own;
}

// The generated plant without its pot and soil (generatePlant adds them last, after the stem
// and leaves): the stem's root ring becomes its footprint, standing in the ground's soil.
void removePot(PlantVariant& v) {
    PlantMesh& m = v.mesh;
    while (!m.parts.empty() && m.parts.back().kind == PartKind::Static &&
           (m.parts.back().name == "pot" || m.parts.back().name == "soil")) {
        const Part& last = m.parts.back();
        m.positions.resize(last.firstVertex);
        m.normals.resize(last.firstVertex);
        v.colors.resize(last.firstVertex);
        m.indices.resize(last.firstIndex);
        m.parts.pop_back();
    }
}

Result<StageModel> loadSpeciesModel(const Scene& scene) {
    StageModel out;
    for (size_t k = 0; k < scene.field.species.size(); ++k) {
        const SpeciesDef& def = scene.field.species[k];
        const int count = speciesVariants(scene.field, def);
        if (def.model.file.empty()) {
            out.variants.insert(out.variants.end(), size_t(count), nullptr);
            out.species.insert(out.species.end(), size_t(count), uint32_t(k));
            continue;
        }
        Result<StageModel> model = loadStageModel(speciesScene(scene, k));
        if (!model)
            return Error{"field.species[" + std::to_string(k) + "].model.file: " + model.error()};
        out.variants.insert(out.variants.end(), model->variants.begin(), model->variants.end());
        out.species.insert(out.species.end(), model->variants.size(), uint32_t(k));
    }
    return out;
}

std::string speciesName(const SpeciesDef& def) {
    if (def.model.file.empty()) return "generated";
    const size_t slash = def.model.file.find_last_of("/\\");
    return slash == std::string::npos ? def.model.file : def.model.file.substr(slash + 1);
}

// A field of species: each variant from its model, or generated from its species' plant (seed
// plant.seed + its index within the species), potted or not as the species says.
Stage createSpeciesStage(const Scene& scene, const StageModel& model, const FieldCheck& check) {
    Stage s;
    for (const SpeciesDef& def : scene.field.species) s.species.push_back(speciesName(def));
    std::vector<uint32_t> within(scene.field.species.size(), 0);
    for (size_t v = 0; v < model.variants.size(); ++v) {
        const uint32_t k = model.species[v];
        const SpeciesDef& def = scene.field.species[k];
        if (model.variants[v]) {
            s.variants.push_back(modelVariant(model.variants[v]));
        } else {
            PlantDef plant = def.plant;
            plant.seed = def.plant.seed + within[k];
            s.variants.push_back(createVariant(plant));
            if (!def.pot) removePot(s.variants.back());
        }
        s.variants.back().species = k;
        ++within[k];
    }
    finishStage(s, scene, check);
    return s;
}

}  // namespace

Result<StageModel> loadStageModel(const Scene& scene) {
    if (!scene.field.species.empty()) return loadSpeciesModel(scene);
    if (isGrammarFile(scene.model.file)) return growStageModel(scene);
    ModelOptions options = defaultModelOptions();
    for (const auto& [name, kind] : scene.model.parts) options.partKinds[name] = kind;
    Result<ModelMesh> model = loadModel(scene.model.file, options);
    if (!model) return Error{model.error()};
    StageModel out;
    out.variants.push_back(std::make_shared<const ModelMesh>(std::move(*model)));
    return out;
}

Stage createModelStage(const Scene& scene, const StageModel& model, const FieldCheck& check) {
    if (!scene.field.species.empty()) return createSpeciesStage(scene, model, check);
    Stage s;
    const size_t count = std::min(model.variants.size(), size_t(std::max(scene.field.plants, 1)));
    for (size_t v = 0; v < count; ++v) s.variants.push_back(modelVariant(model.variants[v]));
    finishStage(s, scene, check);
    return s;
}

Stage createModelStage(const Scene& scene, std::shared_ptr<const ModelMesh> model, const FieldCheck& check) {
    StageModel one;
    one.variants.push_back(std::move(model));
    return createModelStage(scene, one, check);
}

StageModel stageModelOf(const Stage& stage) {
    StageModel out;
    if (!stage.species.empty()) {  // a generated species' variants as null: generated again
        for (const PlantVariant& v : stage.variants) {
            out.variants.push_back(v.model);
            out.species.push_back(v.species);
        }
        return out;
    }
    for (const PlantVariant& v : stage.variants) {
        if (!v.model) return {};
        out.variants.push_back(v.model);
    }
    return out;
}

Result<Stage> buildStage(const Scene& scene, const FieldCheck& check) {
    if (scene.model.file.empty() && scene.field.species.empty()) return createStage(scene, check);
    Result<StageModel> model = loadStageModel(scene);
    if (!model) return Error{model.error()};
    return createModelStage(scene, *model, check);
}

namespace {
Status createSims(Stage& s);
}  // namespace

namespace {

// Host bytes a segment of the field takes once its motion runs: the stage's arrays (local,
// matrices, worldRotation, posedOrigin: 92), a SimState's per-segment vectors (about 184:
// measured 180 a segment on --sim scalar) and a batch's lanes (19 state and 7 scratch floats);
// and a plant's own (its SimState's vectors and fixed fields, placement, wind, forces). The
// estimate assumes the motion runs, as it does unless a test pose is asked for.
constexpr uint64_t kFieldBytesPerSegment =
    2 * sizeof(glm::quat) + sizeof(SegmentMatrix) + sizeof(glm::vec3) + 184 + 26 * sizeof(float);
constexpr uint64_t kFieldBytesPerPlant = 4096;

// Refuses (OutOfMemory) a field whose segments would not fit in memory, or not in the 32-bit
// segment index that every path and shader uses, or that `check` refuses, before any of it is
// allocated.
void requireFieldMemory(const Stage& s, int segments, const FieldCheck& check) {
    uint64_t total = 0;
    for (const PlantInstance& p : s.plants) total += s.variants[p.variant].skeleton.segments.size();
    const uint64_t plants = s.plants.size();
    const std::string what = std::to_string(plants) + " plants of " +
                             std::to_string(plants ? total / plants : 0) + " segments (" +
                             std::to_string(segments) + " per stem or leaf: --plants, --segments, or the "
                             "scene's field.plants, segments)";
    if (total > std::numeric_limits<uint32_t>::max())
        throw OutOfMemory(what + " are " + std::to_string(total) + " segments, more than the 2^32 a field can index");
    requireMemory(total * kFieldBytesPerSegment + plants * kFieldBytesPerPlant, what);
    if (check) check(plants, total);
}

}  // namespace

Status resegmentStage(Stage& s, int segments, const FieldCheck& check) {
    for (PlantVariant& v : s.variants) {
        v.skeleton = segmentPlant(v.mesh, segments);
        tagVertices(v.mesh, v.skeleton, v.tags);
        v.reach = poseReach(v.skeleton, v.mesh.positions, v.tags);
    }
    requireFieldMemory(s, segments, check);
    uint32_t base = 0;
    for (PlantInstance& p : s.plants) {
        p.segmentBase = base;
        base += uint32_t(s.variants[p.variant].skeleton.segments.size());
    }
    s.local.assign(base, glm::quat(1, 0, 0, 0));
    s.matrices.resize(base);
    s.worldRotation.resize(base);
    s.posedOrigin.resize(base);
    // A running motion model restarts from the new skeletons' rest shapes, keeping its time,
    // wind and definitions (the viewer re-tags live).
    if (s.motion.active) {
        if (Status ok = createSims(s); !ok) {
            s.motion.active = false;
            s.motion.sims.clear();
            s.motion.error = "motion stopped on re-cutting to " + std::to_string(segments) +
                             " segments: " + ok.error();
            updateMatrices(s);
            return Error{s.motion.error};
        }
    }
    updateMatrices(s);
    return {};
}

void poseStage(Stage& s, const PoseDef& pose, double t) {
    float degrees = 0.0f;
    switch (pose.kind) {
    case PoseKind::Sim:  // the motion model poses the stage itself: see advanceStage
    case PoseKind::Rest: break;
    case PoseKind::Bend: degrees = pose.bendDegrees; break;
    case PoseKind::Sway:
        degrees = pose.bendDegrees *
                  float(std::sin(2.0 * std::numbers::pi * t / double(pose.swayPeriod)));
        break;
    }
    for (const PlantInstance& p : s.plants) {
        const Skeleton& skeleton = s.variants[p.variant].skeleton;
        bendPose(skeleton, glm::radians(degrees),
                 std::span(s.local).subspan(p.segmentBase, skeleton.segments.size()));
    }
    updateMatrices(s);
}

namespace {

void updatePlantMatrices(Stage& s, size_t first, size_t last, std::span<SegmentMatrix> out) {
    for (size_t i = first; i < last; ++i) {
        const PlantInstance& p = s.plants[i];
        const Skeleton& skeleton = s.variants[p.variant].skeleton;
        const size_t n = skeleton.segments.size();
        const std::span<const glm::quat> local =
            s.motion.active ? std::span<const glm::quat>(s.motion.sims[i].local)
                            : std::span<const glm::quat>(s.local).subspan(p.segmentBase, n);
        computeSegmentMatrices(skeleton, local, p.placement, out.subspan(p.segmentBase, n),
                               std::span(s.worldRotation).subspan(p.segmentBase, n),
                               std::span(s.posedOrigin).subspan(p.segmentBase, n));
    }
}

bool batched(const Stage& s) { return s.motion.active && s.motion.path == SimPath::Batched; }

// Batch b's matrices straight from the frames its last step left.
void writeBatchMatrices(Stage& s, PlantBatch& b, std::span<SegmentMatrix> out) {
    float* lanes[kBatchLanes];
    for (uint32_t l = 0; l < b.sim.lanes; ++l) lanes[l] = &out[s.plants[b.plants[l]].segmentBase].rows[0].x;
    batchMatrices(b.sim, std::span<float* const>(lanes, b.sim.lanes));
}

}  // namespace

void updateMatrices(Stage& s, ThreadPool* pool, std::span<SegmentMatrix> target) {
    const std::span<SegmentMatrix> out = target.empty() ? std::span<SegmentMatrix>(s.matrices) : target;
    if (batched(s)) {
        auto work = [&](size_t first, size_t last) {
            for (size_t b = first; b < last; ++b) writeBatchMatrices(s, s.motion.batches[b], out);
        };
        if (pool) pool->parallelFor(s.motion.batches.size(), work, 1);
        else work(0, s.motion.batches.size());
        return;
    }
    auto work = [&](size_t first, size_t last) { updatePlantMatrices(s, first, last, out); };
    if (pool) pool->parallelFor(s.plants.size(), work);
    else work(0, s.plants.size());
}

namespace {

// The gust front's delay for each plant: its distance along the wind's horizontal direction
// from the most upwind plant, over the front's speed (a wind field's: its changes travel with
// its turbulence). A plant is where its footprint stands (placement.h), which is its model's
// origin only when the model is centred on it; the field is sampled there too.
void computeDelays(Stage& s) {
    StageMotion& m = s.motion;
    const glm::vec2 dir = windDirection(m.windDef.vector);
    m.fieldLaw = windFieldLaw(m.field, m.windDef.vector);
    m.delay.assign(s.plants.size(), 0.0f);
    m.place.assign(s.plants.size(), glm::vec2(0.0f));
    std::vector<glm::vec4> feet;
    for (const PlantVariant& v : s.variants) feet.push_back(glm::vec4(meshFootprint(v.mesh), 1.0f));
    for (size_t i = 0; i < s.plants.size(); ++i) {
        const glm::vec3 at(s.plants[i].placement * feet[s.plants[i].variant]);
        m.place[i] = glm::vec2(at.x, at.z);
    }
    if (s.plants.size() < 2) return;  // a single plant feels the mean wind as given
    const float speed = m.field.present ? m.field.speed : m.gust.speed;
    float nearest = 0.0f;
    for (size_t i = 0; i < s.plants.size(); ++i) {
        m.delay[i] = glm::dot(m.place[i], dir) / speed;
        nearest = i == 0 ? m.delay[i] : std::min(nearest, m.delay[i]);
    }
    for (float& d : m.delay) d -= nearest;
}

}  // namespace

namespace {

// The batches of the Batched path from the plants' states as they are: the plants of each
// variant in order, kBatchLanes to a batch, the last partly filled.
void buildBatches(Stage& s) {
    StageMotion& m = s.motion;
    m.batches.clear();
    m.simsBehind = false;
    for (size_t v = 0; v < s.variants.size(); ++v) {
        std::shared_ptr<const BatchVariant> variant;
        PlantBatch* open = nullptr;
        for (size_t i = 0; i < s.plants.size(); ++i) {
            if (s.plants[i].variant != v) continue;
            if (!variant) variant = std::make_shared<const BatchVariant>(createBatchVariant(m.sims[i], &s.variants[v].skeleton));
            if (!open || open->sim.lanes == kBatchLanes) {
                m.batches.push_back(PlantBatch{createBatch(variant, m.sims[i], 1), {}});
                open = &m.batches.back();
                open->sim.lanes = 0;
            }
            const uint32_t lane = open->sim.lanes++;
            open->plants[lane] = uint32_t(i);
            loadLane(open->sim, lane, m.sims[i]);
            setLanePlacement(open->sim, lane, s.plants[i].placement);
        }
    }
}

// The forces of motion.forces.def over every plant as placed (createForces; `always`: even
// when there are none yet).
Forces stageForces(Stage& s, bool always) {
    std::vector<glm::mat4> placements;
    std::vector<const Skeleton*> skeletons;  // each segment's capsule radius and part
    for (const PlantInstance& p : s.plants) {
        placements.push_back(p.placement);
        skeletons.push_back(&s.variants[p.variant].skeleton);
    }
    return createForces(s.motion.forces.def, s.motion.sims, placements, s.motion.def, always, skeletons);
}

// One state per plant from the skeletons as they are now: each plant's drooped rest shape,
// posed at rest. m.def must be valid.
Status createSims(Stage& s) {
    StageMotion& m = s.motion;
    std::vector<SimState> perVariant;
    for (const PlantVariant& v : s.variants) {
        Result<SimState> sim = createSim(v.skeleton, v.mesh.parts, m.def);
        if (!sim) return Error{sim.error()};
        perVariant.push_back(std::move(*sim));
    }
    m.sims.clear();
    m.toModel.clear();
    m.batches.clear();
    m.simsBehind = false;
    m.refusedAt.assign(s.plants.size(), -1.0);
    for (const PlantInstance& p : s.plants) {
        m.sims.push_back(perVariant[p.variant]);
        setFlutterClock(m.sims.back(), uint32_t(m.sims.size() - 1));  // clones do not flutter in step
        // Placement is a turn R about +Y times a uniform scale s: world directions reach the
        // model frame through R^T = transpose(s R) / s.
        const glm::mat3 linear(p.placement);
        m.toModel.push_back(glm::transpose(linear) / glm::length(linear[0]));
    }
    m.forces = stageForces(s, false);
    if (m.path == SimPath::Batched) buildBatches(s);
    return {};
}

}  // namespace

Status startMotion(Stage& s, const Scene& scene) {
    if (Status valid = validateSimDef(scene.motion); !valid) return valid;
    if (Status valid = validateWindDef(scene.wind); !valid) return valid;
    if (Status valid = validateForcesDef(scene.forces); !valid) return valid;
    StageMotion& m = s.motion;
    m = StageMotion();
    m.def = scene.motion;
    m.forces.def = scene.forces;
    m.path = scene.sim;
    m.gust = scene.gust;
    m.field = scene.windField;
    // A lone plant feels the mean wind as given, as under the gust front, so that it moves
    // exactly as `frond trace` traces it (traceSim knows no place).
    m.field.present = m.field.present && s.plants.size() > 1;
    if (Status ok = createSims(s); !ok) return ok;
    m.active = true;
    setStageWind(s, scene.wind);
    updateMatrices(s);
    return {};
}

void setStageWind(Stage& s, const WindDef& def) {
    StageMotion& m = s.motion;
    m.windDef = def;
    computeDelays(s);
    // Each plant's wind starts now, at its own delay, so a change mid-run neither replays the
    // random walk since t = 0 nor jumps.
    m.winds.clear();
    for (size_t i = 0; i < s.plants.size(); ++i)
        m.winds.push_back(createWindAt(def, std::max(0.0, m.time - double(m.delay[i]))));
    m.reference = createWindAt(def, m.time);
}

namespace {

// Plant i's own time at the start of step `step`: the one clock less its gust delay.
double plantTime(const Stage& s, size_t i, int64_t step) {
    return std::max(0.0, stepStartTime(step, s.motion.def.dt) - double(s.motion.delay[i]));
}

// Plant i's wind in the part of step `step` from `share` of it (0: its start) before a wind
// field (world): its own wind at its delay, zero once its cut acts (stepWind), scaled by the
// gust front when there is no field.
glm::vec3 meanWind(Stage& s, size_t i, int64_t step, float share = 0.0f) {
    StageMotion& m = s.motion;
    const double local = plantTime(s, i, step);
    glm::vec3 wind = stepWind(m.winds[i], local, m.def.dt, share);
    if (!m.field.present && s.plants.size() > 1 && m.gust.strength > 0.0f)
        wind *= 1.0f + m.gust.strength * float(std::sin(2.0 * std::numbers::pi * local / double(m.gust.period)));
    return wind;
}

}  // namespace

glm::vec3 plantWind(Stage& s, size_t i, int64_t step, float share) {
    StageMotion& m = s.motion;
    glm::vec3 wind = meanWind(s, i, step, share);
    if (m.field.present)  // the field scrolls on the one clock; the mean arrives at its delay
        wind = sampleWindField(m.fieldLaw, m.place[i], windFieldScroll(m.field, stepStartTime(step, m.def.dt)), wind);
    return m.toModel[i] * wind;
}

float plantStepShare(Stage& s, size_t i, int64_t step) {
    StageMotion& m = s.motion;
    return std::min(cutShare(m.winds[i], plantTime(s, i, step), m.def.dt),
                    pushShare(m.forces, i, stepStartTime(step, m.def.dt), m.def.dt));
}

namespace {

// Steps plants [first, last) by `steps` fixed steps, the first being step `firstStep` of the
// one clock (sim.h). Plants are independent, so any split across threads gives the same result.
// A refused step stops that plant's stepping and is recorded in m.refusedAt[i] (its wind's time).
void stepPlants(Stage& s, size_t first, size_t last, int steps, int64_t firstStep) {
    StageMotion& m = s.motion;
    for (size_t i = first; i < last; ++i) {
        for (int k = 0; k < steps; ++k) {
            SimState& st = m.sims[i];
            if (!stepPlantInParts(s, i, firstStep + k, [&](glm::vec3 wi, float h) { return stepSim(st, wi, h); })) {
                m.refusedAt[i] = plantTime(s, i, firstStep + k);
                break;
            }
            m.sims[i].time = stepStartTime(firstStep + k + 1, m.def.dt);
            resolveColliders(m.forces, i, m.sims[i], m.sims[i].time, m.def.dt);
        }
    }
}

// Batch b by `steps` steps from `firstStep`, then (when `out` is not empty) its matrices, in
// one pass while its state is in cache. A refused step stops the batch, recorded as stepPlants.
void stepBatchPlants(Stage& s, PlantBatch& b, int steps, int64_t firstStep, std::span<SegmentMatrix> out) {
    StageMotion& m = s.motion;
    glm::vec3 winds[kBatchLanes];
    float shares[kBatchLanes];
    for (int k = 0; k < steps; ++k) {
        const int64_t step = firstStep + k;
        bool split = false;
        for (uint32_t l = 0; l < b.sim.lanes; ++l) {
            winds[l] = plantWind(s, b.plants[l], step);
            shares[l] = plantStepShare(s, b.plants[l], step);
            split = split || shares[l] < 1.0f;
        }
        // Forces reach a lane through its plant's SimState, which carries their arrays (the rest
        // of it lags the lane on this path; applyForces reads the pose only when drops fall,
        // which are caught by the leaves where they are: the lane goes out first).
        if (m.forces.active) {
            for (uint32_t l = 0; l < b.sim.lanes; ++l) {
                if (rainFalls(m.forces, b.plants[l], step, m.def.dt)) storeLane(b.sim, l, m.sims[b.plants[l]]);
                applyForces(m.forces, b.plants[l], m.sims[b.plants[l]], step, m.def.dt, shares[l]);
                loadLaneForces(b.sim, l, m.sims[b.plants[l]]);
            }
        }
        // A lane whose step holds an event goes out to its plant's state, is stepped there in
        // the step's two parts (stepInParts, the one-lane kernel: the same law), and comes back
        // over what the batch made of it, so the batched kernel itself steps whole steps alone.
        for (uint32_t l = 0; split && l < b.sim.lanes; ++l) {
            if (!(shares[l] < 1.0f)) continue;
            const size_t i = b.plants[l];
            SimState& st = m.sims[i];
            storeLane(b.sim, l, st);
            const double end = b.sim.time[l] + double(m.def.dt);  // as stepBatch advances the lane
            const glm::vec3 after = plantWind(s, i, step, shares[l]);
            if (!stepInParts(m.forces, i, st, m.def.dt, shares[l], winds[l], after,
                             [&](glm::vec3 wi, float h) { return stepSim(st, wi, h); }))
                shares[l] = 1.0f;  // refused: stepBatch refuses the same wind below
            st.time = end;
        }
        const int refused = stepBatch(b.sim, std::span<const glm::vec3>(winds, b.sim.lanes), m.def.dt);
        if (refused >= 0) {
            const uint32_t i = b.plants[refused];
            m.refusedAt[i] = plantTime(s, i, step);
            break;
        }
        for (uint32_t l = 0; split && l < b.sim.lanes; ++l)
            if (shares[l] < 1.0f) loadLane(b.sim, l, m.sims[b.plants[l]]);
        // A collider works on a plant's current frames: a lane it reaches goes out to the
        // plant's state and, if a segment was turned, back.
        const double end = stepStartTime(firstStep + k + 1, m.def.dt);
        for (uint32_t l = 0; m.forces.active && l < b.sim.lanes; ++l) {
            if (!collidersNear(m.forces, b.plants[l], end, m.def.dt)) continue;
            SimState& st = m.sims[b.plants[l]];
            storeLane(b.sim, l, st);
            if (resolveColliders(m.forces, b.plants[l], st, end, m.def.dt)) loadLane(b.sim, l, st);
        }
    }
    if (!out.empty()) writeBatchMatrices(s, b, out);
}

// Every plant by `steps` steps; on the Batched path each batch's matrices into `out` as well
// (none when empty).
Status stepAll(Stage& s, int steps, ThreadPool* pool, std::span<SegmentMatrix> out) {
    StageMotion& m = s.motion;
    const int64_t firstStep = m.steps;
    if (m.path == SimPath::Batched) {
        auto work = [&](size_t first, size_t last) {
            for (size_t b = first; b < last; ++b) stepBatchPlants(s, m.batches[b], steps, firstStep, out);
        };
        if (pool) pool->parallelFor(m.batches.size(), work, 1);
        else work(0, m.batches.size());
        m.simsBehind = m.simsBehind || steps > 0;
    } else {
        auto work = [&](size_t first, size_t last) { stepPlants(s, first, last, steps, firstStep); };
        if (pool) pool->parallelFor(s.plants.size(), work);
        else work(0, s.plants.size());
    }
    advanceClock(s, steps);
    for (size_t i = 0; i < m.refusedAt.size(); ++i) {
        if (m.refusedAt[i] < 0.0) continue;
        refuseWind(s, i, m.refusedAt[i]);
        return Error{m.error};
    }
    return {};
}

}  // namespace

Status stepStage(Stage& s) { return stepAll(s, 1, nullptr, {}); }

int takeFixedSteps(Stage& s, double frameSeconds, int maxSteps) {
    StageMotion& m = s.motion;
    m.accumulator += frameSeconds;
    const double dt = double(m.def.dt);
    const int steps = int(std::min(double(maxSteps), std::floor(m.accumulator / dt)));
    m.accumulator -= dt * steps;
    if (steps == maxSteps) m.accumulator = 0.0;  // a stall must not spiral
    return steps;
}

void advanceClock(Stage& s, int steps) {
    StageMotion& m = s.motion;
    m.steps += steps;
    m.time = stepStartTime(m.steps, m.def.dt);
    m.wind = sampleWind(m.reference, m.time);
}

Result<int> advanceStage(Stage& s, double frameSeconds, int maxSteps, ThreadPool* pool,
                         std::span<SegmentMatrix> target) {
    if (!s.motion.active) return 0;
    const int steps = takeFixedSteps(s, frameSeconds, maxSteps);
    const std::span<SegmentMatrix> out = target.empty() ? std::span<SegmentMatrix>(s.matrices) : target;
    Status ok;
    if (batched(s)) {
        ok = stepAll(s, steps, pool, out);  // the matrices too, even after no step: `out` may be
                                           // a frame slot's buffer that was not written yet
        if (!ok) updateMatrices(s, pool, out);
    } else {
        if (steps > 0) ok = stepAll(s, steps, pool, {});
        updateMatrices(s, pool, out);
    }
    if (!ok) return Error{ok.error()};
    return steps;
}

void syncPlantStates(Stage& s) {
    StageMotion& m = s.motion;
    if (!m.simsBehind) return;
    for (const PlantBatch& b : m.batches) {
        for (uint32_t l = 0; l < b.sim.lanes; ++l) {
            SimState& sim = m.sims[b.plants[l]];
            storeLane(b.sim, l, sim);
            sim.time = m.time;
        }
    }
    m.simsBehind = false;
}

bool writePlantWinds(Stage& s, int steps, std::span<glm::vec4> out) {
    StageMotion& m = s.motion;
    for (size_t i = 0; i < s.plants.size(); ++i) {
        for (int k = 0; k < steps; ++k) {
            const glm::vec3 w = m.toModel[i] * meanWind(s, i, m.steps + k);  // the device adds the field
            if (!(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z))) {
                refuseWind(s, i, plantTime(s, i, m.steps + k));
                return false;
            }
            out[i * size_t(steps) + size_t(k)] = glm::vec4(w, 0.0f);
        }
    }
    return true;
}

void writePlantForces(Stage& s, int steps, std::span<gpu::SimStep> out, std::span<ForceRecord> records) {
    StageMotion& m = s.motion;
    // Where each plant's step holding an event splits (plantStepShare), and whether its wind is
    // cut from there on, as stepPlants steps it (none on a stage whose caller writes the winds
    // itself and has no winds of its own, as the device law tests' one-plant stages).
    for (size_t i = 0; i < s.plants.size() && m.winds.size() == s.plants.size(); ++i) {
        for (int k = 0; k < steps; ++k) {
            gpu::SimStep& st = out[i * size_t(steps) + size_t(k)];
            const float share = plantStepShare(s, i, m.steps + k);
            const double cut = m.winds[i].def.cutAt;
            st.split = share < 1.0f ? share : 0.0f;
            st.cutAfterSplit = share < 1.0f && cut >= 0.0 && actsFrom(plantTime(s, i, m.steps + k), m.def.dt, share, cut, INFINITY);
        }
    }
    if (!m.forces.active) return;
    size_t used = 0;
    for (int k = 0; k < steps; ++k) {  // the pulse tables, one a step for every plant
        const uint32_t n = pulseRecords(m.forces, m.steps + k, m.def.dt, records.subspan(used));
        for (size_t i = 0; i < s.plants.size(); ++i) {
            out[i * size_t(steps) + size_t(k)].firstPulse = uint32_t(used);
            out[i * size_t(steps) + size_t(k)].pulseCount = n;
        }
        used += n;
    }
    for (size_t i = 0; i < s.plants.size(); ++i) {
        for (int k = 0; k < steps; ++k) {
            const std::span<ForceRecord> open = records.subspan(used);
            const float share = out[i * size_t(steps) + size_t(k)].split;
            uint32_t n = deviceForceRecords(m.forces, i, m.steps + k, m.def.dt, open, share > 0.0f ? share : 1.0f);
            n += sphereRecords(m.forces, i, stepStartTime(m.steps + k + 1, m.def.dt), m.def.dt, open.subspan(n));
            out[i * size_t(steps) + size_t(k)].firstRecord = uint32_t(used);
            out[i * size_t(steps) + size_t(k)].recordCount = n;
            used += n;
        }
    }
}

Forces* liveForces(Stage& s) {
    StageMotion& m = s.motion;
    if (!m.active || m.path == SimPath::Compute) return nullptr;
    if (!m.forces.active) m.forces = stageForces(s, true);
    return &m.forces;
}

void refuseWind(Stage& s, size_t plant, double at) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer,
                  "motion stopped: plant %zu's wind at t = %.4g s is not finite in its model "
                  "frame (wind.vector and gust.strength too large?)",
                  plant, at);
    s.motion.error = buffer;
    s.motion.active = false;
}

void setStagePath(Stage& s, SimPath path) {
    StageMotion& m = s.motion;
    if (m.path == path) return;
    syncPlantStates(s);
    m.batches.clear();
    m.path = path;
    if (m.active && path == SimPath::Batched) buildBatches(s);
}

void stopMotion(Stage& s) {
    s.motion.active = false;
    s.motion.sims.clear();
    s.motion.batches.clear();
    s.motion.simsBehind = false;
}

ModeCounts stageModes(const Stage& s) {
    ModeCounts total;
    if (s.motion.path == SimPath::Batched && !s.motion.batches.empty()) {
        for (const PlantBatch& b : s.motion.batches) {
            const ModeCounts c = countBatchModes(b.sim);
            total.restoring += c.restoring;
            total.oscillating += c.oscillating;
        }
        return total;
    }
    for (const SimState& sim : s.motion.sims) {
        const ModeCounts c = countModes(sim);
        total.restoring += c.restoring;
        total.oscillating += c.oscillating;
    }
    return total;
}

size_t stageVertexCount(const Stage& s) {
    size_t n = 0;
    for (const PlantInstance& p : s.plants) n += s.variants[p.variant].mesh.positions.size();
    return n;
}

Camera stageCamera(const Stage& s, const Scene& scene) {
    Camera c = frameBounds(s.bounds, scene.camera, float(scene.render.width) / float(scene.render.height));
    c.farPlane = std::max(c.farPlane, groundReach(s, c.distance));
    return c;
}

float groundReach(const Stage& s, float distance) {
    if (!s.ground.present) return 0.0f;
    return distance + (kSkirtReach + 0.5f) * s.ground.size * std::numbers::sqrt2_v<float>;  // to a far corner
}

glm::mat4 stageViewProjection(const Stage& s, const Scene& scene) {
    return viewProjection(stageCamera(s, scene), float(scene.render.width) / float(scene.render.height));
}

}  // namespace frond
