// The .lsys reader (docs/lsystem-format.md): line by line, comments, #define, header keys and
// rules, compiled into CompiledRules; then the checks that need the whole file (stochastic
// groups adding to 1, parameter counts against the rules and the turtle).
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "engine/base/input_file.h"
#include "engine/lsys/grammar_rules.h"

namespace frond::lsys {
namespace {

constexpr size_t kShown = 40;  // characters of offending text a message shows

bool isSpace(char c) { return c == ' ' || c == '\t'; }
bool isNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool isNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Where the comment of `line` starts: '#' followed by a space, a tab or the end (so #define and
// #4a7a2a are not comments), or '//' as the first text of the line. Not '//' elsewhere: ABOP
// writes rolls as runs of '/' ("S ///// F", figure 1.25).
size_t commentStart(const std::string& line) {
    size_t first = 0;
    while (first < line.size() && isSpace(line[first])) ++first;
    if (line.compare(first, 2, "//") == 0) return first;
    for (size_t i = 0; i < line.size(); ++i)
        if (line[i] == '#' && (i + 1 == line.size() || isSpace(line[i + 1]))) return i;
    return line.size();
}

// The parameter counts (bit k: k parameters) the turtle takes for each symbol
// (docs/lsystem-format.md); 0 for symbols the turtle ignores.
uint32_t turtleCounts(char c) {
    switch (c) {
    case 'F': case 'f': case '+': case '-': case '&': case '^': case '\\': case '/': case '!': case '\'':
        return 0b11;
    case '|': case '$': case '[': case ']': case '{': case '.': case '}': return 0b1;
    case '~': return 0b1111;
    default: return 0;
    }
}

std::string countsText(uint32_t mask) {
    std::string out;
    int last = -1;
    for (int k = 0; k <= kMaxParameters; ++k)
        if (mask & (1u << k)) last = k;
    for (int k = 0; k <= kMaxParameters; ++k)
        if (mask & (1u << k)) out += (out.empty() ? "" : k == last ? " or " : ", ") + std::to_string(k);
    return out;
}

std::string formatNumber(float v) {
    char out[32];
    std::snprintf(out, sizeof out, "%g", double(v));
    return out;
}

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

struct Reader {
    Reader(const std::string& name, Grammar& g, CompiledRules& r) : file(name), grammar(g), rules(r) {}

    const std::string& file;
    Grammar& grammar;
    CompiledRules& rules;
    std::vector<std::pair<std::string, float>> constants;
    std::string error;
    int line = 0;
    std::string text;  // the current line, its comment cut
    size_t pos = 0;
    std::vector<std::pair<std::string, int>> keysSeen;
    bool axiomSeen = false;
    std::vector<std::pair<int, int>> probabilityAt;  // per rule: line and column of ': p'

    bool fail(size_t at, const std::string& what) {
        if (error.empty())
            error = file + ":" + std::to_string(line) + ":" + std::to_string(at + 1) + ": " + what;
        return false;
    }
    bool failExpr(const ExprError& e) { return fail(e.pos, e.what); }
    void skipSpace() {
        while (pos < text.size() && isSpace(text[pos])) ++pos;
    }
    bool atEnd() {
        skipSpace();
        return pos >= text.size();
    }
    // The rest of the line from `at`, cut short, for a message.
    std::string shown(size_t at) const {
        std::string out(1, '\'');  // not "'" + ...: GCC 12 warns falsely (-Wrestrict) on that
        out += shownPrefix(std::string_view(text).substr(std::min(at, text.size())), kShown);
        return out += '\'';
    }
    size_t arrowAt(size_t at) const {
        if (text.compare(at, 3, "-->") == 0) return 3;
        if (text.compare(at, 2, "->") == 0) return 2;
        return 0;
    }

    // A constant expression (numbers and #define constants, no rand) at pos.
    bool constant(float& out) {
        skipSpace();
        const size_t at = pos, codeSize = rules.code.size();
        ExprScope scope{&constants, nullptr};
        Expr e;
        ExprError ee;
        if (!compileExpr(text, pos, scope, rules, e, ee)) return failExpr(ee);
        for (uint32_t i = e.begin; i < e.end; ++i)
            if (rules.code[i].op == Op::Rand) return fail(at, "rand() is not allowed in a constant");
        std::vector<float> stack(size_t(rules.maxStack));
        uint64_t noRandom = 0;
        const char* why = nullptr;
        const bool ok = evalExpr(rules, e, nullptr, stack.data(), noRandom, out, &why);
        rules.code.resize(codeSize);
        return ok || fail(at, std::string(why) + " in " + shown(at));
    }
    bool number(float& out, float low, float high, const char* what) {
        skipSpace();
        const size_t at = pos;
        if (!constant(out)) return false;
        if (!(out >= low && out <= high))
            return fail(at, std::string(what) + " must be in [" + formatNumber(low) + ", " + formatNumber(high) +
                                "], not " + shown(at));
        return true;
    }

    bool unknownSurface() {
        size_t end = pos;
        while (end < text.size() && isNameChar(text[end])) ++end;
        if (end == pos) return fail(pos, "expected a surface name after '~' (~leaf, ~petal, ~blade)");
        return fail(pos, "unknown surface '~" + shownPrefix(std::string_view(text).substr(pos, end - pos), kShown) +
                             "' (known: ~leaf, ~petal, ~blade)");
    }
    bool define();
    bool header();
    bool headerValue(const std::string& key, size_t keyAt);
    bool colors();
    bool ignore();
    bool products(const std::vector<std::string>* params, bool stopAtColon, std::vector<Product>& out);
    bool parameters(const std::vector<std::string>* params, Product& m);
    bool formalParameters(std::vector<std::string>& params, Pattern& p);
    bool patterns(std::vector<std::string>& params, bool brackets, std::vector<Pattern>& out);
    bool rule();
    bool ruleTail(Rule& r, std::vector<std::string>& params);
    bool readLine(const std::string& raw);
    bool groupStochastic();
    bool checkCounts();
};

bool Reader::define() {
    pos = 7;  // past "#define"
    if (pos < text.size() && !isSpace(text[pos])) return fail(0, "unknown directive " + shown(0));
    skipSpace();
    const size_t at = pos;
    if (pos >= text.size() || !isNameStart(text[pos])) return fail(pos, "expected a name after #define");
    while (pos < text.size() && isNameChar(text[pos])) ++pos;
    std::string name = text.substr(at, pos - at);
    for (const auto& c : constants)
        if (c.first == name) return fail(at, "constant '" + shownPrefix(name, kShown) + "' defined twice");
    float value = 0;
    if (!constant(value)) return false;
    if (!atEnd()) return fail(pos, "unexpected " + shown(pos) + " after the value of " + name);
    constants.emplace_back(std::move(name), value);
    return true;
}

bool Reader::header() {
    pos = 0;
    skipSpace();
    const size_t at = pos;
    while (pos < text.size() && (std::isalnum(static_cast<unsigned char>(text[pos])) || text[pos] == '-')) ++pos;
    const std::string key = text.substr(at, pos - at);
    skipSpace();
    if (key.empty() || pos >= text.size() || text[pos] != ':')
        return fail(at, "expected 'key: value' or a rule 'predecessor -> successor', not " + shown(at));
    ++pos;
    for (const auto& [seen, seenLine] : keysSeen)
        if (seen == key)
            return fail(at, "'" + key + "' given twice (first at line " + std::to_string(seenLine) + ")");
    keysSeen.emplace_back(key, line);
    skipSpace();
    if (!headerValue(key, at)) return false;
    return atEnd() || fail(pos, "unexpected " + shown(pos) + " after the value of '" + key + "'");
}

bool Reader::headerValue(const std::string& key, size_t keyAt) {
    TurtleDef& t = grammar.turtle;
    PlantLook& look = grammar.look;
    constexpr float kBig = 1e6f;
    if (key == "n") {
        float n = 0;
        const size_t at = pos;
        if (!number(n, 0, float(kMaxSteps), "n")) return false;
        if (n != std::floor(n)) return fail(at, "n must be a whole number, not " + shown(at));
        grammar.steps = int(n);
        return true;
    }
    if (key == "delta") return number(t.delta, -kBig, kBig, "delta");
    if (key == "length") return number(t.length, 1e-6f, kBig, "length");
    if (key == "width") return number(t.width, 0, kBig, "width");
    if (key == "width-ratio") return number(t.widthRatio, 0, kBig, "width-ratio");
    if (key == "height") return number(t.height, 0, kBig, "height");
    if (key == "stiffness") return number(look.stiffness, 1e-6f, kBig, "stiffness");
    if (key == "leaf-stiffness") return number(look.leafStiffness, 1e-6f, kBig, "leaf-stiffness");
    if (key == "sides") {
        float s = 0;
        const size_t at = pos;
        if (!number(s, 3, 16, "sides")) return false;
        if (s != std::floor(s)) return fail(at, "sides must be a whole number, not " + shown(at));
        look.sides = int(s);
        return true;
    }
    if (key == "tropism") {
        float v[4] = {};
        for (int i = 0; i < 4; ++i) {
            if (i > 0 && (skipSpace(), pos >= text.size() || text[pos++] != ','))
                return fail(pos > 0 ? pos - 1 : 0, "tropism takes X,Y,Z,E");
            if (!number(v[i], -kBig, kBig, "tropism")) return false;
        }
        t.tropism = {v[0], v[1], v[2]};
        t.elasticity = v[3];
        if (v[3] != 0 && v[0] == 0 && v[1] == 0 && v[2] == 0)
            return fail(keyAt, "tropism's direction X,Y,Z is zero");
        return true;
    }
    if (key == "axiom") {
        axiomSeen = true;
        if (atEnd()) return fail(pos, "the axiom is empty");
        return products(nullptr, false, rules.axiom);
    }
    if (key == "ignore") return ignore();
    if (key == "colors") return colors();
    // A rule's label without its arrow reads as a key: say what is missing instead.
    if (key.size() > 1 && key[0] == 'p' && key.find_first_not_of("0123456789", 1) == std::string::npos)
        return fail(keyAt, "rule " + key + " has no '->' (or '-->') between its predecessor and its successor");
    return fail(keyAt, "unknown key '" + shownPrefix(key, kShown) + "'");
}

bool Reader::ignore() {
    for (skipSpace(); pos < text.size(); skipSpace()) {
        const char c = text[pos];
        if (c <= ' ' || c > '~' || c == '(' || c == ')' || c == ',' || c == ':')
            return fail(pos, "expected module symbols, not " + shown(pos));
        rules.ignored[static_cast<unsigned char>(c)] = true;
        ++pos;
    }
    return true;
}

bool Reader::colors() {
    for (skipSpace(); pos < text.size(); skipSpace()) {
        const size_t at = pos;
        unsigned rgb = 0;
        bool ok = text[pos] == '#' && pos + 7 <= text.size();
        for (size_t i = 1; ok && i < 7; ++i) {
            const char c = text[pos + i];
            ok = std::isxdigit(static_cast<unsigned char>(c));
            rgb = rgb * 16 + unsigned(std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : (c | 0x20) - 'a' + 10);
        }
        if (ok && pos + 7 < text.size() && !isSpace(text[pos + 7])) ok = false;
        if (!ok) return fail(at, "expected a colour #rrggbb, not " + shown(at));
        pos += 7;
        if (grammar.look.colors.size() >= 256) return fail(at, "more than 256 colours");
        grammar.look.colors.push_back({srgbToLinear(float((rgb >> 16) & 255) / 255.0f),
                                       srgbToLinear(float((rgb >> 8) & 255) / 255.0f),
                                       srgbToLinear(float(rgb & 255) / 255.0f)});
    }
    return true;
}

// The parenthesised expressions of a module at pos (just past its symbol), if any.
bool Reader::parameters(const std::vector<std::string>* params, Product& m) {
    skipSpace();
    m.first = uint32_t(rules.exprs.size());
    if (pos >= text.size() || text[pos] != '(') return true;
    const size_t open = pos++;
    ExprScope scope{&constants, params};
    for (;;) {
        Expr e;
        ExprError ee;
        if (!compileExpr(text, pos, scope, rules, e, ee)) return failExpr(ee);
        if (m.count == kMaxParameters)
            return fail(open, "a module has at most " + std::to_string(kMaxParameters) + " parameters");
        rules.exprs.push_back(e);
        ++m.count;
        if (pos < text.size() && text[pos] == ',') {
            ++pos;
            continue;
        }
        if (pos < text.size() && text[pos] == ')') break;
        return fail(pos, "expected ',' or ')' in the parameters of '" + std::string(1, m.symbol) + "', not " +
                             (pos < text.size() ? shown(pos) : std::string("the end of the line")));
    }
    ++pos;
    return true;
}

// A surface's name after '~' at pos.
bool surfaceName(const std::string& text, size_t& pos, uint16_t& name) {
    const size_t at = pos;
    while (pos < text.size() && isNameChar(text[pos])) ++pos;
    const std::string id = text.substr(at, pos - at);
    const std::vector<std::string>& names = surfaceNames();
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == id) return name = uint16_t(i), true;
    pos = at;
    return false;
}

bool Reader::products(const std::vector<std::string>* params, bool stopAtColon, std::vector<Product>& out) {
    for (skipSpace(); pos < text.size(); skipSpace()) {
        const char c = text[pos];
        if (c == ':' && stopAtColon) return true;
        if (c <= ' ' || c > '~' || c == '(' || c == ')' || c == ',' || c == ':')
            return fail(pos, "expected a module, not " + shown(pos));
        Product m{c};
        m.line = line;
        m.col = int(pos + 1);
        ++pos;
        if (c == '~' && !surfaceName(text, pos, m.name))
            return unknownSurface();
        if (!parameters(params, m)) return false;
        out.push_back(m);
    }
    return true;
}

// The parenthesised parameter names of a predecessor or context module at pos, if any.
bool Reader::formalParameters(std::vector<std::string>& params, Pattern& p) {
    skipSpace();
    if (pos >= text.size() || text[pos] != '(') return true;
    do {
        ++pos;
        skipSpace();
        const size_t at = pos;
        while (pos < text.size() && isNameChar(text[pos])) ++pos;
        const std::string id = text.substr(at, pos - at);
        const std::string shownId = "'" + shownPrefix(id, kShown) + "'";
        if (id.empty() || !isNameStart(id[0])) return fail(at, "expected a parameter name, not " + shown(at));
        if (std::find(params.begin(), params.end(), id) != params.end())
            return fail(at, "parameter " + shownId + " named twice in one rule");
        for (const auto& k : constants)
            if (k.first == id) return fail(at, "parameter " + shownId + " is also a constant");
        if (p.count == kMaxParameters || params.size() == kMaxSlots)
            return fail(at, "too many parameters (a module takes at most " + std::to_string(kMaxParameters) +
                                ", a rule " + std::to_string(kMaxSlots) + ")");
        params.push_back(id);
        ++p.count;
        skipSpace();
    } while (pos < text.size() && text[pos] == ',');
    if (pos >= text.size() || text[pos] != ')') return fail(pos, "expected ',' or ')' after a parameter name");
    ++pos;
    return true;
}

// Modules with formal parameters (a predecessor or a context) up to '<', '>', ':' or the arrow.
bool Reader::patterns(std::vector<std::string>& params, bool brackets, std::vector<Pattern>& out) {
    for (skipSpace(); pos < text.size() && !arrowAt(pos); skipSpace()) {
        const char c = text[pos];
        if (c == '<' || c == '>' || c == ':') return true;
        if (c <= ' ' || c > '~' || c == '(' || c == ')' || c == ',')
            return fail(pos, "expected a module, not " + shown(pos));
        if (!brackets && (c == '[' || c == ']'))
            return fail(pos, "'" + std::string(1, c) + "' only belongs in a right context");
        Pattern p{c};
        p.first = uint8_t(params.size());
        ++pos;
        if (c == '~' && !surfaceName(text, pos, p.name))
            return unknownSurface();
        if (!formalParameters(params, p)) return false;
        out.push_back(p);
    }
    return true;
}

bool Reader::rule() {
    pos = 0;
    skipSpace();
    if (pos < text.size() && text[pos] == 'p') {  // a label p1:, p12:
        size_t q = pos + 1;
        while (q < text.size() && std::isdigit(static_cast<unsigned char>(text[q]))) ++q;
        size_t r = q;
        while (r < text.size() && isSpace(text[r])) ++r;
        if (q > pos + 1 && r < text.size() && text[r] == ':') pos = r + 1;
    }
    Rule r;
    r.line = line;
    std::vector<std::string> params;
    std::vector<Pattern> modules;
    size_t predAt = (skipSpace(), pos);
    if (!patterns(params, false, modules)) return false;
    if (pos < text.size() && text[pos] == '<') {
        ++pos;
        r.left = std::move(modules);
        modules.clear();
        predAt = (skipSpace(), pos);
        if (!patterns(params, false, modules)) return false;
    }
    if (modules.size() != 1)
        return fail(predAt, modules.empty() ? "expected a predecessor before the arrow"
                                            : "the predecessor is one module (a left context ends with '<')");
    r.pred = modules[0];
    if (pos < text.size() && text[pos] == '>') {
        ++pos;
        if (!patterns(params, true, r.right)) return false;
    }
    if (pos < text.size() && text[pos] == '<') return fail(pos, "a second '<' in one rule");
    if (pos < text.size() && text[pos] == '>') return fail(pos, "a second '>' in one rule");
    // cpfg's '*' context: any context at all, as none.
    for (std::vector<Pattern>* context : {&r.left, &r.right})
        if (context->size() == 1 && (*context)[0].symbol == '*' && (*context)[0].count == 0) context->clear();
    return ruleTail(r, params);
}

// The condition, the arrow, the successor and the probability of a rule.
bool Reader::ruleTail(Rule& r, std::vector<std::string>& params) {
    if (pos < text.size() && text[pos] == ':') {
        ++pos;
        skipSpace();
        if (pos < text.size() && text[pos] == '*') {
            ++pos;  // cpfg's ': *', no condition
        } else {
            Expr e;
            ExprError ee;
            if (!compileExpr(text, pos, ExprScope{&constants, &params}, rules, e, ee)) return failExpr(ee);
            r.condition = int(rules.exprs.size());
            rules.exprs.push_back(e);
        }
    }
    skipSpace();
    const size_t arrow = arrowAt(pos);
    if (!arrow) return fail(pos, "expected '->' after the predecessor, not " + shown(pos));
    pos += arrow;
    if (!products(&params, true, r.successor)) return false;
    probabilityAt.emplace_back(0, 0);
    if (pos < text.size() && text[pos] == ':') {
        ++pos;
        skipSpace();
        probabilityAt.back() = {line, int(pos)};
        if (!number(r.probability, 0, 1, "a probability")) return false;
    }
    if (!atEnd()) return fail(pos, "unexpected " + shown(pos) + " after the successor");
    r.slots = int(params.size());
    for (const Product& m : r.successor) r.successorParams += m.count;
    rules.rules.push_back(std::move(r));
    return true;
}

bool Reader::readLine(const std::string& raw) {
    text = raw;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    text.resize(commentStart(text));
    pos = 0;
    if (atEnd()) return true;
    if (text.compare(pos, 7, "#define") == 0) return define();
    if (text[pos] == '#') return fail(pos, "unknown directive " + shown(pos) + " (a comment is '# ' or '//')");
    for (size_t i = 0; i < text.size(); ++i)
        if (arrowAt(i)) return rule();
    return header();
}

// A key of the rules that form one stochastic group: one predecessor, same contexts.
std::string groupKey(const Rule& r) {
    std::string key;
    auto add = [&](const Pattern& p) {
        key += p.symbol;
        key += char(p.count);
        key += char(p.name);
    };
    add(r.pred);
    key += '<';
    for (const Pattern& p : r.left) add(p);
    key += '>';
    for (const Pattern& p : r.right) add(p);
    return key;
}

bool Reader::groupStochastic() {
    std::map<std::string, int> groups;
    std::vector<double> sums;
    std::vector<size_t> firsts;
    for (size_t i = 0; i < rules.rules.size(); ++i) {
        if (probabilityAt[i].first == 0) continue;
        const auto [it, added] = groups.emplace(groupKey(rules.rules[i]), int(sums.size()));
        if (added) {
            sums.push_back(0);
            firsts.push_back(i);
        }
        rules.rules[i].group = it->second;
        sums[size_t(it->second)] += rules.rules[i].probability;
    }
    for (size_t g = 0; g < sums.size(); ++g) {
        if (std::fabs(sums[g] - 1.0) <= 1e-4) continue;
        const Rule& r = rules.rules[firsts[g]];
        line = probabilityAt[firsts[g]].first;
        char sum[32];
        std::snprintf(sum, sizeof sum, "%g", sums[g]);
        return fail(size_t(probabilityAt[firsts[g]].second),
                    "the probabilities of the rules for '" + std::string(1, r.pred.symbol) + "' add up to " + sum +
                        ", not 1");
    }
    return true;
}

bool Reader::checkCounts() {
    std::array<uint32_t, 256> ruleCounts{};
    for (const Rule& r : rules.rules) ruleCounts[static_cast<unsigned char>(r.pred.symbol)] |= 1u << r.pred.count;
    auto check = [&](const Product& m) {
        const uint32_t byRules = ruleCounts[static_cast<unsigned char>(m.symbol)];
        const uint32_t byTurtle = turtleCounts(m.symbol);
        if ((!byRules && !byTurtle) || ((byRules | byTurtle) & (1u << m.count))) return true;
        line = m.line;
        const std::string what = "'" + std::string(1, m.symbol) + "' with " + std::to_string(m.count) +
                                 " parameter" + (m.count == 1 ? "" : "s");
        if (!byRules) return fail(size_t(m.col - 1), what + ": the turtle's '" + std::string(1, m.symbol) +
                                                           "' takes " + countsText(byTurtle));
        return fail(size_t(m.col - 1), what + ": the rules for it take " + countsText(byRules) +
                                           (byTurtle ? " (the turtle " + countsText(byTurtle) + ")" : ""));
    };
    for (const Product& m : rules.axiom)
        if (!check(m)) return false;
    for (const Rule& r : rules.rules)
        for (const Product& m : r.successor)
            if (!check(m)) return false;
    return true;
}

}  // namespace

Result<Grammar> parseGrammar(const std::string& text, const std::string& name) {
    Grammar grammar;
    grammar.file = name;
    auto rules = std::make_shared<CompiledRules>();
    Reader reader(name, grammar, *rules);
    for (size_t start = 0; start <= text.size();) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        ++reader.line;
        if (!reader.readLine(text.substr(start, end - start))) return Error{reader.error};
        start = end + 1;
    }
    if (!reader.axiomSeen) return Error{name + ":1:1: no axiom (a line 'axiom: MODULES')"};
    if (!reader.groupStochastic() || !reader.checkCounts()) return Error{reader.error};
    for (size_t i = 0; i < rules->rules.size(); ++i) {
        const Rule& r = rules->rules[i];
        rules->bySymbol[static_cast<unsigned char>(r.pred.symbol)].push_back(int(i));
        rules->leftContexts = rules->leftContexts || !r.left.empty();
        rules->rightContexts = rules->rightContexts || !r.right.empty();
        for (const Pattern& p : r.right)
            if (p.symbol == '[' || p.symbol == ']') rules->bracketContexts = true;
    }
    grammar.rules = int(rules->rules.size());
    grammar.compiled = std::move(rules);
    return grammar;
}

}  // namespace frond::lsys
