// Included by both C++ (engine/gpu) and GLSL (shaders/*): binding indices, limits, the values of
// the enums the shaders read, and every GPU-visible struct, declared once. In C++ the structs
// are frond::gpu's, with GLM's types under GLSL's names; each member has its own name and only
// scalars, vec4, uvec4, ivec4 and mat4 appear, whose std430 layout matches C++'s when every
// vec4 starts on 16 bytes (explicit `unused` members keep it so). tools/gpu-layout checks at
// build time that glslang's std430 offsets equal C++'s offsetof for every member and fails the
// build naming the struct and member; engine/gpu pins the same with static_assert.
#ifndef FROND_SHADERS_SHARED_H
#define FROND_SHADERS_SHARED_H

#define FROND_SET_FRAME 0          // per frame in flight
#define FROND_BINDING_SEGMENTS 0   // set 0, storage buffer: SegmentMatrix[] for this frame
#define FROND_BINDING_SHADOW_MAP 1 // set 0, depth-compare sampler: the frame's sun shadow map
#define FROND_BINDING_SHADOW 2     // set 0, uniform buffer: the frame's ShadowConstants
#define FROND_SET_MATERIAL 1       // per material, written once at load
#define FROND_BINDING_BASE_COLOR 0 // set 1, combined image sampler: sRGB base colour texture

#define FROND_ATTR_POSITION 0      // vec3, binding 0 (rest or CPU-skinned)
#define FROND_ATTR_NORMAL 1        // vec3, binding 1
#define FROND_ATTR_SEGMENT 2       // uint, binding 2: segment index within the plant
#define FROND_ATTR_COLOR 3         // unorm8x4, binding 2: linear RGBA, base colour factor included
#define FROND_ATTR_SEGMENT_BASE 4  // uint, binding 3, per instance: the plant's first matrix
#define FROND_ATTR_UV 5            // vec2, binding 4: base colour texture coordinates

#define FROND_VERTEX_BINDING_UV 4

// The compute pass (shaders/sim.comp, engine/gpu/sim_pass.h): one set, per frame in flight.
#define FROND_SIM_BINDING_SEGMENTS 0  // SegmentMatrix[]: the frame's matrices, what skin.vert reads
#define FROND_SIM_BINDING_STEPS 1     // SimStep[]: the frame's winds and records, plant p's step k at p * steps + k
#define FROND_SIM_BINDING_STATE 2     // SimSegmentState[]: every plant's segments, read and written
#define FROND_SIM_BINDING_PLANTS 3    // SimPlant[]: per plant, heldWind read and written
#define FROND_SIM_BINDING_CONSTANTS 4 // SimSegmentConstants[]: every variant's segments
#define FROND_SIM_BINDING_VARIANTS 5  // SimVariant[]
#define FROND_SIM_BINDING_FORCES 6    // SimForceRecord[]: the frame's pushes and drops (forces.h ForceRecord)
#define FROND_SIM_BINDING_RAIN 7      // SimRainHit[]: per plant FROND_SIM_RAIN_HITS drops pushing it, read and written
#define FROND_SIM_BINDINGS 8
#define FROND_SIM_RAIN_HITS 256u      // forces.h kMaxRainHits (static_assert in sim_pass.cpp)
#define FROND_SIM_FORCE_RECORDS 65536u // per frame in flight
#define FROND_SIM_GROUP_SIZE 64       // plants per workgroup

// engine/sim/sim.h AxisMode, per axis of SimSegmentState::mode (static_assert in sim_pass.cpp).
#define FROND_AXIS_FOLLOWING 0u       // AxisMode::None: the target axis followed
#define FROND_AXIS_RESTORATION 1u
#define FROND_AXIS_OSCILLATION 2u
// engine/sim/forces.h ForceKind, SimForceRecord::kind (static_assert in sim_pass.cpp).
#define FROND_FORCE_CHAIN 0u          // the chain from the segment to the anchor
#define FROND_FORCE_LEAF_CHAIN 1u     // the chain within the segment's leaf
#define FROND_FORCE_RIDERS 2u         // the segments above it ride the push
#define FROND_FORCE_SPHERE 3u         // a collider: force.xyz its centre, force.w its radius
#define FROND_FORCE_DROP 4u           // a drop falling this step: force.xy its model x-z, force.z the catch radius
#define FROND_FORCE_PULSE 5u          // a drop's pulse at its age: force.x the share of the step it pushes
#define FROND_FIRST_PART 1u          // a force record acts in the step's first part (its whole, unsplit)
#define FROND_SECOND_PART 2u         // and in its second part, after the split
// engine/sim/forces.h's contact constants (static_assert in sim_pass.cpp).
#define FROND_CONTACT_YIELD 1.0f      // kContactYield
#define FROND_SWEEP_SPACING 0.5f      // kSweepSpacing
#define FROND_MAX_SWEEP_STEPS 128     // kMaxSweepSteps
// Sub-steps of a sweep that one dispatch takes (sim.comp says why they are split), and the
// dispatches a step with spheres takes after its own to finish a sweep of the most sub-steps.
#define FROND_SWEEP_CHUNK 8
#define FROND_SWEEP_DISPATCHES ((FROND_MAX_SWEEP_STEPS + FROND_SWEEP_CHUNK - 1) / FROND_SWEEP_CHUNK - 1)

// The culling pass (shaders/cull.comp, engine/gpu/draw_list.h): one set, per frame in flight.
#define FROND_CULL_BINDING_PLANTS 0    // CullPlant[]: every instance, written once at load
#define FROND_CULL_BINDING_MESHES 1    // CullMesh[]: every mesh's levels, written once at load
#define FROND_CULL_BINDING_COMMANDS 2  // uint[]: the frame's VkDrawIndexedIndirectCommands, 5 each
#define FROND_CULL_BINDING_INSTANCES 3 // uint[]: the frame's instance lists (segment bases)
#define FROND_CULL_BINDING_LEVELS 4    // uint[]: per instance, the level it was drawn at last
#define FROND_CULL_BINDING_SHADOW_COMMANDS 5  // uint[]: the shadow pass's commands, as COMMANDS
#define FROND_CULL_BINDING_SHADOW_INSTANCES 6 // uint[]: the shadow pass's instance lists
#define FROND_CULL_BINDINGS 7
#define FROND_CULL_GROUP_SIZE 64       // instances per workgroup
#define FROND_LOD_LEVELS 4u            // engine/plant/lod.h kLodLevels
#define FROND_LOD_NONE 0xffffffffu     // a level state before the first frame
// A plant the view draws at this level or coarser casts its impostor, where it has one, in the
// shadow pass (engine/gpu/shadow.h); a finer one casts its mesh kShadowLevelShift levels coarser.
#define FROND_SHADOW_CARD_LEVEL 2u
// A plant moves to a coarser level only once that level's error is below this share of the
// threshold, and back to a finer one once its own error exceeds the threshold: between the two
// it keeps its level, so a camera drifting across a threshold does not flip it frame by frame.
// engine/camera/view_choice.h kLodHysteresis, the CPU's choice (static_assert in draw_list.cpp).
#define FROND_LOD_HYSTERESIS 0.7f
// The impostor level (engine/gpu/impostor.h). A plant fades from its mesh to its impostor while
// the impostor's error projects to between FROND_IMPOSTOR_BAND and 1 times the threshold: both
// are drawn, screen-door dithered by the plant's fade, which its instance-list entry carries
// in its top byte (FROND_FADE_SHIFT): bit 7 set for the impostor's draw, bits 0..6 the fade q
// out of FROND_FADE_STEPS. With t a pixel's dither threshold in [0, 1), the mesh keeps the
// pixels where t >= q / FROND_FADE_STEPS and the impostor the others, so the two never overlap
// and never leave a hole. Entry 0 in the top byte: the whole mesh.
#define FROND_IMPOSTOR_BAND 1.5f
#define FROND_FADE_SHIFT 24u
#define FROND_FADE_STEPS 127u
#define FROND_FADE_IMPOSTOR 128u
#define FROND_SEGMENT_BASE_MASK 0xffffffu

// MaterialConstants::unlit.
#define FROND_MATERIAL_UNLIT 1.0

#ifdef __cplusplus
#include "glsl_types.h"

namespace frond::gpu {
#else
// The C++ mirror is engine/skin/skin.h's (the skinning's output, Vulkan-free), pinned in
// engine/gpu/renderer.cpp and by tools/gpu-layout.
struct SegmentMatrix {
    vec4 rows[3];         // the first three rows of an affine 4x4, row-major
};
#endif

// The frame's constants, pushed once per draw list at offset 0.
struct PushConstants {
    mat4 viewProj;        // clip = viewProj * vec4(world, 1)
    vec4 sunDir;          // xyz: unit vector toward the sun, world space; w: fog start (m, sky.glsl)
    vec4 sunColor;        // rgb; w: fog end (m; 0: no fog)
    vec4 ambient;         // rgb sky ambient; w: ground ambient factor
};
// The material of a draw, pushed before it at kMaterialConstantsOffset.
struct MaterialConstants {
    float alphaCutoff;    // fragments with alpha below are discarded; 0: opaque
    float unlit;          // FROND_MATERIAL_UNLIT: base colour with a mild sky gradient only
};

// The sun's shadow map (engine/gpu/shadow.h), read by plant.frag and ground.frag.
struct ShadowConstants {
    mat4 lightViewProj;   // map clip from world: x, y across the map, z depth from the sun's side
    vec4 params;          // x: 1 shadows on, 0 off; y: one map texel in uv; z: how far a receiver
                          // is moved toward the sun before it is looked up (m); w: unused
};

// The compute pass's structs (engine/gpu/sim_pass.cpp fills them). Quaternions are vec4
// (x, y, z, w); a vec4 of per-axis values holds x pitch, y yaw, z roll (leaves only), w unused.
struct SimSegmentConstants {
    int parent;             // -1 for the anchor
    uint isLeaf;            // 1: three axes and the leaves' timing; 0: two axes, the stems'
    float segmentLength;    // SimState::length, model m
    float extent;           // forces.h PlantForces::extent: how far the segment and what hangs
                            // from it reach past its origin (0 without forces)
    vec4 relativeFrame;     // SimState::relativeFrame, C_s
    vec4 relativeOffset;    // xyz SimState::relativeOffset
    vec4 inverseRigidity;   // xyz
    vec4 restDeflection;    // xyz
    vec4 frame;             // Segment::frame, F_s (skin.h)
    vec4 origin;            // xyz Segment::origin, o_s
    vec4 restGravity;       // xyz SimState::restGravity
    float radius;           // forces.h PlantForces::radius: the capsule a collider meets, model m
    float compliance;       // PlantForces::compliance: its share of a contact's yield
    int partRoot;           // PlantForces::partRoot: the first segment of its part
    int firstChild;         // its first child (children in index order), -1 without
    int nextSibling;        // its parent's next child after it, -1 after the last
    uint contactUnused[3];
    float windGain;         // SimState::windGain: 1 + the leaf load a stem segment carries, 1 on leaves
    float gainUnused[3];
    vec4 flutterPhase;      // SimState::flutterPhase: (cos p1, sin p1, cos p2, sin p2), zero on stems
};

// A variant's constants: SimState's scalars, and its AxisTiming per kind ([0] stems, [1] leaves).
struct SimVariant {
    float segmentFraction;
    float gravity;
    float restorationThreshold;
    float restorationStart;
    float restorationWindDrop;
    float flutter;          // SimState::flutter
    float unused[2];
    vec4 growth[2];
    vec4 restoreTime[2];
    vec4 speed[2];
    vec4 totalTime[2];
};

struct SimPlant {
    uint firstSegment;      // in the state and the matrices
    uint segmentCount;
    uint firstConstant;     // its variant's first SimSegmentConstants
    uint variant;
    mat4 placement;         // PlantInstance::placement
    float heldWind;         // SimState::heldWind, read and written
    uint forced;            // 1 when the plant takes forces (SimState::forced)
    float deepest;          // the deepest point inside a sphere after the last step's resolve, model m
    float deepestBefore;    // the same before the resolve (over its sweep)
    vec4 rainForce;         // xyz: a drop's push on its leaf, model frame, wind units
    uint rainHits;          // drops landed so far (PlantForces::rainHits)
    uint hitCount;          // its SimRainHits pushing now
    uint swept;             // 1: the last step ended in a resolve, whose pose the next sweep starts from
    float maxRadius;        // PlantForces::maxRadius, model m
    float minRadius;        // PlantForces::minRadius
    uint sweepSteps;        // the sub-steps of the sweep in progress, 0 without
    uint unused[2];
    vec4 windPlace;         // xy: where the wind field is sampled for it (its footprint's world
                            // x, z: StageMotion::place); zw unused
};

// One plant's input to one step: its model-frame wind and its records in SimForceRecord[].
struct SimStep {
    vec4 wind;              // xyz, wind units; w unused
    uint firstRecord;
    uint recordCount;
    uint firstPulse;        // the step's FROND_FORCE_PULSE records, one per age a drop's pulse
    uint pulseCount;        // lasts (shared by every plant); 0 without rain
    vec4 flutterWave;       // engine/sim flutterWave at the step's start, this plant's clock
    vec4 fieldScroll;       // the wind field's scrolls at the step's start (wind_field.h
                            // windFieldAt; engine/stage windFieldScroll); zw unused
    // A step holding an event (a cut, a push's start or end) is taken in two parts, split at it
    // (engine/sim/forces.h stepInParts): the plant's segments step firstDt, then secondDt.
    vec4 secondFlutterWave; // flutterWave at the split, this plant's clock
    float split;            // the share of the step before the split; 0: not split
    uint cutAfterSplit;     // 1: the wind is cut from the split on (the second part blows with 0)
    float firstDt;          // s: split * dt, as the CPU steps it (dt when not split)
    float secondDt;         // s: dt - firstDt; 0 when not split
    float firstAlpha;       // followFactor of firstDt and of secondDt, as stepSim computes them
    float secondAlpha;
    uint splitPad0, splitPad1;
};

// forces.h ForceRecord as the shader reads it (static_assert in sim_pass.cpp).
struct SimForceRecord {
    vec4 force;             // xyz model-space force; FROND_FORCE_SPHERE: xyz its centre, w its radius
    uint segment;
    uint kind;              // FROND_FORCE_*
    float contactMargin;    // FROND_FORCE_SPHERE: the contact margin, model m
    uint parts;             // CHAIN, LEAF_CHAIN, RIDERS: the parts of the step it acts in
                            // (FROND_FIRST_PART, FROND_SECOND_PART: forces.h kFirstPart, ...)
    vec4 start;             // FROND_FORCE_SPHERE: xyz its centre at the step's start
};

// A drop pushing a plant's leaf (forces.h RainHit): the leaf segment it landed on and the steps
// since it landed.
struct SimRainHit {
    int segment;
    uint age;
};

struct SimSegmentState {
    vec4 deflection;        // SimState::deflection, per axis
    vec4 shown;
    vec4 timer;
    vec4 force;
    uvec4 mode;             // FROND_AXIS_* per axis
    vec4 local;             // q_s
    vec4 worldFrame;        // W_s
    vec4 rotation;          // D_s of skin.h: scratch of the matrices' forward pass
    vec4 posedOrigin;       // p_s, likewise
    vec4 externalForce;     // xyz SimState::external this step (GLSL reserves "external")
    float heldExternal;     // SimState::heldExternal
    uint ride;              // SimState::ride
    uint contact;           // SimState::contact
    uint turned;            // scratch of the colliders: 1 a contact turned it this step, 2 it
                            // or a segment below it was (forces.cpp's touched and moved)
    vec4 sweepShown;        // scratch of the colliders: xyz its shown deflection at a sub-step
    vec4 startShown;        // xyz shown at the step's start: where a swept step starts from
};

// sim.comp's push constants: one dispatch per step, then one for the matrices.
struct SimConstants {
    uint steps;             // fixed steps this frame: the SimSteps' stride
    uint step;              // the step this dispatch takes
    uint plants;
    uint matrices;          // 1: no step, the matrices from the last step's rotations
    float dt;               // s
    float alpha;            // 1 - exp(-dt / windResponseTime), as stepSim computes it
    uint sweepChunk;        // 0: the step; n > 0: the step's sweep's sub-steps from n FROND_SWEEP_CHUNKs on
    uint fieldSeed;         // the wind field (shaders/wind_field.h): its seed
    vec4 fieldAxis;         // windFieldAt's axis; z = 0: no field, the step's wind as written
    vec4 fieldGusts;        // windFieldAt's gusts
};

struct CullPlant {
    vec4 sphere;            // xyz world centre, w radius: holds every pose (poseReach)
    uint mesh;
    uint segmentBase;
    float scale;            // the placement's scale: model metres to world
    uint unused;
};

// One value per level of detail in each uvec4.
struct CullMesh {
    vec4 error;             // per level: its largest deviation, model metres
    uvec4 firstCommand;     // per level: its first draw command (one per section)
    uvec4 commandCount;     // per level: its sections
    uvec4 firstInstance;    // per level: where its instance list starts
    uvec4 impostor;         // x first command, y commands (0: no impostor), z first instance
    vec4 impostorError;     // x: the impostor's error, model metres; yzw unused
};

// cull.comp's push constants.
struct CullConstants {
    mat4 viewProj;
    float targetHeight;     // pixels
    float lodPixels;        // the screen-space error a level may make, pixels
    int forcedLevel;        // every plant at this level; negative: chosen per plant
    uint cull;              // 1: skip plants outside the frustum
    uint plants;
    uint shadows;           // 1: also list the shadow pass's casters
    uint shadowShift;       // a caster is drawn this many levels coarser than its view level
    float impostorPixels;   // the screen-space error an impostor may make, pixels; 0: no impostors
    vec4 sweep;             // xyz: a shadow's offset per metre of drop (-sun / sun.y); w: the
                            // ground's relief, m (a shadow may drop that much below its root)
};

#ifdef __cplusplus
inline constexpr unsigned kMaterialConstantsOffset = sizeof(PushConstants);
static_assert(sizeof(PushConstants) + sizeof(MaterialConstants) <= 128,
              "push constants must stay within lavapipe's 128 bytes");
}  // namespace frond::gpu
#elif !defined(FROND_SIM_COMPUTE) && !defined(FROND_CULL_COMPUTE)  // compute passes push their own
layout(push_constant) uniform Push {
    PushConstants pc;
    MaterialConstants material;
};
#ifdef FROND_SHADOW_RECEIVER  // plant.frag and ground.frag (shadow.glsl)
layout(std140, set = FROND_SET_FRAME, binding = FROND_BINDING_SHADOW) uniform Shadow {
    ShadowConstants shadow;
};
#endif
#endif

#endif
