// What the viewer's panel shows and edits: the scene being viewed and the session's settings, plus the
// requests the panel makes of the frame loop (done between frames, where the device may be idled).
#pragma once
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "interact/camera_controller.h"
#include "scene/scene.h"
#include "vk/timing.h"

namespace prism::window {

enum class OrbitMode : int { Turntable = 0, Arcball = 1 };

struct ViewerStats {
    std::deque<float> frameMs;            // CPU frame-to-frame, the last kHistory frames
    std::vector<vk::PassTime> passes;     // GPU ms per pass, the last completed frame
    bool shadowsCached = false;           // that frame kept the shadow maps of an earlier one (no shadow pass)
    double gpuMs = 0;
    uint32_t drawCalls = 0;
    uint64_t triangles = 0;
    uint32_t width = 0, height = 0, samples = 1;
    uint32_t frameWidth = 0, frameHeight = 0;  // the last rendered frame's: smaller while the view moves
    std::string device, presentMode;
    static constexpr size_t kHistory = 240;
};

struct ViewerRequests {
    bool screenshot = false, save = false, frameAll = false, resetCamera = false, nextCamera = false;
    bool reloadShaders = false;
    uint32_t msaa = 0;          // non-zero: recreate the renderer with this sample count
    int vsync = -1;             // 0 / 1: recreate the swapchain with vsync off / on
    std::filesystem::path environmentFile;  // non-empty: load this .hdr/.exr
};

struct ViewerState {
    scene::Scene scene;
    interact::CameraController camera;
    OrbitMode orbitMode = OrbitMode::Turntable;
    uint32_t debugView = 0;
    bool wireframe = false;
    bool vsync = true;
    bool showPanel = true;
    float flySpeed = 1;  // world units per second (set from the scene's size)
    ViewerStats stats;
    ViewerRequests requests;
    std::string shaderStatus;   // "" | "reloaded in N ms" | compile errors (FILE:LINE: ...)
    bool shaderError = false;
    std::string sceneStatus;    // reload / load / save messages
    std::string progress;       // non-empty while an environment bakes
    // The panel's widgets by label, as drawn in the last frame (ImGui coordinates, min and max corners): input
    // scripts click them by name. Labels inside a light's section are prefixed "light N/".
    std::map<std::string, std::pair<glm::vec2, glm::vec2>> widgets;
    // Each combo's rectangle from the last frame it was drawn closed: an open combo is not the last item drawn
    // (its list is), so it keeps this one in `widgets` and can be clicked again in the frame after a pick.
    std::map<std::string, std::pair<glm::vec2, glm::vec2>> closedCombos;
};

}  // namespace prism::window
