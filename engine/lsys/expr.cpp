// The expression language of .lsys files (docs/lsystem-format.md): compiled once by recursive
// descent into postfix code, evaluated over a float stack. C's precedence, with ^ (power,
// right-associative) binding tighter than unary minus as in cpfg: -2^2 is -4.
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>

#include "engine/lsys/grammar_rules.h"

namespace frond::lsys {
namespace {

// Deeper nesting than this is refused, so that no input can run the recursive reader out of
// stack.
constexpr int kMaxNesting = 128;

struct Function {
    const char* name;
    Op op;
    int args;
};
constexpr Function kFunctions[] = {
    {"sin", Op::Sin, 1},   {"cos", Op::Cos, 1},     {"tan", Op::Tan, 1},   {"sqrt", Op::Sqrt, 1},
    {"exp", Op::Exp, 1},   {"log", Op::Log, 1},     {"abs", Op::Abs, 1},   {"floor", Op::Floor, 1},
    {"ceil", Op::Ceil, 1}, {"min", Op::Min, 2},     {"max", Op::Max, 2},   {"pow", Op::PowFn, 2},
    {"rand", Op::Rand, 2},
};

bool isNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool isNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

struct Compiler {
    const std::string& text;
    size_t& pos;
    const ExprScope& scope;
    CompiledRules& rules;
    ExprError& error;
    int nesting = 0;
    int depth = 0;  // of the stack after the code emitted so far

    bool fail(size_t at, std::string what) {
        if (error.what.empty()) error = {at, std::move(what)};
        return false;
    }
    void skipSpace() {
        while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
    }
    // Whether the next characters are `s` (after spaces); consumes them when they are.
    bool accept(const char* s) {
        skipSpace();
        size_t n = std::char_traits<char>::length(s);
        if (text.compare(pos, n, s) != 0) return false;
        // '<' is not '<=', '-' not the arrow '->', '&' must be '&&', '|' '||'.
        if (n == 1 && pos + 1 < text.size()) {
            const char next = text[pos + 1];
            if ((s[0] == '<' || s[0] == '>' || s[0] == '!' || s[0] == '=') && next == '=') return false;
            if (s[0] == '-' && (next == '>' || (next == '-' && pos + 2 < text.size() && text[pos + 2] == '>')))
                return false;
        }
        pos += n;
        return true;
    }
    void emit(Op op, int stackChange, uint32_t arg = 0, float value = 0) {
        rules.code.push_back({op, arg, value});
        depth += stackChange;
        rules.maxStack = std::max(rules.maxStack, depth);
    }

    bool binaryLevel(bool (Compiler::*next)(), std::initializer_list<std::pair<const char*, Op>> ops) {
        if (!(this->*next)()) return false;
        for (;;) {
            const std::pair<const char*, Op>* found = nullptr;
            for (const auto& o : ops)
                if (accept(o.first)) {
                    found = &o;
                    break;
                }
            if (!found) return true;
            if (!(this->*next)()) return false;
            emit(found->second, -1);
        }
    }
    bool logical(bool (Compiler::*next)(), const char* token, Op jump) {
        if (!(this->*next)()) return false;
        while (accept(token)) {
            const size_t at = rules.code.size();
            emit(jump, -1);
            if (!(this->*next)()) return false;
            emit(Op::Bool, 0);
            rules.code[at].arg = uint32_t(rules.code.size());
        }
        return true;
    }
    bool orExpr() { return logical(&Compiler::andExpr, "||", Op::OrJump); }
    bool andExpr() { return logical(&Compiler::equality, "&&", Op::AndJump); }
    bool equality() { return binaryLevel(&Compiler::relation, {{"==", Op::Eq}, {"!=", Op::Ne}}); }
    bool relation() {
        return binaryLevel(&Compiler::sum, {{"<=", Op::Le}, {">=", Op::Ge}, {"<", Op::Lt}, {">", Op::Gt}});
    }
    bool sum() { return binaryLevel(&Compiler::product, {{"+", Op::Add}, {"-", Op::Sub}}); }
    bool product() { return binaryLevel(&Compiler::unary, {{"*", Op::Mul}, {"/", Op::Div}, {"%", Op::Mod}}); }

    bool unary() {
        if (++nesting > kMaxNesting) return fail(pos, "expression nested more than 128 deep");
        bool ok = true;
        if (accept("-")) {
            ok = unary() && (emit(Op::Neg, 0), true);
        } else if (accept("!")) {
            ok = unary() && (emit(Op::Not, 0), true);
        } else if (accept("+")) {
            ok = unary();
        } else {
            ok = power();
        }
        --nesting;
        return ok;
    }
    bool power() {
        if (!primary()) return false;
        if (!accept("^")) return true;
        if (!unary()) return false;  // right-associative: 2^3^2 is 2^9
        emit(Op::Pow, -1);
        return true;
    }

    bool number() {
        // from_chars, not strtod: the same in every locale.
        const char* begin = text.data() + pos;
        double v = 0;
        const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), v);
        if (ec == std::errc::invalid_argument) return fail(pos, "expected a number");
        if (ec == std::errc::result_out_of_range || !std::isfinite(float(v)))
            return fail(pos, "number out of range");
        pos += size_t(end - begin);
        emit(Op::Number, 1, 0, float(v));
        return true;
    }
    bool call(size_t at, const std::string& name) {
        const Function* f = nullptr;
        for (const Function& g : kFunctions)
            if (name == g.name) f = &g;
        if (!f) return fail(at, "unknown function '" + name + "'");
        int args = 0;
        if (!accept(")")) {
            do {
                if (!orExpr()) return false;
                ++args;
            } while (accept(","));
            if (!accept(")")) return fail(pos, "expected ',' or ')' in the arguments of " + name + "()");
        }
        if (args != f->args)
            return fail(at, name + "() takes " + std::to_string(f->args) + " argument" +
                                (f->args == 1 ? "" : "s") + ", not " + std::to_string(args));
        emit(f->op, 1 - args);
        return true;
    }
    bool name() {
        const size_t at = pos;
        while (pos < text.size() && isNameChar(text[pos])) ++pos;
        const std::string id = text.substr(at, pos - at);
        if (accept("(")) return call(at, id);
        if (scope.params)
            for (size_t i = 0; i < scope.params->size(); ++i)
                if ((*scope.params)[i] == id) {
                    emit(Op::Slot, 1, uint32_t(i));
                    return true;
                }
        if (scope.constants)
            for (const auto& [constant, value] : *scope.constants)
                if (constant == id) {
                    emit(Op::Number, 1, 0, value);
                    return true;
                }
        return fail(at, "unknown name '" + id + "'");
    }
    bool primary() {
        skipSpace();
        if (pos >= text.size()) return fail(pos, "expected an expression");
        const char c = text[pos];
        if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
        if (isNameStart(c)) return name();
        if (accept("(")) {
            if (++nesting > kMaxNesting) return fail(pos, "expression nested more than 128 deep");
            if (!orExpr()) return false;
            --nesting;
            if (!accept(")")) return fail(pos, "expected ')'");
            return true;
        }
        return fail(pos, std::string("expected an expression, not '") + c + "'");
    }
};

float degrees(float a) { return a * (std::numbers::pi_v<float> / 180.0f); }

}  // namespace

bool compileExpr(const std::string& text, size_t& pos, const ExprScope& scope, CompiledRules& rules,
                 Expr& out, ExprError& error) {
    Compiler c{text, pos, scope, rules, error};
    out.begin = uint32_t(rules.code.size());
    if (!c.orExpr()) return false;
    out.end = uint32_t(rules.code.size());
    c.skipSpace();
    return true;
}

bool evalExpr(const CompiledRules& rules, Expr e, const float* slots, float* stack, uint64_t& rng,
              float& out, const char** why) {
    int top = -1;  // stack[top] is the top
    const Instr* code = rules.code.data();
    for (uint32_t i = e.begin; i < e.end; ++i) {
        const Instr& in = code[i];
        float& a = stack[top > 0 ? top - 1 : 0];  // left operand of a binary op
        const float b = top >= 0 ? stack[top] : 0.0f;
        switch (in.op) {
        case Op::Number: stack[++top] = in.value; break;
        case Op::Slot: stack[++top] = slots[in.arg]; break;
        case Op::Add: a = a + b, --top; break;
        case Op::Sub: a = a - b, --top; break;
        case Op::Mul: a = a * b, --top; break;
        case Op::Div:
            if (b == 0.0f) return *why = "division by zero", false;
            a = a / b, --top;
            break;
        case Op::Mod:
            if (b == 0.0f) return *why = "% by zero", false;
            a = std::fmod(a, b), --top;
            break;
        case Op::Pow:
        case Op::PowFn: a = std::pow(a, b), --top; break;
        case Op::Neg: stack[top] = -b; break;
        case Op::Not: stack[top] = b == 0.0f ? 1.0f : 0.0f; break;
        case Op::Lt: a = a < b ? 1.0f : 0.0f, --top; break;
        case Op::Le: a = a <= b ? 1.0f : 0.0f, --top; break;
        case Op::Gt: a = a > b ? 1.0f : 0.0f, --top; break;
        case Op::Ge: a = a >= b ? 1.0f : 0.0f, --top; break;
        case Op::Eq: a = a == b ? 1.0f : 0.0f, --top; break;
        case Op::Ne: a = a != b ? 1.0f : 0.0f, --top; break;
        case Op::AndJump:
            if (b == 0.0f) i = in.arg - 1;  // leaves the 0
            else --top;
            break;
        case Op::OrJump:
            if (b != 0.0f) stack[top] = 1.0f, i = in.arg - 1;
            else --top;
            break;
        case Op::Bool: stack[top] = b != 0.0f ? 1.0f : 0.0f; break;
        case Op::Sin: stack[top] = std::sin(degrees(b)); break;
        case Op::Cos: stack[top] = std::cos(degrees(b)); break;
        case Op::Tan: stack[top] = std::tan(degrees(b)); break;
        case Op::Sqrt: stack[top] = std::sqrt(b); break;
        case Op::Exp: stack[top] = std::exp(b); break;
        case Op::Log: stack[top] = std::log(b); break;
        case Op::Abs: stack[top] = std::fabs(b); break;
        case Op::Floor: stack[top] = std::floor(b); break;
        case Op::Ceil: stack[top] = std::ceil(b); break;
        case Op::Min: a = std::min(a, b), --top; break;
        case Op::Max: a = std::max(a, b), --top; break;
        case Op::Rand: a = a + (b - a) * nextUniform(rng), --top; break;
        }
    }
    out = stack[0];
    if (!std::isfinite(out)) return *why = "the result is not a finite number", false;
    return true;
}

}  // namespace frond::lsys
