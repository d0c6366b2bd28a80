#include "engine/stage/wind_field.h"

#include <cmath>

#include "shaders/wind_field.h"

namespace frond {

glm::vec2 windDirection(glm::vec3 mean) {
    const glm::vec2 dir(mean.x, mean.z);
    return glm::length(dir) > 1e-6f ? glm::normalize(dir) : glm::vec2(1.0f, 0.0f);
}

WindFieldLaw windFieldLaw(const WindFieldDef& def, glm::vec3 mean) {
    const glm::vec2 dir = windDirection(mean);
    WindFieldLaw law;
    law.axis = glm::vec4(dir, 1.0f / def.scale, def.turbulence);
    law.gusts = glm::vec4(def.gustStrength, 1.0f / def.gustSpacing, def.gustWidth / def.gustSpacing, 0.0f);
    law.seed = def.seed;
    return law;
}

glm::vec2 windFieldScroll(const WindFieldDef& def, double t) {
    // Both patterns repeat every FROND_WIND_TILE along the wind, so a whole number of tiles
    // off the scroll is no change.
    auto wrap = [](double x) { return float(x - double(FROND_WIND_TILE) * std::floor(x / double(FROND_WIND_TILE))); };
    return {wrap(t * double(def.speed) / double(def.scale)), wrap(t * double(def.gustSpeed) / double(def.gustSpacing))};
}

glm::vec3 sampleWindField(const WindFieldLaw& law, glm::vec2 place, glm::vec2 scroll, glm::vec3 mean) {
    return gpu::applyWindField(mean, gpu::windFieldAt(place, law.axis, law.gusts, law.seed, scroll));
}

}  // namespace frond
