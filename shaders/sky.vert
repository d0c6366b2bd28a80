#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

// The sky behind a landscape: one triangle over the whole frame at the far plane, drawn where
// nothing else was (depth test less-or-equal against the cleared 1.0, no depth write). Each
// corner carries its view ray's near and far points, homogeneous, so that the fragment's ray
// interpolates exactly (the inverse projection is linear in homogeneous coordinates).

layout(location = 0) out vec4 outNear;
layout(location = 1) out vec4 outFar;

void main() {
    vec2 ndc = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
    mat4 toWorld = inverse(pc.viewProj);
    outNear = toWorld * vec4(ndc, 0.0, 1.0);
    outFar = toWorld * vec4(ndc, 1.0, 1.0);
    gl_Position = vec4(ndc, 1.0, 1.0);
}
