// Mouse and keys, input scripts, and the requests the panel files.
#include "window/viewer_impl.h"

namespace prism::window::detail {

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

// A scripted click or drag, like a person's: the mouse rests on the widget for two frames (a press arriving
// with the move was not taken by the panel in ImGui 1.86), holds the button for two (a drag then moves in four
// steps) and releases it for one (widgets act on the release); then the script goes on.
bool Viewer::nextGestureStep() {
    const GestureStep g = gesture_.front();
    gesture_.pop_front();
    const auto it = st_.widgets.find(g.widget);
    if (it == st_.widgets.end()) {
        fatal_ = o_.script.string() + ": the widget '" + g.widget + "' left the panel during a click or drag";
        gesture_.clear();
        return false;
    }
    const glm::vec2 p = glm::mix(it->second.first, it->second.second, g.at) + g.offset;
    scriptedMouse_ = Ui::ScriptedMouse{p.x, p.y, g.down};
    return true;
}

void Viewer::applyScript() {
    scriptHeld_ = false;
    if (!script_) return;
    if (!gesture_.empty()) {  // a click or drag in progress: one mouse state per frame, the script waits
        nextGestureStep();
        scriptHeld_ = true;
        return;
    }
    scriptedMouse_.reset();
    if (waiting_) {
        if (reloadAttempts_ > waiting_->first) {
            waiting_.reset();
        } else {
            if (Clock::now() > waiting_->second)
                fatal_ = o_.script.string() + ": waitReload: no reload within the time given";
            scriptHeld_ = true;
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
        else if (const auto* zoom = std::get_if<ac::Zoom>(&a)) {
            const glm::vec2 at = zoom->cursor.value_or(vp * 0.5f);
            if (!(at.x >= 0 && at.y >= 0 && at.x <= vp.x && at.y <= vp.y)) {  // a person's wheel is over the window
                char where[160];
                std::snprintf(where, sizeof where, "/cursor: (%g, %g) is outside the %gx%g window", double(at.x),
                              double(at.y), double(vp.x), double(vp.y));
                fatal_ = o_.script.string() + ": " + script_->events[nextEvent_].pointer + where;
                return;
            }
            cam.dollyToCursor(zoom->steps, at, vp);
        }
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
        else if (const auto* cap = std::get_if<ac::Capture>(&a)) pendingCaptures_.push_back(cap->file);
        else if (std::holds_alternative<ac::Click>(a) || std::holds_alternative<ac::Drag>(a)) {
            // Not before the third frame: a click started in the second was lost (measured: ImGui 1.86's
            // auto-sized panel takes its place over its first frames), so it waits, as a person would.
            if (frame_ < 2) return;
            const auto* drag = std::get_if<ac::Drag>(&a);
            const std::string& widget = drag ? drag->widget : std::get<ac::Click>(a).widget;
            const char* what = drag ? "drag" : "click";
            const auto it = st_.widgets.find(widget);
            if (it == st_.widgets.end()) {
                fatal_ = o_.script.string() + ": " + what + ": no widget '" + widget + "' in the panel" +
                         (st_.showPanel ? "" : " (the panel is hidden: the key H shows it)");
                return;
            }
            // A widget below the window's edge (a small window, a long panel) cannot be clicked: say so rather
            // than click nothing.
            const glm::vec2 centre = glm::mix(it->second.first, it->second.second, drag ? drag->at : glm::vec2(0.5f));
            const glm::vec2 window = ui_->displaySize();
            if (centre.x < 0 || centre.y < 0 || centre.x >= window.x || centre.y >= window.y) {
                char where[96];
                std::snprintf(where, sizeof where, " is at (%.0f, %.0f), outside the %.0fx%.0f window", centre.x,
                              centre.y, window.x, window.y);
                fatal_ = o_.script.string() + ": " + what + ": the widget '" + widget + "'" + where;
                return;
            }
            const glm::vec2 at = drag ? drag->at : glm::vec2(0.5f);
            const glm::vec2 delta = drag ? drag->delta : glm::vec2(0);
            // The frames of the gesture (see nextGestureStep); resting first also lets a list that has just
            // opened take its place, as it is placed only after its first frame.
            auto step = [&](glm::vec2 offset, bool down) { return GestureStep{widget, at, offset, down}; };
            gesture_ = {step({0, 0}, false), step({0, 0}, false), step({0, 0}, true), step({0, 0}, true)};
            if (drag)
                for (int k = 1; k <= 4; ++k) gesture_.push_back(step(delta * (float(k) / 4.0f), true));
            gesture_.push_back(step(delta, false));
            ++nextEvent_;
            nextGestureStep();
            scriptHeld_ = true;
            return;
        } else if (const auto* fly = std::get_if<ac::Fly>(&a)) cam.fly(fly->seconds, fly->move, fly->look, st_.flySpeed);
        else if (const auto* save = std::get_if<ac::Save>(&a)) {
            // What the panel asked for in the last frame (an MSAA pick) and the keys above are applied first,
            // as they would be before a person's next key press.
            handleRequests();
            if (Status s = saveScene(save->file); !s) scriptWriteFailed("save: " + s.error());
            else message("saved " + save->file.string());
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
            scriptHeld_ = true;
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
    if (rq.msaa) {
        VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
        auto r = createRenderer(renderer_->width(), renderer_->height(), rq.msaa);
        if (r) {
            dropMovingRenderer();
            renderer_ = std::move(*r);
            makeMovingRenderer();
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
        } else {
            watchSceneFiles();  // editing the new file re-bakes it (and the old one is no longer watched)
        }
    }
    if (rq.reloadShaders) reloadShaders(Clock::now());
    // Saves last: they record what the requests above applied (a panel's MSAA pick of the last frame).
    if (rq.save) {
        if (Status s = saveScene(savePath_); !s) st_.sceneStatus = s.error();
        else st_.sceneStatus = "saved " + savePath_.string();
        message(st_.sceneStatus);
    }
    rq = {};
}

}  // namespace prism::window::detail
