// The turtle of ABOP chapter 1 (engine/lsys/turtle.h): positions and headings of short strings
// worked out by hand, no drift over long strings, tropism, and how F's group into branch axes
// with their parents, surfaces and polygons.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "engine/lsys/turtle.h"
#include "tests/unit/lsys_test_strings.h"

namespace frond::lsys {
namespace {

using test::modules;

constexpr float kExact = 1e-5f;      // turtle units after a few float turns and moves
constexpr float kNoDrift = 1e-5f;    // frame components after 39,600 turns
constexpr float kSqrtHalf = 0.70710678f;

TurtleDef rightAngles() {
    TurtleDef def;
    def.delta = 90.0f;
    def.length = 1.0f;
    def.width = 0.1f;
    return def;
}

Drawing walk(const std::string& text, const TurtleDef& def = rightAngles()) {
    Result<Drawing> d = walkTurtle(modules(text), def, "test.lsys");
    EXPECT_TRUE(d) << d.error();
    return d ? *d : Drawing{};
}

void expectVec(glm::vec3 actual, glm::vec3 expected, float tolerance = kExact) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

TEST(LsysTurtle, StartsAtTheOriginHeadingUpWithLeftMinusXAndUpPlusZ) {
    TurtleEnd e = walk("").end;
    expectVec(e.position, {0, 0, 0});
    expectVec(e.heading, {0, 1, 0});
    expectVec(e.left, {-1, 0, 0});
    expectVec(e.up, {0, 0, 1});
}

TEST(LsysTurtle, FPlusFEndsAtMinusOneOneHeadingMinusX) {
    TurtleEnd e = walk("F+F").end;
    expectVec(e.position, {-1, 1, 0});
    expectVec(e.heading, {-1, 0, 0});
}

TEST(LsysTurtle, MinusTurnsRightAboutUp) {
    TurtleEnd e = walk("-F").end;
    expectVec(e.position, {1, 0, 0});
    expectVec(e.up, {0, 0, 1});
}

TEST(LsysTurtle, AmpersandPitchesTheHeadingDownTowardMinusUp) {
    TurtleEnd e = walk("&F").end;
    expectVec(e.position, {0, 0, -1});
    expectVec(e.up, {0, 1, 0});
    expectVec(e.left, {-1, 0, 0});
}

TEST(LsysTurtle, CaretPitchesTheHeadingUpTowardUp) {
    TurtleEnd e = walk("^F").end;
    expectVec(e.position, {0, 0, 1});
    expectVec(e.up, {0, -1, 0});
}

TEST(LsysTurtle, BackslashRollsLeftTakingLeftTowardUp) {
    TurtleEnd e = walk("\\").end;
    expectVec(e.heading, {0, 1, 0});
    expectVec(e.left, {0, 0, 1});
    expectVec(e.up, {1, 0, 0});
    // The turn that follows is about the rolled up: + now heads toward +Z.
    expectVec(walk("\\+F").end.position, {0, 0, 1});
}

TEST(LsysTurtle, SlashRollsRightTakingLeftTowardMinusUp) {
    TurtleEnd e = walk("/").end;
    expectVec(e.left, {0, 0, -1});
    expectVec(e.up, {-1, 0, 0});
}

TEST(LsysTurtle, ParameterOverridesDelta) {
    TurtleEnd e = walk("+(45)F").end;
    expectVec(e.position, {-kSqrtHalf, kSqrtHalf, 0});
}

TEST(LsysTurtle, FParameterSetsTheStep) {
    expectVec(walk("F(2.5)").end.position, {0, 2.5f, 0});
    TurtleDef def = rightAngles();
    def.length = 0.5f;
    expectVec(walk("FF", def).end.position, {0, 1, 0});
}

TEST(LsysTurtle, BarTurnsAroundAboutUp) {
    TurtleEnd e = walk("F|F").end;
    expectVec(e.position, {0, 0, 0});
    expectVec(e.heading, {0, -1, 0});
    expectVec(e.up, {0, 0, 1});
}

TEST(LsysTurtle, DollarRollsSoThatLeftIsHorizontal) {
    TurtleEnd tilted = walk("&(30)\\(40)").end;
    TurtleEnd e = walk("&(30)\\(40)$").end;
    expectVec(e.heading, tilted.heading);
    // ABOP 2.3: L = V x H / |V x H| with V = +Y, U = H x L.
    glm::vec3 l = glm::normalize(glm::cross(glm::vec3(0, 1, 0), e.heading));
    expectVec(e.left, l);
    expectVec(e.up, glm::cross(e.heading, l));
    EXPECT_NEAR(e.left.y, 0.0f, kExact);
}

TEST(LsysTurtle, BracketsRestorePositionFrameWidthAndColour) {
    TurtleEnd e = walk("F[+F&F!(0.5)'(2)]").end;
    expectVec(e.position, {0, 1, 0});
    expectVec(e.heading, {0, 1, 0});
    expectVec(e.left, {-1, 0, 0});
    EXPECT_NEAR(e.width, 0.1f, kExact);
    EXPECT_EQ(e.color, 0);
}

TEST(LsysTurtle, BangSetsTheWidthAndWithoutParameterMultipliesByTheRatio) {
    TurtleDef def = rightAngles();
    def.widthRatio = 0.7f;
    EXPECT_NEAR(walk("!(0.4)", def).end.width, 0.4f, kExact);
    EXPECT_NEAR(walk("!(0.4)!", def).end.width, 0.28f, kExact);
}

TEST(LsysTurtle, ApostropheSetsTheColourAndWithoutParameterAddsOne) {
    EXPECT_EQ(walk("'(3)").end.color, 3);
    EXPECT_EQ(walk("'(3)''").end.color, 5);
}

TEST(LsysTurtle, AxisWidthsAndColourComeFromTheTurtle) {
    Drawing d = walk("!(0.3)'(2)F!(0.2)F");
    ASSERT_EQ(d.axes.size(), 1u);
    ASSERT_EQ(d.axes[0].widths.size(), 3u);
    EXPECT_NEAR(d.axes[0].widths[0], 0.3f, kExact);
    EXPECT_NEAR(d.axes[0].widths[1], 0.3f, kExact);
    EXPECT_NEAR(d.axes[0].widths[2], 0.2f, kExact);
    EXPECT_EQ(d.axes[0].color, 2);
}

TEST(LsysTurtle, LongStringsOfTurnsReturnToTheStartFrameWithoutDrift) {
    // 3600 turns of 0.1 degree and 36,000 rolls of 1 degree: a whole turn and a hundred rolls.
    TurtleEnd e = walk(test::repeated("+(0.1)", 3600) + test::repeated("/(1)", 36000)).end;
    expectVec(e.heading, {0, 1, 0}, kNoDrift);
    expectVec(e.left, {-1, 0, 0}, kNoDrift);
    expectVec(e.up, {0, 0, 1}, kNoDrift);
}

TEST(LsysTurtle, TropismBendsTheHeadingTowardTAfterEachF) {
    TurtleDef def = rightAngles();
    def.tropism = {2, 0, 0};  // normalised by the turtle
    def.elasticity = 0.2f;
    // ABOP 2.2: H = +Y, T = +X: |H x T| = 1, so H turns 0.2 radians toward +X.
    TurtleEnd e = walk("F", def).end;
    expectVec(e.position, {0, 1, 0});
    expectVec(e.heading, {std::sin(0.2f), std::cos(0.2f), 0});
    // A heading along T is not bent.
    expectVec(walk("-F", def).end.heading, {1, 0, 0});
}

TEST(LsysTurtle, ABranchIsAnAxisWhoseParentIsTheMainAxisAttachedAtTheFirstFsEnd) {
    Drawing d = walk("F[+F]F");
    ASSERT_EQ(d.axes.size(), 2u);
    const DrawnAxis& main = d.axes[0];
    const DrawnAxis& branch = d.axes[1];
    ASSERT_EQ(main.points.size(), 3u);  // the main axis continues after ']'
    expectVec(main.points[2], {0, 2, 0});
    EXPECT_EQ(main.parent, -1);
    EXPECT_EQ(main.depth, 0);
    EXPECT_EQ(branch.parent, 0);
    EXPECT_EQ(branch.depth, 1);
    ASSERT_EQ(branch.points.size(), 2u);
    expectVec(branch.points[0], main.points[1]);
    expectVec(branch.points[1], {-1, 1, 0});
}

TEST(LsysTurtle, TurnsBetweenFsContinueOneCurvedAxis) {
    Drawing d = walk("F+F-F&F");
    ASSERT_EQ(d.axes.size(), 1u);
    EXPECT_EQ(d.axes[0].points.size(), 5u);
}

TEST(LsysTurtle, SmallFEndsTheAxisAndTheNextFStartsOneWithTheSameParent) {
    Drawing root = walk("FfF");
    ASSERT_EQ(root.axes.size(), 2u);
    EXPECT_EQ(root.axes[1].parent, -1);
    expectVec(root.axes[1].points[0], {0, 2, 0});
    Drawing branch = walk("F[+FfF]");
    ASSERT_EQ(branch.axes.size(), 3u);
    EXPECT_EQ(branch.axes[1].parent, 0);
    EXPECT_EQ(branch.axes[2].parent, 0);
}

TEST(LsysTurtle, ABracketWithoutFMakesNoAxis) {
    Drawing d = walk("F[+][-&]F");
    ASSERT_EQ(d.axes.size(), 1u);
    EXPECT_EQ(d.axes[0].points.size(), 3u);
}

TEST(LsysTurtle, ABranchHangsFromTheInnermostEnclosingAxisThatDrewAnF) {
    Drawing d = walk("F[+[-F]]");
    ASSERT_EQ(d.axes.size(), 2u);
    EXPECT_EQ(d.axes[1].parent, 0);
    Drawing anchored = walk("[+F]");
    ASSERT_EQ(anchored.axes.size(), 1u);
    EXPECT_EQ(anchored.axes[0].parent, -1);
}

TEST(LsysTurtle, ASurfaceGrowsFromTheInnermostAxisWithAnF) {
    Drawing d = walk("~leaf F[+F~petal][~blade]");
    ASSERT_EQ(d.surfaces.size(), 3u);
    EXPECT_EQ(d.surfaces[0].axis, -1);
    EXPECT_EQ(d.surfaces[1].axis, 1);
    EXPECT_EQ(d.surfaces[1].kind, SurfaceKind::Petal);
    EXPECT_EQ(d.surfaces[2].axis, 0);
    expectVec(d.surfaces[1].position, {-1, 1, 0});
    expectVec(d.surfaces[1].heading, {-1, 0, 0});
    expectVec(d.surfaces[1].up, {0, 0, 1});
}

TEST(LsysTurtle, SurfaceParametersDefaultByKind) {
    TurtleDef def = rightAngles();
    def.length = 2.0f;
    Drawing d = walk("~leaf ~petal(3) ~blade(4,0.1)", def);
    ASSERT_EQ(d.surfaces.size(), 3u);
    EXPECT_NEAR(d.surfaces[0].length, 2.0f, kExact);
    EXPECT_NEAR(d.surfaces[0].width, 0.4f, kExact);
    EXPECT_NEAR(d.surfaces[0].curl, 20.0f, kExact);
    EXPECT_NEAR(d.surfaces[1].length, 3.0f, kExact);
    EXPECT_NEAR(d.surfaces[1].width, 0.35f, kExact);
    EXPECT_NEAR(d.surfaces[1].curl, 10.0f, kExact);
    EXPECT_NEAR(d.surfaces[2].width, 0.1f, kExact);
    EXPECT_NEAR(d.surfaces[2].curl, 45.0f, kExact);
}

TEST(LsysTurtle, APolygonRecordsItsVerticesAndFInsideItDrawsNoStem) {
    Drawing d = walk("F[{.F.+F.}]");
    ASSERT_EQ(d.axes.size(), 1u);
    EXPECT_EQ(d.axes[0].points.size(), 2u);
    ASSERT_EQ(d.polygons.size(), 1u);
    const DrawnPolygon& p = d.polygons[0];
    EXPECT_EQ(p.axis, 0);
    ASSERT_EQ(p.points.size(), 3u);
    expectVec(p.points[0], {0, 1, 0});
    expectVec(p.points[1], {0, 2, 0});
    expectVec(p.points[2], {-1, 2, 0});
}

TEST(LsysTurtle, SymbolsTheTurtleDoesNotKnowAreSkipped) {
    Drawing d = walk("A(1,2,3)FB X");
    ASSERT_EQ(d.axes.size(), 1u);
    expectVec(d.end.position, {0, 1, 0});
}

TEST(LsysTurtle, MalformedStringsAreOneLineErrorsNamingTheFileAndModule) {
    struct Case {
        const char* text;
        const char* says;
    };
    const Case cases[] = {
        {"F]", "module 1 of the derived string (']'): a ']' without its '['"},
        {"F}", "module 1 of the derived string ('}'): a '}' without its '{'"},
        {"F.", "module 1 of the derived string ('.'): a '.' outside a polygon"},
        {"{..}", "module 3 of the derived string ('}'): a polygon of 2 vertices (at least 3)"},
        {"F(1,2)", "module 0 of the derived string ('F'): 2 parameters (it takes at most 1)"},
        {"|(1)", "module 0 of the derived string ('|'): 1 parameters (it takes at most 0)"},
        {"~leaf(1,2,3,4)", "module 0 of the derived string ('~'): 4 parameters (it takes at most 3)"},
        {"F+(inf)", "module 1 of the derived string ('+'): parameter 1 is not a finite number"},
        {"~twig", "module 0 of the derived string ('~'): unknown surface '~twig'"},
        {"{.F.F.", "ends inside a polygon"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        Result<Drawing> d = walkTurtle(modules(c.text), rightAngles(), "bad.lsys");
        ASSERT_FALSE(d);
        EXPECT_EQ(d.error().rfind("bad.lsys: ", 0), 0u) << d.error();
        EXPECT_NE(d.error().find(c.says), std::string::npos) << d.error();
        EXPECT_EQ(d.error().find('\n'), std::string::npos);
    }
}

TEST(LsysTurtle, PastItsLimitsTheTurtleOnlyCounts) {
    TurtleLimits limits;
    limits.maxParts = 2;
    Result<Drawing> d = walkTurtle(modules("[F][F~leaf][FF][{.F.F.}]"), rightAngles(), "test.lsys", limits);
    ASSERT_TRUE(d) << d.error();
    EXPECT_FALSE(d->complete);
    EXPECT_EQ(d->parts, 5u);
    EXPECT_EQ(d->axes.size(), 2u);
    EXPECT_TRUE(d->surfaces.empty());
    EXPECT_TRUE(d->polygons.empty());
    EXPECT_TRUE(walk("[F][F~leaf][FF][{.F.F.}]").complete);
}

TEST(LsysTurtle, BracketsNestedPastTheLimitAreAnError) {
    std::string deep(kMaxNesting + 1, '[');
    Result<Drawing> d = walkTurtle(modules(deep), rightAngles(), "deep.lsys");
    ASSERT_FALSE(d);
    EXPECT_EQ(d.error(), "deep.lsys: module 100000 of the derived string ('['): brackets nested deeper than 100000");
}

}  // namespace
}  // namespace frond::lsys
