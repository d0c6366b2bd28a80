// GLFW input: the camera (orbit with the left button, pan with the right or middle button,
// zoom with the wheel), the keys (wind as in the paper's 5.1, pause, step, screenshot, key
// map), and the user's wind as the keys and the panel set it. Dear ImGui's GLFW backend chains
// to these callbacks; input it wants (a slider dragged, a field typed in) goes no further.
#include <algorithm>
#include <cmath>

#include <GLFW/glfw3.h>
#include <imgui.h>

#include "view_state.h"

namespace frond::cli {

namespace {

constexpr float kOrbitPerPixel = 0.008f;  // radians
constexpr float kZoomPerNotch = 0.88f;    // distance factor per wheel notch
constexpr float kMaxPitch = 1.5f;         // just short of straight up or down

ViewerState& stateOf(GLFWwindow* window) {
    return *static_cast<ViewerState*>(glfwGetWindowUserPointer(window));
}

// Keeps the clip planes around the field as the camera moves: near as far out as the field
// allows (depth precision), far just behind it.
void fitClipPlanes(ViewerState& st) {
    Camera& c = st.camera;
    const Bounds& b = st.player.stage.bounds;
    const glm::vec3 centre = 0.5f * (b.min + b.max);
    const float radius = std::max(0.5f * glm::length(b.max - b.min), 1e-4f) * 1.5f;
    const float d = glm::length(cameraPosition(c) - centre);
    c.nearPlane = std::max(d - radius, 0.01f * c.distance);
    c.farPlane = std::max({d + radius, c.nearPlane * 2.0f, groundReach(st.player.stage, d)});
}

void orbit(ViewerState& st, float dx, float dy) {
    st.camera.yaw -= dx * kOrbitPerPixel;
    st.camera.pitch = std::clamp(st.camera.pitch + dy * kOrbitPerPixel, -kMaxPitch, kMaxPitch);
    fitClipPlanes(st);
}

// Moves the target in the view plane so the point under the cursor follows it.
void pan(ViewerState& st, float dx, float dy) {
    Camera& c = st.camera;
    int width = 0, height = 0;
    glfwGetWindowSize(st.window, &width, &height);
    const float worldPerPixel = 2.0f * c.distance * std::tan(0.5f * c.fovY) / float(std::max(height, 1));
    const glm::vec3 back = glm::normalize(cameraPosition(c) - c.target);
    const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
    const glm::vec3 up = glm::cross(back, right);
    c.target += (-dx * right + dy * up) * worldPerPixel;
    fitClipPlanes(st);
}

void onCursor(GLFWwindow* window, double x, double y) {
    ViewerState& st = stateOf(window);
    const float dx = float(x - st.cursorX), dy = float(y - st.cursorY);
    st.cursorX = x;
    st.cursorY = y;
    if (st.forces.push >= 0) dragPush(st, x, y);
    if (st.orbiting) st.fly.on ? flyLook(st, dx, dy) : orbit(st, dx, dy);
    if (st.panning) pan(st, dx, dy);
}

void onMouseButton(GLFWwindow* window, int button, int action, int mods) {
    ViewerState& st = stateOf(window);
    const bool press = action == GLFW_PRESS;
    if (press && ImGui::GetIO().WantCaptureMouse) return;
    glfwGetCursorPos(window, &st.cursorX, &st.cursorY);
    if (button == GLFW_MOUSE_BUTTON_LEFT && !press) endDragPush(st);
    if (button == GLFW_MOUSE_BUTTON_LEFT && press && (mods & GLFW_MOD_SHIFT) && beginDragPush(st, st.cursorX, st.cursorY))
        return;  // Shift + left drag on a plant pushes it
    if (button == GLFW_MOUSE_BUTTON_LEFT) st.orbiting = press;
    if (button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE) st.panning = press;
}

void onScroll(GLFWwindow* window, double /*dx*/, double dy) {
    ViewerState& st = stateOf(window);
    if (ImGui::GetIO().WantCaptureMouse) return;
    if (st.fly.on) return flySpeed(st, dy);
    st.camera.distance *= std::pow(kZoomPerNotch, float(dy));
    st.camera.distance = std::clamp(st.camera.distance, 1e-3f, 1e4f);
    fitClipPlanes(st);
}

void onFramebufferSize(GLFWwindow* window, int /*width*/, int /*height*/) {
    stateOf(window).framebufferResized = true;
}

// X/Y/Z raise that wind component, with Shift lower it.
bool windKey(ViewerState& st, int key, bool shift) {
    int axis = -1;
    if (key == GLFW_KEY_X) axis = 0;
    if (key == GLFW_KEY_Y) axis = 1;
    if (key == GLFW_KEY_Z) axis = 2;
    if (axis < 0) return false;
    st.wind.vector[axis] += shift ? -st.wind.keyStep : st.wind.keyStep;
    applyWind(st);
    return true;
}

// [ and ] halve and double the segments per part, - and = the plants: the panel's sliders.
bool fieldKey(ViewerState& st, int key) {
    if (key == GLFW_KEY_LEFT_BRACKET || key == GLFW_KEY_RIGHT_BRACKET) {
        const int n = key == GLFW_KEY_RIGHT_BRACKET ? st.scene.segments * 2 : st.scene.segments / 2;
        st.changes.segments = st.editSegments = std::clamp(n, 1, kMaxViewSegments);
        return true;
    }
    if (key == GLFW_KEY_MINUS || key == GLFW_KEY_EQUAL) {
        const int n = key == GLFW_KEY_EQUAL ? st.scene.field.plants * 2 : st.scene.field.plants / 2;
        st.changes.plants = st.editPlants = std::clamp(n, 1, kMaxViewPlants);
        return true;
    }
    return false;
}

void onKey(GLFWwindow* window, int key, int /*scancode*/, int action, int mods) {
    ViewerState& st = stateOf(window);
    if (flyKeyEvent(st, key, action != GLFW_RELEASE)) return;  // held, flown each frame
    if (action == GLFW_RELEASE || ImGui::GetIO().WantCaptureKeyboard) return;
    pressKey(st, key, mods, action == GLFW_REPEAT);
}

}  // namespace

void pressKey(ViewerState& st, int key, int mods, bool repeat) {
    if (flyTap(st, key)) return;
    if (windKey(st, key, (mods & GLFW_MOD_SHIFT) != 0) || forceKey(st, key) || repeat || fieldKey(st, key)) return;
    switch (key) {
    case GLFW_KEY_R:
        st.wind.randomised = !st.wind.randomised;
        applyWind(st);
        break;
    case GLFW_KEY_C: cutWind(st); break;
    case GLFW_KEY_L: st.scene.render.lod = st.scene.render.lod >= 3 ? -1 : st.scene.render.lod + 1; break;
    case GLFW_KEY_K: st.scene.render.cull = !st.scene.render.cull; break;
    case GLFW_KEY_U:  // the renderer fixes its shadow map when it is made: a new one, the motion kept
        st.scene.render.shadows = st.renderer.shadows ? 0 : 1;
        app::releasePlayerRenderer(*st.ctx, st.player, st.renderer);
        createViewRenderer(st);
        break;
    case GLFW_KEY_B: st.player.windArrows = st.scene.render.windArrows = !st.player.windArrows; break;
    case GLFW_KEY_SPACE: st.paused = !st.paused; break;
    case GLFW_KEY_N: st.stepOnce = st.paused; break;
    case GLFW_KEY_F: reframe(st); break;
    case GLFW_KEY_V: toggleFly(st); break;
    case GLFW_KEY_P:
    case GLFW_KEY_F12: st.screenshotRequested = true; break;
    case GLFW_KEY_H:
    case GLFW_KEY_F1: st.showHelp = !st.showHelp; break;
    case GLFW_KEY_TAB: st.showPanel = !st.showPanel; break;
    case GLFW_KEY_G:
        setViewPaths(st, st.player.stage.motion.path,
                     st.player.skinning == gpu::Skinning::Gpu ? gpu::Skinning::Cpu : gpu::Skinning::Gpu);
        break;
    case GLFW_KEY_M:
        setViewPaths(st, st.player.stage.motion.path == SimPath::Compute ? SimPath::Batched : SimPath::Compute,
                     st.player.skinning);
        break;
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q: glfwSetWindowShouldClose(st.window, GLFW_TRUE); break;
    default: break;
    }
}

void setViewPaths(ViewerState& st, SimPath sim, gpu::Skinning skinning) {
    // --sim gpu needs GPU skinning: asking for it skins on the GPU, and CPU skinning steps on
    // the CPU.
    if (sim == SimPath::Compute && st.player.stage.motion.path != SimPath::Compute) skinning = gpu::Skinning::Gpu;
    app::setPlayerPaths(*st.ctx, st.player, st.renderer, sim, skinning);
    st.scene.sim = st.player.stage.motion.path;  // a restart of the motion keeps it
}

void installCallbacks(ViewerState& st) {
    glfwSetWindowUserPointer(st.window, &st);
    glfwSetCursorPosCallback(st.window, onCursor);
    glfwSetMouseButtonCallback(st.window, onMouseButton);
    glfwSetScrollCallback(st.window, onScroll);
    glfwSetKeyCallback(st.window, onKey);
    glfwSetFramebufferSizeCallback(st.window, onFramebufferSize);
}

void reframe(ViewerState& st) {
    st.camera = frameBounds(st.player.stage.bounds, st.scene.camera, aspectRatio(st));
    st.camera.farPlane = std::max(st.camera.farPlane, groundReach(st.player.stage, st.camera.distance));
}

}  // namespace frond::cli
