// Placeholder until the grammar reader lands (issue 19).
#include "engine/lsys/grammar.h"

namespace frond::lsys {

std::string formatModules(const ModuleString&) { return {}; }
Result<Grammar> loadGrammar(const std::string& path) { return Error{path + ": grammar reader not built yet"}; }
Result<Grammar> parseGrammar(const std::string&, const std::string& name) { return Error{name + ": grammar reader not built yet"}; }
Result<ModuleString> derive(const Grammar& g, uint32_t, const DeriveLimits&) { return Error{g.file + ": not built yet"}; }

}  // namespace frond::lsys
