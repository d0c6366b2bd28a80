// What a frond::api::Field holds: the scene it was made from and the stage running it. Shared
// by frond::motion (field.cpp) and frond::renderer (renderer.cpp), which draws the stage.
#pragma once

#include <cstdint>

#include "engine/scene/scene.h"
#include "engine/stage/stage.h"
#include "frond/frond.hpp"

namespace frond::api {

struct Field::Impl {
    Scene scene;
    Stage stage;
    int64_t windSince = 0;  // the step from which the wind last set blows (sample's wind)
};

}  // namespace frond::api
