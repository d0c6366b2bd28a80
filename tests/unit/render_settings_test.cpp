// The render settings every drawing command shares: render.samples and --samples, and the
// allocator tuning main applies first.
#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include "engine/app/allocator.h"
#include "engine/app/flags.h"
#include "engine/scene/scene.h"

namespace frond {
namespace {

TEST(RenderSamples, AbsentMeansAutomatic) {
    Result<Scene> scene = parseScene(R"({"render": {"width": 64}})", "inline");
    ASSERT_TRUE(scene) << scene.error();
    EXPECT_EQ(scene->render.samples, 0);
}

TEST(RenderSamples, EachPowerOfTwoUpToEightIsRead) {
    for (int n : {1, 2, 4, 8}) {
        Result<Scene> scene = parseScene(R"({"render": {"samples": )" + std::to_string(n) + "}}", "inline");
        ASSERT_TRUE(scene) << scene.error();
        EXPECT_EQ(scene->render.samples, n);
    }
}

TEST(RenderSamples, AnyOtherValueNamesTheKey) {
    for (const char* bad : {"0", "3", "16", "-4", "4.5", "\"4\"", "true"}) {
        Result<Scene> scene = parseScene(std::string(R"({"render": {"samples": )") + bad + "}}", "s.json");
        ASSERT_FALSE(scene) << bad;
        EXPECT_NE(scene.error().find("s.json: render.samples: expected 1, 2, 4 or 8"), std::string::npos)
            << scene.error();
    }
}

TEST(RenderSamples, TheFlagOverridesTheScene) {
    CLI::App cli;
    app::SceneFlags flags;
    app::addSceneFlags(cli, flags, app::kSamplesFlag);
    cli.parse(std::vector<std::string>{"2", "--samples"});  // CLI11 takes the arguments reversed
    Result<Scene> scene = app::sceneFromFlags(flags);
    ASSERT_TRUE(scene) << scene.error();
    EXPECT_EQ(scene->render.samples, 2);
}

TEST(RenderSamples, TheFlagRefusesCountsOtherThanOneTwoFourEight) {
    for (const char* bad : {"0", "3", "16", "four"}) {
        CLI::App cli;
        app::SceneFlags flags;
        app::addSceneFlags(cli, flags, app::kSamplesFlag);
        EXPECT_THROW(cli.parse(std::vector<std::string>{bad, "--samples"}), CLI::ParseError) << bad;
    }
}

// Only where glibc's allocator is the one in use: AddressSanitizer replaces it, and the test
// is not built there (rather than skipped and counted as passed).
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
TEST(Allocator, GlibcAcceptsTheTuning) { EXPECT_TRUE(app::tuneAllocator()); }
#endif

}  // namespace
}  // namespace frond
