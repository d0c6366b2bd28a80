// The user's forces: the wind as in the paper's 5.1 (keys and panel), and the forces of its
// future work (engine/sim/forces.h): Shift + left drag pushes a plant where the mouse ray meets
// it and lets go on release; O puts a sphere beside the field that the arrow keys move through
// it; W turns rain on and off. The sphere and the rain go into the viewer's scene as well, so a
// restart of the motion (the panel's sliders) keeps them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <GLFW/glfw3.h>
#include <imgui.h>

#include "view_state.h"

namespace frond::cli {

namespace {

constexpr float kPushPerMetre = 30.0f;  // wind units per metre the cursor drags at the plant
constexpr float kMaxDragPush = 10.0f;   // wind units
constexpr float kPickRadius = 0.02f;    // m: how near a segment's centre line the ray must pass

// The live forces, or null with the reason in the panel's message.
Forces* forcesOrSay(ViewerState& st) {
    Forces* f = liveForces(st.player.stage);
    if (!f) st.message = "pushes, spheres and rain are added on the CPU paths (M switches), then run on either";
    return f;
}

glm::vec3 sphereCentre(const ViewerState& st) {
    return st.scene.forces.colliders[size_t(st.forces.sphere)].path.front().centre;
}

void placeSphere(ViewerState& st, glm::vec3 centre) {
    st.scene.forces.colliders[size_t(st.forces.sphere)].path = {{0.0, centre}};
    if (Forces* f = liveForces(st.player.stage)) f->def.colliders[size_t(st.forces.sphere)].path = {{0.0, centre}};
}

void toggleSphere(ViewerState& st) {
    Forces* f = forcesOrSay(st);
    if (!f) return;
    std::vector<ColliderDef>& mine = st.scene.forces.colliders;
    if (st.forces.sphere >= 0) {
        removeCollider(*f, size_t(st.forces.sphere));
        mine.erase(mine.begin() + st.forces.sphere);
        st.forces.sphere = -1;
        return;
    }
    // At the field's left edge, at 60% of its height, a sixth of that across.
    const Bounds& b = st.player.stage.bounds;
    const float height = b.max.y - b.min.y, radius = std::max(0.08f * height, 0.01f);
    ColliderDef sphere;
    sphere.radius = radius;
    sphere.path = {{0.0, glm::vec3(b.min.x - 1.5f * radius, b.min.y + 0.6f * height, 0.5f * (b.min.z + b.max.z))}};
    mine.push_back(sphere);
    addCollider(*f, sphere);
    st.forces.sphere = int(mine.size()) - 1;
}

// Arrows: along the view's right and its forward on the ground, a third of the radius a press.
void moveSphere(ViewerState& st, float right, float forward) {
    if (st.forces.sphere < 0) return;
    const glm::vec3 eye = cameraPosition(st.camera);
    glm::vec3 ahead = st.camera.target - eye;
    ahead.y = 0.0f;
    ahead = glm::length(ahead) > 0.0f ? glm::normalize(ahead) : glm::vec3(0, 0, -1);
    const glm::vec3 side = glm::cross(ahead, glm::vec3(0, 1, 0));
    const float step = st.scene.forces.colliders[size_t(st.forces.sphere)].radius / 3.0f;
    placeSphere(st, sphereCentre(st) + step * (right * side + forward * ahead));
}

void toggleRain(ViewerState& st) {
    Forces* f = forcesOrSay(st);
    if (!f) return;
    const float rate = st.scene.forces.rain.rate > 0.0f ? 0.0f : st.forces.rainRate;
    st.scene.forces.rain.rate = f->def.rain.rate = rate;
}

}  // namespace

// The scene's wind (seed, step, range, tick rate) with the user's vector and mode, and the
// timed cut until the user changes the wind (the viewer's own cut is immediate: cutWind).
WindDef viewWindDef(const ViewerState& st) {
    WindDef def = st.scene.wind;
    def.vector = st.wind.vector;
    def.randomised = st.wind.randomised;
    def.cutAt = st.wind.cutAt;
    return def;
}

void applyWind(ViewerState& st) {
    st.wind.cutAt = -1.0;  // the user has taken over from the timed cut
    if (st.player.stage.motion.active) setStageWind(st.player.stage, viewWindDef(st));
}

void cutWind(ViewerState& st) {
    // The paper's closed window (4.1): the wind drops to zero at once; restoration and then
    // oscillation bring every segment back to rest.
    st.wind.vector = glm::vec3(0.0f);
    st.wind.randomised = false;
    applyWind(st);
}

bool forceKey(ViewerState& st, int key) {
    switch (key) {
    case GLFW_KEY_O: toggleSphere(st); return true;
    case GLFW_KEY_W: toggleRain(st); return true;
    case GLFW_KEY_LEFT: moveSphere(st, -1.0f, 0.0f); return true;
    case GLFW_KEY_RIGHT: moveSphere(st, 1.0f, 0.0f); return true;
    case GLFW_KEY_UP: moveSphere(st, 0.0f, 1.0f); return true;
    case GLFW_KEY_DOWN: moveSphere(st, 0.0f, -1.0f); return true;
    default: return false;
    }
}

bool beginDragPush(ViewerState& st, double x, double y) {
    Forces* f = forcesOrSay(st);
    if (!f) return false;
    int width = 0, height = 0;
    glfwGetWindowSize(st.window, &width, &height);
    const float nx = 2.0f * float(x) / float(std::max(width, 1)) - 1.0f;
    const float ny = 1.0f - 2.0f * float(y) / float(std::max(height, 1));
    const glm::vec3 eye = cameraPosition(st.camera);
    const SegmentPick pick = pickSegment(*f, eye, cameraRay(st.camera, aspectRatio(st), nx, ny), kPickRadius);
    if (pick.plant < 0) return false;
    st.forces.grab = pick.point;
    st.forces.grabX = x;
    st.forces.grabY = y;
    st.forces.push = int(addPush(*f, {st.player.stage.motion.time, kMaxForceTime, pick.point, glm::vec3(0.0f)}));
    return true;
}

// The force follows the cursor: its drag from where it took hold, in metres at the plant's
// depth along the view's right and up, times kPushPerMetre.
void dragPush(ViewerState& st, double x, double y) {
    Forces* f = liveForces(st.player.stage);
    if (!f || size_t(st.forces.push) >= f->def.pushes.size()) return;
    int width = 0, height = 0;
    glfwGetWindowSize(st.window, &width, &height);
    const glm::vec3 eye = cameraPosition(st.camera);
    const float depth = glm::length(st.forces.grab - eye);
    const float perPixel = 2.0f * depth * std::tan(0.5f * st.camera.fovY) / float(std::max(height, 1));
    const glm::vec3 forward = glm::normalize(st.camera.target - eye);
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, forward);
    glm::vec3 force = kPushPerMetre * perPixel * (float(x - st.forces.grabX) * right - float(y - st.forces.grabY) * up);
    if (glm::length(force) > kMaxDragPush) force *= kMaxDragPush / glm::length(force);
    f->def.pushes[size_t(st.forces.push)].force = force;
}

void endDragPush(ViewerState& st) {
    if (st.forces.push < 0) return;
    Forces* f = liveForces(st.player.stage);
    if (f && size_t(st.forces.push) < f->def.pushes.size()) {
        PushDef& p = f->def.pushes[size_t(st.forces.push)];
        p.t1 = std::max(st.player.stage.motion.time, p.t0 + double(st.player.stage.motion.def.dt));
    }
    st.forces.push = -1;
}

std::string forcesSummary(const ViewerState& st) {
    const Forces& f = st.player.stage.motion.forces;
    if (!f.active) return {};
    const ForceTotals t = forceTotals(f);
    char buffer[200];
    const glm::vec3 c = st.forces.sphere >= 0 ? sphereCentre(st) : glm::vec3(0.0f);
    std::snprintf(buffer, sizeof buffer, ", %zu spheres, sphere at %.3f %.3f %.3f, rain %.0f, deepest %.1f mm, %lld drops",
                  f.def.colliders.size(), double(c.x), double(c.y), double(c.z), double(f.def.rain.rate),
                  double(t.deepest) * 1000.0, static_cast<long long>(t.drops));
    return buffer;
}

void panelForces(ViewerState& st) {
    ImGui::Separator();
    ImGui::TextUnformatted("Pushes, sphere, rain");
    bool raining = st.scene.forces.rain.rate > 0.0f;
    if (ImGui::Checkbox("rain (W)", &raining)) toggleRain(st);
    ImGui::SameLine();
    if (ImGui::SliderFloat("drops/s/m2", &st.forces.rainRate, 10.0f, 10000.0f, "%.0f", ImGuiSliderFlags_Logarithmic) &&
        raining) {
        if (Forces* f = forcesOrSay(st)) st.scene.forces.rain.rate = f->def.rain.rate = st.forces.rainRate;
    }
    if (ImGui::Button(st.forces.sphere >= 0 ? "remove the sphere (O)" : "add a sphere (O)")) toggleSphere(st);
    ImGui::SameLine();
    ImGui::TextDisabled("arrows move it; Shift + drag pushes");
    if (!st.player.stage.motion.forces.active) return;
    const ForceTotals t = forceTotals(st.player.stage.motion.forces);
    ImGui::Text("deepest in a sphere %.1f mm, drops landed %lld", double(t.deepest) * 1000.0,
                static_cast<long long>(t.drops));
}

}  // namespace frond::cli
