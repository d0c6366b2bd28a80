// Included by both C++ (engine/gpu) and GLSL (shaders/*.vert, *.frag): binding indices, limits
// and the layouts of every GPU-visible struct. C++ mirrors are pinned with static_assert in
// engine/gpu/renderer.cpp.
#ifndef FROND_SHADERS_SHARED_H
#define FROND_SHADERS_SHARED_H

#define FROND_BINDING_SEGMENTS 0   // storage buffer: SegmentMatrix[] for this frame in flight

#define FROND_ATTR_POSITION 0      // vec3, binding 0 (rest or CPU-skinned)
#define FROND_ATTR_NORMAL 1        // vec3, binding 1
#define FROND_ATTR_SEGMENT 2       // uint, binding 2: segment index within the plant
#define FROND_ATTR_COLOR 3         // unorm8x4, binding 2: linear RGB, alpha unused
#define FROND_ATTR_SEGMENT_BASE 4  // uint, binding 3, per instance: the plant's first matrix

#ifdef __cplusplus
namespace frond::gpu {
struct PushConstants {
    float viewProj[16];   // column-major, clip = viewProj * vec4(world, 1)
    float sunDir[4];      // xyz: unit vector toward the sun, world space
    float sunColor[4];    // rgb
    float ambient[4];     // rgb sky ambient; w: ground ambient factor
};
static_assert(sizeof(PushConstants) == 112, "push constants must stay within lavapipe's 128 bytes");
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
} pc;
#endif

#endif
