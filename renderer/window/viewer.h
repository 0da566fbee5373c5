// prism-render --window: the interactive viewer. A GLFW window with a Vulkan swapchain shows the forward
// renderer's image (the same Renderer as headless, so a screenshot equals the headless render of the same camera
// and settings) with a Dear ImGui panel over it; the camera follows the mouse (interact::CameraController);
// shaders, the scene file and the environment reload when they change on disk; .gltf/.glb/.hdr/.exr files
// dropped on the window replace the models or the environment; Ctrl+S saves the scene file.
//
// Frames: two in flight (Renderer::kSlots), each with its own command buffer, fence and acquire semaphore; the
// swapchain image is written by a copy (or blit) of the renderer's tone-mapped image, then the UI pass;
// presenting waits on a per-image semaphore. While the view moves, frames are rendered smaller than the window
// when full ones would miss the frame-time target, and scaled up by the blit (dynamic resolution); a still view,
// a screenshot and a capture are always full size.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "app/devices.h"
#include "config.h"
#include "core/result.h"
#include "passes/renderer.h"
#include "scene/scene.h"

namespace prism::window {

struct ViewerOptions {
    std::filesystem::path scenePath;    // what was opened (.json / .gltf / .glb), watched for hot reload
    std::filesystem::path shaderDir;    // GLSL sources for hot reload; empty: none (embedded SPIR-V only)
    bool compileShaderDirAtStart = false;  // the first pipelines too come from shaderDir (--shader-dir given)
    bool vsync = true;
    uint64_t frames = 0;                // render this many frames, then exit (0: until the window is closed)
    std::filesystem::path screenshot;   // written after the last frame
    std::filesystem::path script;       // interact::InputScript to play
    uint32_t debugView = 0;
    bool wireframe = false;
    bool quiet = false;
    bool json = false;                  // print frame statistics at exit as one JSON object on stdout
    bool useCache = true;               // environment bake cache
    bool cacheShadows = true;           // --no-shadow-cache: false
    // While the view moves, frames smaller than the window (interact::DynamicResolution) when full ones would
    // miss config::kDynamicResolutionTargetMs; --no-dynamic-resolution: false.
    bool dynamicResolution = true;
    float frameTargetMs = config::kDynamicResolutionTargetMs;  // --frame-target: the frame time it aims at
    passes::ShadingPath path = passes::ShadingPath::Auto;  // --path
    app::DeviceOptions device;
    // The command line's overrides of the scene file (--exposure, --tonemap, --msaa, --camera, ...): applied to
    // the scene passed to runViewer and again to each reload of the scene file, so that the flags win over the
    // file then too. Empty: none. An error fails that reload (the last good scene stays).
    std::function<Status(scene::Scene&)> overrides;
    bool cameraReplaced = false;  // --camera: reloads do not read the file's camera (scene::LoadOptions)
};

// Runs the viewer until the window closes (or `frames` / a script's quit). `scene` is loaded with the command
// line's overrides applied; its render size is the window's initial size. Returns the exit status; errors are
// printed as one line "prism-render: ...".
int runViewer(const ViewerOptions& options, scene::Scene scene);

}  // namespace prism::window
