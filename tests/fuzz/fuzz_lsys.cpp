// libFuzzer target for the grammar reader, the derivation and the turtle and mesher: every input
// is .lsys text to parseGrammar and, when it reads, to growPlant (derive(), the turtle, the
// meshes) and the run-time cut, under small limits; each must answer with a value or an Error
// and nothing else (no throw escapes, no sanitizer report). The limits keep any input within the
// fuzzer's memory and its -timeout: at most 64 steps (n may say 1,000; the later steps run the
// same code), each over at most 20,000 modules, a plant of at most 20,000 segments.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/lsys/grow.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    frond::Result<frond::lsys::Grammar> grammar = frond::lsys::parseGrammar(text, "fuzz.lsys");
    if (!grammar) return 0;
    grammar->steps = std::min(grammar->steps, 64);
    frond::lsys::GrowLimits limits;
    limits.derive.maxModules = 20'000;
    limits.derive.maxParams = 100'000;
    limits.maxSegments = 20'000;
    limits.maxVertices = 200'000;
    frond::Result<frond::lsys::ModuleString> string = frond::lsys::derive(*grammar, 1, limits.derive);
    if (!string) return 0;
    (void)frond::lsys::formatModules(*string);
    constexpr int kSegments = 4;
    frond::Result<frond::lsys::GrownPlant> plant = frond::lsys::growPlant(*grammar, *string, kSegments, limits);
    if (!plant) return 0;
    const frond::Skeleton skeleton = frond::segmentPlant(plant->model.plant, kSegments);
    std::vector<uint32_t> tags;
    frond::tagVertices(plant->model.plant, skeleton, tags);
    return 0;
}
