// Module strings written inline in the turtle and grow tests, without the grammar reader:
// "F(1)+[~leaf(2,0.4,20)]" as formatModules prints them (numbers only, no expressions).
#pragma once

#include <cctype>
#include <cstdlib>
#include <string>

#include "engine/lsys/grammar.h"

namespace frond::test {

inline lsys::ModuleString modules(const std::string& text) {
    lsys::ModuleString s;
    size_t i = 0;
    while (i < text.size()) {
        if (std::isspace(static_cast<unsigned char>(text[i]))) {
            ++i;
            continue;
        }
        lsys::Module m;
        m.symbol = text[i++];
        m.first = static_cast<uint32_t>(s.params.size());
        if (m.symbol == '~') {
            std::string name;
            while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) name += text[i++];
            m.name = static_cast<uint16_t>(s.names.size());
            s.names.push_back(name);
        }
        if (i < text.size() && text[i] == '(') {
            ++i;
            while (i < text.size() && text[i] != ')') {
                char* end = nullptr;
                s.params.push_back(std::strtof(text.c_str() + i, &end));
                i = static_cast<size_t>(end - text.c_str());
                ++m.count;
                if (i < text.size() && text[i] == ',') ++i;
            }
            ++i;  // ')'
        }
        s.modules.push_back(m);
    }
    return s;
}

inline std::string repeated(const std::string& text, int count) {
    std::string out;
    out.reserve(text.size() * static_cast<size_t>(count));
    for (int i = 0; i < count; ++i) out += text;
    return out;
}

}  // namespace frond::test
