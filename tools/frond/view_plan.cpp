// frond view's test hooks (--frames, --screenshot, --resize-at, --press-at): parsed once, then
// applied before each frame, so that CI drives the viewer as a person would.
#include <algorithm>

#include <GLFW/glfw3.h>

#include "view_state.h"

namespace frond::cli {

int parseKey(const std::string& name, int& mods) {
    std::string k = name;
    mods = 0;
    if (k.rfind("shift+", 0) == 0) {
        mods = GLFW_MOD_SHIFT;
        k = k.substr(6);
    }
    if (k.size() == 1 && k[0] >= 'a' && k[0] <= 'z') return GLFW_KEY_A + (k[0] - 'a');
    if (k == "[") return GLFW_KEY_LEFT_BRACKET;
    if (k == "]") return GLFW_KEY_RIGHT_BRACKET;
    if (k == "-") return GLFW_KEY_MINUS;
    if (k == "=") return GLFW_KEY_EQUAL;
    if (k == "space") return GLFW_KEY_SPACE;
    if (k == "tab") return GLFW_KEY_TAB;
    if (k == "f1") return GLFW_KEY_F1;
    if (k == "f12") return GLFW_KEY_F12;
    if (k == "left") return GLFW_KEY_LEFT;
    if (k == "right") return GLFW_KEY_RIGHT;
    if (k == "up") return GLFW_KEY_UP;
    if (k == "down") return GLFW_KEY_DOWN;
    return -1;
}

namespace {

Status resolvePresses(const ViewArgs& a, ViewPlan& plan) {
    for (const auto& [frame, name] : a.presses) {
        int mods = 0;
        const int key = parseKey(name, mods);
        if (key < 0)
            return Error{"--press-at " + std::to_string(frame) + " " + name +
                         ": unknown key (a-z, shift+a-z, space, tab, f1, f12, [, ], -, =, left, right, up, down)"};
        if (frame < 0) return Error{"--press-at " + std::to_string(frame) + ": expected a frame >= 0"};
        plan.presses.push_back({frame, key, mods});
    }
    std::stable_sort(plan.presses.begin(), plan.presses.end(),
                     [](const ViewPlan::Press& x, const ViewPlan::Press& y) { return x.frame < y.frame; });
    return {};
}

}  // namespace

Status resolveViewPlan(const ViewArgs& a, ViewPlan& plan) {
    plan.frames = a.frames;
    plan.screenshot = a.screenshot;
    if (!a.resize.empty()) {
        try {
            size_t end = 0;
            plan.resizeAt = std::stoi(a.resize[0], &end);
            if (end != a.resize[0].size() || plan.resizeAt < 0) throw std::invalid_argument("");
        } catch (const std::exception&) {
            return Error{"--resize-at " + a.resize[0] + ": expected a frame number >= 0"};
        }
        Status size = app::parseSize(a.resize[1], kMaxImageSide, plan.resizeWidth, plan.resizeHeight);
        if (!size) return Error{"--resize-at: " + size.error().substr(size.error().find(' ') + 1)};
    }
    return resolvePresses(a, plan);
}

// Test hooks before frame st.frame: the mid-run resize, and the last frame's screenshot.
void applyViewPlan(ViewerState& st, ViewPlan& plan) {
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

}  // namespace frond::cli
