// The viewer's fly mode (issue 20 part 6): V toggles it; W, A, S, D fly forward, left, back and
// right along the view (held keys, at the fly speed, per frame's real time), a left drag looks
// around the eye instead of orbiting the target, and the wheel sets the speed instead of
// zooming. The camera stays the orbit camera (target, yaw, pitch, distance): flying moves the
// target and the eye with it, looking turns the target about the eye.
#include <algorithm>
#include <cmath>

#include <GLFW/glfw3.h>

#include "view_state.h"

namespace frond::cli {

namespace {

constexpr float kLookPerPixel = 0.004f;   // radians
constexpr float kSpeedPerNotch = 1.25f;   // fly speed factor per wheel notch
constexpr float kMaxLookPitch = 1.5f;
constexpr double kTapSeconds = 0.25;      // what one --press-at of W, A, S or D flies

int flyBit(int key) {
    switch (key) {
    case GLFW_KEY_W: return 1;
    case GLFW_KEY_S: return 2;
    case GLFW_KEY_A: return 4;
    case GLFW_KEY_D: return 8;
    default: return 0;
    }
}

// The eye's forward (along the view, up and down included) and right (level) directions.
void flyAxes(const Camera& c, glm::vec3& forward, glm::vec3& right) {
    forward = glm::normalize(c.target - cameraPosition(c));
    right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
}

void fly(ViewerState& st, int held, double seconds) {
    glm::vec3 forward, right;
    flyAxes(st.camera, forward, right);
    glm::vec3 move(0.0f);
    if (held & 1) move += forward;
    if (held & 2) move -= forward;
    if (held & 4) move -= right;
    if (held & 8) move += right;
    if (glm::length(move) > 0.0f) st.camera.target += glm::normalize(move) * st.fly.speed * float(seconds);
}

}  // namespace

void toggleFly(ViewerState& st) {
    st.fly.on = !st.fly.on;
    st.fly.held = 0;
    Camera& c = st.camera;
    if (st.fly.on) {  // deep enough for the whole ground, near enough to pass between plants
        c.nearPlane = 0.01f;
        c.farPlane = std::max(100.0f, groundReach(st.player.stage, st.player.stage.ground.size));
        st.fly.speed = std::clamp(0.25f * c.distance, 0.1f, 50.0f);
    } else {
        reframe(st);
    }
}

bool flyKeyEvent(ViewerState& st, int key, bool press) {
    const int bit = flyBit(key);
    if (!st.fly.on || bit == 0) return false;
    st.fly.held = press ? st.fly.held | bit : st.fly.held & ~bit;
    return true;
}

bool flyTap(ViewerState& st, int key) {
    const int bit = flyBit(key);
    if (!st.fly.on || bit == 0) return false;
    fly(st, bit, kTapSeconds);
    return true;
}

void flyStep(ViewerState& st, double realSeconds) {
    if (st.fly.on && st.fly.held != 0) fly(st, st.fly.held, std::min(realSeconds, 0.1));
}

void flyLook(ViewerState& st, float dx, float dy) {
    Camera& c = st.camera;
    const glm::vec3 eye = cameraPosition(c);
    c.yaw -= dx * kLookPerPixel;
    c.pitch = std::clamp(c.pitch + dy * kLookPerPixel, -kMaxLookPitch, kMaxLookPitch);
    c.target += eye - cameraPosition(c);  // the eye stays; the target turns about it
}

void flySpeed(ViewerState& st, double notches) {
    st.fly.speed = std::clamp(st.fly.speed * std::pow(kSpeedPerNotch, float(notches)), 0.01f, 500.0f);
}

}  // namespace frond::cli
