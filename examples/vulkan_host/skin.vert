#version 450
// frond's skinning contract (docs/embedding.md): vertex v moves by its segment's matrix, the
// first three rows of an affine 4x4 from rest model space to the world.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in uint segment;
layout(location = 3) in vec4 color;
layout(set = 0, binding = 0) readonly buffer Segments { vec4 rows[]; } segments;
layout(push_constant) uniform Frame { mat4 viewProj; } frame;
layout(location = 0) out vec3 shade;

void main() {
    const uint s = 3u * segment;
    const vec4 p = vec4(position, 1.0);
    const vec3 world = vec3(dot(segments.rows[s], p), dot(segments.rows[s + 1u], p), dot(segments.rows[s + 2u], p));
    const vec3 n = normalize(vec3(dot(segments.rows[s].xyz, normal), dot(segments.rows[s + 1u].xyz, normal),
                                  dot(segments.rows[s + 2u].xyz, normal)));
    shade = color.rgb * (0.35 + 0.65 * abs(dot(n, normalize(vec3(0.4, 1.0, 0.3)))));
    gl_Position = frame.viewProj * vec4(world, 1.0);
}
