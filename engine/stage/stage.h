// What is drawn: a field of one or more plants. Plants share a few mesh variants (each a
// generated plant with its own leaf arrangement, or the one plant of a glTF model, with its
// skeleton and vertex tags); each plant has
// its placement and its own run of segments in one array of all plants' poses and matrices.
// No Vulkan: engine/gpu reads these arrays (engine/gpu/stage_geometry.h) and uploads them.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/base/thread_pool.h"
#include "engine/plant/plant.h"
#include "engine/scene/scene.h"
#include "engine/stage/ground.h"
#include "engine/stage/wind_field.h"
#include "engine/sim/batch.h"
#include "engine/sim/sim.h"
#include "engine/sim/wind.h"
#include "engine/camera/camera.h"
#include "engine/skin/skin.h"
#include "shaders/shared.h"

namespace frond {

struct ModelMesh;

struct PlantVariant {
    PlantMesh mesh;
    std::shared_ptr<const ModelMesh> model;  // set when the plant came from a glTF file
    Skeleton skeleton;
    std::vector<uint32_t> tags;    // per vertex: segment within the plant
    std::vector<uint32_t> colors;  // per vertex: packed RGBA8, linear
    float reach = 0.0f;            // poseReach: model-space radius about the anchor that holds
                                   // the mesh in every pose (the culling sphere of issue 11)
    uint32_t species = 0;          // of field.species (Stage::species); 0 without
};

struct PlantInstance {
    uint32_t variant = 0;
    uint32_t segmentBase = 0;      // first of this plant's segments in Stage::local/matrices
    glm::mat4 placement{1.0f};     // model to world: position, turn about +Y, uniform scale
};

// Up to kBatchLanes plants of one variant stepped together (SimPath::Batched).
struct PlantBatch {
    SimBatch sim;
    uint32_t plants[kBatchLanes] = {};  // the stage's plant in each lane in use
};

// The motion model running over every plant of the field (engine/sim), at a fixed timestep
// against frame time. Each plant has its own state; the wind reaches each plant in its own
// model frame (its placement's turn undone), shaped by the gust front (GustDef) when the
// field has more than one plant.
struct StageMotion {
    bool active = false;
    SimPath path = SimPath::Batched;  // how the CPU steps (Compute: engine/gpu steps, the stage
                                      // keeps the clock and the winds)
    SimDef def;
    WindDef windDef;
    GustDef gust;
    WindFieldDef field;               // wind.field: when present it replaces the gust front
    WindFieldLaw fieldLaw;            // field's constants for the mean wind's direction
    std::vector<SimState> sims;       // per plant; on the Batched path only after syncPlantStates
    std::vector<PlantBatch> batches;  // Batched: where every plant's state lives, the plants of
                                      // each variant in order, kBatchLanes to a batch
    bool simsBehind = false;          // Batched: `sims` lag the batches
    std::vector<Wind> winds;          // per plant: one wind, each sampled at its own delay
    Wind reference;                   // the same wind, undelayed: what the user set
    std::vector<float> delay;         // per plant, s: when the gust front (or the field's
                                      // scroll) brings the mean wind to it
    std::vector<glm::vec2> place;     // per plant: its footprint's world x, z (the field's sample)
    std::vector<glm::mat3> toModel;   // per plant: world directions into its model frame
    int64_t steps = 0;                // fixed steps taken; time = stepStartTime(steps, def.dt)
    double time = 0.0, accumulator = 0.0;
    glm::vec3 wind{0.0f};             // the wind as given (before gusts) at `time`: the next
                                      // step's wind (the one clock of sim.h)
    Forces forces;                    // pushes, colliders, rain (engine/sim/forces.h); per plant
                                      // its max penetration and drops landed
    std::vector<double> refusedAt;    // per plant: the time of a step stepSim refused, or -1
    std::string error;                // why the motion stopped (a step was refused); empty if not
};

struct Stage {
    std::vector<PlantVariant> variants;
    std::vector<PlantInstance> plants;
    std::vector<glm::quat> local;          // per segment of every plant: the pose
    std::vector<SegmentMatrix> matrices;   // per segment of every plant: the last computed here
                                           // (a frame loop that has advanceStage write into a
                                           // device buffer leaves these as they were)
    std::vector<glm::quat> worldRotation;  // per segment: D_s of skin.h, from the last matrices
    std::vector<glm::vec3> posedOrigin;    // per segment: p_s of skin.h, likewise
    Bounds bounds;                         // world-space bounds of the field at rest
    Ground ground;                         // scene.ground's heightfield (present false: none);
                                           // each plant's root stands on it
    std::vector<std::string> species;      // field.species' names (a model's file name, or
                                           // "generated"), each species' variants in turn in
                                           // `variants`; empty: a field of one plant
    StageMotion motion;
};

// Called once a field's plants and segments are known, before its arrays are allocated, by a
// caller that knows limits beyond the host's memory (a device's: gpu::requireFieldOnDevice);
// it throws OutOfMemory to refuse the field. Empty: the host's memory alone is checked.
using FieldCheck = std::function<void(uint64_t plants, uint64_t segments)>;

// Lays out scene.field.plants generated plants; deterministic in scene.plant.seed and
// scene.field.seed. Ignores scene.model. A field whose poses and motion would not fit in the
// memory left (engine/base/memory.h), or that `check` refuses, throws OutOfMemory before its
// arrays are allocated; so do buildStage, createModelStage and resegmentStage. A field of
// species (scene.field.species) is built as buildStage builds it, but its files are read here
// unchecked: a caller with a scene from a user goes through buildStage (or loadStageModel and
// createModelStage), which return a file that cannot be read as an Error; one that reaches
// createStage is a bug of the caller's (std::logic_error).
Stage createStage(const Scene& scene, const FieldCheck& check = {});

// The stage of a scene: its model file's plant when scene.model.file is set (every plant of the
// field an instance of it), else generated plants as createStage. A model that cannot be read
// is an Error naming the file and what is wrong.
Result<Stage> buildStage(const Scene& scene, const FieldCheck& check = {});

// The plants of scene.model.file: a glTF model's one mesh (scene.model.parts applied), or a
// grammar's (.lsys, engine/lsys) plants, one per variant of the field, each derived from its own
// seed scene.plant.seed + v. Empty: the generated plant.
// A field of species (scene.field.species): every species' variants in turn, a generated
// species' as null (the stage generates them), and each variant's species.
struct StageModel {
    std::vector<std::shared_ptr<const ModelMesh>> variants;
    std::vector<uint32_t> species;  // per variant, for a field of species; empty otherwise
    bool grammar = false;  // grown from a .lsys file
    explicit operator bool() const { return !variants.empty(); }
};

// True for a path that names a grammar file (.lsys), which the stage grows instead of reading
// as glTF.
bool isGrammarFile(const std::string& path);

// Distinct plants a field of `plants` draws from: field.variants, or when it is 0 (auto) 8
// generated plants or 16 grammar plants; at most `plants`; 1 for a glTF model.
int fieldVariants(const FieldDef& field, bool grammar);
// A species' variants: its own `variants` as fieldVariants reads field.variants (8 generated,
// 16 grammar, 1 glTF when 0), at most field.plants.
int speciesVariants(const FieldDef& field, const SpeciesDef& species);

// The model of scene.model.file as buildStage reads it, for callers that build several stages
// of one model (frond bench): a grammar grows fieldVariants(scene.field, true) plants (in
// parallel). An Error names the file and what is wrong.
Result<StageModel> loadStageModel(const Scene& scene);
// A stage whose plants are instances of `model`'s variants (as many as it has, at most
// scene.field.plants), laid out as scene.field says.
Stage createModelStage(const Scene& scene, const StageModel& model, const FieldCheck& check = {});
Stage createModelStage(const Scene& scene, std::shared_ptr<const ModelMesh> model, const FieldCheck& check = {});
// The models a stage was built from (its variants' ModelMesh), to build it again.
StageModel stageModelOf(const Stage& stage);

// Re-cuts every variant into `segments` per part and re-tags every vertex; meshes untouched.
// A running motion model restarts on the new skeletons; when it cannot (createSim refuses
// them), the motion stops and the Error says why.
Status resegmentStage(Stage& stage, int segments, const FieldCheck& check = {});

// A deterministic test pose at time t seconds (see PoseDef), then the matrices from it.
void poseStage(Stage& stage, const PoseDef& pose, double t);
// Matrices of every plant from the motion model's frames when it runs, else Stage::local, into
// `target` (one per segment of every plant, as Stage::matrices) or, when it is empty, into
// Stage::matrices; plants (or batches) split across the pool's threads when one is given.
void updateMatrices(Stage& stage, ThreadPool* pool = nullptr, std::span<SegmentMatrix> target = {});

// Starts the motion model on every plant with the scene's motion, wind and gust definitions:
// computes each plant's drooped rest shape and poses the stage in it. An invalid definition is
// an Error naming the field and value.
Status startMotion(Stage& stage, const Scene& scene);

// Adds frameSeconds of real time and takes as many fixed steps as fit, at most maxSteps (after
// a stall of more than that the rest of the accumulator is dropped, so that it cannot spiral),
// then writes the matrices into `target` (see updateMatrices): on the Batched path each batch
// is stepped and its matrices written in one task, while its state is in cache. Returns the
// steps taken. No allocation. Step k blows with the wind
// at stepStartTime(k, dt), as traceSim does, so a single plant moves exactly as `frond trace`.
// Plants are stepped in parallel on `pool` when given; the result is the same either way.
// A step that stepSim refuses (a wind that overflowed to infinity) stops the motion: the
// Error, also kept in motion.error, names the plant, the time and the wind.
Result<int> advanceStage(Stage& stage, double frameSeconds, int maxSteps = 16, ThreadPool* pool = nullptr,
                         std::span<SegmentMatrix> target = {});

// Brings StageMotion::sims up to the batches on the Batched path (a no-op on the others), for
// readers of one plant's state: traces, bakes, tests. Allocation-free, but a copy of the whole
// field's state: not for every frame.
void syncPlantStates(Stage& stage);

// Stops the motion because plant `plant`'s wind at its own time `at` (s) is not finite: the one
// message of a refused step, in motion.error, on every path.
void refuseWind(Stage& stage, size_t plant, double at);

// Moves a running motion to another path mid-run: the plants' states carry over (from and into
// the batches as the paths need), so the motion goes on where it was. Allocates.
void setStagePath(Stage& stage, SimPath path);

// Stops the motion model and drops its states (the viewer before re-cutting the skeletons).
void stopMotion(Stage& stage);

// advanceStage in two halves, for a path that steps elsewhere (SimPath::Compute): how many
// fixed steps frameSeconds of real time allows (consuming the accumulator as advanceStage
// does), and moving the clock (steps, time, wind) past `steps` steps once they are taken.
int takeFixedSteps(Stage& stage, double frameSeconds, int maxSteps = 16);
void advanceClock(Stage& stage, int steps);

// The wind plant `plant` blows with in step `step` of the one clock, in its model frame: its
// own wind sampled at its gust delay (zero in the part of the step `share` on once its cut acts: stepWind), scaled
// by the gust front, or with a wind field (motion.field) the field's law over it at the
// plant's place (shaders/wind_field.h). Calls for one plant must come
// with non-decreasing steps (the random walk only moves forward). No allocation.
glm::vec3 plantWind(Stage& stage, size_t plant, int64_t step, float share = 0.0f);
// The share of plant `plant`'s step before its first event inside it (its cut at its gust
// delay, a push's start or end: cutShare, pushShare), 1 when none: where stepInParts (forces.h)
// splits it. The part from `share` on blows with plantWind(stage, plant, step, share).
float plantStepShare(Stage& stage, size_t plant, int64_t step);

// Step `step` of plant `plant` on its SimState as the stage's own plant-by-plant path steps it:
// its forces (applyForces), its wind (plantWind), split at its event (plantStepShare,
// stepInParts), `stepPart` (stepSim's signature, bool(glm::vec3 wind, float dt)) taking each
// part; `wind`, when given, receives the wind at the step's start. False where stepPart refused
// a wind. Moving the state's clock and resolving the colliders are the caller's. No allocation.
template <class Step>
bool stepPlantInParts(Stage& stage, size_t plant, int64_t step, Step&& stepPart, glm::vec3* wind = nullptr) {
    StageMotion& m = stage.motion;
    SimState& state = m.sims[plant];
    const float share = plantStepShare(stage, plant, step);
    applyForces(m.forces, plant, state, step, m.def.dt, share);
    const glm::vec3 w = plantWind(stage, plant, step);
    const glm::vec3 after = share < 1.0f ? plantWind(stage, plant, step, share) : w;
    if (wind) *wind = w;
    return stepInParts(m.forces, plant, state, m.def.dt, share, w, after, std::forward<Step>(stepPart));
}

// The winds of the next `steps` steps of every plant (plantWind from step motion.steps on), plant
// p's step k into out[p * steps + k] (w zero), for a path that steps elsewhere (the compute
// pass). With a wind field, the mean wind before the field, which the device applies
// (shaders/sim.comp, from SimPlant::windPlace and SimStep::fieldScroll). A wind that is not
// finite stops the motion (refuseWind) and returns false. No
// allocation; the clock does not move (advanceClock once the steps are taken).
bool writePlantWinds(Stage& stage, int steps, std::span<glm::vec4> out);

// The forces of the next `steps` steps of every plant as records for the compute pass (forces.h
// pulseRecords, deviceForceRecords and sphereRecords), into `records` from its start: each
// step's pulse table, then plant p's step k's records, whose ranges go into the record fields
// of out[p * steps + k] (the wind is writePlantWinds'), and each step's split at an event
// (SimStep::split, cutAfterSplit; plantStepShare), forces or not. Records past the span's end
// are dropped. Call once per frame's steps, before advanceClock. No allocation; no records
// when the stage has no forces.
void writePlantForces(Stage& stage, int steps, std::span<gpu::SimStep> out, std::span<ForceRecord> records);

// One fixed step of every plant, without updating matrices; an Error as advanceStage.
Status stepStage(Stage& stage);

// Replaces the wind from now on (the viewer's controls); its random walk restarts from `def`.
// `def` must pass validateWindDef.
void setStageWind(Stage& stage, const WindDef& def);

// The running motion's forces for the viewer to add pushes, spheres and rain to as it runs
// (engine/sim/forces.h addPush, addCollider, def.rain), made (empty) when the scene had none.
// Null when the motion is not running, or runs on the compute path (whose pass is sized and
// flagged for the forces it started with: switch to a CPU path to add them). Allocates the
// first time.
Forces* liveForces(Stage& stage);

// Segment-axes in restoration and in oscillation mode, over every plant.
ModeCounts stageModes(const Stage& stage);

size_t stageVertexCount(const Stage& stage);  // over all plants

uint32_t packColor(glm::vec3 linear);

// The camera of a frame: the field's rest bounds framed at the render's aspect ratio, with
// the scene camera's margin leaving room for motion. Clip space as Vulkan wants it.
glm::mat4 stageViewProjection(const Stage& stage, const Scene& scene);
// The camera stageViewProjection looks through: the scene's camera framing the field's bounds.
Camera stageCamera(const Stage& stage, const Scene& scene);

// How deep a view from `distance` metres off the field's centre must reach to take in the whole
// of the ground's skirt (0 without a ground): the far plane of a framed view of a landscape, so
// that the ground ends at the skirt's level far ring, the horizon, not where a far plane fitted
// to the field cuts the relief (a raised step against the sky where the edge is high).
float groundReach(const Stage& stage, float distance);

}  // namespace frond
