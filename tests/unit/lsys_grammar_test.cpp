// The .lsys reader and derive() (engine/lsys/grammar.h): the examples of Prusinkiewicz and
// Lindenmayer's "The Algorithmic Beauty of Plants" (ABOP) give the strings the book gives, and
// every kind of bad input is one line naming the file and line:column or the step.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/lsys/grammar.h"

namespace frond::lsys {
namespace {

constexpr float kExact = 1e-6f;

// The string `text` derives to with `seed`, formatted; or "ERROR: message".
std::string derived(const std::string& text, uint32_t seed = 1, const DeriveLimits& limits = {}) {
    Result<Grammar> g = parseGrammar(text, "test.lsys");
    if (!g) return "ERROR: " + g.error();
    Result<ModuleString> s = derive(*g, seed, limits);
    if (!s) return "ERROR: " + s.error();
    return formatModules(*s);
}

size_t derivedSize(const std::string& text) {
    Result<Grammar> g = parseGrammar(text, "test.lsys");
    EXPECT_TRUE(g) << g.error();
    if (!g) return 0;
    Result<ModuleString> s = derive(*g, 1);
    EXPECT_TRUE(s) << s.error();
    return s ? s->size() : 0;
}

// The error parseGrammar gives for `text` (empty when it reads).
std::string parseError(const std::string& text) {
    Result<Grammar> g = parseGrammar(text, "bad.lsys");
    return g ? std::string() : g.error();
}

std::string withSteps(const std::string& text, int n) { return "n: " + std::to_string(n) + "\n" + text; }

// ---- the reader ----------------------------------------------------------------------------

TEST(LsysGrammar, ReadsHeaderKeys) {
    Result<Grammar> g = parseGrammar(
        "n: 5\ndelta: 25.7\naxiom: F\nlength: 2\nwidth: 0.2\nwidth-ratio: 0.5\ntropism: 0,-1,0,0.2\n"
        "height: 0.4\nstiffness: 3\nleaf-stiffness: 0.5\nsides: 8\nignore: + -\n",
        "keys.lsys");
    ASSERT_TRUE(g) << g.error();
    EXPECT_EQ(g->steps, 5);
    EXPECT_NEAR(g->turtle.delta, 25.7f, kExact);
    EXPECT_NEAR(g->turtle.length, 2.0f, kExact);
    EXPECT_NEAR(g->turtle.width, 0.2f, kExact);
    EXPECT_NEAR(g->turtle.widthRatio, 0.5f, kExact);
    EXPECT_NEAR(g->turtle.tropism.y, -1.0f, kExact);
    EXPECT_NEAR(g->turtle.elasticity, 0.2f, kExact);
    EXPECT_NEAR(g->turtle.height, 0.4f, kExact);
    EXPECT_NEAR(g->look.stiffness, 3.0f, kExact);
    EXPECT_NEAR(g->look.leafStiffness, 0.5f, kExact);
    EXPECT_EQ(g->look.sides, 8);
    EXPECT_EQ(g->file, "keys.lsys");
}

TEST(LsysGrammar, ColorsAreReadAsSrgbAndStoredLinear) {
    constexpr float kLinear = 1e-4f;
    Result<Grammar> g = parseGrammar("axiom: F\ncolors: #ffffff #000000 #808080\n", "c.lsys");
    ASSERT_TRUE(g) << g.error();
    ASSERT_EQ(g->look.colors.size(), 3u);
    EXPECT_NEAR(g->look.colors[0].r, 1.0f, kLinear);
    EXPECT_NEAR(g->look.colors[1].g, 0.0f, kLinear);
    EXPECT_NEAR(g->look.colors[2].b, 0.2158605f, kLinear);  // ((128/255 + 0.055) / 1.055)^2.4
}

TEST(LsysGrammar, CommentsAreNotDefinesColoursOrRollsOfTheBook) {
    // '//' is a comment only as the first text of a line: ABOP writes rolls as runs of '/'.
    const std::string text =
        "# a comment\n"
        "  // another\n"
        "#define R 2   # R is two\n"
        "colors: #4a7a2a\n"
        "axiom: A(R) S\n"
        "n: 1\n"
        "S -> F ///// F  # ABOP figure 1.25\n";
    EXPECT_EQ(derived(text), "A(2)F/////F");
}

TEST(LsysGrammar, LabelsLongArrowsAndNoConditionAreAccepted) {
    EXPECT_EQ(derived("axiom: A\nn: 2\np1: A --> AB\np2 : B : * -> C\n"), "ABC");
}

TEST(LsysGrammar, FormatModulesPrintsCpfgStyle) {
    EXPECT_EQ(derived("axiom: F(1)[+(25.7)F(0.5)]~leaf(2,1) X ~petal\n"), "F(1)[+(25.7)F(0.5)]~leaf(2,1)X~petal");
}

TEST(LsysGrammar, ExpressionsFollowCsPrecedenceWithPowerAboveUnaryMinus) {
    EXPECT_EQ(derived("axiom: A(1+2*3, -2^2, 2^3^2, 7%3, 10-4-3, 2*(3+4))\n"), "A(7,-4,512,1,3,14)");
    EXPECT_EQ(derived("axiom: A(1<2 && 2<1, 1<2 || 2<1, !0, 3>=3, 3!=3, 2==2)\n"), "A(0,1,1,1,0,1)");
}

TEST(LsysGrammar, FunctionsTakeDegreesAsCpfgDoes) {
    EXPECT_EQ(derived("axiom: A(sin(30), cos(60), tan(45), sqrt(16), abs(-3), floor(2.7), ceil(2.2))\n"),
              "A(0.5,0.5,1,4,3,2,3)");
    EXPECT_EQ(derived("axiom: A(min(2,3), max(2,3), pow(2,10), exp(0), log(1))\n"), "A(2,3,1024,1,0)");
}

TEST(LsysGrammar, ShortCircuitSkipsTheRightOperand) {
    // 1/0 on the right of a false && (or a true ||) is never evaluated, as in C.
    EXPECT_EQ(derived("axiom: A(0 && 1/0, 1 || 1/0)\n"), "A(0,1)");
}

TEST(LsysGrammar, ConstantsMayUseEarlierConstants) {
    EXPECT_EQ(derived("#define A 3\n#define B A*2\naxiom: X(B)\n"), "X(6)");
}

TEST(LsysGrammar, LoadGrammarReadsAFile) {
    char path[] = "/tmp/frond_lsys_testXXXXXX";
    const int fd = mkstemp(path);
    ASSERT_GE(fd, 0);
    const std::string text = "axiom: F\nn: 2\nF -> FF\n";
    ASSERT_EQ(write(fd, text.data(), text.size()), ssize_t(text.size()));
    close(fd);
    Result<Grammar> g = loadGrammar(path);
    unlink(path);
    ASSERT_TRUE(g) << g.error();
    EXPECT_EQ(g->file, path);
    EXPECT_EQ(g->rules, 1);
    EXPECT_EQ(formatModules(*derive(*g, 1)), "FFFF");
}

TEST(LsysGrammar, LoadGrammarRefusesWhatIsNotARegularFile) {
    Result<Grammar> g = loadGrammar("/tmp");
    ASSERT_FALSE(g);
    EXPECT_EQ(g.error(), "/tmp: cannot read grammar file: it is a directory, not a regular file");
}

// ---- errors at parse time: each names file:line:col ----------------------------------------

TEST(LsysGrammar, SyntaxErrorNamesLineAndColumn) {
    EXPECT_EQ(parseError("axiom: F\nF -> F(1\n"),
              "bad.lsys:2:9: expected ',' or ')' in the parameters of 'F', not the end of the line");
}

TEST(LsysGrammar, UnknownKeyIsNamed) {
    EXPECT_EQ(parseError("axiom: F\n  angle: 30\n"), "bad.lsys:2:3: unknown key 'angle'");
}

TEST(LsysGrammar, KeyGivenTwiceIsAnError) {
    EXPECT_EQ(parseError("axiom: F\nn: 2\nn: 3\n"), "bad.lsys:3:1: 'n' given twice (first at line 2)");
}

TEST(LsysGrammar, StepsPastTheLimitAreAnError) {
    EXPECT_EQ(parseError("axiom: F\nn: 1001\n"), "bad.lsys:2:4: n must be in [0, 1000], not '1001'");
    EXPECT_EQ(parseError("axiom: F\nn: 2.5\n"), "bad.lsys:2:4: n must be a whole number, not '2.5'");
}

TEST(LsysGrammar, MissingAxiomIsAnError) {
    EXPECT_EQ(parseError("n: 2\n"), "bad.lsys:1:1: no axiom (a line 'axiom: MODULES')");
}

TEST(LsysGrammar, UnknownNameInAnExpressionIsAnError) {
    EXPECT_EQ(parseError("axiom: A(1)\nA(x) -> A(x + y)\n"), "bad.lsys:2:15: unknown name 'y'");
}

TEST(LsysGrammar, UnknownFunctionIsAnError) {
    EXPECT_EQ(parseError("axiom: A(1)\nA(x) -> A(sinh(x))\n"), "bad.lsys:2:11: unknown function 'sinh'");
}

TEST(LsysGrammar, WrongArgumentCountIsAnError) {
    EXPECT_EQ(parseError("axiom: A(min(1))\n"), "bad.lsys:1:10: min() takes 2 arguments, not 1");
}

TEST(LsysGrammar, UnknownSurfaceIsAnError) {
    EXPECT_EQ(parseError("axiom: F ~flower(1)\n"),
              "bad.lsys:1:11: unknown surface '~flower' (known: ~leaf, ~petal, ~blade)");
}

TEST(LsysGrammar, ProbabilitiesNotAddingToOneAreAnError) {
    EXPECT_EQ(parseError("axiom: F\nF -> F[+F]F : 0.5\nF -> F[-F]F : 0.4\n"),
              "bad.lsys:2:15: the probabilities of the rules for 'F' add up to 0.9, not 1");
}

TEST(LsysGrammar, ParameterCountNoRuleTakesIsAnError) {
    EXPECT_EQ(parseError("axiom: A(1)\nA(x) -> B A(x, 2)\n"),
              "bad.lsys:2:11: 'A' with 2 parameters: the rules for it take 1");
}

TEST(LsysGrammar, TurtleModuleWithTooManyParametersIsAnError) {
    EXPECT_EQ(parseError("axiom: F(1, 2)\n"), "bad.lsys:1:8: 'F' with 2 parameters: the turtle's 'F' takes 0 or 1");
    EXPECT_EQ(parseError("axiom: ~leaf(1,2,3,4)\n"),
              "bad.lsys:1:8: '~' with 4 parameters: the turtle's '~' takes 0, 1, 2 or 3");
}

TEST(LsysGrammar, ARuleMayGiveATurtleSymbolMoreParameters) {
    EXPECT_EQ(derived("axiom: F(1,2)\nn: 1\nF(a,b) -> F(a+b)\n"), "F(3)");
}

TEST(LsysGrammar, AParameterNamedTwiceInARuleIsAnError) {
    EXPECT_EQ(parseError("axiom: A(1)B(2)\nA(x) < B(x) -> C\n"), "bad.lsys:2:10: parameter 'x' named twice in one rule");
}

TEST(LsysGrammar, RandInAConstantIsAnError) {
    EXPECT_EQ(parseError("#define R rand(0,1)\naxiom: F\n"), "bad.lsys:1:11: rand() is not allowed in a constant");
}

TEST(LsysGrammar, NestingPastTheLimitIsAnErrorNotACrash) {
    const std::string deep = "axiom: A(" + std::string(100000, '(') + "1" + std::string(100000, ')') + ")\n";
    const std::string error = parseError(deep);
    EXPECT_EQ(error.substr(0, 11), "bad.lsys:1:");
    EXPECT_NE(error.find(": expression nested more than 128 deep"), std::string::npos) << error;
}

// ---- derivation: ABOP's examples -----------------------------------------------------------

// ABOP figure 1.24 a: n=5, delta 25.7, F -> F[+F]F[-F]F.
TEST(LsysDerive, Figure124aGivesTheBooksStrings) {
    const std::string rules = "delta: 25.7\naxiom: F\nF -> F[+F]F[-F]F\n";
    EXPECT_EQ(derived(withSteps(rules, 1)), "F[+F]F[-F]F");
    EXPECT_EQ(derived(withSteps(rules, 2)),
              "F[+F]F[-F]F[+F[+F]F[-F]F]F[+F]F[-F]F[-F[+F]F[-F]F]F[+F]F[-F]F");
}

// ABOP figure 1.24 d: n=7, delta 20, X -> F[+X]F[-X]+X, F -> FF.
TEST(LsysDerive, Figure124dGivesTheBooksStrings) {
    const std::string rules = "delta: 20\naxiom: X\nX -> F[+X]F[-X]+X\nF -> FF\n";
    EXPECT_EQ(derived(withSteps(rules, 1)), "F[+X]F[-X]+X");
    EXPECT_EQ(derived(withSteps(rules, 2)), "FF[+F[+X]F[-X]+X]FF[-F[+X]F[-X]+X]+F[+X]F[-X]+X");
}

// The module counts of all six plants of figure 1.24 at the book's n. For a: 5^5 F's and six
// other modules for each F rewritten, 6 (5^5 - 1) / 4: 3125 + 4686.
TEST(LsysDerive, Figure124ModuleCountsAtTheBooksSteps) {
    struct Plant {
        const char* text;
        size_t modules;
    };
    const Plant plants[] = {
        {"n: 5\naxiom: F\nF -> F[+F]F[-F]F\n", 7811},
        {"n: 5\naxiom: F\nF -> F[+F]F[-F][F]\n", 9373},
        {"n: 4\naxiom: F\nF -> FF-[-F+F+F]+[+F-F-F]\n", 11116},
        {"n: 7\naxiom: X\nX -> F[+X]F[-X]+X\nF -> FF\n", 13956},
        {"n: 7\naxiom: X\nX -> F[+X][-X]FX\nF -> FF\n", 12863},
        {"n: 5\naxiom: X\nX -> F-[[X]+X]+F[+FX]-X\nF -> FF\n", 6263},
    };
    for (const Plant& p : plants) EXPECT_EQ(derivedSize(p.text), p.modules) << p.text;
}

// ABOP figure 1.27: F -> F[+F]F[-F]F : .33 | F[+F]F : .33 | F[-F]F : .34, one step per seed.
TEST(LsysDerive, StochasticFigure127GivesEachRuleItsShare) {
    constexpr int kDerivations = 10000;
    constexpr double kShare = 0.02;  // over 4 standard deviations of a share at 10,000 draws
    Result<Grammar> g = parseGrammar(
        "n: 1\naxiom: F\nF -> F[+F]F[-F]F : 0.33\nF -> F[+F]F : 0.33\nF -> F[-F]F : 0.34\n", "1.27.lsys");
    ASSERT_TRUE(g) << g.error();
    std::array<int, 3> counts{};
    for (uint32_t seed = 0; seed < kDerivations; ++seed) {
        const std::string s = formatModules(*derive(*g, seed));
        if (s == "F[+F]F[-F]F") ++counts[0];
        else if (s == "F[+F]F") ++counts[1];
        else if (s == "F[-F]F") ++counts[2];
        else ADD_FAILURE() << s;
    }
    EXPECT_NEAR(counts[0] / double(kDerivations), 0.33, kShare);
    EXPECT_NEAR(counts[1] / double(kDerivations), 0.33, kShare);
    EXPECT_NEAR(counts[2] / double(kDerivations), 0.34, kShare);
}

TEST(LsysDerive, SameSeedSameStringDifferentSeedDifferentString) {
    const std::string text = "n: 4\naxiom: F\nF -> F[+F]F[-F]F : 0.33\nF -> F[+F]F : 0.33\nF -> F[-F]F : 0.34\n";
    EXPECT_EQ(derived(text, 7), derived(text, 7));
    EXPECT_NE(derived(text, 7), derived(text, 8));
}

TEST(LsysDerive, RandDrawsFromTheSeedWithinItsBounds) {
    const std::string text = "axiom: A(rand(2,3))\n";
    EXPECT_EQ(derived(text, 5), derived(text, 5));
    EXPECT_NE(derived(text, 5), derived(text, 6));
    const float value = std::stof(derived(text, 5).substr(2));
    EXPECT_GE(value, 2.0f);
    EXPECT_LT(value, 3.0f);
}

// ABOP section 1.10.1, figure 1.30: the parametric example and its first steps.
TEST(LsysDerive, ParametricSection110GivesTheBooksSteps) {
    const std::string rules =
        "axiom: B(2)A(4,4)\n"
        "p1: A(x,y) : y <= 3 -> A(x*2, x+y)\n"
        "p2: A(x,y) : y > 3 -> B(x)A(x/y, 0)\n"
        "p3: B(x) : x < 1 -> C\n"
        "p4: B(x) : x >= 1 -> B(x-1)\n";
    EXPECT_EQ(derived(withSteps(rules, 1)), "B(1)B(4)A(1,0)");
    EXPECT_EQ(derived(withSteps(rules, 2)), "B(0)B(3)A(2,1)");
    EXPECT_EQ(derived(withSteps(rules, 3)), "CB(2)A(4,3)");
    EXPECT_EQ(derived(withSteps(rules, 4)), "CB(1)A(8,7)");
    EXPECT_EQ(derived(withSteps(rules, 5)), "CB(0)B(8)A(1.14286,0)");
}

TEST(LsysDerive, APredecessorMatchesOnlyItsParameterCount) {
    EXPECT_EQ(derived("n: 1\naxiom: A A(1) A\nA(x) -> B(x)\nA -> C\n"), "CB(1)C");
}

TEST(LsysDerive, TheFirstMatchingRuleInFileOrderApplies) {
    EXPECT_EQ(derived("n: 1\naxiom: A(5)\nA(x) : x > 3 -> B\nA(x) : x > 1 -> C\nA(x) -> D\n"), "B");
    EXPECT_EQ(derived("n: 1\naxiom: A(2)\nA(x) : x > 3 -> B\nA(x) : x > 1 -> C\nA(x) -> D\n"), "C");
}

// ABOP section 1.8: a signal propagates along a filament, one cell a step.
TEST(LsysDerive, ContextSignalPropagatesOneCellAStep) {
    const std::string rules = "axiom: baaaaaaaa\nb < a -> b\nb -> a\n";
    EXPECT_EQ(derived(withSteps(rules, 1)), "abaaaaaaa");
    EXPECT_EQ(derived(withSteps(rules, 2)), "aabaaaaaa");
    EXPECT_EQ(derived(withSteps(rules, 8)), "aaaaaaaab");
}

// ABOP section 1.8: BC < S > G[H]M matches S in ABC[DE][SG[HI[JK]L]MNO].
TEST(LsysDerive, BracketedContextsMatchAsSection18Says) {
    EXPECT_EQ(derived("n: 1\naxiom: ABC[DE][SG[HI[JK]L]MNO]\nB C < S > G[H]M -> X\n"), "ABC[DE][XG[HI[JK]L]MNO]");
}

TEST(LsysDerive, LeftContextDoesNotLookIntoASiblingBranch) {
    EXPECT_EQ(derived("n: 1\naxiom: ABC[DE][SG[HI[JK]L]MNO]\nE < S -> X\n"), "ABC[DE][SG[HI[JK]L]MNO]");
}

TEST(LsysDerive, RightContextDoesNotLeaveTheModulesBranch) {
    EXPECT_EQ(derived("n: 1\naxiom: [A]B\nA > B -> X\n"), "[A]B");
    EXPECT_EQ(derived("n: 1\naxiom: A[C]B\nA > B -> X\n"), "X[C]B");
}

TEST(LsysDerive, RightContextBracketSkipsTheRestOfTheBranch) {
    EXPECT_EQ(derived("n: 1\naxiom: A[BC]D\nA > [B]D -> X\n"), "X[BC]D");
    EXPECT_EQ(derived("n: 1\naxiom: A[CB]D\nA > [B]D -> X\n"), "A[CB]D");
}

TEST(LsysDerive, AnUnmatchedBracketEndsTheContextSearch) {
    EXPECT_EQ(derived("n: 1\naxiom: A]B\nA < B -> X\n"), "A]B");
    EXPECT_EQ(derived("n: 1\naxiom: B[A\nB > A -> X\n"), "B[A");
}

TEST(LsysDerive, IgnoredSymbolsAreSkippedByContexts) {
    EXPECT_EQ(derived("n: 1\nignore: + -\naxiom: A+-B\nA < B -> X\n"), "A+-X");
    EXPECT_EQ(derived("n: 1\naxiom: A+-B\nA < B -> X\n"), "A+-B");
}

TEST(LsysDerive, ContextParametersBindNames) {
    EXPECT_EQ(derived("n: 1\naxiom: A(2)B(3)C(4)\nA(x) < B(y) > C(z) -> B(x*100 + y*10 + z)\n"), "A(2)B(234)C(4)");
}

// ABOP figure 1.31 a: n=30, delta 22.5, ignore + - F; its first four steps worked by hand.
TEST(LsysDerive, Figure131aGivesItsFirstSteps) {
    const std::string rules =
        "delta: 22.5\nignore: + - F\naxiom: F1F1F1\n"
        "0 < 0 > 0 -> 0\n0 < 0 > 1 -> 1[+F1F1]\n0 < 1 > 0 -> 1\n0 < 1 > 1 -> 1\n"
        "1 < 0 > 0 -> 0\n1 < 0 > 1 -> 1F1\n1 < 1 > 0 -> 0\n1 < 1 > 1 -> 0\n"
        "* < + > * -> -\n* < - > * -> +\n";
    EXPECT_EQ(derived(withSteps(rules, 1)), "F1F0F1");
    EXPECT_EQ(derived(withSteps(rules, 2)), "F1F1F1F1");
    EXPECT_EQ(derived(withSteps(rules, 3)), "F1F0F0F1");
    EXPECT_EQ(derived(withSteps(rules, 4)), "F1F0F1[+F1F1]F1");
    EXPECT_EQ(derived(withSteps(rules, 5)), "F1F1F1F1[-F0F1]F1");
}

TEST(LsysDerive, ModulesWithoutARuleAreCopiedWithTheirParameters) {
    EXPECT_EQ(derived("n: 2\naxiom: A(1.5)F(2)~leaf(1,0.5)\nA(x) -> A(x+1)\n"), "A(3.5)F(2)~leaf(1,0.5)");
}

// ---- errors at derive time: each names the step ----------------------------------------------

TEST(LsysDerive, DivisionByZeroNamesTheStepAndTheRulesLine) {
    EXPECT_EQ(derived("n: 5\naxiom: A(3)\nA(x) -> A(x-1) B(1/x)\n"),
              "ERROR: test.lsys: step 4: rule at line 3: division by zero");
    EXPECT_EQ(derived("n: 1\naxiom: A(0)\nA(x) : 1 % x > 0 -> B\n"),
              "ERROR: test.lsys: step 1: rule at line 3: % by zero");
}

TEST(LsysDerive, NonFiniteResultIsAnError) {
    EXPECT_EQ(derived("n: 1\naxiom: A(-1)\nA(x) -> A(sqrt(x))\n"),
              "ERROR: test.lsys: step 1: rule at line 3: the result is not a finite number");
    EXPECT_EQ(derived("axiom: A(1/0)\n"), "ERROR: test.lsys: step 0: axiom at line 1: division by zero");
}

// A doubling string with n = 1000 would need 2^1000 modules: the limit stops it at the step that
// passes it, before that string exists.
TEST(LsysDerive, AStringPastTheModuleLimitStopsAtItsStep) {
    DeriveLimits limits;
    limits.maxModules = 1000;
    EXPECT_EQ(derived("n: 1000\naxiom: A\nA -> AA\n", 1, limits),
              "ERROR: test.lsys: step 10: the string grows to 1024 modules, more than the limit of 1000");
}

TEST(LsysDerive, AStringPastTheParameterLimitStopsAtItsStep) {
    DeriveLimits limits;
    limits.maxParams = 100;
    EXPECT_EQ(derived("n: 1000\naxiom: A(1)\nA(x) -> A(x)A(x)\n", 1, limits),
              "ERROR: test.lsys: step 7: the string grows to 128 parameters, more than the limit of 100");
}

// A string held at 64 modules for 1000 steps never passes the module limit, but its work does:
// the derivation stops at the step whose rewrites pass maxRewrites.
TEST(LsysDerive, ADerivationPastTheRewriteLimitStopsAtItsStep) {
    DeriveLimits limits;
    limits.maxRewrites = 1000;
    const std::string grammar = "n: 1000\naxiom: A(0)\nA(i) : i < 6 -> A(i+1)A(i+1)\nA(i) : i >= 6 -> A(i)\n";
    // Steps 1..6 rewrite 1+2+...+32 = 63 modules, then 64 a step: step 21 brings the sum to 1023.
    EXPECT_EQ(derived(grammar, 1, limits),
              "ERROR: test.lsys: step 21: the derivation rewrites 1023 modules in all, more than the limit of 1000 "
              "(fewer steps, or a string that grows less)");
    limits.maxRewrites = 1023;
    EXPECT_EQ(derived("n: 21\naxiom: A(0)\nA(i) : i < 6 -> A(i+1)A(i+1)\nA(i) : i >= 6 -> A(i)\n", 1, limits).substr(0, 5),
              "A(6)A");
}

}  // namespace
}  // namespace frond::lsys
