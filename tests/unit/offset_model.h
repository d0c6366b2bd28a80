// The generated plant as a model whose geometry lies `offset` away from its origin, as a file
// exported from a larger scene is: for the placement and ground tests of placing by footprint.
#pragma once

#include <memory>

#include <glm/glm.hpp>

#include "engine/model/model.h"
#include "engine/plant/plant.h"

namespace frond::test {

inline std::shared_ptr<ModelMesh> offsetPlantModel(const PlantDef& def, glm::vec3 offset) {
    auto model = std::make_shared<ModelMesh>();
    model->plant = generatePlant(def);
    for (glm::vec3& p : model->plant.positions) p += offset;
    for (Part& part : model->plant.parts) {
        part.axisStart += offset;
        part.axisEnd += offset;
        for (glm::vec3& c : part.curve) c += offset;
    }
    model->colors.assign(model->plant.positions.size(), glm::vec4(1.0f));
    return model;
}

}  // namespace frond::test
