// The viewer's panel and key map (Dear ImGui 1.86 from Debian's libimgui-dev). The GLFW
// backend is here; the Vulkan backend, which draws inside the swapchain's overlay pass, is
// engine/gpu/window.h's Overlay.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>

#include "view_state.h"

namespace frond::cli {

namespace {

void panelStats(ViewerState& st) {
    const ViewTimings& t = st.timings;
    ImGui::Text("%.1f fps  %.2f ms/frame", t.frameMs > 0.0 ? 1000.0 / t.frameMs : 0.0, t.frameMs);
    ImGui::Text("simulation     %7.3f ms", t.simMs);
    ImGui::Text("skin + upload  %7.3f ms (%s)", t.skinMs, gpu::skinningName(st.player.skinning));
    if (t.gpuMs >= 0.0) ImGui::Text("GPU            %7.3f ms", t.gpuMs);
    else ImGui::TextUnformatted("GPU            (no timestamps)");
    ImGui::Text("%zu plants, %zu vertices, %zu segments", st.player.stage.plants.size(),
                stageVertexCount(st.player.stage), st.player.stage.matrices.size());
    ImGui::Text("%s, %ux%u", st.ctx->properties.deviceName, st.swapchain.extent.width,
                st.swapchain.extent.height);
}

void panelWind(ViewerState& st) {
    ImGui::Separator();
    ImGui::TextUnformatted("Wind (paper 5.1)");
    if (ImGui::SliderFloat3("wind x y z", &st.wind.vector.x, -3.0f, 3.0f, "%.2f")) applyWind(st);
    if (ImGui::Checkbox("randomised (R)", &st.wind.randomised)) applyWind(st);
    ImGui::SameLine();
    if (ImGui::Button("cut (C)")) cutWind(st);
    const glm::vec3 w = st.sim.currentWind;
    ImGui::Text("wind now  %.3f %.3f %.3f", double(w.x), double(w.y), double(w.z));
    if (st.sim.modes.restoring >= 0)
        ImGui::Text("segment-axes restoring %d, oscillating %d", st.sim.modes.restoring, st.sim.modes.oscillating);
    else
        ImGui::TextUnformatted("segment-axes' modes: on the device (--sim gpu)");
    ImGui::Checkbox("paused (Space)", &st.paused);
    ImGui::SameLine();
    if (ImGui::Button("step (N)")) st.stepOnce = st.paused;
    if (!st.sim.error.empty()) ImGui::TextWrapped("no simulation: %s", st.sim.error.c_str());
}

void panelModel(ViewerState& st) {
    ImGui::Separator();
    ImGui::TextUnformatted("Plant");
    const ImGuiSliderFlags log = ImGuiSliderFlags_Logarithmic;
    ImGui::SliderFloat3("stem rigidity", &st.sim.def.stem.rigidity.x, 0.05f, 50.0f, "%.2f", log);
    if (ImGui::IsItemDeactivatedAfterEdit()) st.changes.rigidity = true;
    ImGui::SliderFloat3("leaf rigidity", &st.sim.def.leaf.rigidity.x, 0.05f, 50.0f, "%.2f", log);
    if (ImGui::IsItemDeactivatedAfterEdit()) st.changes.rigidity = true;
    ImGui::SliderInt("segments per part", &st.editSegments, 1, kMaxViewSegments);
    if (ImGui::IsItemDeactivatedAfterEdit()) st.changes.segments = st.editSegments;
    ImGui::SliderInt("plants", &st.editPlants, 1, kMaxViewPlants);
    if (ImGui::IsItemDeactivatedAfterEdit()) st.changes.plants = st.editPlants;
    int path = st.player.skinning == gpu::Skinning::Cpu ? 1 : 0;
    ImGui::TextUnformatted("skinning (G)");
    ImGui::SameLine();
    ImGui::RadioButton("GPU##skin", &path, 0);
    ImGui::SameLine();
    ImGui::RadioButton("CPU##skin", &path, 1);
    int sim = st.player.stage.motion.path == SimPath::Compute ? 0 : 1;
    ImGui::TextUnformatted("simulation (M)");
    ImGui::SameLine();
    ImGui::RadioButton("GPU##sim", &sim, 0);
    ImGui::SameLine();
    ImGui::RadioButton("CPU##sim", &sim, 1);
    const gpu::Skinning skinning = path == 1 ? gpu::Skinning::Cpu : gpu::Skinning::Gpu;
    const SimPath simPath = sim == 0 ? SimPath::Compute : SimPath::Batched;
    if (skinning != st.player.skinning || simPath != st.player.stage.motion.path) setViewPaths(st, simPath, skinning);
    if (!st.message.empty()) ImGui::TextWrapped("%s", st.message.c_str());
    ImGui::TextDisabled("F1 or H: keys");
}

// Level of detail and culling (engine/gpu/draw_list.h), live; kept in the scene so that a
// re-created renderer (plants, segments) draws the same way.
void panelDraw(ViewerState& st) {
    ImGui::Separator();
    ImGui::TextUnformatted("Drawing");
    RenderDef& render = st.scene.render;
    int lod = render.lod + 1;  // 0 auto, 1 off, 2..4 levels 1..3
    const char* names[] = {"auto", "off (level 0)", "level 1", "level 2", "level 3"};
    ImGui::Combo("level of detail (L)", &lod, names, 5);
    ImGui::SliderFloat("lod pixels", &render.lodPixels, 0.1f, 20.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
    render.lod = lod - 1;
    ImGui::Checkbox("cull outside the view (K)", &render.cull);
    ImGui::Checkbox("wind arrows (B)", &st.player.windArrows);
    render.windArrows = st.player.windArrows;
    ImGui::Text("sun's shadows (U): %s", st.renderer.shadows ? "on" : "off");
    ImGui::Text("drawn: %u plants, %llu triangles", st.timings.drawn.plants,
                (unsigned long long)st.timings.drawn.triangles);
}

void keyMap(ViewerState& st) {
    ImGui::SetNextWindowPos(ImVec2(360, 10), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Keys", &st.showHelp, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::End();
        return;
    }
    const char* rows[][2] = {
        {"left drag", "orbit"},           {"right / middle drag", "pan"},
        {"wheel", "zoom"},                {"F", "reframe the field"},
        {"X / Shift+X", "wind x up / down"}, {"Y / Shift+Y", "wind y up / down"},
        {"Z / Shift+Z", "wind z up / down"}, {"R", "randomised wind on / off"},
        {"C", "cut the wind to zero"},    {"Space", "pause"},
        {"N", "step one frame (paused)"}, {"G", "GPU / CPU skinning"},
        {"M", "simulation in a compute shader / on the CPU"},
        {"L", "level of detail: auto, off, 1, 2, 3"}, {"K", "culling on / off"},
        {"B", "the wind's arrows on / off"}, {"U", "the sun's shadows on / off"},
        {"[ / ]", "segments per part / 2, x 2"}, {"- / =", "plants / 2, x 2"},
        {"P or F12", "screenshot PNG"},   {"Tab", "panel on / off"},
        {"Shift + left drag", "push the plant where the ray meets it; release: it springs back"},
        {"O", "a sphere beside the field on / off"}, {"arrows", "move the sphere"},
        {"W", "rain on / off (fly mode: forward)"},
        {"V", "fly mode on / off: W A S D fly, left drag looks, wheel sets the speed"},
        {"F1 or H", "this key map"},      {"Esc or Q", "quit"},
    };
    for (const auto& row : rows) {
        ImGui::TextUnformatted(row[0]);
        ImGui::SameLine(150.0f);
        ImGui::TextUnformatted(row[1]);
    }
    ImGui::End();
}

}  // namespace

void createViewUi(ViewerState& st) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working directory
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(st.window, true);  // chains to installCallbacks' callbacks
    st.overlay = gpu::createOverlay(*st.ctx, st.swapchain, uint32_t(st.renderer.slots.size()));
}

void destroyViewUi(ViewerState& st) {
    gpu::destroyOverlay(*st.ctx, st.overlay);
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

void buildViewUi(ViewerState& st) {
    gpu::beginOverlayFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (st.showPanel) {
        ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.8f);
        if (ImGui::Begin("frond view", &st.showPanel, ImGuiWindowFlags_AlwaysAutoResize)) {
            panelStats(st);
            panelWind(st);
            panelForces(st);
            panelModel(st);
            panelDraw(st);
        }
        ImGui::End();
    }
    if (st.showHelp) keyMap(st);
    ImGui::Render();
}

}  // namespace frond::cli
