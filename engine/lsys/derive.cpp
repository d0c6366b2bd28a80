// derive(): parallel rewriting of a module string (ABOP chapter 1), two strings swapped per
// step. Each module looks up the rules of its symbol (a table of 256), takes the first whose
// predecessor, contexts and condition match in file order (a stochastic group: one draw among
// its matching rules), and appends its successor; modules no rule matches are copied.
#include <algorithm>
#include <cstdio>

#include "engine/lsys/grammar_rules.h"

namespace frond::lsys {
namespace {

constexpr uint32_t kNoPartner = UINT32_MAX;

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
    const Grammar& grammar;
    const CompiledRules& rules;
    const DeriveLimits& limits;
    uint64_t rng;
    std::vector<float> stack;
    float bound[kMaxSlots] = {};
    std::vector<uint32_t> partner;  // per module of the current string: its matching bracket
    std::vector<uint32_t> opens;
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
    void findPartners(const ModuleString& s);
    bool leftMatches(const Rule& r, const ModuleString& s, size_t i);
    bool rightMatches(const Rule& r, const ModuleString& s, size_t i);
    bool conditionHolds(const Rule& r, bool& holds);
    const Rule* choose(const ModuleString& s, size_t i, bool& ok);
    const Rule* chooseInGroup(const std::vector<int>& list, size_t from, bool& ok);
    bool produce(const std::vector<Product>& successor, int line, ModuleString& next);
    bool rewrite(const ModuleString& cur, ModuleString& next);
};

void Deriver::findPartners(const ModuleString& s) {
    partner.assign(s.size(), kNoPartner);
    opens.clear();
    for (size_t i = 0; i < s.size(); ++i) {
        const char c = s.modules[i].symbol;
        if (c == '[') {
            opens.push_back(uint32_t(i));
        } else if (c == ']' && !opens.empty()) {
            partner[i] = opens.back();
            partner[opens.back()] = uint32_t(i);
            opens.pop_back();
        }
    }
}

// ABOP 1.8: the left context is searched toward the root, skipping ignored symbols and whole
// branches (a ']' to its '['), stepping out of the branch the module is in over its '['.
bool Deriver::leftMatches(const Rule& r, const ModuleString& s, size_t i) {
    size_t j = i;
    for (size_t k = r.left.size(); k > 0;) {
        if (j == 0) return false;
        const Module& m = s.modules[--j];
        if (m.symbol == ']') {
            if (partner[j] == kNoPartner) return false;
            j = partner[j];
            continue;
        }
        if (m.symbol == '[' || rules.ignored[static_cast<unsigned char>(m.symbol)]) continue;
        if (!same(r.left[k - 1], m)) return false;
        bind(r.left[k - 1], s, m);
        --k;
    }
    return true;
}

// ABOP 1.8: the right context may be a bracketed pattern (S > G[H]M). A '[' of the pattern
// enters the string's branch there; its ']' skips the rest of that branch; other branches of
// the string and ignored symbols are skipped; the end of the module's own branch ends it.
bool Deriver::rightMatches(const Rule& r, const ModuleString& s, size_t i) {
    const size_t n = s.size();
    size_t j = i + 1;
    for (size_t k = 0; k < r.right.size();) {
        const Pattern& p = r.right[k];
        if (p.symbol == ']') {
            while (j < n && s.modules[j].symbol != ']') {
                if (s.modules[j].symbol == '[' && (j = partner[j]) == kNoPartner) return false;
                ++j;
            }
            if (j >= n) return false;
            ++j, ++k;
            continue;
        }
        if (j >= n) return false;
        const Module& m = s.modules[j];
        if (m.symbol == '[') {
            if (p.symbol == '[') {
                ++j, ++k;
            } else {
                if (partner[j] == kNoPartner) return false;
                j = partner[j] + 1;
            }
            continue;
        }
        if (m.symbol == ']') return false;
        if (rules.ignored[static_cast<unsigned char>(m.symbol)]) {
            ++j;
            continue;
        }
        if (!same(p, m)) return false;
        bind(p, s, m);
        ++j, ++k;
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
    if (rules.contexts) findPartners(cur);
    uint64_t modules = 0, params = 0;
    bool counting = false;
    for (size_t i = 0; i < cur.size(); ++i) {
        const Module& m = cur.modules[i];
        bool ok = true;
        const Rule* r = rules.bySymbol[static_cast<unsigned char>(m.symbol)].empty() ? nullptr : choose(cur, i, ok);
        if (!ok) return false;
        const uint64_t addModules = r ? r->successor.size() : 1;
        uint64_t addParams = m.count;
        if (r) {
            addParams = 0;
            for (const Product& p : r->successor) addParams += p.count;
        }
        modules += addModules, params += addParams;
        counting = counting || modules > limits.maxModules || params > limits.maxParams;
        if (counting) continue;
        makeRoom(next.modules, size_t(addModules), limits.maxModules);
        makeRoom(next.params, size_t(addParams), limits.maxParams);
        if (r) {
            if (!produce(r->successor, r->line, next)) return false;
        } else {
            next.modules.push_back({m.symbol, m.count, m.name, uint32_t(next.params.size())});
            next.params.insert(next.params.end(), cur.params.begin() + m.first,
                               cur.params.begin() + m.first + m.count);
        }
    }
    if (modules > limits.maxModules) return error = over(step, grammar.file, modules, limits.maxModules, "modules"), false;
    if (params > limits.maxParams) return error = over(step, grammar.file, params, limits.maxParams, "parameters"), false;
    return true;
}

}  // namespace

Result<ModuleString> derive(const Grammar& grammar, uint32_t seed, const DeriveLimits& limits) {
    if (!grammar.compiled) return Error{grammar.file + ": no rules (the grammar was not read)"};
    const CompiledRules& rules = *grammar.compiled;
    Deriver d{grammar, rules, limits, seed};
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
    for (d.step = 1; d.step <= grammar.steps; ++d.step) {
        if (!d.rewrite(cur, next)) return Error{d.error};
        std::swap(cur, next);
    }
    return cur;
}

}  // namespace frond::lsys
