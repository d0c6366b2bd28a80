// Private to engine/lsys's grammar reader and derivation: what a .lsys file compiles to. The
// expressions are postfix code over a float stack with formal parameters resolved to slots and
// constants folded to numbers when read, so that derive() evaluates them without a lookup or an
// allocation per module.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/lsys/grammar.h"

namespace frond::lsys {

enum class Op : uint8_t {
    Number, Slot, Add, Sub, Mul, Div, Mod, Pow, Neg, Not, Lt, Le, Gt, Ge, Eq, Ne,
    AndJump,  // a && b: 0 left on the stack and a jump past b when a is 0
    OrJump,   // a || b: 1 left and a jump past b when a is not 0
    Bool,     // b of a && b or a || b as 0 or 1
    Sin, Cos, Tan, Sqrt, Exp, Log, Abs, Floor, Ceil, Min, Max, PowFn, Rand,
};

struct Instr {
    Op op = Op::Number;
    uint32_t arg = 0;  // Slot: the bound parameter; AndJump, OrJump: the instruction to go on at
    float value = 0;   // Number
};

// One expression: code[begin, end) of CompiledRules::code.
struct Expr {
    uint32_t begin = 0, end = 0;
};

// A module of a predecessor or a context: its parameters are formal names bound to slots
// first, first+1, ... of the rule's bound parameters.
struct Pattern {
    char symbol = 0;
    uint8_t count = 0;
    uint16_t name = 0;  // '~' only
    uint8_t first = 0;
};

// A module of the axiom or a successor: its parameters are expressions exprs[first, first+count).
struct Product {
    char symbol = 0;
    uint8_t count = 0;
    uint16_t name = 0;  // '~' only
    uint32_t first = 0;
    int line = 0, col = 0;  // where it was read (parse-time checks)
};

struct Rule {
    int line = 0;
    Pattern pred;
    std::vector<Pattern> left;   // left context in the order written
    std::vector<Pattern> right;  // right context, '[' and ']' included
    int condition = -1;          // index into exprs; -1: none
    std::vector<Product> successor;
    float probability = 1.0f;
    int group = -1;  // stochastic group (rules of one predecessor with probabilities); -1: none
    int slots = 0;   // formal parameters of left, pred and right together
    uint32_t successorParams = 0;  // parameters of the successor's modules together
};

inline constexpr int kMaxSlots = 64;  // formal parameters of one rule, contexts included

struct CompiledRules {
    std::vector<Instr> code;
    std::vector<Expr> exprs;
    std::vector<Product> axiom;
    std::vector<Rule> rules;                   // in file order
    std::array<std::vector<int>, 256> bySymbol;  // rules of each predecessor symbol, file order
    std::array<bool, 256> ignored{};           // ignore: symbols
    bool leftContexts = false;                 // some rule has a left context
    bool rightContexts = false;                // ... a right context
    bool bracketContexts = false;              // ... a right context with '[' or ']'
    int maxStack = 1;                          // deepest stack of any expression
};

// The surface names of '~' (Module::name indexes this list).
inline const std::vector<std::string>& surfaceNames() {
    static const std::vector<std::string> names{"leaf", "petal", "blade"};
    return names;
}

// Where an expression is read from: the line's text, the position in it, and the names it may
// use. Used by the reader; compileExpr appends to rules.code and returns an Expr.
struct ExprScope {
    const std::vector<std::pair<std::string, float>>* constants = nullptr;
    const std::vector<std::string>* params = nullptr;  // formal parameters, by slot
};

// Compiles the expression at text[pos] up to the first token it cannot continue with (',' ')'
// ':' the arrow or the end); pos moves past it. An error is "COL: what" with a 1-based column.
struct ExprError {
    size_t pos = 0;
    std::string what;
};
bool compileExpr(const std::string& text, size_t& pos, const ExprScope& scope, CompiledRules& rules,
                 Expr& out, ExprError& error);

// Evaluates `e` with `slots` bound; rand() draws from the generator state `rng`. `stack` has
// room for rules.maxStack floats. False on division (or %) by zero or a result that is not
// finite, with *why saying which.
bool evalExpr(const CompiledRules& rules, Expr e, const float* slots, float* stack, uint64_t& rng,
              float& out, const char** why);

// The generator of derive(): splitmix64, the same numbers on every machine.
inline uint64_t nextRandom(uint64_t& state) {
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
// Uniform in [0, 1), from the top 24 bits (exact in a float).
inline float nextUniform(uint64_t& state) { return float(nextRandom(state) >> 40) * (1.0f / 16777216.0f); }

}  // namespace frond::lsys
