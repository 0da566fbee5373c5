#include "window/panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "passes/debug_views.h"
#include "window/viewer_state.h"

namespace prism::window {
namespace {

// Records where the widget just drawn is (for scripted clicks) and passes its result on.
std::string g_prefix;  // "light N/" while a light's widgets are drawn
bool tracked(ViewerState& s, const char* label, bool result) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    s.widgets[g_prefix + label] = {glm::vec2(a.x, a.y), glm::vec2(b.x, b.y)};
    return result;
}

// ImGui::Combo that also records its entries while the list is open, as "LABEL/ENTRY" (a scripted click opens
// the combo, a second one picks the entry). While open, the combo keeps the rectangle recorded while closed.
bool trackedCombo(ViewerState& s, const char* label, int* current, const char* const items[], int count) {
    bool changed = false;
    const std::string key = g_prefix + label;
    // The list as tall as its entries: a shorter one scrolls to the current entry when it opens, which hid the
    // first entries of the debug views' list from a click aimed at where they were drawn.
    if (!ImGui::BeginCombo(label, items[*current], ImGuiComboFlags_HeightLargest)) {
        tracked(s, label, false);
        s.closedCombos[key] = s.widgets[key];
        return false;
    }
    if (const auto it = s.closedCombos.find(key); it != s.closedCombos.end()) s.widgets[key] = it->second;
    for (int i = 0; i < count; ++i) {
        const bool selected = i == *current;
        if (tracked(s, (std::string(label) + "/" + items[i]).c_str(), ImGui::Selectable(items[i], selected))) {
            *current = i;
            changed = true;
        }
        if (selected) ImGui::SetItemDefaultFocus();
    }
    ImGui::EndCombo();
    return changed;
}

// A light's travel direction as azimuth / elevation in degrees, for dragging.
void directionEditor(ViewerState& s, const char* label, glm::vec3& d) {
    const glm::vec3 n = glm::length(d) > 0 ? glm::normalize(d) : glm::vec3(0, -1, 0);
    float angles[2] = {glm::degrees(std::atan2(n.x, n.z)), glm::degrees(std::asin(std::clamp(n.y, -1.0f, 1.0f)))};
    if (tracked(s, label, ImGui::DragFloat2(label, angles, 0.5f, -180.0f, 180.0f, "%.1f deg"))) {
        angles[1] = std::clamp(angles[1], -90.0f, 90.0f);
        const double az = glm::radians(double(angles[0])), el = glm::radians(double(angles[1]));
        // Rounded from the unit sphere in double, as the scene loader makes directions, so that a save writes
        // numbers that load as this very vector (scene_writer.cpp's directionJson).
        d = glm::vec3(scene::robustNormalize(glm::dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az))));
    }
}

void statsSection(ViewerState& s) {
    const ViewerStats& st = s.stats;
    std::vector<float> history(st.frameMs.begin(), st.frameMs.end());
    float mean = 0;
    for (float v : history) mean += v;
    mean = history.empty() ? 0 : mean / float(history.size());
    ImGui::Text("%.1f ms/frame (%.0f fps), GPU %.1f ms", mean, mean > 0 ? 1000.0f / mean : 0.0f, st.gpuMs);
    if (!history.empty())
        ImGui::PlotLines("##frametimes", history.data(), int(history.size()), 0, "frame ms", 0.0f,
                         std::max(33.0f, *std::max_element(history.begin(), history.end())), ImVec2(0, 60));
    // The shadow pass always has its line (timed, kept from an earlier frame, or none), so the widgets below do
    // not move when shadows are switched or cached (a scripted click aims at last frame's layout).
    const bool shadowTimed = std::any_of(st.passes.begin(), st.passes.end(),
                                         [](const vk::PassTime& p) { return p.name == "shadow"; });
    if (!shadowTimed) ImGui::Text("  %-10s  %s", "shadow", st.shadowsCached ? "cached" : "none");
    for (const auto& p : st.passes) ImGui::Text("  %-10s %7.2f ms", p.name.c_str(), p.ms);
    if (st.frameWidth > 0 && (st.frameWidth != st.width || st.frameHeight != st.height))  // dynamic resolution
        ImGui::Text("%ux%u (moving: %ux%u), MSAA %u, %s", st.width, st.height, st.frameWidth, st.frameHeight,
                    st.samples, st.presentMode.c_str());
    else
        ImGui::Text("%ux%u, MSAA %u, %s", st.width, st.height, st.samples, st.presentMode.c_str());
    ImGui::Text("%llu triangles, %u draws", (unsigned long long)st.triangles, st.drawCalls);
    ImGui::Text("%zu meshes, %zu materials, %zu textures, %zu lights", s.scene.model.meshes.size(),
                s.scene.model.materials.size(), s.scene.model.textures.size(), s.scene.model.lights.size());
    ImGui::TextDisabled("%s", st.device.c_str());
}

void environmentSection(ViewerState& s) {
    scene::Environment& e = s.scene.environment;
    const char* source = e.source == scene::EnvironmentSource::Procedural ? "procedural studio"
                         : e.source == scene::EnvironmentSource::Uniform  ? "uniform"
                                                                          : nullptr;
    ImGui::Text("%s", source ? source : e.file.filename().string().c_str());
    static char path[512] = "";
    tracked(s, "HDR file", ImGui::InputText("HDR file", path, sizeof path));
    ImGui::SameLine();
    if (tracked(s, "Load", ImGui::Button("Load")) && path[0]) s.requests.environmentFile = path;
    tracked(s, "intensity", ImGui::SliderFloat("intensity", &e.intensity, 0.0f, 8.0f, "%.2f", ImGuiSliderFlags_Logarithmic));
    tracked(s, "rotation", ImGui::SliderFloat("rotation", &e.rotationDegrees, -180.0f, 180.0f, "%.0f deg"));
    int bg = int(e.background);
    const char* kinds[] = {"skybox", "blurred skybox", "colour", "transparent"};
    if (trackedCombo(s, "background", &bg, kinds, 4)) e.background = scene::BackgroundKind(bg);
    if (e.background == scene::BackgroundKind::Blur) tracked(s, "blur roughness", ImGui::SliderFloat("blur roughness", &e.blurRoughness, 0.0f, 1.0f));
    if (e.background == scene::BackgroundKind::Color) tracked(s, "colour", ImGui::ColorEdit3("colour", &e.backgroundColor.x, ImGuiColorEditFlags_Float));
    int irr = int(e.irradiance);
    const char* sources[] = {"irradiance cube", "SH9"};
    if (trackedCombo(s, "diffuse", &irr, sources, 2)) e.irradiance = scene::IrradianceSource(irr);
}

void imageSection(ViewerState& s) {
    scene::RenderSettings& r = s.scene.render;
    tracked(s, "exposure", ImGui::SliderFloat("exposure", &r.exposure, -8.0f, 8.0f, "%.2f EV"));
    int tm = int(r.tonemap);
    const char* mappers[] = {"aces", "khronos-neutral", "agx", "reinhard", "none"};
    if (trackedCombo(s, "tone mapper", &tm, mappers, 5)) r.tonemap = scene::ToneMapper(tm);
    int msaa = r.msaa == 8 ? 3 : r.msaa == 4 ? 2 : r.msaa == 2 ? 1 : 0;
    const char* counts[] = {"1", "2", "4", "8"};
    if (trackedCombo(s, "MSAA", &msaa, counts, 4)) s.requests.msaa = 1u << msaa;
    int view = int(s.debugView);
    std::vector<const char*> names;
    for (uint32_t i = 0; i < passes::debugViewCount(); ++i) names.push_back(passes::debugViewName(i));
    if (trackedCombo(s, "debug view", &view, names.data(), int(names.size()))) s.debugView = uint32_t(view);
    tracked(s, "wireframe overlay (L)", ImGui::Checkbox("wireframe overlay (L)", &s.wireframe));
    bool vsync = s.vsync;
    if (tracked(s, "vsync", ImGui::Checkbox("vsync", &vsync))) s.requests.vsync = vsync ? 1 : 0;
}

void lightsSection(ViewerState& s) {
    auto& lights = s.scene.model.lights;
    if (lights.empty()) ImGui::TextDisabled("no punctual lights");
    for (size_t i = 0; i < lights.size(); ++i) {
        scene::Light& l = lights[i];
        ImGui::PushID(int(i));
        g_prefix = "light " + std::to_string(i) + "/";
        const char* type = l.type == scene::LightType::Directional ? "directional"
                           : l.type == scene::LightType::Point     ? "point"
                                                                   : "spot";
        ImGui::Text("%zu: %s %s", i, type, l.name.c_str());
        if (l.type != scene::LightType::Point) directionEditor(s, "azimuth, elevation", l.direction);
        tracked(s, "colour", ImGui::ColorEdit3("colour", &l.color.x));
        // Logarithmic: ImGui scales a drag into the 0..1 of the whole range (0.01 to 1e6 for "%.2f": 8 decades),
        // so the speed is per pixel of that: 250 / 1e6, 0.002 decades (about 0.5%) a pixel. With the 0.05 of a
        // linear drag, a 1000-pixel drag moved 2 lux by 0.2%, which the format's rounding then undid.
        tracked(s, "intensity", ImGui::DragFloat("intensity", &l.intensity, 250.0f, 0.0f, 1e6f, "%.2f",
                                                 ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_NoRoundToFormat));
        tracked(s, "shadows", ImGui::Checkbox("shadows", &l.castShadows));
        ImGui::PopID();
        g_prefix.clear();
    }
}

void cameraSection(ViewerState& s) {
    int mode = int(s.orbitMode);
    const char* modes[] = {"turntable", "arcball"};
    if (trackedCombo(s, "orbit (T)", &mode, modes, 2)) s.orbitMode = OrbitMode(mode);
    bool ortho = s.camera.projection() == scene::Projection::Orthographic;
    if (tracked(s, "orthographic (P)", ImGui::Checkbox("orthographic (P)", &ortho)))
        s.camera.setProjection(ortho ? scene::Projection::Orthographic : scene::Projection::Perspective);
    if (tracked(s, "frame all (F)", ImGui::Button("frame all (F)"))) s.requests.frameAll = true;
    ImGui::SameLine();
    if (tracked(s, "reset (R)", ImGui::Button("reset (R)"))) s.requests.resetCamera = true;
    ImGui::SameLine();
    if (tracked(s, "next glTF camera (C)", ImGui::Button("next glTF camera (C)"))) s.requests.nextCamera = true;
    ImGui::TextDisabled("LMB orbit, Shift+LMB / MMB pan, wheel zoom to cursor, RMB + WASDQE fly");
}

}  // namespace

void drawPanel(ViewerState& s) {
    s.widgets.clear();  // only what this frame draws can be clicked
    if (!s.progress.empty()) {
        ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x * 0.5f, ImGui::GetIO().DisplaySize.y * 0.5f),
                                ImGuiCond_Always, ImVec2(0.5f, 0.5f));
        ImGui::Begin("##progress", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize);
        ImGui::TextUnformatted(s.progress.c_str());
        ImGui::End();
    }
    if (!s.showPanel) return;
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    // Fits its content: sections open and close, the window follows (no scroll bar in a 720p window).
    ImGui::Begin("Prism (H hides)", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    if (tracked(s, "Statistics", ImGui::CollapsingHeader("Statistics", ImGuiTreeNodeFlags_DefaultOpen))) statsSection(s);
    if (tracked(s, "Image", ImGui::CollapsingHeader("Image", ImGuiTreeNodeFlags_DefaultOpen))) imageSection(s);
    if (tracked(s, "Environment", ImGui::CollapsingHeader("Environment"))) environmentSection(s);
    if (tracked(s, "Lights", ImGui::CollapsingHeader("Lights"))) lightsSection(s);
    if (tracked(s, "Camera", ImGui::CollapsingHeader("Camera"))) cameraSection(s);
    if (tracked(s, "screenshot (F12)", ImGui::Button("screenshot (F12)"))) s.requests.screenshot = true;
    ImGui::SameLine();
    if (tracked(s, "save scene (Ctrl+S)", ImGui::Button("save scene (Ctrl+S)"))) s.requests.save = true;
    ImGui::SameLine();
    if (tracked(s, "reload shaders (F5)", ImGui::Button("reload shaders (F5)"))) s.requests.reloadShaders = true;
    if (!s.shaderStatus.empty()) {
        if (s.shaderError) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.4f, 1.0f));
        ImGui::TextWrapped("shaders: %s", s.shaderStatus.c_str());
        if (s.shaderError) ImGui::PopStyleColor();
    }
    if (!s.sceneStatus.empty()) ImGui::TextWrapped("%s", s.sceneStatus.c_str());
    ImGui::End();
}

}  // namespace prism::window
