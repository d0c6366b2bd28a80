// The wind field of a scene's wind.field (WindFieldDef) as the stage samples it: the constants
// of shaders/wind_field.h's law, its scrolls at a time, and the wind at a place. The law itself
// is in that header, which C++ and the compute shader both compile.
#pragma once

#include <glm/glm.hpp>

#include "engine/scene/scene.h"

namespace frond {

// windFieldAt's constants (shaders/wind_field.h) for `def`, the mean wind's horizontal
// direction taken from `mean` (+x when it has none, as the gust front's delays take it).
struct WindFieldLaw {
    glm::vec4 axis{0.0f};
    glm::vec4 gusts{0.0f};
    uint32_t seed = 0;
};
WindFieldLaw windFieldLaw(const WindFieldDef& def, glm::vec3 mean);

// The mean wind's horizontal direction (world x, z) of `mean`; +x without one.
glm::vec2 windDirection(glm::vec3 mean);

// How far the turbulence (x, cells) and the gust fronts (y, spacings) have scrolled downwind at
// time t (s), computed in double and wrapped every FROND_WIND_TILE, so the floats stay exact.
glm::vec2 windFieldScroll(const WindFieldDef& def, double t);

// The wind at world x-z place `place` over the mean wind `mean` (world), at scrolls `scroll`.
glm::vec3 sampleWindField(const WindFieldLaw& law, glm::vec2 place, glm::vec2 scroll, glm::vec3 mean);

}  // namespace frond
