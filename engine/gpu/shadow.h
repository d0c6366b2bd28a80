// The sun's shadow (issue 20 part 4): before each frame's rendering, a depth-only pass draws
// the plants from the sun into a shadow map; plant.frag and ground.frag then read it (shaders/
// shadow.glsl) with 3x3 percentage-closer filtering.
//
// The map is an orthographic view along the sun fitted to the field: its square holds the
// sphere around every plant's every-pose sphere, seen from the sun, so it depends on neither
// the camera nor the frame and does not swim as the camera moves. Its depth runs across that
// sphere; a receiver beyond it (a ground farther from the sun than any plant) compares at the
// far side, behind every caster. Outside the square nothing casts, and that is all of the
// ground beyond the field. One map of kShadowMapSize texels a side per frame in flight: over a
// field of radius R a texel is 2R / kShadowMapSize (2 cm for a 10 m field).
//
// Casters are the plants of the frame's shadow lists (engine/gpu/draw_list.h): one level of
// detail coarser than the view draws each plant (kShadowLevelShift), skinned by the same
// segment matrices through depth-only variants of skin.vert and static.vert. With impostors
// (engine/gpu/impostor.h) a plant the view draws at FROND_SHADOW_CARD_LEVEL (2) or coarser
// casts as its cards: the mesh levels stop at a few triangles a part (level 3 is still 150 to
// 350 a plant of the meadow), and in scenes/meadow.json at 640x360, most of whose plants the
// view draws at level 2 or 3, the mesh casters took 176 ms of lavapipe's 344 and the cards 39
// of 209, the frame 2.0 and 1.2 times the one without shadows (docs/benchmarks.md). The
// picture's mean brightness moved by 1.6% at most in a band of rows, lighter where a mesh is
// shaded by its cards rather than by its own leaves. Casters are culled
// against the view with each plant's sphere swept along the sun's rays as far as its shadow
// may fall (its height plus the ground's relief), so a plant outside the view still casts into
// it. The shadow pass reuses the frame's draw code and allocates nothing per frame.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "engine/gpu/renderer.h"

namespace frond::gpu {

inline constexpr uint32_t kShadowMapSize = 1024;
inline constexpr uint32_t kShadowLevelShift = 1;  // casters this many levels coarser than the view's
// The receiver's offset toward the sun before its lookup, in map texels (shadow.glsl).
inline constexpr float kShadowReceiverTexels = 1.5f;

// Whether a renderer of `geometry` drawn with `draw` has shadows: DrawOptions::shadows, or,
// kShadowsAuto, whether there is a ground to receive them; never without plants.
bool shadowsWanted(const DrawOptions& draw, const Geometry& geometry);

// The sphere the map is fitted to: around every instance's every-pose sphere.
glm::vec4 shadowBounds(const Geometry& geometry);

// Map clip coordinates from world ones: looking along -sunDirection at `bounds` (centre,
// radius), x and y over [-1, 1] across it, depth 0 at its sunward side and 1 at its far side.
glm::mat4 lightViewProjection(const glm::vec4& bounds, glm::vec3 sunDirection);

// cull.comp's CullConstants::sweep (and the CPU choice's): -sun / sun.y, the ground's relief.
glm::vec4 shadowSweep(const Renderer& renderer, glm::vec3 sunDirection);

// For createRenderer (after the slots and the frame set layout exist) and destroyRenderer: the
// maps (1x1 without shadows, so the frame's descriptors stay valid), their sampler, each slot's
// ShadowConstants and descriptors.
void createShadows(const Context& ctx, Renderer& renderer);
void destroyShadows(const Context& ctx, Renderer& renderer);

// Writes the slot's ShadowConstants and, with shadows, records the shadow pass (outside any
// rendering, after the lists are chosen; prepareDraws calls it).
void recordShadowPass(VkCommandBuffer cmd, const Renderer& renderer, FrameSlot& slot, Skinning skinning,
                      const PushConstants& constants);

}  // namespace frond::gpu
