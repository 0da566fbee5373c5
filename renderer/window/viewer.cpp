#include "window/viewer.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/errors.h"
#include "app/measure.h"
#include "core/log.h"
#include "gpu/environment.h"
#include "gpu/gpu_scene.h"
#include "image/image.h"
#include "interact/input_script.h"
#include "passes/debug_views.h"
#include "passes/renderer.h"
#include "scene/scene_file.h"
#include "scene/scene_writer.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "window/file_watcher.h"
#include "window/panel.h"
#include "window/swapchain.h"
#include "window/ui.h"
#include "window/viewer_state.h"

namespace prism::window {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr const char* kTool = "prism-render";
constexpr uint32_t kSlots = passes::Renderer::kSlots;

std::string glfwError() {
    const char* d = nullptr;
    glfwGetError(&d);
    return d ? d : "unknown error";
}

bool isModelFile(const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e == ".gltf" || e == ".glb";
}
bool isEnvironmentFile(const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e == ".hdr" || e == ".exr";
}

bool sameEnvironmentSource(const scene::Environment& a, const scene::Environment& b) {
    return a.source == b.source && a.file == b.file && a.uniform == b.uniform;
}
bool sameCamera(const scene::Camera& a, const scene::Camera& b) {
    return a.world == b.world && a.projection == b.projection && a.yfov == b.yfov && a.ymag == b.ymag &&
           a.znear == b.znear && a.zfar == b.zfar;
}

class Viewer {
public:
    Viewer(const ViewerOptions& o, scene::Scene s) : o_(o) { st_.scene = std::move(s); }
    ~Viewer();
    int run();

private:
    Status init();
    Status loadEnvironment();
    Status loadModels();
    void resetCameraFromScene();
    Status recreateSwapchain();
    // One frame: acquire, record (scene unless renderScene is false: the last image is shown again, for
    // progress frames during a bake), blit, UI, submit, present. False when the window cannot present now.
    bool drawFrame(bool renderScene);
    void handleInput(float dt);
    void pressKey(const std::string& name);
    void applyScript();
    void handleRequests();
    void checkReloads();
    void reloadShaders(Clock::time_point detected);
    void reloadScene();
    void dropFiles();
    Status screenshot(const fs::path& path);
    Status saveScene(const fs::path& path);
    void message(const std::string& text) const {
        if (!o_.quiet) std::fprintf(stderr, "%s: %s\n", kTool, text.c_str());
    }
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
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cmds_[kSlots]{};
    VkFence fences_[kSlots]{};
    VkSemaphore acquired_[kSlots]{};
    bool slotUsed_[kSlots]{};
    bool haveImage_ = false;  // the renderer's image holds a frame (progress frames can show it again)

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
    uint64_t scriptFrame_ = 0;  // the script's clock: frames rendered while no waitReload holds it
    bool quit_ = false;         // stop before the next frame
    bool quitAfterFrame_ = false;  // a script's quit: finish this frame (its screenshots) first
    std::vector<fs::path> pendingScreenshots_;
    FileWatcher shaderWatcher_, sceneWatcher_;
    std::vector<fs::path> droppedModels_;  // the models now shown when they came from a drop (for saving)
    fs::path savePath_;
    size_t nextCamera_ = 0;  // C cycles through the glTF cameras
    std::vector<double> frameTimes_, hotReloadMs_;
    Clock::time_point lastFrame_{};
    std::optional<Clock::time_point> reloadPending_;  // a reload's detection time until its frame is presented
    uint64_t reloadAttempts_ = 0;  // hot reloads tried: shaders, scene file, environment (a script's waitReload)
    bool shadersFromDir_ = false;  // the pipelines were last compiled from o_.shaderDir (not the embedded SPIR-V)
    std::optional<std::pair<uint64_t, Clock::time_point>> waiting_;  // waitReload: attempts then, deadline
    std::string fatal_;                                // ends the run with this error (a script timed out)
    std::optional<Clock::time_point> minimizedUntil_;  // a script's minimize: restore the window then
    bool reportedMinimized_ = false;
};

Viewer::~Viewer() {
    if (ctx_) {
        vkDeviceWaitIdle(ctx_->device());
        ui_.reset();
        for (uint32_t i = 0; i < kSlots; ++i) {
            if (fences_[i]) vkDestroyFence(ctx_->device(), fences_[i], nullptr);
            if (acquired_[i]) vkDestroySemaphore(ctx_->device(), acquired_[i], nullptr);
        }
        if (pool_) vkDestroyCommandPool(ctx_->device(), pool_, nullptr);
        renderer_.reset();
        gpuScene_.reset();
        env_.reset();
        swapchain_.reset();
        if (surface_) vkDestroySurfaceKHR(ctx_->instance(), surface_, nullptr);
    }
    ctx_.reset();
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
}

Status Viewer::init() {
    if (!o_.script.empty()) {
        auto s = interact::loadInputScript(o_.script);
        if (!s) return std::move(s).takeError();
        script_ = std::move(*s);
        for (const auto& e : script_->events)
            if (const auto* d = std::get_if<interact::action::Debug>(&e.action); d) {
                uint32_t v;
                if (!passes::parseDebugView(d->view, v))
                    return fail("%s: debug view '%s': expected one of %s", o_.script.string().c_str(),
                                d->view.c_str(), passes::debugViewList().c_str());
            }
    }
    // No display is the common failure (a CI shell, ssh without X forwarding): say so and how to go on.
    if (!glfwInit())
        return fail("--window: cannot open a display (%s); set DISPLAY or WAYLAND_DISPLAY, or render headless "
                    "without --window", glfwError().c_str());
    if (!glfwVulkanSupported()) return fail("--window: GLFW found no Vulkan loader able to present (%s)", glfwError().c_str());
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);  // HiDPI: the window keeps its size in points
    const std::string title = "Prism - " + o_.scenePath.filename().string();
    window_ = glfwCreateWindow(int(st_.scene.render.width), int(st_.scene.render.height), title.c_str(), nullptr, nullptr);
    if (!window_) return fail("--window: cannot create a window (%s)", glfwError().c_str());
    glfwSetWindowUserPointer(window_, this);
    // Our callbacks first: ImGui's GLFW backend chains to them.
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
        if (action == GLFW_PRESS) static_cast<Viewer*>(glfwGetWindowUserPointer(w))->keys_.emplace_back(key, mods);
    });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double y) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->scroll_ += y;
    });
    glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) {
        auto* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
        for (int i = 0; i < count; ++i) v->dropped_.emplace_back(paths[i]);
    });
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->framebufferResized_ = true;
    });

    uint32_t extCount = 0;
    const char** exts = glfwGetRequiredInstanceExtensions(&extCount);
    if (!exts) return fail("--window: no Vulkan surface extensions for this display (%s)", glfwError().c_str());
    auto ctx = app::createContext(o_.device, std::vector<const char*>(exts, exts + extCount),
                                  {VK_KHR_SWAPCHAIN_EXTENSION_NAME});
    if (!ctx) return std::move(ctx).takeError();
    ctx_ = std::move(*ctx);
    if (glfwCreateWindowSurface(ctx_->instance(), window_, nullptr, &surface_) != VK_SUCCESS)
        return fail("--window: cannot create a Vulkan surface for the window (%s)", glfwError().c_str());
    VkBool32 canPresent = VK_FALSE;
    VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx_->physicalDevice(), ctx_->queueFamily(), surface_, &canPresent));
    if (!canPresent)
        return fail("--window: %s cannot present to this window from its graphics queue",
                    ctx_->deviceInfo().name.c_str());

    st_.vsync = o_.vsync;
    st_.debugView = o_.debugView;
    st_.wireframe = o_.wireframe;
    swapchain_ = std::make_unique<Swapchain>(*ctx_, surface_);
    int fbw = 0, fbh = 0;
    glfwGetFramebufferSize(window_, &fbw, &fbh);
    PRISM_TRY(swapchain_->recreate(uint32_t(std::max(fbw, 1)), uint32_t(std::max(fbh, 1)), st_.vsync));
    float sx = 1, sy = 1;
    glfwGetWindowContentScale(window_, &sx, &sy);
    ui_ = std::make_unique<Ui>(*ctx_, window_, *swapchain_, std::max(sx, sy));

    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = ctx_->queueFamily();
    VK_CHECK(vkCreateCommandPool(ctx_->device(), &pi, nullptr, &pool_));
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = kSlots;
    VK_CHECK(vkAllocateCommandBuffers(ctx_->device(), &ai, cmds_));
    for (uint32_t i = 0; i < kSlots; ++i) {
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        VK_CHECK(vkCreateFence(ctx_->device(), &fi, nullptr, &fences_[i]));
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VK_CHECK(vkCreateSemaphore(ctx_->device(), &si, nullptr, &acquired_[i]));
    }

    const VkExtent2D e = swapchain_->valid() ? swapchain_->extent() : VkExtent2D{st_.scene.render.width, st_.scene.render.height};
    auto renderer = passes::Renderer::create(*ctx_, e.width, e.height, st_.scene.render.msaa);
    if (!renderer) return std::move(renderer).takeError();
    renderer_ = std::move(*renderer);
    PRISM_TRY(loadModels());
    PRISM_TRY(loadEnvironment());
    resetCameraFromScene();

    if (!o_.shaderDir.empty()) shaderWatcher_.watchTree(o_.shaderDir, {".vert", ".frag", ".comp", ".glsl", ".h"});
    std::vector<fs::path> sceneFiles = {o_.scenePath};
    if (st_.scene.environment.source == scene::EnvironmentSource::Hdr ||
        st_.scene.environment.source == scene::EnvironmentSource::Ibl)
        sceneFiles.push_back(st_.scene.environment.file);
    sceneWatcher_.watch(sceneFiles);
    savePath_ = o_.scenePath.extension() == ".json" ? o_.scenePath : fs::path(o_.scenePath).replace_extension(".json");
    st_.stats.device = ctx_->deviceInfo().name;
    return {};
}

Status Viewer::loadModels() {
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    gpuScene_.reset();
    auto gs = gpu::GpuScene::create(*ctx_, st_.scene.model);
    if (!gs) return fail("%s: %s", o_.scenePath.string().c_str(), gs.error().c_str());
    gpuScene_ = std::move(*gs);
    const float r = std::max(st_.scene.model.bounds().radius(), 1e-3f);
    st_.flySpeed = r;  // cross the model in about two seconds
    return {};
}

Status Viewer::loadEnvironment() {
    gpu::EnvironmentOptions eo;
    eo.useCache = o_.useCache;
    // The bake reports at its stage boundaries (between queue submissions): show a frame with the progress
    // each time, so the window stays responsive instead of frozen.
    eo.progress = [&](const char* stage, float done) {
        char text[128];
        std::snprintf(text, sizeof text, "baking the environment: %s (%.0f%%)", stage, done * 100.0f);
        st_.progress = text;
        glfwPollEvents();
        if (env_ && gpuScene_) drawFrame(false);
    };
    auto env = gpu::loadEnvironment(*ctx_, st_.scene.environment, eo);
    st_.progress.clear();
    if (!env) return std::move(env).takeError();
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    env_ = std::make_unique<gpu::GpuEnvironment>(std::move(*env));
    return {};
}

void Viewer::resetCameraFromScene() {
    st_.camera = interact::CameraController::fromCamera(st_.scene.camera, st_.scene.model.bounds());
}

Status Viewer::recreateSwapchain() {
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    PRISM_TRY(swapchain_->recreate(uint32_t(std::max(w, 0)), uint32_t(std::max(h, 0)), st_.vsync));
    ui_->onSwapchainRecreated(*swapchain_);
    if (swapchain_->valid()) {
        PRISM_TRY(renderer_->resize(swapchain_->extent().width, swapchain_->extent().height));
        haveImage_ = false;
    }
    framebufferResized_ = false;
    return {};
}

bool Viewer::drawFrame(bool renderScene) {
    if (!swapchain_->valid()) return false;
    const uint32_t slot = uint32_t(frame_ % kSlots);
    VkDevice dev = ctx_->device();
    VK_CHECK(vkWaitForFences(dev, 1, &fences_[slot], VK_TRUE, UINT64_MAX));
    if (slotUsed_[slot]) {
        auto passes = renderer_->passTimes(slot);
        if (!passes.empty()) {
            st_.stats.passes = passes;
            st_.stats.gpuMs = 0;
            for (const auto& p : passes) st_.stats.gpuMs += p.ms;
        }
        slotUsed_[slot] = false;
    }
    uint32_t image = 0;
    VkResult r = vkAcquireNextImageKHR(dev, swapchain_->handle(), UINT64_MAX, acquired_[slot], VK_NULL_HANDLE, &image);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
        framebufferResized_ = true;
        return false;
    }
    if (r != VK_SUBOPTIMAL_KHR) VK_CHECK(r);
    VK_CHECK(vkResetFences(dev, 1, &fences_[slot]));

    ui_->newFrame();
    drawPanel(st_);

    VkCommandBuffer cmd = cmds_[slot];
    VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    if (renderScene) {
        scene::Scene& s = st_.scene;
        s.camera = st_.camera.camera();
        passes::RenderOptions ro;
        ro.debugView = st_.debugView;
        ro.wireframe = st_.wireframe;
        ro.readLdr = false;
        const passes::FrameStats fs = renderer_->record(cmd, slot, s, *gpuScene_, *env_, ro);
        if (frame_ == 0)
            for (const auto& w : fs.warnings) PRISM_WARN("%s: %s", o_.scenePath.string().c_str(), w.c_str());
        st_.stats.drawCalls = fs.drawCalls;
        st_.stats.triangles = fs.triangles;
        slotUsed_[slot] = true;
        haveImage_ = true;
    }
    const VkImage target = swapchain_->image(image);
    const VkExtent2D e = swapchain_->extent();
    const VkImageSubresourceRange colour{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    auto barrier = [&](VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                       VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
        vk::imageBarrier(cmd, target, colour, {from, to, srcStage, dstStage, srcAccess, dstAccess});
    };
    // The acquire semaphore is waited at the transfer stage: the blit is the image's first use.
    barrier(VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
            VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    if (haveImage_) {
        VkImageBlit region{};
        region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.srcOffsets[1] = {int32_t(renderer_->width()), int32_t(renderer_->height()), 1};
        region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.dstOffsets[1] = {int32_t(e.width), int32_t(e.height), 1};
        const bool same = renderer_->width() == e.width && renderer_->height() == e.height;
        vkCmdBlitImage(cmd, renderer_->ldrImage().handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region, same ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);
    } else {
        VkClearColorValue grey{{0.05f, 0.05f, 0.05f, 1.0f}};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &grey, 1, &range);
    }
    barrier(VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
            VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
            VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    ui_->render(cmd, image);  // ends in PRESENT_SRC_KHR
    VK_CHECK(vkEndCommandBuffer(cmd));

    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = acquired_[slot];
    wait.stageMask = VK_PIPELINE_STAGE_2_TRANSFER_BIT;
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = swapchain_->renderDone(image);
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cbi.commandBuffer = cmd;
    VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    si.waitSemaphoreInfoCount = 1;
    si.pWaitSemaphoreInfos = &wait;
    si.commandBufferInfoCount = 1;
    si.pCommandBufferInfos = &cbi;
    si.signalSemaphoreInfoCount = 1;
    si.pSignalSemaphoreInfos = &signal;
    VK_CHECK(vkQueueSubmit2(ctx_->queue(), 1, &si, fences_[slot]));

    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    VkSemaphore done = swapchain_->renderDone(image);
    pi.pWaitSemaphores = &done;
    pi.swapchainCount = 1;
    VkSwapchainKHR sc = swapchain_->handle();
    pi.pSwapchains = &sc;
    pi.pImageIndices = &image;
    r = vkQueuePresentKHR(ctx_->queue(), &pi);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) framebufferResized_ = true;
    else VK_CHECK(r);
    return renderScene;
}

void Viewer::pressKey(const std::string& name) {
    interact::CameraController& cam = st_.camera;
    if (name == "F") st_.requests.frameAll = true;
    else if (name == "R") st_.requests.resetCamera = true;
    else if (name == "C") st_.requests.nextCamera = true;
    else if (name == "P") cam.toggleProjection();
    else if (name == "T")
        st_.orbitMode = st_.orbitMode == OrbitMode::Turntable ? OrbitMode::Arcball : OrbitMode::Turntable;
    else if (name == "H") st_.showPanel = !st_.showPanel;
    else if (name == "L") st_.wireframe = !st_.wireframe;
    else if (name == "F5") st_.requests.reloadShaders = true;
    else if (name == "F12") st_.requests.screenshot = true;
    else if (name == "Ctrl+S") st_.requests.save = true;
    else if (name == "Escape") quit_ = true;
}

void Viewer::handleInput(float dt) {
    for (auto [key, mods] : keys_) {
        if (ui_->wantsKeyboard()) break;
        const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0;
        if (ctrl && key == GLFW_KEY_S) pressKey("Ctrl+S");
        else if (key == GLFW_KEY_F12 || key == GLFW_KEY_PRINT_SCREEN) pressKey("F12");
        else if (key == GLFW_KEY_F5) pressKey("F5");
        else if (key == GLFW_KEY_ESCAPE) pressKey("Escape");
        else if (!ctrl && key >= GLFW_KEY_A && key <= GLFW_KEY_Z &&
                 glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) != GLFW_PRESS)
            pressKey(std::string(1, char('A' + (key - GLFW_KEY_A))));
    }
    keys_.clear();

    glm::dvec2 cursor;
    glfwGetCursorPos(window_, &cursor.x, &cursor.y);
    // Window coordinates to framebuffer pixels (HiDPI: the framebuffer may have more pixels than the window).
    int ww = 1, wh = 1, fw = 1, fh = 1;
    glfwGetWindowSize(window_, &ww, &wh);
    glfwGetFramebufferSize(window_, &fw, &fh);
    const glm::dvec2 scale(double(fw) / std::max(ww, 1), double(fh) / std::max(wh, 1));
    const glm::vec2 px = glm::vec2(cursor * scale);
    const glm::vec2 delta = glm::vec2((cursor - lastCursor_) * scale);
    lastCursor_ = cursor;
    if (ui_->wantsMouse()) {
        scroll_ = 0;
        dragging_ = false;
        return;
    }
    interact::CameraController& cam = st_.camera;
    const bool left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool middle = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    const bool right = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    const bool shift = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                       glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    if (dragging_ && delta != glm::vec2(0)) {
        if ((left && shift) || middle) cam.pan(delta.x, delta.y, viewport());
        else if (left && st_.orbitMode == OrbitMode::Turntable) cam.orbit(delta.x, delta.y, viewport());
        else if (left) cam.arcball(px - delta, px, viewport());
    }
    if (right) {  // fly: hold the right button, WASD + QE to move, the mouse to look
        auto k = [&](int key) { return glfwGetKey(window_, key) == GLFW_PRESS ? 1.0f : 0.0f; };
        const glm::vec3 move(k(GLFW_KEY_D) - k(GLFW_KEY_A), k(GLFW_KEY_E) - k(GLFW_KEY_Q), k(GLFW_KEY_W) - k(GLFW_KEY_S));
        cam.fly(dt, move, dragging_ ? delta : glm::vec2(0), st_.flySpeed * (shift ? 4.0f : 1.0f));
    }
    dragging_ = left || middle || right;
    if (scroll_ != 0) cam.dollyToCursor(float(scroll_), px, viewport());
    scroll_ = 0;
}

void Viewer::applyScript() {
    if (!script_) return;
    if (waiting_) {
        if (reloadAttempts_ > waiting_->first) {
            waiting_.reset();
        } else {
            if (Clock::now() > waiting_->second)
                fatal_ = o_.script.string() + ": waitReload: no reload within the time given";
            return;
        }
    }
    interact::CameraController& cam = st_.camera;
    const glm::vec2 vp = viewport();
    for (; nextEvent_ < script_->events.size() && script_->events[nextEvent_].frame <= scriptFrame_; ++nextEvent_) {
        const interact::Action& a = script_->events[nextEvent_].action;
        namespace ac = interact::action;
        if (const auto* orbit = std::get_if<ac::Orbit>(&a)) cam.orbit(orbit->delta.x, orbit->delta.y, vp);
        else if (const auto* ball = std::get_if<ac::Arcball>(&a)) cam.arcball(ball->from, ball->to, vp);
        else if (const auto* pan = std::get_if<ac::Pan>(&a)) cam.pan(pan->delta.x, pan->delta.y, vp);
        else if (const auto* zoom = std::get_if<ac::Zoom>(&a)) cam.dollyToCursor(zoom->steps, zoom->cursor.value_or(vp * 0.5f), vp);
        else if (const auto* resize = std::get_if<ac::Resize>(&a)) {
            glfwSetWindowSize(window_, int(resize->width), int(resize->height));
            // Wait (briefly) for the window system to apply it, so that the next frame has the new size.
            const auto until = Clock::now() + std::chrono::seconds(2);
            int w = 0, h = 0;
            do {
                glfwPollEvents();
                glfwGetWindowSize(window_, &w, &h);
            } while ((uint32_t(w) != resize->width || uint32_t(h) != resize->height) && Clock::now() < until);
            framebufferResized_ = true;
        } else if (const auto* debug = std::get_if<ac::Debug>(&a)) passes::parseDebugView(debug->view, st_.debugView);
        else if (const auto* key = std::get_if<ac::Key>(&a)) pressKey(key->name);
        else if (const auto* shot = std::get_if<ac::Screenshot>(&a)) pendingScreenshots_.push_back(shot->file);
        else if (const auto* save = std::get_if<ac::Save>(&a)) {
            if (Status s = saveScene(save->file); !s) message(s.error());
        } else if (const auto* ev = std::get_if<ac::Exposure>(&a)) st_.scene.render.exposure = ev->ev;
        else if (const auto* tm = std::get_if<ac::Tonemap>(&a)) st_.scene.render.tonemap = tm->tonemap;
        else if (std::get_if<ac::Quit>(&a)) quitAfterFrame_ = true;
        else if (const auto* drop = std::get_if<ac::Drop>(&a)) {
            dropped_ = drop->files;
            dropFiles();
        } else if (const auto* mini = std::get_if<ac::Minimize>(&a)) {
            glfwIconifyWindow(window_);
            minimizedUntil_ = Clock::now() + std::chrono::milliseconds(int64_t(mini->seconds * 1000.0f));
            ++nextEvent_;
            return;  // the events after it come after the restore
        } else if (const auto* wait = std::get_if<ac::WaitReload>(&a)) {
            const auto ms = std::chrono::milliseconds(int64_t(wait->seconds * 1000.0f));
            waiting_ = std::make_pair(reloadAttempts_, Clock::now() + ms);
            ++nextEvent_;
            return;  // the events after it wait for the reload
        }
    }
}

void Viewer::handleRequests() {
    ViewerRequests& rq = st_.requests;
    interact::CameraController& cam = st_.camera;
    if (rq.frameAll) cam.frameAll(st_.scene.model.bounds(), viewport().x / std::max(viewport().y, 1.0f));
    if (rq.resetCamera) cam.reset();
    if (rq.nextCamera) {
        const auto& cams = st_.scene.model.cameras;
        if (!cams.empty()) cam.setFromCamera(cams[nextCamera_++ % cams.size()], st_.scene.model.bounds());
        else st_.sceneStatus = "the scene has no glTF cameras";
    }
    if (rq.screenshot) {
        fs::path p = fs::path(o_.scenePath.stem().string() + "-" + std::to_string(frame_) + ".png");
        if (Status s = screenshot(p); !s) st_.sceneStatus = s.error();
        else st_.sceneStatus = "wrote " + p.string();
        message(st_.sceneStatus);
    }
    if (rq.save) {
        if (Status s = saveScene(savePath_); !s) st_.sceneStatus = s.error();
        else st_.sceneStatus = "saved " + savePath_.string();
        message(st_.sceneStatus);
    }
    if (rq.msaa) {
        VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
        auto r = passes::Renderer::create(*ctx_, renderer_->width(), renderer_->height(), rq.msaa,
                                          shadersFromDir_ ? o_.shaderDir : fs::path{});
        if (r) {
            renderer_ = std::move(*r);
            st_.scene.render.msaa = renderer_->samples();
            haveImage_ = false;
            for (bool& u : slotUsed_) u = false;
        } else {
            st_.sceneStatus = r.error();
        }
    }
    if (rq.vsync >= 0) {
        st_.vsync = rq.vsync != 0;
        if (Status s = recreateSwapchain(); !s) st_.sceneStatus = s.error();
    }
    if (!rq.environmentFile.empty()) {
        scene::Environment old = st_.scene.environment;
        st_.scene.environment.source = scene::EnvironmentSource::Hdr;
        st_.scene.environment.file = rq.environmentFile;
        if (Status s = loadEnvironment(); !s) {
            st_.sceneStatus = s.error();
            st_.scene.environment = old;
            message(s.error());
        }
    }
    if (rq.reloadShaders) reloadShaders(Clock::now());
    rq = {};
}

void Viewer::reloadShaders(Clock::time_point detected) {
    if (o_.shaderDir.empty()) {
        st_.shaderStatus = "no shader folder to reload from (--shader-dir)";
        return;
    }
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    ++reloadAttempts_;
    if (Status s = renderer_->reloadShaders(o_.shaderDir); !s) {
        st_.shaderStatus = s.error();
        st_.shaderError = true;
        // One line per error, like the compiler's; the last good pipelines keep running.
        message("shader reload failed, keeping the last good pipelines: " + s.error());
        return;
    }
    st_.shaderError = false;
    shadersFromDir_ = true;
    reloadPending_ = detected;
}

void Viewer::reloadScene() {
    ++reloadAttempts_;
    auto loaded = scene::loadScene(o_.scenePath);
    if (!loaded) {
        st_.sceneStatus = loaded.error();
        message("scene reload failed, keeping the last good scene: " + loaded.error());
        return;
    }
    scene::Scene next = std::move(*loaded);
    const scene::Scene& cur = st_.scene;
    const bool newCamera = !sameCamera(next.camera, cur.camera);
    const bool newEnv = !sameEnvironmentSource(next.environment, cur.environment);
    next.render.width = cur.render.width;  // the window owns the size
    next.render.height = cur.render.height;
    const uint32_t msaa = next.render.msaa;
    const scene::Camera keep = cur.camera;
    st_.scene = std::move(next);
    droppedModels_.clear();
    if (Status s = loadModels(); !s) message(s.error());
    if (newEnv)
        if (Status s = loadEnvironment(); !s) message(s.error());
    if (newCamera) resetCameraFromScene();
    else st_.scene.camera = keep;
    if (msaa != renderer_->samples()) st_.requests.msaa = msaa;
    std::vector<fs::path> files = {o_.scenePath};
    if (st_.scene.environment.source == scene::EnvironmentSource::Hdr ||
        st_.scene.environment.source == scene::EnvironmentSource::Ibl)
        files.push_back(st_.scene.environment.file);
    sceneWatcher_.watch(files);
    st_.sceneStatus = "reloaded " + o_.scenePath.string();
    message(st_.sceneStatus);
}

void Viewer::checkReloads() {
    const auto shaderChanges = shaderWatcher_.poll();
    if (!shaderChanges.empty()) reloadShaders(Clock::now());
    const auto sceneChanges = sceneWatcher_.poll();
    if (sceneChanges.empty()) return;
    const bool sceneFile = std::find(sceneChanges.begin(), sceneChanges.end(), o_.scenePath) != sceneChanges.end();
    if (sceneFile) {
        reloadScene();
    } else {  // the environment file alone
        ++reloadAttempts_;
        if (Status s = loadEnvironment(); !s) message("environment reload failed: " + s.error());
        else message("reloaded " + st_.scene.environment.file.string());
    }
}

void Viewer::dropFiles() {
    std::vector<fs::path> files;
    files.swap(dropped_);
    for (const fs::path& f : files) {
        if (isEnvironmentFile(f)) {
            st_.requests.environmentFile = f;
        } else if (isModelFile(f)) {
            auto loaded = scene::loadScene(f);  // the model as a default scene: its models, lights, cameras
            if (!loaded) {
                st_.sceneStatus = loaded.error();
                message(loaded.error());
                continue;
            }
            st_.scene.model = std::move(loaded->model);
            st_.scene.sourceText.clear();  // saving now writes the dropped model, not the old scene's models
            st_.scene.fileLightsBegin = st_.scene.model.lights.size();
            droppedModels_ = {fs::absolute(f)};
            if (Status s = loadModels(); !s) message(s.error());
            st_.camera.frameAll(st_.scene.model.bounds(), viewport().x / std::max(viewport().y, 1.0f));
            st_.sceneStatus = "loaded " + f.string();
        } else {
            st_.sceneStatus = f.string() + ": not a .gltf, .glb, .hdr or .exr file";
            message(st_.sceneStatus);
        }
    }
}

Status Viewer::screenshot(const fs::path& path) {
    if (!haveImage_) return fail("%s: no frame rendered yet", path.string().c_str());
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    return image::writePng(path, renderer_->readLdr());
}

Status Viewer::saveScene(const fs::path& path) {
    scene::Scene s = st_.scene;
    s.camera = st_.camera.camera();
    s.render.width = renderer_->width();
    s.render.height = renderer_->height();
    s.render.msaa = renderer_->samples();
    PRISM_TRY(scene::saveScene(s, path, droppedModels_));
    sceneWatcher_.rebase();  // our own write is no reason to reload
    return {};
}

int Viewer::run() {
    if (Status s = init(); !s) return app::printError(kTool, s.error());
    lastFrame_ = Clock::now();
    while (!quit_ && !glfwWindowShouldClose(window_)) {
        glfwPollEvents();
        const auto now = Clock::now();
        const float dt = std::chrono::duration<float>(now - lastFrame_).count();
        if (!dropped_.empty()) dropFiles();
        int fbw = 0, fbh = 0;
        glfwGetFramebufferSize(window_, &fbw, &fbh);
        if (framebufferResized_ || uint32_t(fbw) != swapchain_->extent().width ||
            uint32_t(fbh) != swapchain_->extent().height)
            if (Status s = recreateSwapchain(); !s) return app::printError(kTool, s.error());
        if (minimizedUntil_ && Clock::now() >= *minimizedUntil_) {
            glfwRestoreWindow(window_);
            const auto until = Clock::now() + std::chrono::seconds(2);
            while (glfwGetWindowAttrib(window_, GLFW_ICONIFIED) && Clock::now() < until) glfwWaitEventsTimeout(0.05);
            minimizedUntil_.reset();
            framebufferResized_ = true;
            continue;
        }
        // Minimised (iconified, or a zero-sized surface): nothing to draw into; wait for events, don't spin.
        const bool iconified = glfwGetWindowAttrib(window_, GLFW_ICONIFIED) != 0;
        if (iconified || !swapchain_->valid() || minimizedUntil_) {
            if (iconified && !reportedMinimized_) message("window minimised: not drawing");
            reportedMinimized_ = iconified;
            glfwWaitEventsTimeout(0.05);
            lastFrame_ = Clock::now();  // the pause is no frame time
            continue;
        }
        reportedMinimized_ = false;
        applyScript();
        handleInput(dt);
        handleRequests();
        checkReloads();
        if (!fatal_.empty()) return app::printError(kTool, fatal_);
        if (quit_) break;
        if (!drawFrame(true)) continue;
        lastFrame_ = now;
        if (frame_ > 0) {
            st_.stats.frameMs.push_back(dt * 1000.0f);
            if (st_.stats.frameMs.size() > ViewerStats::kHistory) st_.stats.frameMs.pop_front();
            frameTimes_.push_back(dt * 1000.0);
        }
        st_.stats.width = renderer_->width();
        st_.stats.height = renderer_->height();
        st_.stats.samples = renderer_->samples();
        st_.stats.presentMode = swapchain_->presentMode() == VK_PRESENT_MODE_FIFO_KHR ? "fifo (vsync)"
                                : swapchain_->presentMode() == VK_PRESENT_MODE_MAILBOX_KHR ? "mailbox" : "immediate";
        if (reloadPending_) {  // edit -> the new pipelines' first frame submitted for presentation
            const double ms = std::chrono::duration<double, std::milli>(Clock::now() - *reloadPending_).count();
            hotReloadMs_.push_back(ms);
            char text[64];
            std::snprintf(text, sizeof text, "shaders reloaded in %.0f ms", ms);
            st_.shaderStatus = text;
            message(text);
            reloadPending_.reset();
        }
        for (const fs::path& p : pendingScreenshots_)
            if (Status s = screenshot(p); !s) message(s.error());
            else message("wrote " + p.string());
        pendingScreenshots_.clear();
        ++frame_;
        if (!waiting_) ++scriptFrame_;
        if (quitAfterFrame_ || (o_.frames > 0 && frame_ >= o_.frames)) break;
    }
    if (!o_.screenshot.empty()) {
        if (Status s = screenshot(o_.screenshot); !s) return app::printError(kTool, s.error());
        message("wrote " + o_.screenshot.string());
    }
    if (o_.json) {
        std::vector<double> sorted = frameTimes_;
        std::sort(sorted.begin(), sorted.end());
        nlohmann::ordered_json j;
        j["frames"] = frame_;
        j["frameMs"] = {{"median", sorted.empty() ? 0.0 : sorted[sorted.size() / 2]},
                        {"min", sorted.empty() ? 0.0 : sorted.front()}};
        nlohmann::ordered_json passes = nlohmann::ordered_json::object();
        for (const auto& p : st_.stats.passes) passes[p.name] = p.ms;
        j["passes"] = passes;
        j["gpuMs"] = st_.stats.gpuMs;
        j["width"] = renderer_->width();
        j["height"] = renderer_->height();
        j["msaa"] = renderer_->samples();
        j["presentMode"] = st_.stats.presentMode;
        j["hotReloadMs"] = hotReloadMs_;
        j["peakRssMb"] = app::peakRssMb();
        j["device"] = ctx_->deviceInfo().name;
        std::printf("%s\n", j.dump().c_str());
    }
    return 0;
}

}  // namespace

int runViewer(const ViewerOptions& options, scene::Scene scene) {
    Viewer v(options, std::move(scene));
    return v.run();
}

}  // namespace prism::window
