// derive(): parallel rewriting of a module string (ABOP chapter 1), two strings swapped per
// step. Each module looks up the rules of its symbol (a table of 256), takes the first whose
// predecessor, contexts and condition match in file order (a stochastic group: one draw among
// its matching rules), and appends its successor; modules no rule matches are copied.
#include <algorithm>
#include <cstdio>

#include "engine/lsys/grammar_rules.h"

namespace frond::lsys {
namespace {

constexpr uint32_t kNone = UINT32_MAX;

bool same(const Pattern& p, const Module& m) {
    return p.symbol == m.symbol && p.count == m.count && (p.symbol != '~' || p.name == m.name);
}

// Grows `v` for `extra` more elements without passing `cap` (the limit), so that the doubling
// of push_back never allocates past what the limits allow.
template <class T>
void makeRoom(std::vector<T>& v, size_t extra, uint64_t cap) {
    if (v.size() + extra <= v.capacity()) return;
    const uint64_t want = std::max<uint64_t>(uint64_t(v.capacity()) * 2, v.size() + extra);
    v.reserve(size_t(std::min(want, std::max<uint64_t>(cap, v.size() + extra))));
}

struct Deriver {
    Deriver(const Grammar& g, const CompiledRules& r, const DeriveLimits& l, uint64_t seed)
        : grammar(g), rules(r), limits(l), rng(seed) {
        // Module::first is 32 bits: no caller's limit may let the parameters outgrow it.
        limits.maxParams = std::min<uint64_t>(limits.maxParams, UINT32_MAX);
    }

    const Grammar& grammar;
    const CompiledRules& rules;
    DeriveLimits limits;
    uint64_t rng;
    std::vector<float> stack;
    float bound[kMaxSlots] = {};
    // Per module of the current string (derive.cpp's findNeighbours): where context matching
    // goes next. Only those the rules need are made.
    std::vector<uint32_t> before, after, afterAny, closing;
    std::vector<uint32_t> levels, closes;  // scratch of findNeighbours
    std::vector<int> candidates;    // matching rules of a stochastic group
    std::string error;
    int step = 0;
    const char* where = "rule";  // what is to blame for a failed expression: a rule or the axiom

    bool fail(int line, const char* why) {
        error = grammar.file + ": step " + std::to_string(step) + ": " + where + " at line " + std::to_string(line) +
                ": " + why;
        return false;
    }
    void bind(const Pattern& p, const ModuleString& s, const Module& m) {
        for (int q = 0; q < p.count; ++q) bound[p.first + q] = s.params[m.first + uint32_t(q)];
    }
    void findNeighbours(const ModuleString& s);
    bool leftMatches(const Rule& r, const ModuleString& s, size_t i);
    bool rightMatches(const Rule& r, const ModuleString& s, size_t i);
    bool conditionHolds(const Rule& r, bool& holds);
    const Rule* choose(const ModuleString& s, size_t i, bool& ok);
    const Rule* chooseInGroup(const std::vector<int>& list, size_t from, bool& ok);
    bool produce(const std::vector<Product>& successor, int line, ModuleString& next);
    bool rewrite(const ModuleString& cur, ModuleString& next);
};

// The neighbours context matching follows, found for the whole string in one pass each so that
// a context costs its own length and not the runs of ignored symbols and branches it skips
// (a hostile grammar would otherwise make each step quadratic in the string).
void Deriver::findNeighbours(const ModuleString& s) {
    const size_t n = s.size();
    auto ignored = [&](char c) { return c != '[' && c != ']' && rules.ignored[static_cast<unsigned char>(c)]; };
    if (rules.leftContexts) {
        // The left neighbour toward the root: a branch ends, its '[' gives back the neighbour
        // from before it; stepping into a branch keeps the neighbour of its '['.
        before.resize(n);
        levels.clear();
        uint32_t last = kNone;
        for (size_t i = 0; i < n; ++i) {
            before[i] = last;
            const char c = s.modules[i].symbol;
            if (c == '[') {
                levels.push_back(last);
            } else if (c == ']') {
                last = levels.empty() ? kNone : levels.back();
                if (!levels.empty()) levels.pop_back();
            } else if (!ignored(c)) {
                last = uint32_t(i);
            }
        }
    }
    if (!rules.rightContexts) return;
    // Right to left: the next module at the same level (branches and ignored symbols
    // skipped, kNone at the branch's end), the next symbol of any kind but ignored ones, and
    // the ']' that closes the branch each position is in.
    after.resize(n + 1);
    afterAny.resize(n + 1);
    closing.resize(n + 1);
    after[n] = afterAny[n] = closing[n] = kNone;
    levels.clear();
    closes.clear();
    for (size_t p = n; p-- > 0;) {
        const char c = s.modules[p].symbol;
        afterAny[p] = ignored(c) ? afterAny[p + 1] : uint32_t(p);
        if (c == ']') {
            levels.push_back(after[p + 1]);
            closes.push_back(uint32_t(p));
            after[p] = kNone;
            closing[p] = uint32_t(p);
            continue;
        }
        if (c == '[') {
            after[p] = levels.empty() ? kNone : levels.back();
            if (!levels.empty()) levels.pop_back(), closes.pop_back();
        } else {
            after[p] = ignored(c) ? after[p + 1] : uint32_t(p);
        }
        closing[p] = closes.empty() ? kNone : closes.back();
    }
}

// ABOP 1.8: the left context is searched toward the root, skipping ignored symbols and whole
// branches (a ']' to its '['), stepping out of the branch the module is in over its '['.
bool Deriver::leftMatches(const Rule& r, const ModuleString& s, size_t i) {
    uint32_t j = uint32_t(i);
    for (size_t k = r.left.size(); k > 0; --k) {
        if ((j = before[j]) == kNone) return false;
        const Module& m = s.modules[j];
        if (!same(r.left[k - 1], m)) return false;
        bind(r.left[k - 1], s, m);
    }
    return true;
}

// ABOP 1.8: the right context may be a bracketed pattern (S > G[H]M). A '[' of the pattern
// enters the string's branch there; its ']' skips the rest of that branch; other branches of
// the string and ignored symbols are skipped; the end of the module's own branch ends it.
bool Deriver::rightMatches(const Rule& r, const ModuleString& s, size_t i) {
    uint32_t j = uint32_t(i + 1);
    for (const Pattern& p : r.right) {
        const uint32_t at = p.symbol == ']' ? closing[j] : p.symbol == '[' ? afterAny[j] : after[j];
        if (at == kNone) return false;
        const Module& m = s.modules[at];
        if (p.symbol != ']') {
            if (!same(p, m)) return false;
            bind(p, s, m);
        }
        j = at + 1;
    }
    return true;
}

bool Deriver::conditionHolds(const Rule& r, bool& holds) {
    holds = true;
    if (r.condition < 0) return true;
    float value = 0;
    const char* why = nullptr;
    if (!evalExpr(rules, rules.exprs[size_t(r.condition)], bound, stack.data(), rng, value, &why))
        return fail(r.line, why);
    holds = value != 0.0f;
    return true;
}

// The rule that rewrites module i, or null; ok false on an error (error set).
const Rule* Deriver::choose(const ModuleString& s, size_t i, bool& ok) {
    const Module& m = s.modules[i];
    const std::vector<int>& list = rules.bySymbol[static_cast<unsigned char>(m.symbol)];
    for (size_t at = 0; at < list.size(); ++at) {
        const Rule& r = rules.rules[size_t(list[at])];
        if (!same(r.pred, m)) continue;
        bind(r.pred, s, m);
        if (!r.left.empty() && !leftMatches(r, s, i)) continue;
        if (!r.right.empty() && !rightMatches(r, s, i)) continue;
        bool holds = false;
        if (!(ok = conditionHolds(r, holds))) return nullptr;
        if (!holds) continue;
        if (r.group < 0) return &r;
        return chooseInGroup(list, at, ok);
    }
    return nullptr;
}

// The draw among the rules of list[from]'s stochastic group whose conditions hold. They share
// the predecessor and contexts, so the bound parameters are theirs too.
const Rule* Deriver::chooseInGroup(const std::vector<int>& list, size_t from, bool& ok) {
    const int group = rules.rules[size_t(list[from])].group;
    candidates.clear();
    float total = 0;
    for (size_t at = from; at < list.size(); ++at) {
        const Rule& r = rules.rules[size_t(list[at])];
        if (r.group != group || r.probability <= 0) continue;
        bool holds = at == from;  // list[from]'s condition has been evaluated
        if (!holds && !(ok = conditionHolds(r, holds))) return nullptr;
        if (!holds) continue;
        candidates.push_back(list[at]);
        total += r.probability;
    }
    const Rule* chosen = &rules.rules[size_t(list[from])];
    float u = nextUniform(rng) * total;
    for (int c : candidates) {
        chosen = &rules.rules[size_t(c)];
        if ((u -= chosen->probability) < 0) break;
    }
    return chosen;
}

// Appends `successor` with its parameters evaluated; the caller has made room within the limits.
bool Deriver::produce(const std::vector<Product>& successor, int line, ModuleString& next) {
    for (const Product& p : successor) {
        next.modules.push_back({p.symbol, p.count, p.name, uint32_t(next.params.size())});
        for (uint32_t q = 0; q < p.count; ++q) {
            float value = 0;
            const char* why = nullptr;
            if (!evalExpr(rules, rules.exprs[p.first + q], bound, stack.data(), rng, value, &why))
                return fail(line, why);
            next.params.push_back(value);
        }
    }
    return true;
}

std::string over(int step, const std::string& file, uint64_t count, uint64_t limit, const char* what) {
    return file + ": step " + std::to_string(step) + ": the string grows to " + std::to_string(count) + " " + what +
           ", more than the limit of " + std::to_string(limit);
}

// One step, cur to next. Past a limit it goes on counting without writing, so that the message
// gives the size the string would have had.
bool Deriver::rewrite(const ModuleString& cur, ModuleString& next) {
    next.modules.clear();
    next.params.clear();
    if (rules.leftContexts || rules.rightContexts) findNeighbours(cur);
    uint64_t modules = 0, params = 0;
    bool counting = false;
    for (size_t i = 0; i < cur.size(); ++i) {
        const Module& m = cur.modules[i];
        bool ok = true;
        const Rule* r = rules.bySymbol[static_cast<unsigned char>(m.symbol)].empty() ? nullptr : choose(cur, i, ok);
        if (!ok) return false;
        const uint64_t addModules = r ? r->successor.size() : 1;
        const uint64_t addParams = r ? r->successorParams : m.count;
        modules += addModules, params += addParams;
        counting = counting || modules > limits.maxModules || params > limits.maxParams;
        if (counting) continue;
        makeRoom(next.modules, size_t(addModules), limits.maxModules);
        makeRoom(next.params, size_t(addParams), limits.maxParams);
        if (r) {
            if (!produce(r->successor, r->line, next)) return false;
        } else {
            next.modules.push_back({m.symbol, m.count, m.name, uint32_t(next.params.size())});
            for (uint32_t q = 0; q < m.count; ++q) next.params.push_back(cur.params[m.first + q]);
        }
    }
    if (modules > limits.maxModules) error = over(step, grammar.file, modules, limits.maxModules, "modules");
    else if (params > limits.maxParams) error = over(step, grammar.file, params, limits.maxParams, "parameters");
    return error.empty();
    return true;
}

}  // namespace

Result<ModuleString> derive(const Grammar& grammar, uint32_t seed, const DeriveLimits& limits) {
    if (!grammar.compiled) return Error{grammar.file + ": no rules (the grammar was not read)"};
    const CompiledRules& rules = *grammar.compiled;
    Deriver d(grammar, rules, limits, seed);
    d.stack.resize(size_t(rules.maxStack) + 1);
    ModuleString cur, next;
    cur.names = surfaceNames();
    next.names = cur.names;
    uint64_t params = 0;
    for (const Product& p : rules.axiom) params += p.count;
    if (rules.axiom.size() > limits.maxModules)
        return Error{over(0, grammar.file, rules.axiom.size(), limits.maxModules, "modules")};
    if (params > limits.maxParams) return Error{over(0, grammar.file, params, limits.maxParams, "parameters")};
    cur.modules.reserve(rules.axiom.size());
    cur.params.reserve(size_t(params));
    const int axiomLine = rules.axiom.empty() ? 0 : rules.axiom[0].line;
    d.where = "axiom";
    if (!d.produce(rules.axiom, axiomLine, cur)) return Error{d.error};
    d.where = "rule";
    // The work of a derivation is the modules it rewrites over all its steps: bounded too, so
    // that a string held just under maxModules for a thousand steps is refused, not run for
    // minutes.
    uint64_t rewritten = 0;
    for (d.step = 1; d.step <= grammar.steps; ++d.step) {
        rewritten += cur.modules.size();
        if (rewritten > limits.maxRewrites)
            return Error{grammar.file + ": step " + std::to_string(d.step) + ": the derivation rewrites " +
                         std::to_string(rewritten) + " modules in all, more than the limit of " +
                         std::to_string(limits.maxRewrites) + " (fewer steps, or a string that grows less)"};
        if (!d.rewrite(cur, next)) return Error{d.error};
        std::swap(cur, next);
    }
    return cur;
}

}  // namespace frond::lsys
