#include "window/viewer_impl.h"

namespace prism::window::detail {

Viewer::~Viewer() {
    if (ctx_) {
        vkDeviceWaitIdle(ctx_->device());
        ui_.reset();
        for (auto& t : presentTimers_) t.reset();
        for (uint32_t i = 0; i < kSlots; ++i) {
            if (fences_[i]) vkDestroyFence(ctx_->device(), fences_[i], nullptr);
            if (acquired_[i]) vkDestroySemaphore(ctx_->device(), acquired_[i], nullptr);
        }
        if (pool_) vkDestroyCommandPool(ctx_->device(), pool_, nullptr);
        movingRenderer_.reset();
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
                    return fail("%s: %s/debug: '%s' is not a debug view (one of %s)", o_.script.string().c_str(),
                                e.pointer.c_str(), d->view.c_str(), passes::debugViewList().c_str());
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
        presentTimers_[i] = std::make_unique<vk::GpuTimer>(*ctx_);
    }

    const VkExtent2D e = swapchain_->valid() ? swapchain_->extent() : VkExtent2D{st_.scene.render.width, st_.scene.render.height};
    shadersFromDir_ = o_.compileShaderDirAtStart;
    auto renderer = createRenderer(e.width, e.height, st_.scene.render.msaa);
    if (!renderer) return std::move(renderer).takeError();
    renderer_ = std::move(*renderer);
    makeMovingRenderer();
    auto gs = uploadModel(st_.scene.model);
    if (!gs) return std::move(gs).takeError();
    useGpuScene(std::move(*gs));
    st_.sceneStatus = withDrawNote("");
    PRISM_TRY(loadEnvironment());
    resetCameraFromScene();

    if (!o_.shaderDir.empty()) shaderWatcher_.watchTree(o_.shaderDir, {".vert", ".frag", ".comp", ".glsl", ".h"});
    watchSceneFiles();
    savePath_ = o_.scenePath.extension() == ".json" ? o_.scenePath : fs::path(o_.scenePath).replace_extension(".json");
    st_.stats.device = ctx_->deviceInfo().name;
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
        FrameInputs inputs = frameInputs();
        const bool changed = !haveImage_ || !lastRendered_ || *lastRendered_ != inputs;
        // Dynamic resolution: a view that changed in the frame before too is moving, and renders at the size
        // that keeps it to the frame-time target; a picture that is kept (a screenshot, a capture, the last
        // frame) is full size, and so is a still view shown after a smaller frame (rendered once more).
        const bool kept = !pendingScreenshots_.empty() || !pendingCaptures_.empty() || quitAfterFrame_ ||
                          (o_.frames > 0 && frame_ + 1 >= o_.frames);
        const bool scaled = o_.dynamicResolution && changed && changedLastFrame_ && !kept;
        const bool render = changed || shownScaled();
        if (!drawFrame(render, scaled)) continue;
        changedLastFrame_ = changed;
        // dt was the last loop's: when it rendered the scene, what its GPU time leaves of dt is the unscaled part
        // (an average of a few frames, each counted up to the target: a part that alone misses it sends the scale
        // to its floor, and an outlier, a reload or a screenshot's write, then moves the average less). Not under
        // FIFO, where the display's refresh paces the frames: waiting for it would count as such, and shrink
        // frames that already keep the pace.
        if (o_.dynamicResolution && frame_ > 1 && renderedLastLoop_ && lastSceneMs_ > 0.0f &&
            swapchain_->presentMode() != VK_PRESENT_MODE_FIFO_KHR) {
            const float unscaled = std::clamp(dt * 1000.0f - lastSceneMs_, 0.0f, o_.frameTargetMs);
            unscaledMs_ += 0.25f * (unscaled - unscaledMs_);
        }
        renderedLastLoop_ = render;
        if (render) {
            lastRendered_ = std::move(inputs);
            ++renderedFrames_;
        }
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
        for (const fs::path& p : pendingScreenshots_)  // a script's
            if (Status s = screenshot(p); !s) scriptWriteFailed("screenshot: " + s.error());
            else message("wrote " + p.string());
        pendingScreenshots_.clear();
        ++frame_;
        if (!scriptHeld_) ++scriptFrame_;
        if (quitAfterFrame_ || (o_.frames > 0 && frame_ >= o_.frames)) break;
    }
    if (!fatal_.empty()) return app::printError(kTool, fatal_);
    // An automated run cut short by --frames (or a closed window) says what of its script did not run.
    if (script_ && !quitAfterFrame_ && !quit_) {
        const size_t left = script_->events.size() - nextEvent_;
        if (left > 0)
            PRISM_WARN("%s: the run ended before the script did: %zu of its %zu events not played (--frames %llu)",
                       o_.script.string().c_str(), left, script_->events.size(), (unsigned long long)o_.frames);
        else if (waiting_ || !gesture_.empty())
            PRISM_WARN("%s: the run ended during the script's last %s (--frames %llu)", o_.script.string().c_str(),
                       waiting_ ? "waitReload" : "click or drag", (unsigned long long)o_.frames);
    }
    // The last frames' GPU timings (a short run has not waited for any of them yet).
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    if (frame_ > 0) takeTimings(uint32_t((frame_ - 1) % kSlots));
    if (!o_.screenshot.empty()) {
        if (Status s = screenshot(o_.screenshot); !s) return app::printError(kTool, s.error());
        message("wrote " + o_.screenshot.string());
    }
    if (o_.json) {
        std::vector<double> sorted = frameTimes_;
        std::sort(sorted.begin(), sorted.end());
        nlohmann::ordered_json j;
        j["frames"] = frame_;
        j["renderedFrames"] = renderedFrames_;  // the others showed the last image again (nothing had changed)
        // Of those, the frames a moving view rendered smaller than the window, and the smallest scale of an axis.
        j["scaledFrames"] = scaledFrames_;
        j["smallestScale"] = smallestScale_;
        j["unscaledMs"] = unscaledMs_;  // what dynamic resolution left room for (0: vsync, or none)
        // Triangles: the last frame's (still, when the run ends still), and the fewest of a moving view's frame,
        // whose levels of detail may be coarser (0: no frame of a moving view).
        j["triangles"] = st_.stats.triangles;
        j["movingTriangles"] = movingTriangles_;
        j["movingMsaa"] = movingSamples_;  // 0: no frame of a moving view
        j["frameMs"] = {{"median", sorted.empty() ? 0.0 : sorted[sorted.size() / 2]},
                        {"min", sorted.empty() ? 0.0 : sorted.front()},
                        {"max", sorted.empty() ? 0.0 : sorted.back()}};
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
        // What the panel's status lines say at exit (the last load, reload, drop or save; the shaders'),
        // for automated runs to check.
        j["status"] = {{"scene", st_.sceneStatus}, {"shaders", st_.shaderStatus}, {"shaderError", st_.shaderError}};
        // Replaced, not thrown on: a file name need not be UTF-8.
        std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    }
    return 0;
}

}  // namespace prism::window::detail

namespace prism::window {

int runViewer(const ViewerOptions& options, scene::Scene scene) {
    detail::Viewer v(options, std::move(scene));
    return v.run();
}

}  // namespace prism::window
