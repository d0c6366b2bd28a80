// Scene files: JSON that sets the plant, the render and the camera (docs/scene-format.md lists
// every key). Values a user can get wrong come back as an Error naming the file, the JSON path
// of the field and what was expected.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/base/result.h"
#include "engine/plant/plant.h"
#include "engine/sim/forces.h"
#include "engine/sim/sim.h"
#include "engine/sim/wind.h"
#include "engine/camera/camera.h"
#include "engine/image/image.h"

namespace frond {

// Where each frame's pose comes from: the motion model (the default), or a deterministic test
// pose that needs none (tests, --pose).
enum class PoseKind { Sim, Rest, Bend, Sway };

struct PoseDef {
    PoseKind kind = PoseKind::Sim;
    float bendDegrees = 3.0f;   // per stem segment; leaves twice (see bendPose)
    float swayPeriod = 2.0f;    // seconds, for Sway: bend(t) = bendDegrees * sin(2 pi t / period)
};

struct RenderDef {
    int width = 1280, height = 720;
    int frames = 48;
    float fps = 24.0f;
    int samples = 0;  // MSAA samples per pixel, 1, 2, 4 or 8; 0: automatic (gpu::defaultSamples)
    int lod = -1;     // level of detail: -1 auto (per plant from its screen-space error), 0 (off:
                      // the meshes as made) to 3 (every plant at that level); engine/gpu/draw_list.h
    float lodPixels = 1.0f;  // auto: the deviation a level may project to, pixels
    bool cull = true;        // plants wholly outside the view are not drawn
    int shadows = -1;        // the sun's shadow map: 1 on, 0 off, -1 on with a ground (gpu::kShadowsAuto)
    bool impostors = false;  // far plants drawn as baked cards (engine/gpu/impostor.h)
    float impostorPixels = 2.0f;  // the depth an impostor's cards flatten may project to, pixels
    bool windArrows = false; // the wind's arrows over the field (--wind-arrows, view's B key; no
                             // scene key: a way of looking, not part of the scene)
};

// How a field's plants are set out: a jittered grid, or a blue-noise scatter (Poisson-disk:
// no two plants closer than the spacing, no large holes; engine/stage/placement.h).
enum class FieldLayout { Grid, Scatter };

// A plant from a glTF file instead of the generated one (engine/model). `parts` maps node,
// mesh or material names to kinds, overriding extras, names and geometry.
struct ModelDef {
    std::string file;  // empty: the generated plant; relative paths are relative to the scene
    std::vector<std::pair<std::string, PartKind>> parts;
};

// One species of a mixed field (field.species; issue 20 part 2): its plant, the share of the
// field's plants it takes, how close two of it may stand and how each one is scaled.
struct SpeciesDef {
    ModelDef model;              // a .gltf/.glb or .lsys file; empty: the generated plant, `plant`
    PlantDef plant;              // the generated plant's keys (a grammar's seed), over the scene's
    float weight = 1.0f;         // its share of the plants is weight / the sum of the weights
    float spacing = 0.0f;        // m, the least distance between two plants of this species;
                                 // 0: 1.2 times its plant's width
    float scaleLo = 0.0f, scaleHi = 0.0f;  // each plant's scale drawn in [lo, hi]; both 0: the
                                           // field's 1 -/+ scale_jitter
    int variants = 0;            // as field.variants, for this species alone
    bool pot = true;             // the generated plant's pot; false: it stands in the soil
};

// A field of plants (the paper's future work: "several hundred models"): a grid or a scatter
// with a seeded turn, scale and leaf arrangement per plant.
struct FieldDef {
    FieldLayout layout = FieldLayout::Grid;
    int plants = 1;
    int variants = 0;       // distinct plants the field draws from (generated leaf arrangements
                            // or grammar derivations); 0: auto, 8 generated or 16 grammar
                            // plants (fieldVariants in engine/stage/stage.h)
    float spacing = 0.0f;   // metres between grid points, or a scatter's minimum distance
                            // between plants; 0: from the plant's size
    float jitter = 0.35f;   // of spacing, each way (grid only)
    float scaleJitter = 0.15f;  // plant scale in [1 - j, 1 + j]
    float yawDegrees = 360.0f;  // each plant turned about +Y by a random angle in [0, this)
    uint32_t seed = 7;
    // Where a scatter may put plants (issue 20; engine/stage/placement.h applies them). A
    // greyscale PNG, white = full density, black = none, stretched over the ground's square (or
    // the field's without a ground); read by loadScene, resolved against the scene's folder.
    std::string density;  // empty: full density everywhere
    std::shared_ptr<const ImageGrey16> densityMap;
    float slopeMaxDegrees = 90.0f;  // the ground's steepest slope a plant stands on; 90: any
    float heightLo = -std::numeric_limits<float>::infinity();  // m, the ground's height a plant
    float heightHi = std::numeric_limits<float>::infinity();   // stands at lies in [lo, hi]
    // Several species mixed by weight, each scattered as blue noise at its own spacing
    // (placement.h). Empty: the scene's one plant (plant, or model.file), as before.
    std::vector<SpeciesDef> species;
};

// Whether a field thins its scatter by density, slope or height (each plant kept or dropped
// where it would stand); false: the scatter as it always was.
bool fieldHasLimits(const FieldDef& field);

// How the wind varies across a field, so that plants do not move in lockstep: a gust front
// travels with the wind's direction, and each plant feels the wind scaled by
//   1 + strength * sin(2 pi (t - d / speed) / period),  d = plant position . wind direction,
// and delayed by d / speed (so a randomised wind reaches the far plants later).
struct GustDef {
    float strength = 0.25f;  // 0: every plant feels the same wind
    float speed = 1.5f;      // m/s, how fast the front crosses the field
    float period = 3.0f;     // s
};

// A wind field in space and time (issue 20; shaders/wind_field.h has the law, docs/motion-model.md
// "The wind field"): turbulence of cell `scale` scrolled downwind at `speed` over the mean wind,
// and gust fronts across the wind rolling at their own speed. It replaces the gust front above
// (the mean's delay is the distance along the wind over `speed`). Absent: the gust front.
struct WindFieldDef {
    bool present = false;
    float scale = 2.0f;         // m, the turbulence's cell: plants this far apart sway apart
    float speed = 1.5f;         // m/s, how fast the turbulence and the mean's changes travel downwind
    float turbulence = 0.3f;    // 0..1: each horizontal component within this share of the mean's speed
    float gustStrength = 0.5f;  // 0..4: a front's peak adds up to this share of the wind
    float gustSpeed = 3.0f;     // m/s, the fronts' own speed downwind
    float gustSpacing = 8.0f;   // m between fronts
    float gustWidth = 2.0f;     // m, each front's width along the wind, at most the spacing
    uint32_t seed = 1;
};

// The ground under the field (issue 20; engine/stage/ground.h builds it): fractal value noise.
// Absent from a scene: no ground (the plants stand in the void, as every scene before it did).
struct GroundDef {
    bool present = false;
    float size = 0.0f;        // m, side of the square centred on the origin; 0: from the field
    float height = 0.15f;     // m, the relief: heights span about [-height/2, height/2]
    float scale = 1.5f;       // m, the width of the largest hills (the first octave's cell)
    float roughness = 0.45f;  // 0..1, each finer octave's share of the one before
    int octaves = 4;          // 1..8
    uint32_t seed = 1;
    // A greyscale PNG instead of the noise: black at -height/2, white at +height/2, stretched
    // over the square (rows along +z, columns along +x). Read by loadScene.
    std::string heightmap;  // resolved against the scene's folder; empty: the noise
    std::shared_ptr<const ImageGrey16> map;
};

struct Scene {
    PlantDef plant = defaultPlantDef();
    ModelDef model;
    int segments = 20;          // per stem or leaf (paper section 2.1)
    CameraDef camera = defaultCameraDef();
    RenderDef render;
    PoseDef pose;
    FieldDef field;
    GroundDef ground;
    SimDef motion = defaultSimDef();
    SimPath sim = SimPath::Batched;  // motion.sim: "cpu" (batched, the default), "gpu", "scalar"
    WindDef wind = defaultWindDef();
    GustDef gust;
    WindFieldDef windField;  // wind.field
    ForcesDef forces;  // pushes, colliders, rain (issue 10)
};

Scene defaultScene();

// render.lod and --lod: "auto" (-1), "off" or "0" (0), "1" to "3". False for anything else.
bool parseLod(const std::string& text, int& out);
const char* lodName(int lod);  // "auto", "off", "1", "2", "3"

// Reads `path` over the defaults. Unknown keys are errors (a typo must not be ignored), and so
// are a path that is not a regular file, a file over kMaxSceneBytes, a NUL byte and JSON nested
// deeper than kMaxJsonDepth (engine/base/input_file.h); values in messages are cut short.
Result<Scene> loadScene(const std::string& path);
// The same from JSON text; `name` is used in messages in place of a path.
Result<Scene> parseScene(const std::string& text, const std::string& name);

// Limits shared by the scene reader and the command line.
inline constexpr int kMaxSegments = 256;
inline constexpr int kMaxImageSide = 8192;
inline constexpr int kMaxFrames = 100000;
inline constexpr int kMaxLeaves = 1000;
inline constexpr int kMaxPlants = 100000;
inline constexpr int kMaxVariants = 64;
inline constexpr uint64_t kMaxSceneBytes = 16u << 20;  // a scene file, bytes

}  // namespace frond
