// libFuzzer target for the grammar reader and the derivation: every input is .lsys text to
// parseGrammar and, when it reads, to derive() under small limits, which must answer with a
// string or an Error and nothing else (no throw escapes, no sanitizer report). The limits keep
// any input within the fuzzer's memory and its -timeout: at most 64 steps (n may say 1,000; the
// later steps run the same code), each over at most 20,000 modules.
#include <algorithm>
#include <cstdint>
#include <string>

#include "engine/lsys/grammar.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    frond::Result<frond::lsys::Grammar> grammar = frond::lsys::parseGrammar(text, "fuzz.lsys");
    if (!grammar) return 0;
    grammar->steps = std::min(grammar->steps, 64);
    frond::lsys::DeriveLimits limits;
    limits.maxModules = 20'000;
    limits.maxParams = 100'000;
    frond::Result<frond::lsys::ModuleString> string = frond::lsys::derive(*grammar, 1, limits);
    if (string) (void)frond::lsys::formatModules(*string);
    return 0;
}
