// Reading a grammar file and printing a derived string; the reader itself is grammar_parse.cpp,
// the derivation derive.cpp.
#include "engine/lsys/grammar.h"

#include <cstdio>

#include "engine/base/input_file.h"

namespace frond::lsys {

std::string formatModules(const ModuleString& s) {
    std::string out;
    out.reserve(s.size() * 2);
    char number[32];
    for (const Module& m : s.modules) {
        out += m.symbol;
        if (m.symbol == '~' && m.name < s.names.size()) out += s.names[m.name];
        if (m.count == 0) continue;
        out += '(';
        for (int i = 0; i < m.count; ++i) {
            std::snprintf(number, sizeof number, "%g", double(s.param(m, i)));
            if (i > 0) out += ',';
            out += number;
        }
        out += ')';
    }
    return out;
}

Result<Grammar> loadGrammar(const std::string& path) {
    Result<std::string> text = readInputFile(path, kMaxGrammarBytes, "grammar file");
    if (!text) return Error{text.error()};
    return parseGrammar(*text, path);
}

}  // namespace frond::lsys
