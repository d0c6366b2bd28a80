// libFuzzer target for the scene reader: every input is JSON text to parseScene, which must
// answer with a Scene or an Error and nothing else (no throw escapes it, no sanitizer report).
#include <cstdint>
#include <string>

#include "engine/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    frond::Result<frond::Scene> scene = frond::parseScene(text, "fuzz.json");
    (void)scene;
    return 0;
}
