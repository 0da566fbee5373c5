// The viewer's implementation, shared by its source files (viewer.cpp: set-up, teardown and the loop;
// viewer_frame.cpp: swapchain and one frame; viewer_input.cpp: mouse, keys, scripts and panel requests;
// viewer_reload.cpp: hot reload, loading, drops, screenshots and saving). Not a public header.
#pragma once
#include "window/viewer.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/errors.h"
#include "app/measure.h"
#include "config.h"
#include "core/files.h"
#include "core/log.h"
#include "gpu/environment.h"
#include "gpu/gpu_scene.h"
#include "image/image.h"
#include "interact/dynamic_resolution.h"
#include "interact/input_script.h"
#include "passes/debug_views.h"
#include "passes/renderer.h"
#include "scene/scene_file.h"
#include "scene/scene_writer.h"
#include "vk/check.h"
#include "vk/timing.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "window/file_watcher.h"
#include "window/panel.h"
#include "window/swapchain.h"
#include "window/ui.h"
#include "window/viewer_state.h"

namespace prism::window::detail {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
inline constexpr const char* kTool = "prism-render";
inline constexpr uint32_t kSlots = passes::Renderer::kSlots;

inline std::string glfwError() {
    const char* d = nullptr;
    glfwGetError(&d);
    return d ? d : "unknown error";
}

inline bool isEnvironmentFile(const fs::path& p) {
    const image::FileFormat f = image::formatFromExtension(p);
    return f == image::FileFormat::Hdr || f == image::FileFormat::Exr;
}

inline bool sameEnvironmentSource(const scene::Environment& a, const scene::Environment& b) {
    return a.source == b.source && a.file == b.file && a.uniform == b.uniform;
}

class Viewer {
public:
    Viewer(const ViewerOptions& o, scene::Scene s) : o_(o) { st_.scene = std::move(s); }
    ~Viewer();
    int run();

private:
    Status init();
    Status loadEnvironment();
    // Uploads a model; the caller swaps it in with useGpuScene() together with the CPU model it came from, so
    // that a failed upload leaves the scene as it was (the two sides always match).
    Result<std::unique_ptr<gpu::GpuScene>> uploadModel(const scene::Model& model);
    void useGpuScene(std::unique_ptr<gpu::GpuScene> gpuScene);  // also says when the model draws nothing
    std::string withDrawNote(std::string status) const;  // `status` and, if so, "nothing to draw: ..."
    void watchSceneFiles();  // the scene file and its environment file
    void resetCameraFromScene();  // the camera controller from the scene's camera, also kept as fileCamera_
    Status recreateSwapchain();
    // One frame: acquire, record (scene unless renderScene is false: the last image is shown again, for
    // progress frames during a bake and frames whose inputs did not change), copy (or blit) into the swapchain
    // image, UI, submit, present. False when the window cannot present now.
    // `scaled`: the scene at the dynamic resolution's size (a moving view), else at the renderer's full size.
    bool drawFrame(bool renderScene, bool scaled = false);
    // The frame shown is a moving view's (smaller than the renderer, or the moving renderer's): a still view
    // renders again.
    bool shownScaled() const {
        return haveImage_ && (shownRenderer_ != renderer_.get() || shown_.width != renderer_->width() ||
                              shown_.height != renderer_->height());
    }
    // Makes the renderer of a moving view's frames (config::kMovingMsaa samples) where dynamic resolution is on
    // and the scene asks for more samples, else drops it; a failure to make it is a message, and the moving
    // frames are the main renderer's.
    void makeMovingRenderer();
    // A renderer for this window: its size and samples, the shaders it runs now (the folder's after a reload),
    // the swapchain's byte order.
    Result<std::unique_ptr<passes::Renderer>> createRenderer(uint32_t width, uint32_t height, uint32_t msaa);
    void dropMovingRenderer();  // with the device idle
    // The renderer's byte order for this swapchain, and whether a frame goes into it as a copy (same size and
    // order) rather than a blit (scaled after a resize the device refused, or another format).
    passes::LdrOrder ldrOrder() const;
    bool copiesFrame() const;
    // The GPU timings of the frame recorded in `slot` into the stats, once its submission has completed.
    void takeTimings(uint32_t slot);
    void handleInput(float dt);
    void pressKey(const std::string& name);
    void applyScript();
    void handleRequests();
    void checkReloads();
    void reloadShaders(Clock::time_point detected);
    void reloadScene(bool environmentFileChanged);
    void dropFiles();
    Status screenshot(const fs::path& path);
    // Writes the scene to `path`; onto the scene file itself, the camera saved becomes the file's camera
    // (fileCamera_), so that a later edit of the file keeps the view the user has moved to since.
    Status saveScene(const fs::path& path);
    // The camera loading the scene `saved` at `path` gives, with the command line's overrides.
    scene::Camera savedCamera(const scene::Scene& saved, const fs::path& path) const;
    // One printable line (file names from a script or a drop may hold control bytes).
    void message(const std::string& text) const {
        if (!o_.quiet) std::fprintf(stderr, "%s: %s\n", kTool, log::printable(text).c_str());
    }
    // Whether writing `path` would replace an input of the scene shown (a texture, a buffer, the environment);
    // `scene` is the scene file itself, which saving may replace. Fails naming both.
    Status refuseInput(const fs::path& path, bool saving) const;
    // A script's write failed: the run ends with the error (exit 1), as an automated run must not pass without
    // the files it was asked for.
    void scriptWriteFailed(const std::string& error) { if (fatal_.empty()) fatal_ = o_.script.string() + ": " + error; }
    glm::vec2 viewport() const { return {float(renderer_->width()), float(renderer_->height())}; }

    ViewerOptions o_;
    ViewerState st_;
    GLFWwindow* window_ = nullptr;
    std::unique_ptr<vk::Context> ctx_;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    std::unique_ptr<Swapchain> swapchain_;
    std::unique_ptr<Ui> ui_;
    std::unique_ptr<gpu::GpuScene> gpuScene_;
    std::unique_ptr<gpu::GpuEnvironment> env_;
    std::unique_ptr<passes::Renderer> renderer_;
    // A moving view's frames (dynamic resolution): the same size, fewer samples per pixel (config::kMovingMsaa);
    // null where they are the main renderer's. Which renderer recorded each slot (its timings), and whose image
    // holds the frame shown.
    std::unique_ptr<passes::Renderer> movingRenderer_;
    passes::Renderer* slotRenderer_[kSlots]{};
    passes::Renderer* shownRenderer_ = nullptr;
    bool movingMeasured_ = false;  // the controller has measured a frame of movingRenderer_
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cmds_[kSlots]{};
    VkFence fences_[kSlots]{};
    VkSemaphore acquired_[kSlots]{};
    bool slotUsed_[kSlots]{};
    bool slotShadowsCached_[kSlots]{};  // the frame recorded in the slot kept the shadow maps
    // The window's own GPU work after the renderer's passes: the copy (or blit) into the swapchain image and the
    // panel.
    std::unique_ptr<vk::GpuTimer> presentTimers_[kSlots];
    bool haveImage_ = false;  // the renderer's image holds a frame (progress frames can show it again)
    // Dynamic resolution: the controller, the scale each slot's frame had (its GPU time is measured at it), the
    // size of the frame the renderer's image holds (its top-left corner), and whether the last loop rendered
    // because the inputs changed (a view changing frame after frame is moving).
    interact::DynamicResolution dynamicResolution_{o_.frameTargetMs, config::kDynamicResolutionMinScale};
    float slotScale_[kSlots]{};
    // The frame time that the scene's GPU time does not explain, smoothed (Viewer::run): the blit, the panel and
    // the present, which on lavapipe under Xvfb copies the image down the X socket (~17 ms of a 1280x720 frame in
    // all). The controller leaves room for it. lastSceneMs_: the scene's GPU time of the last frame measured.
    float unscaledMs_ = 0.0f, lastSceneMs_ = 0.0f;
    bool renderedLastLoop_ = false;
    VkExtent2D shown_{0, 0};
    bool changedLastFrame_ = false;
    uint64_t scaledFrames_ = 0;  // frames rendered smaller than the window (--json's scaledFrames)
    float smallestScale_ = 1.0f;
    uint64_t movingTriangles_ = 0;  // the fewest triangles a moving view's frame drew (--json's movingTriangles)
    uint32_t movingSamples_ = 0;    // the samples per pixel of the last moving view's frame (--json's movingMsaa)
    // What a frame's picture depends on besides the GPU objects: a frame whose inputs equal those of the last
    // rendered one shows that image again instead of rendering it anew (a still view had kept lavapipe
    // redrawing the same picture on both cores). Replacing a GPU object the frame uses (the scene upload, the
    // environment, the pipelines) resets lastRendered_; a new renderer or size clears haveImage_.
    struct FrameInputs {
        scene::Camera camera;
        scene::Environment environment;
        scene::RenderSettings render;
        std::vector<scene::Light> lights;
        uint32_t debugView = 0;
        bool wireframe = false;
        bool operator==(const FrameInputs&) const = default;
    };
    FrameInputs frameInputs() const;
    std::optional<FrameInputs> lastRendered_;
    uint64_t renderedFrames_ = 0;  // frames that rendered the scene (--json's renderedFrames)

    // Input.
    std::vector<std::pair<int, int>> keys_;  // (key, mods) presses since the last frame
    double scroll_ = 0;
    std::vector<fs::path> dropped_;
    glm::dvec2 lastCursor_{0};
    bool dragging_ = false;
    bool framebufferResized_ = false;

    // Script, files, session.
    std::optional<interact::InputScript> script_;
    size_t nextEvent_ = 0;
    uint64_t frame_ = 0;
    // The script's clock: frames rendered while no waitReload, click or drag holds it (scriptHeld_: this frame's
    // applyScript waited), so that the events after one run in frames of their own, timed from its end.
    uint64_t scriptFrame_ = 0;
    bool scriptHeld_ = false;
    bool quit_ = false;         // stop before the next frame
    bool quitAfterFrame_ = false;  // a script's quit: finish this frame (its screenshots) first
    std::vector<fs::path> pendingScreenshots_;
    std::vector<fs::path> pendingCaptures_;
    // A scripted click: the widget's centre, pressed for one frame and released in the next; the script waits.
    std::optional<Ui::ScriptedMouse> scriptedMouse_;
    // A click or drag in progress: the scripted mouse of each frame to come, aimed at a widget by its label. The
    // widget's rectangle is looked up each frame (the last panel's layout), as a list that has just opened is
    // placed only after its first frame.
    struct GestureStep {
        std::string widget;
        glm::vec2 at{0.5f};   // fractions of the widget's rectangle
        glm::vec2 offset{0};  // pixels from there (a drag's progress)
        bool down = false;
    };
    std::deque<GestureStep> gesture_;
    bool nextGestureStep();  // sets scriptedMouse_ from the next step; false (and fatal_) if its widget is gone
    FileWatcher shaderWatcher_, sceneWatcher_;
    std::vector<fs::path> droppedModels_;  // the models now shown when they came from a drop (for saving)
    std::string nothingToDraw_;  // "nothing to draw: ..." while the model draws nothing, else empty
    fs::path savePath_;
    size_t nextCamera_ = 0;  // C cycles through the glTF cameras
    // The camera as the scene file gave it, with the command line's overrides (st_.scene.camera follows the
    // controller each frame), or as a save onto the file wrote it: a reload resets the view only when the file's
    // camera changed.
    scene::Camera fileCamera_;
    // What env_ was baked from (a reload whose environment failed to load names another file, whose images
    // are not the ones shown).
    scene::Environment bakedEnvironment_;
    std::vector<double> frameTimes_, hotReloadMs_;
    Clock::time_point lastFrame_{};
    std::optional<Clock::time_point> reloadPending_;  // a reload's detection time until its frame is presented
    uint64_t reloadAttempts_ = 0;  // hot reloads tried: shaders, scene file, environment (a script's waitReload)
    bool shadersFromDir_ = false;  // the pipelines were last compiled from o_.shaderDir (not the embedded SPIR-V)
    std::vector<std::string> unavailable_;  // the last frame's FrameStats::unavailable (reported when new)
    std::optional<std::pair<uint64_t, Clock::time_point>> waiting_;  // waitReload: attempts then, deadline
    std::string fatal_;                                // ends the run with this error (a script timed out)
    std::optional<Clock::time_point> minimizedUntil_;  // a script's minimize: restore the window then
    bool reportedMinimized_ = false;
};

}  // namespace prism::window::detail
