// frond view's state: one struct that the frame loop owns and the GLFW callbacks reach through
// glfwSetWindowUserPointer, and the functions of view_*.cpp that act on it:
//   view.cpp        the command, its flags, set-up, the frame loop and tear-down;
//   view_frame.cpp  one frame: slot, swapchain image, pose (the stage's motion model),
//                   upload, record, submit, present;
//   view_input.cpp  GLFW callbacks: camera (orbit, pan, zoom), keys, the user's wind (5.1);
//   view_ui.cpp     the Dear ImGui panel and key map.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "command.h"
#include "engine/base/thread_pool.h"
#include "engine/gpu/renderer.h"
#include "engine/gpu/swapchain.h"
#include "engine/scene/scene.h"
#include "engine/stage/stage.h"
#include "engine/view/camera.h"

struct GLFWwindow;

namespace frond::cli {

inline constexpr int kMaxViewSegments = 64;   // the panel's and the keys' limits
inline constexpr int kMaxViewPlants = 1000;

struct ViewArgs {
    std::string scene, model, size, skinning = "gpu", screenshot;
    std::vector<std::string> resize;  // --resize-at FRAME WxH
    std::vector<std::pair<int, std::string>> presses;  // --press-at FRAME KEY, repeatable
    int plants = 0, frames = 0;
    DeviceFlags device;
};

// The user's wind, as in the paper's section 5.1: a vector raised and lowered per axis, and a
// randomised mode (5.1.1) that walks each component around it in small steps.
struct WindControl {
    glm::vec3 vector{0.0f};
    bool randomised = false;
    float keyStep = 0.1f;  // wind units per key press
};

// The panel's view of the stage's motion model (Stage::motion does the work).
struct ViewSim {
    SimDef def = defaultSimDef();  // what the rigidity sliders edit; applied on release
    ModeCounts modes;
    glm::vec3 currentWind{0.0f};   // the wind as given, randomised included, before gusts
    std::string error;             // why the motion model is not running (then a test pose)
};

// Milliseconds, smoothed over recent frames.
struct ViewTimings {
    double frameMs = 0.0, simMs = 0.0, skinMs = 0.0, gpuMs = -1.0;
};

// What the panel changed that needs the renderer re-created; applied between frames.
struct ViewChanges {
    int segments = 0, plants = 0;  // 0: unchanged
    bool rigidity = false;         // re-create the simulation
};

struct ViewerState {
    GLFWwindow* window = nullptr;
    gpu::Context* ctx = nullptr;
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    gpu::Swapchain swapchain;
    Scene scene;
    Stage stage;
    gpu::Renderer renderer;  // reads the stage's meshes: re-created whenever the stage is
    gpu::Skinning skinning = gpu::Skinning::Gpu;
    std::vector<bool> slotSubmitted;  // per frame slot: has timestamps to read
    Camera camera;
    ThreadPool pool;  // motion and CPU skinning, one thread per core

    WindControl wind;
    ViewSim sim;
    double poseTime = 0.0;  // seconds of animation (stops while paused)
    bool paused = false, stepOnce = false;

    // Input.
    bool orbiting = false, panning = false;
    double cursorX = 0.0, cursorY = 0.0;
    bool framebufferResized = false;
    bool showHelp = false, showPanel = true;
    bool screenshotRequested = false;
    std::string screenshotPath;  // empty: a name from the frame number
    std::string message;         // last screenshot or error, shown in the panel

    ViewChanges changes;
    int editSegments = 0, editPlants = 0;  // the panel's sliders, applied on release
    ViewTimings timings;
    std::chrono::steady_clock::time_point lastFrame;
    uint64_t frame = 0;  // frames presented
    bool failed = false; // a screenshot could not be written (the exit code says so)
};

// view_frame.cpp
// Draws and presents one frame; false when no frame was drawn (swapchain re-created, or the
// window has no area).
bool drawFrame(ViewerState& state);
// Re-creates the swapchain for the window's framebuffer and resizes the renderer to match.
void updateSwapchain(ViewerState& state);
// Re-creates the stage, renderer and simulation after a panel change (plants, segments).
void applyChanges(ViewerState& state);
void createViewRenderer(ViewerState& state);
float aspectRatio(const ViewerState& state);

// view_input.cpp
void installCallbacks(ViewerState& state);
void reframe(ViewerState& state);
// A key press as the key callback handles it (GLFW key and modifier codes); also the test
// hook --press-at.
void pressKey(ViewerState& state, int key, int mods, bool repeat = false);
// "x", "shift+x", "space", "tab", "f1", "f12", "[", "]", "-", "="; -1 for others.
int parseKey(const std::string& name, int& mods);

// view_frame.cpp: the motion
// (Re)starts the stage's motion model with state.sim.def and state.wind; on error keeps the
// message in state.sim.error and the viewer falls back to the swaying test pose.
void createViewSim(ViewerState& state);
// Stops the motion model (before the stage is re-segmented or replaced).
void stopViewSim(ViewerState& state);
// The one per-frame pose update: advances the motion by frameSeconds and writes
// state.stage.matrices.
void updatePose(ViewerState& state, double frameSeconds);
// view_input.cpp: the wind
// The scene's wind definition with the user's vector and randomised mode.
WindDef viewWindDef(const ViewerState& state);
// Applies state.wind to the stage's wind from now on (the keys and the panel call it).
void applyWind(ViewerState& state);
// Sets the wind to zero at once, randomising off; restoration and oscillation follow.
void cutWind(ViewerState& state);

// view_ui.cpp
struct ViewUi {
    VkDescriptorPool pool = VK_NULL_HANDLE;
};
ViewUi createViewUi(ViewerState& state);
void destroyViewUi(ViewerState& state, ViewUi& ui);
// Builds this frame's ImGui draw lists (panel, key map); the frame records them.
void buildViewUi(ViewerState& state);
void recordViewUi(VkCommandBuffer cmd);

}  // namespace frond::cli
