// libFuzzer target for the glTF reader: each input is written to a file of its own and loaded
// twice, as a .glb and as a .gltf (loadModel reads paths, and picks the parser from the bytes
// and the extension). Any crash, sanitizer report, hang or runaway allocation is a finding;
// an Error is the expected answer to almost every input.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "engine/model/model.h"

namespace {

std::string gDirectory;

// Limits low enough that a fuzzed header cannot ask for gigabytes, high enough for the seeds.
frond::ModelOptions fuzzOptions() {
    frond::ModelOptions options = frond::defaultModelOptions();
    options.maxVertices = 200'000;
    options.maxIndices = 600'000;
    options.maxFileBytes = 4u << 20;
    options.maxTextureSize = 1024;
    return options;
}

void load(const std::string& path, const uint8_t* data, size_t size) {
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    frond::Result<frond::ModelMesh> model = frond::loadModel(path, fuzzOptions());
    if (model && model->plant.parts.size() != model->partInfo.size()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    char pattern[] = "/tmp/frond_fuzz_model_XXXXXX";  // a directory per process: -jobs=N is safe
    if (!mkdtemp(pattern)) std::abort();
    gDirectory = pattern;
    std::atexit([] {
        std::remove((gDirectory + "/input.glb").c_str());
        std::remove((gDirectory + "/input.gltf").c_str());
        rmdir(gDirectory.c_str());
    });
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    load(gDirectory + "/input.glb", data, size);
    load(gDirectory + "/input.gltf", data, size);
    return 0;
}
