#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

// The shadow pass (engine/gpu/shadow.h) writes depth only; this shader only drops what an alpha
// mask material would not draw, so a cut-out leaf casts its cut-out shadow.
layout(set = FROND_SET_MATERIAL, binding = FROND_BINDING_BASE_COLOR) uniform sampler2D baseColorTexture;

layout(location = 1) in vec4 inColor;
layout(location = 3) in vec2 inUv;

void main() {
    if (material.alphaCutoff > 0.0 && inColor.a * texture(baseColorTexture, inUv).a < material.alphaCutoff) discard;
}
