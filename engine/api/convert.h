// Between the public API's types (include/frond/frond.hpp) and the engine's: a FieldDesc
// checked field by field into a Scene, the engine's rows and segments into the API's.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "engine/plant/plant.h"
#include "engine/scene/scene.h"
#include "engine/sim/sim.h"
#include "engine/sim/trace.h"
#include "frond/frond.hpp"

namespace frond::api {

inline glm::vec3 toGlm(Vec3 v) { return {v.x, v.y, v.z}; }
inline Vec3 fromGlm(glm::vec3 v) { return {v.x, v.y, v.z}; }

// The scene frond would run for `desc`: its plant, field, motion, wind and forces over the
// defaults. A value out of the scene format's range (docs/scene-format.md) or not finite is an
// InvalidArgument naming the FieldDesc member and the value; files are not read here.
Expected<Scene> sceneOf(const FieldDesc& desc);

TraceRow fromTraceRow(const frond::TraceRow& row);

// Every segment of a plant at rest, with the rigidity its motion state was made with.
std::vector<SegmentRest> restOf(const Skeleton& skeleton, std::span<const Part> parts, const SimState& state);

}  // namespace frond::api
