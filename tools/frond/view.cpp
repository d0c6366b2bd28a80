// frond view: the interactive viewer. A GLFW window with a Vulkan swapchain, the field of
// plants animated by the motion model under the user's wind, and a Dear ImGui panel. The
// parts live in view_*.cpp (see view_state.h); this file is the command, its set-up, the frame
// loop and the tear-down.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "engine/stage/geometry.h"
#include "view_state.h"

namespace frond::cli {

namespace {

const std::string kCmd = "view";

int noDisplay(const std::string& why) {
    return fail(kCmd, "no display (" + why + "); use frond render for offscreen frames", kExitUsage);
}

bool envSet(const char* name) {
    const char* value = std::getenv(name);
    return value && *value;
}

// The test hooks of --frames and --resize-at, checked before each frame.
struct ViewPlan {
    int frames = 0;            // 0: until the window closes
    std::string screenshot;    // written after the last of `frames`
    int resizeAt = -1;         // frame at which the window is resized to resizeSize
    int resizeWidth = 0, resizeHeight = 0;
    bool resized = false;
    struct Press {
        int frame = 0, key = 0, mods = 0;
    };
    std::vector<Press> presses;  // in the order given; each pressed before its frame
    size_t pressed = 0;
};

std::string resolvePresses(const ViewArgs& a, ViewPlan& plan) {
    for (const auto& [frame, name] : a.presses) {
        int mods = 0;
        const int key = parseKey(name, mods);
        if (key < 0)
            return "--press-at " + std::to_string(frame) + " " + name +
                   ": unknown key (a-z, shift+a-z, space, tab, f1, f12, [, ], -, =)";
        if (frame < 0) return "--press-at " + std::to_string(frame) + ": expected a frame >= 0";
        plan.presses.push_back({frame, key, mods});
    }
    std::stable_sort(plan.presses.begin(), plan.presses.end(),
                     [](const ViewPlan::Press& x, const ViewPlan::Press& y) { return x.frame < y.frame; });
    return {};
}

std::string resolveView(const ViewArgs& a, Scene& scene, gpu::Skinning& skinning, ViewPlan& plan) {
    if (!a.scene.empty()) {
        Result<Scene> loaded = loadScene(a.scene);
        if (!loaded) return loaded.error();
        scene = *loaded;
    }
    if (!a.model.empty()) scene.model.file = a.model;
    if (a.plants != 0) scene.field.plants = a.plants;
    if (!a.size.empty()) {
        std::string error = parseSize(a.size, kMaxImageSide, scene.render.width, scene.render.height);
        if (!error.empty()) return error;
    }
    skinning = a.skinning == "cpu" ? gpu::Skinning::Cpu : gpu::Skinning::Gpu;
    plan.frames = a.frames;
    plan.screenshot = a.screenshot;
    if (!a.resize.empty()) {
        try {
            size_t end = 0;
            plan.resizeAt = std::stoi(a.resize[0], &end);
            if (end != a.resize[0].size() || plan.resizeAt < 0) throw std::invalid_argument("");
        } catch (const std::exception&) {
            return "--resize-at " + a.resize[0] + ": expected a frame number >= 0";
        }
        std::string error = parseSize(a.resize[1], kMaxImageSide, plan.resizeWidth, plan.resizeHeight);
        if (!error.empty()) return "--resize-at: " + error.substr(error.find(' ') + 1);
    }
    return resolvePresses(a, plan);
}

// Everything between the context and the first frame. Returns an empty string or the error.
std::string setUp(ViewerState& st, const Scene& scene, Stage stage, bool hasSceneFile) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    st.window = glfwCreateWindow(scene.render.width, scene.render.height, "frond view", nullptr, nullptr);
    if (!st.window) return "cannot create a window";
    if (VkResult r = glfwCreateWindowSurface(st.ctx->instance, st.window, nullptr, &st.surface);
        r != VK_SUCCESS)
        return std::string("cannot create a Vulkan surface for the window (") + gpu::vkResultName(r) + ")";
    int width = 0, height = 0;
    glfwGetFramebufferSize(st.window, &width, &height);
    const uint32_t framesInFlight = gpu::RendererOptions{}.framesInFlight;
    Result<gpu::Swapchain> swapchain =
        gpu::createSwapchain(*st.ctx, st.surface, {uint32_t(width), uint32_t(height)}, framesInFlight);
    if (!swapchain) return swapchain.error();
    st.swapchain = std::move(*swapchain);

    st.scene = scene;
    st.stage = std::move(stage);
    createViewRenderer(st);
    st.editSegments = scene.segments;
    st.editPlants = scene.field.plants;
    // The scene's wind; without a scene file a gentle randomised breeze, so that the field
    // moves from the start (C cuts it).
    st.wind.vector = scene.wind.vector;
    st.wind.randomised = scene.wind.randomised;
    if (!hasSceneFile) {
        st.wind.vector = glm::vec3(0.5f, 0.0f, 0.2f);
        st.wind.randomised = true;
    }
    st.sim.def = scene.motion;
    createViewSim(st);
    reframe(st);
    installCallbacks(st);
    return {};
}

void tearDown(ViewerState& st) {
    if (st.renderer.pool) gpu::destroyRenderer(*st.ctx, st.renderer);
    if (st.swapchain.overlayPass) gpu::destroySwapchain(*st.ctx, st.swapchain);
    if (st.surface) vkDestroySurfaceKHR(st.ctx->instance, st.surface, nullptr);
    if (st.window) glfwDestroyWindow(st.window);
    st.surface = VK_NULL_HANDLE;
    st.window = nullptr;
}

// Test hooks before frame st.frame: the mid-run resize, and the last frame's screenshot.
void applyPlan(ViewerState& st, ViewPlan& plan) {
    if (plan.resizeAt >= 0 && !plan.resized && st.frame >= uint64_t(plan.resizeAt)) {
        glfwSetWindowSize(st.window, plan.resizeWidth, plan.resizeHeight);
        plan.resized = true;
    }
    for (; plan.pressed < plan.presses.size() &&
           uint64_t(plan.presses[plan.pressed].frame) <= st.frame;
         ++plan.pressed)
        pressKey(st, plan.presses[plan.pressed].key, plan.presses[plan.pressed].mods);
    if (plan.frames > 0 && !plan.screenshot.empty() && st.frame + 1 == uint64_t(plan.frames)) {
        st.screenshotRequested = true;
        st.screenshotPath = plan.screenshot;
    }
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
        applyPlan(st, plan);
        buildViewUi(st);
        drawFrame(st);
        if (plan.frames > 0 && st.frame >= uint64_t(plan.frames)) break;
    }
}

// With --frames: one line of what was drawn, for scripts and tests.
void printSummary(const ViewerState& st) {
    const glm::vec3 w = st.wind.vector;
    std::printf("frond view: %llu frames %ux%u on %s, %s skinning, %zu plants, %zu segments, "
                "wind %.2f %.2f %.2f%s, %d restoring, %d oscillating, %.2f ms/frame\n",
                static_cast<unsigned long long>(st.frame), st.swapchain.extent.width,
                st.swapchain.extent.height, st.ctx->properties.deviceName,
                gpu::skinningName(st.skinning), st.stage.plants.size(), st.stage.matrices.size(),
                double(w.x), double(w.y), double(w.z), st.wind.randomised ? " randomised" : "",
                st.sim.modes.restoring, st.sim.modes.oscillating, st.timings.frameMs);
}

int run(const ViewArgs& a) {
    Scene scene = defaultScene();
    gpu::Skinning skinning = gpu::Skinning::Gpu;
    ViewPlan plan;
    if (std::string error = resolveView(a, scene, skinning, plan); !error.empty())
        return fail(kCmd, error, kExitUsage);
    // A bad model is bad input whether or not there is a display.
    Result<Stage> stage = buildStage(scene);
    if (!stage) return fail(kCmd, stage.error(), kExitUsage);
    if (!envSet("DISPLAY") && !envSet("WAYLAND_DISPLAY")) return noDisplay("DISPLAY is not set");
    if (!glfwInit()) {
        const char* description = nullptr;
        glfwGetError(&description);
        return noDisplay(description ? description : "GLFW cannot start");
    }
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        return fail(kCmd, "GLFW finds no Vulkan loader or no surface extension", kExitFailure);
    }
    gpu::ContextOptions options = contextOptions(a.device);
    uint32_t count = 0;
    const char** required = glfwGetRequiredInstanceExtensions(&count);
    options.instanceExtensions.assign(required, required + count);
    options.swapchain = true;
    Result<gpu::Context> created = gpu::createContext(options);
    if (!created) {
        glfwTerminate();
        return fail(kCmd, created.error(), kExitFailure);
    }

    auto st = std::make_unique<ViewerState>();  // its address is the window's user pointer
    st->ctx = &*created;
    st->skinning = skinning;
    int code = kExitOk;
    if (std::string error = setUp(*st, scene, std::move(*stage), !a.scene.empty()); !error.empty()) {
        code = fail(kCmd, error, kExitFailure);
    } else {
        ViewUi ui = createViewUi(*st);
        frameLoop(*st, plan);
        if (plan.frames > 0) printSummary(*st);
        destroyViewUi(*st, ui);
        if (st->failed) code = kExitFailure;
    }
    tearDown(*st);
    code = finishWithValidation(kCmd, *created, code);
    gpu::destroyContext(*created);
    glfwTerminate();
    return code;
}

}  // namespace

Command addViewCommand(CLI::App& root) {
    auto args = std::make_shared<ViewArgs>();
    CLI::App* app = root.add_subcommand(
        "view", "Interactive viewer: the field in wind in a window (F1 or H in it lists the keys)");
    app->add_option("--scene", args->scene, "Scene file (JSON; docs/scene-format.md)")
        ->option_text("FILE");
    addModelFlag(*app, args->model);
    app->add_option("--plants", args->plants, "Plants in the field (default 1)")
        ->check(CLI::Range(1, kMaxPlants))->option_text("N");
    app->add_option("--skinning", args->skinning,
                    "gpu: segment matrices skin in the vertex shader; cpu: the CPU skins every "
                    "vertex (switchable in the window with G)")
        ->check(CLI::IsMember({"gpu", "cpu"}))->capture_default_str();
    app->add_option("--size", args->size, "Window size WxH in pixels (default 1280x720)")
        ->option_text("WxH");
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
    addDeviceFlags(*app, args->device);
    return {app, [args] { return run(*args); }};
}

}  // namespace frond::cli
