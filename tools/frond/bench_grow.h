// frond bench --paths grow: how long a plant and a field take to build, without a device.
#pragma once

#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace frond::cli {

// Why --paths is not a list of gpu, cpu, static, motion, grow (grow alone), if it is not.
Status checkBenchPaths(const std::string& paths);

// For each plant count: a single plant's derive, mesh and cut (one thread, from growPlant and
// segmentPlant + tagVertices), the whole field built as render builds it (the model's
// variants grown in parallel, laid out, cut) and its motion started, apart, `repeats` times each,
// printed as min, median and max; written as JSON to `json` when set. Returns the exit code.
int runGrowBench(Scene scene, const std::vector<int>& counts, int repeats, const std::string& json);

}  // namespace frond::cli
