// L-system grammars (.lsys files, docs/lsystem-format.md): the notation of Prusinkiewicz and
// Lindenmayer's "The Algorithmic Beauty of Plants" (ABOP) and cpfg, read into a Grammar and
// derived into a string of modules. Parametric, stochastic and context-sensitive rules; an
// expression language with constants and rand(). The paper's future work: "Algorithms
// involving Lindenmayer-Systems will also be considered". Plain C++; no geometry here
// (engine/lsys/turtle.h interprets the string).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"

namespace frond::lsys {

// One module of a derived string: a one-character symbol with up to kMaxParameters actual
// parameters, stored in ModuleString::params. A predefined surface `~name(args)` has symbol '~'
// and `name` indexing ModuleString::names.
inline constexpr int kMaxParameters = 16;

struct Module {
    char symbol = 0;
    uint8_t count = 0;   // parameters
    uint16_t name = 0;   // '~' only: index into ModuleString::names
    uint32_t first = 0;  // its first parameter in ModuleString::params
};

struct ModuleString {
    std::vector<Module> modules;
    std::vector<float> params;
    std::vector<std::string> names;  // surface names ("leaf", "petal", ...) of '~' modules

    size_t size() const { return modules.size(); }
    float param(const Module& m, int i) const { return params[m.first + uint32_t(i)]; }
};

// The derived string as cpfg prints it: modules in order, parameters in brackets separated by
// commas, numbers in the shortest form that reads back (%g): "F(1)[+(25.7)F(0.5)]~leaf(2,1)".
std::string formatModules(const ModuleString& s);

// What a grammar file sets besides its rules. Angles in degrees; lengths in turtle units.
struct TurtleDef {
    float delta = 90.0f;        // delta: the default angle of + - & ^ \ /
    float length = 1.0f;        // length: the default step of F and f
    float width = 0.1f;         // width: the initial diameter of a stem
    float widthRatio = 0.7f;    // width-ratio: what ! without a parameter multiplies it by
    glm::vec3 tropism{0.0f};    // tropism: X,Y,Z,E (ABOP 2.2); direction in model space
    float elasticity = 0.0f;    //   and E; 0: no tropism
    float height = 0.0f;        // height: metres the plant is scaled to (its rest bounds' height);
                                // 0: one turtle unit is one metre
};

// frond's additions for a plant: colours by index (' selects one), stiffness, sides of a tube.
struct PlantLook {
    std::vector<glm::vec3> colors;  // colors: #rrggbb ... (sRGB in the file, linear here);
                                    // index 0 is the first; empty: a default green palette
    float stiffness = 1.0f;         // stiffness: multiplies every part's rigidity
    float leafStiffness = 1.0f;     // leaf-stiffness: multiplies leaves' only
    int sides = 6;                  // sides: vertices around a stem tube (3 to 16)
};

struct CompiledRules;  // grammar.cpp: the axiom, the rules, their compiled expressions

struct Grammar {
    std::string file;  // as given to loadGrammar / parseGrammar (for messages)
    int steps = 0;     // n: derivation steps
    TurtleDef turtle;
    PlantLook look;
    int rules = 0;     // productions read
    std::shared_ptr<const CompiledRules> compiled;
};

// Limits on a derivation; past any of them derive() fails with an Error naming the step.
struct DeriveLimits {
    uint64_t maxModules = 20'000'000;    // modules of the string after any step
    uint64_t maxParams = 100'000'000;    // parameters of the string after any step
    uint64_t maxRewrites = 200'000'000;  // modules rewritten over all steps (the work: a few
                                         // seconds at most)
};
inline constexpr int kMaxSteps = 1000;  // n: larger is a syntax error

// Reads a .lsys file (through engine/base/input_file.h: a regular file of at most
// kMaxGrammarBytes). A syntax error is an Error "FILE:LINE:COL: what is wrong", one line.
inline constexpr uint64_t kMaxGrammarBytes = 4u << 20;
Result<Grammar> loadGrammar(const std::string& path);
// The same from text; `name` stands for the path in messages.
Result<Grammar> parseGrammar(const std::string& text, const std::string& name);

// Derives grammar.steps steps from the axiom. Deterministic in `seed`: stochastic rules and
// rand() draw from one generator seeded with it. An Error names the file and the step (and the
// rule's line where one is to blame): "FILE: step 3: rule at line 7: division by zero".
Result<ModuleString> derive(const Grammar& grammar, uint32_t seed, const DeriveLimits& limits = {});

}  // namespace frond::lsys
