// frond view: the interactive viewer. A GLFW window with a Vulkan swapchain, the field of
// plants animated by the motion model under the user's wind, and a Dear ImGui panel. The
// parts live in view_*.cpp (see view_state.h); this file is the command, its set-up, the frame
// loop and the tear-down.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>

#include "view_state.h"

namespace frond::cli {

namespace {

const std::string kCmd = "view";

Error noDisplay(const std::string& why) {
    return Error{"no display (" + why + "); use frond render for offscreen frames"};
}

bool envSet(const char* name) {
    const char* value = std::getenv(name);
    return value && *value;
}

// Everything between the context and the first frame, or the error.
Status setUp(ViewerState& st, const Scene& scene, app::Player player) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    st.window = glfwCreateWindow(scene.render.width, scene.render.height, "frond view", nullptr, nullptr);
    if (!st.window) return Error{"cannot create a window"};
    Result<VkSurfaceKHR> surface = gpu::createWindowSurface(*st.ctx, st.window);
    if (!surface) return Error{surface.error()};
    st.surface = *surface;
    int width = 0, height = 0;
    glfwGetFramebufferSize(st.window, &width, &height);
    const uint32_t framesInFlight = gpu::RendererOptions{}.framesInFlight;
    Result<gpu::Swapchain> swapchain =
        gpu::createSwapchain(*st.ctx, st.surface, {uint32_t(width), uint32_t(height)}, framesInFlight);
    if (!swapchain) return Error{swapchain.error()};
    st.swapchain = std::move(*swapchain);

    st.scene = scene;
    st.player = std::move(player);
    st.player.maxSteps = 16;
    st.player.pose.kind = PoseKind::Sway;  // shown when the motion model cannot run (sim.error)
    createViewRenderer(st);
    st.editSegments = scene.segments;
    st.editPlants = scene.field.plants;
    st.wind.vector = scene.wind.vector;
    st.wind.randomised = scene.wind.randomised;
    st.wind.cutAt = scene.wind.cutAt;
    st.sim.def = scene.motion;
    createViewSim(st);
    reframe(st);
    installCallbacks(st);
    return {};
}

void tearDown(ViewerState& st) {
    if (st.renderer.pool) gpu::destroyRenderer(*st.ctx, st.renderer);
    if (st.swapchain.overlayPass) gpu::destroySwapchain(*st.ctx, st.swapchain);
    gpu::destroyWindowSurface(*st.ctx, st.surface);
    if (st.window) glfwDestroyWindow(st.window);
    st.surface = VK_NULL_HANDLE;
    st.window = nullptr;
}

void frameLoop(ViewerState& st, ViewPlan& plan) {
    while (!glfwWindowShouldClose(st.window)) {
        glfwPollEvents();
        int width = 0, height = 0;
        glfwGetFramebufferSize(st.window, &width, &height);
        if (width == 0 || height == 0) {  // minimised: nothing to draw into until restored
            glfwWaitEvents();
            continue;
        }
        if (st.framebufferResized) updateSwapchain(st);
        applyChanges(st);
        applyViewPlan(st, plan);
        buildViewUi(st);
        drawFrame(st);
        if (plan.frames > 0 && st.frame >= uint64_t(plan.frames)) break;
    }
}

// With --frames: one line of what was drawn, for scripts and tests.
void printSummary(ViewerState& st) {
    if (st.player.stage.motion.path == SimPath::Compute && st.renderer.sim.pipeline) {
        gpu::readSimState(*st.ctx, st.renderer.sim, st.player.stage);  // the modes, from the device
        st.sim.modes = stageModes(st.player.stage);
    }
    const glm::vec3 w = st.wind.vector;
    const glm::vec3 eye = cameraPosition(st.camera);
    std::printf("frond view: %llu frames %ux%u on %s, %s skinning, %s sim, %zu plants, %zu segments, "
                "wind %.2f %.2f %.2f%s, %d restoring, %d oscillating, lod %s, cull %s, shadows %s%s, %u drawn, %.2f ms/frame%s, "
                "camera at %.2f %.2f %.2f%s\n",
                static_cast<unsigned long long>(st.frame), st.swapchain.extent.width,
                st.swapchain.extent.height, st.ctx->properties.deviceName,
                gpu::skinningName(st.player.skinning), simPathName(st.player.stage.motion.path),
                st.player.stage.plants.size(),
                st.player.stage.matrices.size(),
                double(w.x), double(w.y), double(w.z), st.wind.randomised ? " randomised" : "",
                st.sim.modes.restoring, st.sim.modes.oscillating, lodName(st.scene.render.lod),
                st.scene.render.cull ? "on" : "off", st.renderer.shadows ? "on" : "off",
                st.player.windArrows ? ", wind arrows" : "", st.timings.drawn.plants, st.timings.frameMs,
                forcesSummary(st).c_str(), double(eye.x), double(eye.y), double(eye.z), st.fly.on ? " (flying)" : "");
}

// GLFW and a Vulkan context that can present, or the error and its exit code.
Status startWindowing(const ViewArgs& a, std::optional<gpu::Context>& ctx, int& code) {
    code = kExitUsage;
    if (!envSet("DISPLAY") && !envSet("WAYLAND_DISPLAY")) return noDisplay("DISPLAY is not set");
    if (!glfwInit()) {
        const char* description = nullptr;
        glfwGetError(&description);
        return noDisplay(description ? description : "GLFW cannot start");
    }
    code = kExitFailure;
    if (!glfwVulkanSupported()) return Error{"GLFW finds no Vulkan loader or no surface extension"};
    gpu::ContextOptions options = contextOptions(a.flags);
    options.instanceExtensions = gpu::windowInstanceExtensions();
    options.swapchain = true;
    Result<gpu::Context> created = gpu::createContext(options);
    if (!created) return Error{created.error()};
    ctx = std::move(*created);
    code = kExitOk;
    return {};
}

int run(const ViewArgs& a) {
    ViewPlan plan;
    Result<Scene> scene = app::sceneFromFlags(a.flags);
    if (!scene) return fail(kCmd, scene.error(), kExitUsage);
    if (Status s = resolveViewPlan(a, plan); !s) return fail(kCmd, s.error(), kExitUsage);
    if (Status s = checkOutputFlag("--screenshot", a.screenshot); !s) return fail(kCmd, s.error(), kExitFailure);
    // A bad model is bad input whether or not there is a display.
    std::optional<gpu::Context> probe;  // a large field is checked on the device before it is built
    Result<app::Player> player = app::createPlayer(*scene, skinningOf(a.flags), deviceFieldCheck(a.flags, probe));
    if (probe) gpu::destroyContext(*probe);  // the window's context needs a surface: made below
    if (!player) return fail(kCmd, player.error(), kExitUsage);
    printModelWarnings(kCmd, scene->model.file, player->stage);
    std::optional<gpu::Context> ctx;
    int code = kExitOk;
    if (Status s = startWindowing(a, ctx, code); !s) {
        glfwTerminate();
        return fail(kCmd, s.error(), code);
    }
    auto st = std::make_unique<ViewerState>();  // its address is the window's user pointer
    st->ctx = &*ctx;
    if (Status s = setUp(*st, *scene, std::move(*player)); !s) {
        code = fail(kCmd, s.error(), kExitFailure);
    } else {
        createViewUi(*st);
        frameLoop(*st, plan);
        if (plan.frames > 0) printSummary(*st);
        destroyViewUi(*st);
        if (st->failed) code = kExitFailure;
    }
    tearDown(*st);
    code = finishWithValidation(kCmd, *ctx, code);
    gpu::destroyContext(*ctx);
    glfwTerminate();
    return code;
}

}  // namespace

Command addViewCommand(CLI::App& root) {
    auto args = std::make_shared<ViewArgs>();
    CLI::App* app = root.add_subcommand(
        "view", "Interactive viewer: the field in wind in a window (F1 or H in it lists the keys)");
    app::addSceneFlags(*app, args->flags,
                       app::kSceneFlag | app::kModelFlag | app::kSizeFlag | app::kSegmentsFlag |
                           app::kPlantsFlag | app::kSeedFlag | app::kSkinningFlag | app::kWindFlags | app::kForceFlags | app::kSimFlag |
                           app::kDeviceFlags | app::kSamplesFlag | app::kDrawFlags,
                       {"gpu", "cpu"});
    CLI::Option* frames =
        app->add_option("--frames", args->frames, "Draw N frames, then exit (for tests and scripts)")
            ->check(CLI::Range(1, kMaxFrames))->option_text("N");
    app->add_option("--screenshot", args->screenshot,
                    "With --frames: write the last frame, panel included, to FILE (PNG)")
        ->needs(frames)->option_text("FILE.png");
    app->add_option("--resize-at", args->resize,
                    "Testing aid: before frame FRAME, resize the window to WxH (exercises the "
                    "swapchain's re-creation)")
        ->expected(2)->option_text("FRAME WxH");
    app->add_option("--press-at", args->presses,
                    "Testing aid, repeatable: before frame FRAME, press KEY as if typed (x, "
                    "shift+x, space, tab, f1, f12, [, ], -, =; see the key map)")
        ->option_text("FRAME KEY");
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
