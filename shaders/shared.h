// Included by both C++ (engine/gpu) and GLSL (shaders/*.vert, *.frag): binding indices, limits
// and the layouts of every GPU-visible struct. C++ mirrors are pinned with static_assert in
// engine/gpu/renderer.cpp.
#ifndef FROND_SHADERS_SHARED_H
#define FROND_SHADERS_SHARED_H

#define FROND_SET_FRAME 0          // per frame in flight
#define FROND_BINDING_SEGMENTS 0   // set 0, storage buffer: SegmentMatrix[] for this frame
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
#define FROND_SIM_BINDING_WINDS 1     // vec4[]: the frame's winds, plant p's step k at p * steps + k
#define FROND_SIM_BINDING_STATE 2     // SimSegmentState[]: every plant's segments, read and written
#define FROND_SIM_BINDING_PLANTS 3    // SimPlant[]: per plant, heldWind read and written
#define FROND_SIM_BINDING_CONSTANTS 4 // SimSegmentConstants[]: every variant's segments
#define FROND_SIM_BINDING_VARIANTS 5  // SimVariant[]
#define FROND_SIM_BINDING_FORCES 6    // SimForceRecord[]: the frame's pushes and drops (forces.h
                                      // ForceRecord); a wind's w holds its step's first | count << 16
#define FROND_SIM_FORCE_RECORDS 65536u // per frame in flight
#define FROND_SIM_GROUP_SIZE 64       // plants per workgroup

// The culling pass (shaders/cull.comp, engine/gpu/draw_list.h): one set, per frame in flight.
#define FROND_CULL_BINDING_PLANTS 0    // CullPlant[]: every instance, written once at load
#define FROND_CULL_BINDING_MESHES 1    // CullMesh[]: every mesh's levels, written once at load
#define FROND_CULL_BINDING_COMMANDS 2  // uint[]: the frame's VkDrawIndexedIndirectCommands, 5 each
#define FROND_CULL_BINDING_INSTANCES 3 // uint[]: the frame's instance lists (segment bases)
#define FROND_CULL_BINDING_LEVELS 4    // uint[]: per instance, the level it was drawn at last
#define FROND_CULL_GROUP_SIZE 64       // instances per workgroup
#define FROND_LOD_LEVELS 4u            // engine/plant/lod.h kLodLevels
#define FROND_LOD_NONE 0xffffffffu     // a level state before the first frame
// A plant moves to a coarser level only once that level's error is below this share of the
// threshold, and back to a finer one once its own error exceeds the threshold: between the two
// it keeps its level, so a camera drifting across a threshold does not flip it frame by frame.
#define FROND_LOD_HYSTERESIS 0.7

// PushConstants::material.y flags.
#define FROND_MATERIAL_UNLIT 1.0

#ifdef __cplusplus
namespace frond::gpu {
// The frame's constants, pushed once per draw list at offset 0.
struct PushConstants {
    float viewProj[16];   // column-major, clip = viewProj * vec4(world, 1)
    float sunDir[4];      // xyz: unit vector toward the sun, world space
    float sunColor[4];    // rgb
    float ambient[4];     // rgb sky ambient; w: ground ambient factor
};
// The material of a draw, pushed before it at kMaterialConstantsOffset.
struct MaterialConstants {
    float alphaCutoff = 0.0f;  // fragments with alpha below are discarded; 0: opaque
    float unlit = 0.0f;        // FROND_MATERIAL_UNLIT: base colour with a mild sky gradient only
    float pad[2] = {0.0f, 0.0f};
};
inline constexpr unsigned kMaterialConstantsOffset = sizeof(PushConstants);
static_assert(sizeof(PushConstants) + sizeof(MaterialConstants) == 128,
              "push constants must stay within lavapipe's 128 bytes");
}  // namespace frond::gpu
#else
struct SegmentMatrix {
    vec4 rows[3];         // the first three rows of an affine 4x4, row-major
};

// The compute pass's structs; C++ mirrors in engine/gpu/sim_pass.cpp. Quaternions are vec4
// (x, y, z, w); modes are AxisMode's values (0 following, 1 restoration, 2 oscillation).
struct SimSegmentConstants {
    ivec4 info;             // x parent (-1 for the anchor), y 1 for a leaf segment
    vec4 relativeFrame;     // SimState::relativeFrame, C_s
    vec4 relativeOffset;    // xyz SimState::relativeOffset, w length
    vec4 inverseRigidity;   // xyz
    vec4 restDeflection;    // xyz
    vec4 frame;             // Segment::frame, F_s (skin.h)
    vec4 origin;            // xyz Segment::origin, o_s
    vec4 restGravity;       // xyz SimState::restGravity, w forces.h PlantForces::extent
};

struct SimVariant {
    vec4 scalars0;          // segmentFraction, gravity, restorationThreshold, restorationStart
    vec4 scalars1;          // x restorationWindDrop
    vec4 growth[2];         // AxisTiming per kind: [0] stems, [1] leaves
    vec4 restoreTime[2];
    vec4 speed[2];
    vec4 totalTime[2];
};

struct SimPlant {
    uvec4 info;             // x first segment in the state and matrices, y segment count,
                            // z first of its variant's constants, w its variant
    mat4 placement;         // PlantInstance::placement
    vec4 held;              // x SimState::heldWind, y 1 when the plant takes forces (SimState::forced),
                            // z the deepest point inside a sphere after the last step (model m)
};

struct SimForceRecord {
    vec4 force;             // xyz model-space force
    uvec4 info;             // x segment, y kind: 0 the chain to the anchor, 1 the chain within
                            // the leaf, 2 the riders above the segment, 3 a sphere (force.xyz
                            // its centre, w its radius, info.z the contact margin's float bits)
};

struct SimSegmentState {
    vec4 deflection;
    vec4 shown;
    vec4 timer;
    vec4 force;
    uvec4 mode;
    vec4 local;             // q_s
    vec4 worldFrame;        // W_s
    vec4 rotation;          // D_s of skin.h: scratch of the matrices' forward pass
    vec4 posedOrigin;       // p_s, likewise
    vec4 outside;           // xyz SimState::external this step, w SimState::heldExternal
    uvec4 flags;            // x SimState::ride, y SimState::contact, z scratch of the colliders
};

struct CullPlant {
    vec4 sphere;            // xyz world centre, w radius: holds every pose (poseReach)
    uvec4 info;             // x mesh, y segment base, z floatBitsToUint(placement scale)
};

struct CullMesh {
    vec4 error;             // per level: its largest deviation, model metres
    uvec4 firstCommand;     // per level: its first draw command (one per section)
    uvec4 commandCount;     // per level: its sections
    uvec4 firstInstance;    // per level: where its instance list starts
};

#if !defined(FROND_SIM_COMPUTE) && !defined(FROND_CULL_COMPUTE)  // compute passes push their own
layout(push_constant) uniform PushConstants {
    mat4 viewProj;
    vec4 sunDir;
    vec4 sunColor;
    vec4 ambient;
    vec4 material;        // MaterialConstants: x alpha cutoff, y unlit flag
} pc;
#endif
#endif

#endif
