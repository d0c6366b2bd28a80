// frond view's state: one struct that the frame loop owns and the GLFW callbacks reach through
// glfwSetWindowUserPointer, and the functions of view_*.cpp that act on it:
//   view.cpp        the command, its flags, set-up, the frame loop and tear-down;
//   view_plan.cpp   the test hooks (--frames, --resize-at, --press-at);
//   view_frame.cpp  one frame through the frame player (engine/app/player.h), the motion
//                   model's (re)starts, the swapchain's re-creation;
//   view_input.cpp  GLFW callbacks: camera (orbit, pan, zoom), keys;
//   view_forces.cpp the user's wind (5.1), pushes, sphere and rain;
//   view_ui.cpp     the Dear ImGui panel and key map.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "command.h"
#include "engine/app/player.h"
#include "engine/base/thread_pool.h"
#include "engine/camera/camera.h"
#include "engine/gpu/swapchain.h"
#include "engine/gpu/window.h"
#include "engine/scene/scene.h"

struct GLFWwindow;

namespace frond::cli {

inline constexpr int kMaxViewSegments = 64;   // the panel's and the keys' limits
inline constexpr int kMaxViewPlants = 1000;

struct ViewArgs {
    app::SceneFlags flags;
    std::string screenshot;
    std::vector<std::string> resize;  // --resize-at FRAME WxH
    std::vector<std::pair<int, std::string>> presses;  // --press-at FRAME KEY, repeatable
    int frames = 0;
};

// The user's wind, as in the paper's section 5.1: a vector raised and lowered per axis, and a
// randomised mode (5.1.1) that walks each component around it in small steps.
struct WindControl {
    glm::vec3 vector{0.0f};
    bool randomised = false;
    double cutAt = -1.0;   // the scene's or --cut-at's timed cut; gone once the user takes over
    float keyStep = 0.1f;  // wind units per key press
};

// The user's pushes, sphere and rain (view_forces.cpp).
struct ForceControl {
    int push = -1;            // the push being dragged: its index in the live forces, or -1
    glm::vec3 grab{0.0f};     // where the drag took hold (world)
    double grabX = 0.0, grabY = 0.0;
    int sphere = -1;          // the user's sphere: its index in the scene's colliders, or -1
    float rainRate = 800.0f;  // drops / s / m^2 that W and the panel's switch turn on
};

// The panel's view of the stage's motion model (Stage::motion does the work).
struct ViewSim {
    SimDef def = defaultSimDef();  // what the rigidity sliders edit; applied on release
    ModeCounts modes;
    glm::vec3 currentWind{0.0f};   // the wind as given, randomised included, before gusts
    std::string error;             // why the motion model is not running (then a test pose)
};

// Fly mode (view_fly.cpp).
struct FlyControl {
    bool on = false;
    float speed = 1.0f;  // m/s; the wheel's
    int held = 0;        // W, S, A, D held: bits 1, 2, 4, 8
};

// Milliseconds, smoothed over recent frames.
struct ViewTimings {
    double frameMs = 0.0, simMs = 0.0, skinMs = 0.0, gpuMs = -1.0;
    gpu::DrawStats drawn;  // the last finished frame's plants and triangles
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
    gpu::Overlay overlay;
    Scene scene;
    app::Player player;      // the stage, its path, the test pose when no motion model runs
    gpu::Renderer renderer;  // reads the stage's meshes: re-created whenever the stage is
    Camera camera;
    ThreadPool pool;  // motion and CPU skinning, one thread per core

    WindControl wind;
    ForceControl forces;
    FlyControl fly;
    ViewSim sim;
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

// view_plan.cpp: the test hooks of --frames, --screenshot, --resize-at and --press-at.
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
// Parses the hooks' flags, or the error.
Status resolveViewPlan(const ViewArgs& args, ViewPlan& plan);
// Before frame state.frame: the mid-run resize, the key presses, the last frame's screenshot.
void applyViewPlan(ViewerState& state, ViewPlan& plan);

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
// view_plan.cpp: "x", "shift+x", "space", "tab", "f1", "f12", "[", "]", "-", "="; -1 for others.
int parseKey(const std::string& name, int& mods);

// view_frame.cpp: the motion
// (Re)starts the stage's motion model with state.sim.def and state.wind; on error keeps the
// message in state.sim.error and the viewer falls back to the swaying test pose.
void createViewSim(ViewerState& state);
// Stops the motion model (before the stage is re-segmented or replaced).
void stopViewSim(ViewerState& state);
// view_input.cpp: the paths
// Switches the motion model's path (M, the panel) and the skinning (G, the panel) live;
// --sim gpu goes with GPU skinning (app::setPlayerPaths).
void setViewPaths(ViewerState& state, SimPath sim, gpu::Skinning skinning);
// view_forces.cpp: the wind
// The scene's wind definition with the user's vector and randomised mode.
WindDef viewWindDef(const ViewerState& state);
// Applies state.wind to the stage's wind from now on (the keys and the panel call it).
void applyWind(ViewerState& state);
// Sets the wind to zero at once, randomising off; restoration and oscillation follow.
void cutWind(ViewerState& state);
// view_forces.cpp: pushes, the sphere, rain. forceKey handles O, W and the arrows (true when
// it did); a Shift + left press starts a push when the ray meets a plant (true), the cursor
// drags its force, the release ends it; panelForces is the panel's section.
bool forceKey(ViewerState& state, int key);
bool beginDragPush(ViewerState& state, double x, double y);
void dragPush(ViewerState& state, double x, double y);
void endDragPush(ViewerState& state);
void panelForces(ViewerState& state);
// ", N spheres, sphere at X Y Z, rain R, deepest D mm, N drops" for the summary line; empty
// when no force was ever used.
std::string forcesSummary(const ViewerState& state);

// view_fly.cpp: V toggles fly mode; W, A, S, D held fly (flyKeyEvent from the key callback,
// flyStep each frame), one press through --press-at flies a quarter second (flyTap); in fly mode
// a left drag looks (flyLook) and the wheel sets the speed (flySpeed). Each true when it did.
void toggleFly(ViewerState& state);
bool flyKeyEvent(ViewerState& state, int key, bool press);
bool flyTap(ViewerState& state, int key);
void flyStep(ViewerState& state, double realSeconds);
void flyLook(ViewerState& state, float dx, float dy);
void flySpeed(ViewerState& state, double notches);

// view_ui.cpp
// The panel: Dear ImGui's context, its GLFW backend, and its Vulkan side (state.overlay).
void createViewUi(ViewerState& state);
void destroyViewUi(ViewerState& state);
// Builds this frame's ImGui draw lists (panel, key map); the frame records them.
void buildViewUi(ViewerState& state);

}  // namespace frond::cli
