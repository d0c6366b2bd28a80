// One frame of frond view through the frame player (engine/app/player.h: advance, upload or
// skin, record, submit, present), the screenshot it may copy, the motion model's (re)starts
// after the panel's changes, and the swapchain's re-creation.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include <GLFW/glfw3.h>

#include "engine/image/image.h"
#include "view_state.h"

namespace frond::cli {

namespace {

using Clock = std::chrono::steady_clock;

// Exponential smoothing over about 20 frames, so the panel's figures can be read.
void smooth(double& average, double sample) {
    average = average <= 0.0 ? sample : average + (sample - average) * 0.05;
}

std::string screenshotName(const ViewerState& st) {
    if (!st.screenshotPath.empty()) return st.screenshotPath;
    char name[48];
    std::snprintf(name, sizeof(name), "frond_view_%06llu.png", static_cast<unsigned long long>(st.frame - 1));  // the frame just drawn
    return name;
}

// Reads the copied image (swapchain format, B8G8R8A8 or R8G8B8A8) into RGBA and writes it.
void saveScreenshot(ViewerState& st, const gpu::Buffer& buffer, VkExtent2D extent) {
    ImageRgba image{extent.width, extent.height, {}};
    const auto* src = static_cast<const uint8_t*>(buffer.mapped);
    image.pixels.assign(src, src + size_t(extent.width) * extent.height * 4);
    const bool bgra = st.swapchain.format == VK_FORMAT_B8G8R8A8_UNORM;
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        if (bgra) std::swap(image.pixels[i], image.pixels[i + 2]);
        image.pixels[i + 3] = 255;  // presentation ignores alpha; a PNG should not
    }
    const std::string path = screenshotName(st);
    Status ok = writePng(path, image);
    st.message = ok ? "screenshot " + path : (st.screenshotPath.empty() ? "" : "--screenshot ") + ok.error();
    if (!ok) st.failed = true;
    std::fprintf(ok ? stdout : stderr, "frond view: %s\n", st.message.c_str());
}

// Seconds of animation this frame advances: the time since the last frame (at most 0.1 s, so
// a stall does not jump), nothing while paused, one 1/60 s step when N is pressed.
double frameSeconds(ViewerState& st, double sinceLastMs) {
    if (st.paused && !st.stepOnce) return 0.0;
    const double seconds = st.stepOnce ? 1.0 / 60.0 : std::min(sinceLastMs * 1e-3, 0.1);
    st.stepOnce = false;
    return seconds;
}

}  // namespace

void stopViewSim(ViewerState& st) {
    // resegmentStage and updateMatrices read the motion's per-plant rotations while it is
    // active; they must not see states sized for the old skeleton.
    stopMotion(st.player.stage);
}

void createViewSim(ViewerState& st) {
    st.sim.error.clear();
    Scene scene = st.scene;
    scene.motion = st.sim.def;
    scene.wind = viewWindDef(st);
    if (Status valid = validateWindDef(scene.wind); !valid) {
        st.sim.error = valid.error();
        return;
    }
    Status started = startMotion(st.player.stage, scene);
    if (!started) {
        stopViewSim(st);
        st.sim.error = started.error();
        return;
    }
    app::syncSimPass(*st.ctx, st.player, st.renderer);  // --sim gpu: the new state to the device
}

float aspectRatio(const ViewerState& st) {
    const VkExtent2D e = st.swapchain.extent;
    return e.height == 0 ? 1.0f : float(e.width) / float(e.height);
}

void updateSwapchain(ViewerState& st) {
    int width = 0, height = 0;
    glfwGetFramebufferSize(st.window, &width, &height);
    st.framebufferResized = false;
    if (width == 0 || height == 0) return;  // minimised: the loop waits for events
    const VkExtent2D before = st.swapchain.extent;
    gpu::recreateSwapchain(*st.ctx, st.swapchain, {uint32_t(width), uint32_t(height)});
    const VkExtent2D after = st.swapchain.extent;
    if (after.width && (after.width != before.width || after.height != before.height))
        gpu::resizeRenderer(*st.ctx, st.renderer, after);
}

void createViewRenderer(ViewerState& st) {
    gpu::RendererOptions options;
    options.size = st.swapchain.extent;
    options.colorFormat = st.swapchain.format;
    options.samples = uint32_t(st.scene.render.samples);
    options.draw = app::drawOptions(st.scene.render);
    options.offscreen = false;
    options.readback = false;
    options.cpuPath = true;  // the panel switches paths without re-creating the renderer
    st.renderer = app::createPlayerRenderer(*st.ctx, st.player, options);
    if (!st.renderer.materials.warnings.empty()) st.message = st.renderer.materials.warnings.front();
    printMaterialWarnings("view", st.renderer.materials.warnings);
}

void applyChanges(ViewerState& st) {
    ViewChanges& c = st.changes;
    if (!c.segments && !c.plants && !c.rigidity) return;
    if (c.segments || c.plants) {
        gpu::destroyRenderer(*st.ctx, st.renderer);  // waits; it reads the stage's meshes
        stopViewSim(st);
        Stage& stage = st.player.stage;
        if (c.plants) {
            st.scene.field.plants = c.plants;
            // A model is read once: the new field shares it (a grammar's variants, as grown).
            StageModel model = stageModelOf(stage);
            // A grammar field grown past its variants derives them again, as many as it now takes.
            if (model && isGrammarFile(st.scene.model.file) && int(model.variants.size()) < fieldVariants(st.scene.field, true))
                if (Result<StageModel> grown = loadStageModel(st.scene)) model = std::move(*grown);
            stage = model ? createModelStage(st.scene, model) : createStage(st.scene);
            reframe(st);
        }
        if (c.segments) {
            st.scene.segments = c.segments;
            // Re-tags (the renderer's tags are stale); a skeleton the motion model refuses stops it.
            if (Status ok = resegmentStage(stage, c.segments); !ok) st.sim.error = ok.error();
        }
        createViewRenderer(st);
    }
    createViewSim(st);
    c = ViewChanges{};
}

bool drawFrame(ViewerState& st) {
    if (!st.swapchain.swapchain) {
        updateSwapchain(st);
        if (!st.swapchain.swapchain) return false;
    }
    const auto now = Clock::now();
    const double sinceLastMs = st.frame == 0 ? 0.0 : std::chrono::duration<double, std::milli>(now - st.lastFrame).count();
    gpu::Buffer copy;
    const bool screenshot = st.screenshotRequested && st.swapchain.transferSource;
    if (st.screenshotRequested && !screenshot) {
        st.message = "screenshots need swapchain images that can be copied from";
        st.failed = true;
    }
    const VkExtent2D extent = st.swapchain.extent;
    if (screenshot)
        copy = gpu::createBuffer(*st.ctx, VkDeviceSize(extent.width) * extent.height * 4,
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUse::Readback);
    flyStep(st, sinceLastMs * 1e-3);
    const Bounds& b = st.player.stage.bounds;  // the fog is measured from the field's centre, in fly mode too
    const float fromField = glm::length(cameraPosition(st.camera) - 0.5f * (b.min + b.max));
    const gpu::PushConstants constants = gpu::makePushConstants(viewProjection(st.camera, aspectRatio(st)),
                                                                gpu::stageLighting(st.player.stage, fromField));
    st.renderer.options.draw = app::drawOptions(st.scene.render);  // the panel's and L, K's choices
    const app::SwapchainFrame f =
        app::playSwapchainFrame(*st.ctx, st.player, st.renderer, st.swapchain, st.frame, frameSeconds(st, sinceLastMs),
                                constants, &st.overlay, screenshot ? &copy : nullptr, &st.pool);
    if (f.gpuMs >= 0.0) smooth(st.timings.gpuMs, f.gpuMs);
    st.timings.drawn = f.drawStats;
    if (f.drawn) {
        st.screenshotRequested = false;
        st.lastFrame = now;
        if (sinceLastMs > 0.0) smooth(st.timings.frameMs, sinceLastMs);
        smooth(st.timings.simMs, f.work.simMs);
        smooth(st.timings.skinMs, f.work.skinMs);
        // The compute path's modes stay on the device (reading them back would stall a frame).
        st.sim.modes = st.player.stage.motion.path == SimPath::Compute ? ModeCounts{-1, -1} : stageModes(st.player.stage);
        if (!st.player.stage.motion.error.empty()) st.sim.error = st.player.stage.motion.error;
        st.sim.currentWind = st.player.stage.motion.wind;
        ++st.frame;
        if (screenshot) {
            gpu::acquireSlot(*st.ctx, st.renderer, uint32_t(st.frame - 1));  // waits for the copy
            saveScreenshot(st, copy, extent);
        }
    }
    if (screenshot) gpu::destroyBuffer(*st.ctx, copy);
    if (f.swapchainStale || st.framebufferResized) updateSwapchain(st);
    return f.drawn;
}

}  // namespace frond::cli
