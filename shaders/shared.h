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

layout(push_constant) uniform PushConstants {
    mat4 viewProj;
    vec4 sunDir;
    vec4 sunColor;
    vec4 ambient;
    vec4 material;        // MaterialConstants: x alpha cutoff, y unlit flag
} pc;
#endif

#endif
