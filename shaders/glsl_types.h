// GLSL's vector and matrix type names in C++, for the headers that both languages compile
// (shared.h, wind_field.h): GLM's types under GLSL's names in frond::gpu. GLSL never reads this
// file (its includers take it only under __cplusplus).
#ifndef FROND_SHADERS_GLSL_TYPES_H
#define FROND_SHADERS_GLSL_TYPES_H

#include <cstdint>

#include <glm/glm.hpp>

namespace frond::gpu {
using uint = uint32_t;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using ivec2 = glm::ivec2;
using ivec4 = glm::ivec4;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
}  // namespace frond::gpu

#endif
