// The viewer's panel and key map (Dear ImGui 1.86 from Debian's libimgui-dev, GLFW and Vulkan
// backends). ImGui draws inside the swapchain's overlay pass (see engine/gpu/swapchain.h).
// Its vertex buffers are a ring of ImageCount entries advanced once per recorded frame; one
// more entry than frames in flight means it never rewrites a buffer a pending frame reads.
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include "view_state.h"

namespace frond::cli {

namespace {

void checkImgui(VkResult result) {
    if (result != VK_SUCCESS) gpu::vkCheckFailed("Dear ImGui's Vulkan backend", __FILE__, __LINE__, result);
}

void uploadFonts(const gpu::Context& ctx) {
    VkCommandPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    VkCommandPool pool;
    VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &pool));
    gpu::submitOnce(ctx, pool, [](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    vkDestroyCommandPool(ctx.device, pool, nullptr);
}

void panelStats(ViewerState& st) {
    const ViewTimings& t = st.timings;
    ImGui::Text("%.1f fps  %.2f ms/frame", t.frameMs > 0.0 ? 1000.0 / t.frameMs : 0.0, t.frameMs);
    ImGui::Text("simulation     %7.3f ms", t.simMs);
    ImGui::Text("skin + upload  %7.3f ms (%s)", t.skinMs, gpu::skinningName(st.skinning));
    if (t.gpuMs >= 0.0) ImGui::Text("GPU            %7.3f ms", t.gpuMs);
    else ImGui::TextUnformatted("GPU            (no timestamps)");
    ImGui::Text("%zu plants, %zu vertices, %zu segments", st.stage.plants.size(),
                stageVertexCount(st.stage), st.stage.matrices.size());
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
    ImGui::Text("segment-axes restoring %d, oscillating %d", st.sim.modes.restoring,
                st.sim.modes.oscillating);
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
    int path = st.skinning == gpu::Skinning::Cpu ? 1 : 0;
    ImGui::TextUnformatted("skinning (G)");
    ImGui::SameLine();
    ImGui::RadioButton("GPU", &path, 0);
    ImGui::SameLine();
    ImGui::RadioButton("CPU", &path, 1);
    st.skinning = path == 1 ? gpu::Skinning::Cpu : gpu::Skinning::Gpu;
    if (!st.message.empty()) ImGui::TextWrapped("%s", st.message.c_str());
    ImGui::TextDisabled("F1 or H: keys");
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
        {"[ / ]", "segments per part / 2, x 2"}, {"- / =", "plants / 2, x 2"},
        {"P or F12", "screenshot PNG"},   {"Tab", "panel on / off"},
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

ViewUi createViewUi(ViewerState& st) {
    const gpu::Context& ctx = *st.ctx;
    ViewUi ui;
    VkDescriptorPoolSize size = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8};
    VkDescriptorPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    poolInfo.maxSets = 8;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &size;
    VK_CHECK(vkCreateDescriptorPool(ctx.device, &poolInfo, nullptr, &ui.pool));

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working directory
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(st.window, true);  // chains to installCallbacks' callbacks
    ImGui_ImplVulkan_InitInfo info = {};
    info.Instance = ctx.instance;
    info.PhysicalDevice = ctx.physicalDevice;
    info.Device = ctx.device;
    info.QueueFamily = ctx.queueFamily;
    info.Queue = ctx.queue;
    info.DescriptorPool = ui.pool;
    info.Subpass = 0;
    info.MinImageCount = 2;
    info.ImageCount = uint32_t(st.renderer.slots.size()) + 1;
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkImgui;
    ImGui_ImplVulkan_Init(&info, st.swapchain.overlayPass);
    uploadFonts(ctx);
    return ui;
}

void destroyViewUi(ViewerState& st, ViewUi& ui) {
    VK_CHECK(vkDeviceWaitIdle(st.ctx->device));
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    vkDestroyDescriptorPool(st.ctx->device, ui.pool, nullptr);
    ui = ViewUi{};
}

void buildViewUi(ViewerState& st) {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (st.showPanel) {
        ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.8f);
        if (ImGui::Begin("frond view", &st.showPanel, ImGuiWindowFlags_AlwaysAutoResize)) {
            panelStats(st);
            panelWind(st);
            panelModel(st);
        }
        ImGui::End();
    }
    if (st.showHelp) keyMap(st);
    ImGui::Render();
}

void recordViewUi(VkCommandBuffer cmd) {
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
}

}  // namespace frond::cli
