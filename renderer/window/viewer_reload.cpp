// Loading and hot reload (shaders, scene file, environment), dropped files, saving the scene.
#include "window/viewer_impl.h"

#include "scene/camera.h"

namespace prism::window::detail {

Result<std::unique_ptr<gpu::GpuScene>> Viewer::uploadModel(const scene::Model& model) {
    auto gs = gpu::GpuScene::create(*ctx_, model);
    if (!gs) return fail("%s: %s", o_.scenePath.string().c_str(), gs.error().c_str());
    return std::move(*gs);
}

void Viewer::useGpuScene(std::unique_ptr<gpu::GpuScene> gpuScene) {
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));  // frames in flight may still read the old buffers
    gpuScene_ = std::move(gpuScene);
    lastRendered_.reset();
    st_.flySpeed = std::max(st_.scene.model.bounds().radius(), 1e-3f);  // cross the model in about two seconds
    // As headless prism-render says it: a window showing the background alone says why.
    const std::string nothing = scene::nothingToDraw(st_.scene.model);
    nothingToDraw_ = nothing.empty() ? "" : "nothing to draw: " + nothing;
    if (!nothing.empty()) message("warning: " + o_.scenePath.string() + ": " + nothingToDraw_);
}

std::string Viewer::withDrawNote(std::string status) const {
    if (nothingToDraw_.empty()) return status;
    return status.empty() ? nothingToDraw_ : status + "; " + nothingToDraw_;
}

void Viewer::watchSceneFiles() {
    std::vector<fs::path> files = {o_.scenePath};
    if (st_.scene.environment.source == scene::EnvironmentSource::Hdr ||
        st_.scene.environment.source == scene::EnvironmentSource::Ibl)
        files.push_back(st_.scene.environment.file);
    sceneWatcher_.watch(files);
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
    lastRendered_.reset();
    bakedEnvironment_ = st_.scene.environment;
    return {};
}

void Viewer::resetCameraFromScene() {
    fileCamera_ = st_.scene.camera;
    st_.camera = interact::CameraController::fromCamera(st_.scene.camera, st_.scene.model.bounds());
}

void Viewer::reloadShaders(Clock::time_point detected) {
    if (o_.shaderDir.empty()) {
        st_.shaderStatus = "no shader folder to reload from (--shader-dir)";
        return;
    }
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    ++reloadAttempts_;
    lastRendered_.reset();  // a failed reload may still have replaced some pipelines
    Status s = renderer_->reloadShaders(o_.shaderDir);
    if (s && movingRenderer_) s = movingRenderer_->reloadShaders(o_.shaderDir);
    if (!s) {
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

void Viewer::reloadScene(bool environmentFileChanged) {
    ++reloadAttempts_;
    auto loaded = scene::loadScene(o_.scenePath, {.cameraReplaced = o_.cameraReplaced});
    if (!loaded) {
        st_.sceneStatus = loaded.error();
        message("scene reload failed, keeping the last good scene: " + loaded.error());
        return;
    }
    scene::Scene next = std::move(*loaded);
    // The command line's overrides win over the file on a reload too (and --camera's camera is the file's
    // camera, which the view is compared with below).
    if (o_.overrides)
        if (Status s = o_.overrides(next); !s) {
            st_.sceneStatus = o_.scenePath.string() + ": " + s.error();
            message("scene reload failed, keeping the last good scene: " + st_.sceneStatus);
            return;
        }
    auto gs = uploadModel(next.model);
    if (!gs) {
        st_.sceneStatus = gs.error();
        message("scene reload failed, keeping the last good scene: " + gs.error());
        return;
    }
    const scene::Scene& cur = st_.scene;
    const bool newCamera = !scene::sameView(next.camera, fileCamera_);
    // Compared with what the images were baked from: an environment that failed to load is tried again. The
    // same file, rewritten in the same poll as the scene file, is a new environment too.
    const bool newEnv = !sameEnvironmentSource(next.environment, bakedEnvironment_) || environmentFileChanged;
    next.render.width = cur.render.width;  // the window owns the size
    next.render.height = cur.render.height;
    const scene::Camera shown = cur.camera;
    st_.scene = std::move(next);
    droppedModels_.clear();
    useGpuScene(std::move(*gs));
    // An environment that does not load keeps the last good images; the file's other settings of it
    // (intensity, rotation, background) apply, and its file is the one watched, so that fixing it reloads.
    std::string envFailure;
    if (newEnv)
        if (Status s = loadEnvironment(); !s) {
            envFailure = "environment reload failed, keeping the last one: " + s.error();
            message(envFailure);
        }
    if (newCamera) resetCameraFromScene();
    else st_.scene.camera = shown;  // the view the user has moved to stays
    if (st_.scene.render.msaa != renderer_->samples()) st_.requests.msaa = st_.scene.render.msaa;
    watchSceneFiles();
    message("reloaded " + o_.scenePath.string());
    // The panel says both: the scene is the file's, its environment the last good one.
    st_.sceneStatus = withDrawNote("reloaded " + o_.scenePath.string() + (envFailure.empty() ? "" : "; " + envFailure));
}

void Viewer::checkReloads() {
    const auto shaderChanges = shaderWatcher_.poll();
    if (!shaderChanges.empty()) reloadShaders(Clock::now());
    const auto sceneChanges = sceneWatcher_.poll();
    if (sceneChanges.empty()) return;
    const bool sceneFile = std::find(sceneChanges.begin(), sceneChanges.end(), o_.scenePath) != sceneChanges.end();
    if (sceneFile) {
        const bool envFile = std::any_of(sceneChanges.begin(), sceneChanges.end(),
                                         [&](const fs::path& f) { return f != o_.scenePath; });
        reloadScene(envFile);
    } else {  // the environment file alone
        ++reloadAttempts_;
        if (Status s = loadEnvironment(); !s)
            st_.sceneStatus = "environment reload failed, keeping the last one: " + s.error();
        else
            st_.sceneStatus = "reloaded " + st_.scene.environment.file.string();
        message(st_.sceneStatus);
    }
}

void Viewer::dropFiles() {
    std::vector<fs::path> files, models;
    files.swap(dropped_);
    for (const fs::path& f : files) {
        if (isEnvironmentFile(f)) {
            st_.requests.environmentFile = f;
        } else if (scene::isGltfPath(f)) {
            models.push_back(f);
        } else {
            st_.sceneStatus = f.string() + ": not a .gltf, .glb, .hdr or .exr file";
            message(st_.sceneStatus);
        }
    }
    if (models.empty()) return;
    // The models dropped together are the scene's models, each at the origin as a scene file's {"gltf": FILE}
    // places it; one that does not load keeps the scene as it was.
    scene::Model combined;
    std::string names;
    for (const fs::path& f : models) {
        auto loaded = scene::loadScene(f);  // the model as a default scene: its models, lights, cameras
        if (!loaded) {
            st_.sceneStatus = loaded.error();
            message(loaded.error());
            return;
        }
        scene::appendModel(combined, std::move(loaded->model), glm::mat4(1));
        names += (names.empty() ? "" : ", ") + f.string();
    }
    // The scene file's lights are no model's: they stay, after the dropped models' own (KHR_lights_punctual)
    // lights, which replace the old models' own, as a scene file naming the dropped models would load them.
    const size_t modelLights = combined.lights.size();
    const auto& lights = st_.scene.model.lights;
    const size_t fileLights = std::min(st_.scene.fileLightsBegin, lights.size());
    combined.lights.insert(combined.lights.end(), lights.begin() + ptrdiff_t(fileLights), lights.end());
    auto gs = uploadModel(combined);
    if (!gs) {
        st_.sceneStatus = gs.error();
        message(gs.error());
        return;
    }
    st_.scene.model = std::move(combined);
    st_.scene.sourceText.clear();  // saving now writes the dropped models, not the old scene's
    st_.scene.fileLightsBegin = modelLights;
    droppedModels_.clear();
    for (const fs::path& f : models) droppedModels_.push_back(fs::absolute(f));
    useGpuScene(std::move(*gs));
    st_.camera.frameAll(st_.scene.model.bounds(), viewport().x / std::max(viewport().y, 1.0f));
    st_.sceneStatus = withDrawNote("loaded " + names);
}

Status Viewer::refuseInput(const fs::path& path, bool saving) const {
    const fs::path in = scene::inputAt(st_.scene, path);
    if (in.empty()) return {};
    if (saving && scene::inputAt(st_.scene, o_.scenePath) == in && !scene::isGltfPath(o_.scenePath))
        return {};  // the scene file: what saving is for
    return fail("%s: is the input %s, which writing it would replace", path.string().c_str(), in.string().c_str());
}

Status Viewer::saveScene(const fs::path& path) {
    PRISM_TRY(refuseInput(path, true));
    scene::Scene s = st_.scene;
    s.camera = st_.camera.camera();
    s.render.width = renderer_->width();
    s.render.height = renderer_->height();
    s.render.msaa = renderer_->samples();
    PRISM_TRY(scene::saveScene(s, path, droppedModels_));
    sceneWatcher_.rebase();  // our own write is no reason to reload
    std::error_code ec;
    if (fs::equivalent(path, o_.scenePath, ec)) fileCamera_ = savedCamera(s, path);
    return {};
}

scene::Camera Viewer::savedCamera(const scene::Scene& saved, const fs::path& path) const {
    scene::Camera camera = saved.camera;
    // The camera as the file has it now, read back: a lookAt with its projection, near and far explicit, which
    // needs no models (a {"gltf": N} is the model's camera N, saved.camera itself). A camera that was not made
    // from a lookAt (an unmoved glTF camera) is saved as one derived from its matrix, equal only to a float's
    // rounding: compared with that, a later edit of the file would have reset the view.
    if (auto bytes = readFile(path)) {
        const auto doc = nlohmann::json::parse(bytes->begin(), bytes->end(), nullptr, /*allow_exceptions=*/false);
        if (doc.is_object() && doc.contains("camera") && doc["camera"].is_object() && !doc["camera"].contains("gltf")) {
            const nlohmann::json cameraOnly = {
                {"camera", doc["camera"]}, {"render", {{"width", saved.render.width}, {"height", saved.render.height}}}};
            scene::LoadOptions quiet;
            quiet.quiet = true;  // its unknown keys were said when the file was loaded
            if (auto back = scene::parseScene(cameraOnly.dump(), path, quiet)) camera = back->camera;
        }
    }
    // With the command line's overrides, as a reload applies them (--camera picks one of the model's cameras).
    if (!o_.overrides) return camera;
    scene::Scene overridden;
    overridden.camera = camera;
    overridden.model.cameras = saved.model.cameras;
    overridden.render = saved.render;
    return o_.overrides(overridden) ? overridden.camera : fileCamera_;
}

}  // namespace prism::window::detail
