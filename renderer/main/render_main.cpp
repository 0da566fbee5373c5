// prism-render: a scene file (or a .gltf/.glb) to a PNG or EXR with the forward PBR renderer, on any Vulkan
// device (lavapipe included). A thin main: options, scene, device, GPU resources, frame(s), output, summary.
// Exit status: 0 success; 1 runtime error (ONE stderr line "prism-render: <file>: <problem>", no output file
// left behind); 2 usage error.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/devices.h"
#include "app/errors.h"
#include "app/measure.h"
#include "app/progress.h"
#include "config.h"
#include "core/files.h"
#include "core/log.h"
#include "core/temp_paths.h"
#include "gpu/environment.h"
#include "gpu/gpu_scene.h"
#include "image/image.h"
#include "passes/debug_views.h"
#include "passes/frame_data.h"
#include "passes/renderer.h"
#include "shared/frame.h"
#include "scene/scene_file.h"
#include "vk/check.h"
#include "vk/context.h"
#include "window/viewer.h"

namespace {

using namespace prism;
constexpr const char* kTool = "prism-render";
using app::Clock;
using app::msSince;
using app::peakRssMb;

struct Options {
    std::string scene, output, size, tonemap, camera, debug, layers;
    int64_t msaa = 0;
    bool msaaSet = false;  // any value given, -1 too (it had been the "not given" value)
    float exposure = 0;
    bool exposureSet = false;
    int64_t bench = 0;
    bool stats = false, json = false, quiet = false, noCache = false, exrFloat = false;
    // --window
    bool window = false, noVsync = false, wireframe = false, noShadowCache = false, fixedResolution = false;
    float frameTarget = prism::config::kDynamicResolutionTargetMs;
    bool frameTargetGiven = false;
    uint64_t frames = 0;
    std::string screenshot, script, shaderDir;
    std::string path = "auto";
    app::DeviceOptions device;
};

Status applyOverrides(const Options& o, scene::Scene& s) {
    if (!o.size.empty()) {
        // Decimal digits only, at most 5 of them each: sscanf's %u would wrap 4294967616 round to 320.
        auto side = [](std::string_view digits, unsigned& v) {
            if (digits.empty() || digits.size() > 5 ||
                !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c) != 0; }))
                return false;
            v = unsigned(std::stoul(std::string(digits)));
            return v >= 1 && v <= 16384;
        };
        const std::string_view size = o.size;
        const size_t x = size.find_first_of("xX");
        unsigned w = 0, h = 0;
        if (x == std::string_view::npos || !side(size.substr(0, x), w) || !side(size.substr(x + 1), h))
            return fail("--size %s: expected WIDTHxHEIGHT, each 1..16384", o.size.c_str());
        s.render.width = w;
        s.render.height = h;
    }
    if (o.msaaSet) {
        if (o.msaa != 1 && o.msaa != 2 && o.msaa != 4 && o.msaa != 8)
            return fail("--msaa %lld: expected 1, 2, 4 or 8", (long long)o.msaa);
        s.render.msaa = uint32_t(o.msaa);
    }
    if (o.exposureSet) {
        if (!std::isfinite(o.exposure)) return fail("--exposure: not a finite number");
        if (std::abs(o.exposure) > config::kMaxExposureEv)
            return fail("--exposure %g: expected -%g..%g EV", double(o.exposure), double(config::kMaxExposureEv),
                        double(config::kMaxExposureEv));
        s.render.exposure = o.exposure;
    }
    if (!o.tonemap.empty() && !scene::parseToneMapper(o.tonemap, s.render.tonemap))
        return fail("--tonemap %s: expected aces, khronos-neutral, agx, reinhard or none", o.tonemap.c_str());
    if (!o.camera.empty()) {
        // A name first (a camera may be called "1"), then an index in node order.
        const auto& cams = s.model.cameras;
        size_t named = 0;
        const int64_t index = scene::findCamera(s.model, o.camera, &named);
        const scene::Camera* found = index >= 0 ? &cams[size_t(index)] : nullptr;
        if (named > 1)
            PRISM_WARN("--camera %s: %zu cameras have this name: using the first, index %lld", o.camera.c_str(),
                       named, static_cast<long long>(index));
        // An index: digits only, and short enough not to overflow (stoul would throw on "99999999999999999999").
        if (!found && o.camera.size() <= 9 &&
            std::all_of(o.camera.begin(), o.camera.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; })) {
            const size_t i = std::stoul(o.camera);
            if (i < cams.size()) found = &cams[i];
        }
        if (!found) return fail("--camera %s: no such camera (the scene has %zu)", o.camera.c_str(), cams.size());
        s.camera = *found;
    }
    return {};
}

// --debug NAME: the view (none when not given), or a usage error.
Status parseDebugOption(const std::string& name, uint32_t& view) {
    view = gpu::kDebugNone;
    if (name.empty() || passes::parseDebugView(name, view)) return {};
    return fail("--debug %s: expected one of %s", name.c_str(), passes::debugViewList().c_str());
}

nlohmann::ordered_json passesJson(const std::vector<vk::PassTime>& passes) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& p : passes) j[p.name] = p.ms;
    return j;
}

// --path's value (CLI11 has checked it is one of these).
passes::ShadingPath shadingPath(const std::string& path) {
    return path == "forward" ? passes::ShadingPath::Forward
         : path == "visibility" ? passes::ShadingPath::Visibility
                                : passes::ShadingPath::Auto;
}

// --window: the interactive viewer over the same scene, overrides and renderer.
int runWindow(const Options& o) {
    // The headless image's options: the window writes screenshots (PNG) and saves scenes instead.
    for (const auto& [given, name] : {std::pair{!o.output.empty(), "-o/--output"}, {o.bench > 0, "--bench"},
                                      {!o.layers.empty(), "--exr-layers"}, {o.exrFloat, "--exr-float"},
                                      {o.stats, "--stats"}})
        if (given)
            return app::printError(kTool,
                                   std::string(name) + " is for headless rendering, not --window (the window "
                                                       "writes --screenshot, F12 and Ctrl+S; --json prints its statistics)",
                                   app::kExitUsage);
    auto loaded = scene::loadScene(o.scene, {.cameraReplaced = !o.camera.empty()});
    if (!loaded) return app::printError(kTool, loaded.error());
    scene::Scene s = std::move(*loaded);
    if (Status st = applyOverrides(o, s); !st) return app::printError(kTool, st.error(), app::kExitUsage);
    window::ViewerOptions vo;
    vo.scenePath = o.scene;
    if (Status st = parseDebugOption(o.debug, vo.debugView); !st)
        return app::printError(kTool, st.error(), app::kExitUsage);
    // Hot reload compiles the GLSL of --shader-dir, else $PRISM_SHADER_DIR, else this build's source tree.
    vo.shaderDir = o.shaderDir;
    vo.compileShaderDirAtStart = !o.shaderDir.empty();  // $PRISM_SHADER_DIR is the embedded registry's own
    if (vo.shaderDir.empty())
        if (const char* env = std::getenv("PRISM_SHADER_DIR"); env && *env) vo.shaderDir = env;
    if (vo.shaderDir.empty() && fs::is_directory(PRISM_SOURCE_SHADER_DIR)) vo.shaderDir = PRISM_SOURCE_SHADER_DIR;
    if (!o.shaderDir.empty() && !fs::is_directory(o.shaderDir))
        return app::printError(kTool, "--shader-dir " + o.shaderDir + ": no such directory", app::kExitUsage);
    vo.vsync = !o.noVsync;
    vo.wireframe = o.wireframe;
    vo.frames = o.frames;
    if (!o.screenshot.empty() && image::formatFromExtension(o.screenshot) != image::FileFormat::Png)
        return app::printError(kTool, "--screenshot " + o.screenshot + ": must be .png", app::kExitUsage);
    if (!o.screenshot.empty()) {  // written after the last frame: a path that cannot be written fails now
        if (Status st = probeWritable(o.screenshot); !st) return app::printError(kTool, "--screenshot " + st.error());
        if (const fs::path in = scene::inputAt(s, o.screenshot); !in.empty())
            return app::printError(kTool, "--screenshot " + o.screenshot + ": is the input " + in.string() +
                                              ", which writing the screenshot would replace");
    }
    vo.screenshot = o.screenshot;
    vo.script = o.script;
    vo.quiet = o.quiet;
    vo.json = o.json;
    vo.useCache = !o.noCache;
    vo.cacheShadows = !o.noShadowCache;
    vo.dynamicResolution = !o.fixedResolution;
    vo.frameTargetMs = o.frameTarget;
    vo.path = shadingPath(o.path);
    vo.device = o.device;
    vo.overrides = [o](scene::Scene& reloaded) { return applyOverrides(o, reloaded); };
    vo.cameraReplaced = !o.camera.empty();
    return window::runViewer(vo, std::move(s));
}

int run(const Options& o, Clock::time_point start) {
    const std::string& tool = kTool;
    if (o.window) return runWindow(o);
    if (o.frames || !o.screenshot.empty() || !o.script.empty() || !o.shaderDir.empty() || o.noVsync ||
        o.fixedResolution || o.frameTargetGiven)
        return app::printError(tool,
                               "--frames, --screenshot, --script, --shader-dir, --no-vsync, --no-dynamic-resolution "
                               "and --frame-target need --window",
                               app::kExitUsage);
    app::ProgressBar progress(!o.quiet && !o.json);

    // The Vulkan instance and device come up on another thread while the scene loads (the loader opening
    // every ICD is ~0.1 s of mostly waiting; the glTF images decode meanwhile).
    double contextMsValue = 0;
    auto contextFuture = std::async(std::launch::async, [&] {
        const auto contextStart = Clock::now();
        auto c = app::createContext(o.device);
        contextMsValue = msSince(contextStart);
        return c;
    });
    const auto sceneStart = Clock::now();
    auto loaded = scene::loadScene(o.scene, {.cameraReplaced = !o.camera.empty()});
    const double sceneMs = msSince(sceneStart);
    if (!loaded) return app::printError(tool, loaded.error());
    scene::Scene s = std::move(*loaded);
    if (Status st = applyOverrides(o, s); !st) return app::printError(tool, st.error(), app::kExitUsage);
    uint32_t debugView = 0;
    if (Status st = parseDebugOption(o.debug, debugView); !st) return app::printError(tool, st.error(), app::kExitUsage);

    // --exr-layers: each layer is one more frame in a debug view, without background or tone mapping.
    struct Layer {
        uint32_t view;
        std::vector<std::string> channels;
    };
    std::vector<Layer> layers;
    if (!o.layers.empty()) {
        std::string rest = o.layers + ",";
        for (size_t pos; (pos = rest.find(',')) != std::string::npos; rest.erase(0, pos + 1)) {
            const std::string name = rest.substr(0, pos);
            if (name == "depth") layers.push_back({gpu::kDebugDepth, {"Z"}});
            else if (name == "normal") layers.push_back({gpu::kDebugWorldNormal, {"N.X", "N.Y", "N.Z"}});
            else if (name == "base-color") layers.push_back({gpu::kDebugBaseColor, {"albedo.R", "albedo.G", "albedo.B"}});
            else return app::printError(tool, "--exr-layers " + o.layers + ": '" + name +
                                              "' is not one of depth, normal, base-color", app::kExitUsage);
        }
    }

    fs::path output = !o.output.empty() ? fs::path(o.output)
                      : !s.render.output.empty() ? s.render.output
                                                 : fs::path(fs::path(o.scene).stem().string() + ".png");
    const image::FileFormat format = image::formatFromExtension(output);
    if (format != image::FileFormat::Png && format != image::FileFormat::Exr)
        return app::printError(tool, output.string() + ": output must be .png or .exr", app::kExitUsage);
    if (!layers.empty() && format != image::FileFormat::Exr)
        return app::printError(tool, "--exr-layers needs an .exr output", app::kExitUsage);
    if (o.exrFloat && format != image::FileFormat::Exr)
        return app::printError(tool, "--exr-float needs an .exr output", app::kExitUsage);
    // The overlay is drawn over the tone-mapped image; an EXR holds radiance, which it had left unchanged in silence.
    if (o.wireframe && format != image::FileFormat::Png)
        return app::printError(tool, "--wireframe needs a .png output", app::kExitUsage);
    {
        const fs::path dir = output.has_parent_path() ? output.parent_path() : fs::path(".");
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) return app::printError(tool, output.string() + ": no such directory " + dir.string());
        // Before the render, not after it: the temporary is made beside the output.
        if (Status st = probeWritable(output); !st) return app::printError(tool, st.error());
        if (const fs::path in = scene::inputAt(s, output); !in.empty())
            return app::printError(tool, output.string() + ": is the input " + in.string() +
                                             ", which writing the render would replace");
    }

    auto ctx = contextFuture.get();
    const double contextMs = contextMsValue;
    if (!ctx) return app::printError(tool, ctx.error());
    vk::Context& c = **ctx;

    const auto envStart = Clock::now();
    gpu::EnvironmentOptions eo;
    eo.useCache = !o.noCache;
    eo.progress = [&](const char* stage, float done) { progress.update(stage, done); };
    // Out of memory here is the environment's, which --size and --msaa (the advice for the frame's images, at
    // the end of main) do not change: a 529-byte EXR whose display window is 16384x8192 had been told so.
    const std::string envName = s.environment.file.empty() ? o.scene : s.environment.file.string();
    auto envTooLarge = [&](const std::string& what) {
        progress.clear();
        return app::printError(tool, envName + ": " + what + ": the environment is too large for this machine's memory");
    };
    Result<gpu::GpuEnvironment> env = Error{""};
    try {
        env = gpu::loadEnvironment(c, s.environment, eo);
    } catch (const vk::OutOfMemory& e) {
        return envTooLarge(e.what());
    } catch (const std::bad_alloc&) {
        return envTooLarge("out of host memory");
    }
    progress.clear();
    if (!env) return app::printError(tool, env.error());
    const double envMs = msSince(envStart);

    const auto uploadStart = Clock::now();
    auto gs = gpu::GpuScene::create(c, s.model);
    if (!gs) return app::printError(tool, std::string(o.scene) + ": " + gs.error());
    const double uploadMs = msSince(uploadStart);

    // --exr-float: float targets through the whole frame, so the EXR has float precision, not half's in 32 bits.
    auto renderer = passes::Renderer::create(c, s.render.width, s.render.height, s.render.msaa, {},
                                             o.exrFloat ? passes::HdrTargets::Float : passes::HdrTargets::Half);
    if (!renderer) return app::printError(tool, renderer.error());

    passes::RenderOptions ro;
    ro.debugView = debugView;
    ro.wireframe = o.wireframe;
    ro.cacheShadows = !o.noShadowCache;
    ro.path = shadingPath(o.path);
    ro.readLdr = format == image::FileFormat::Png;
    ro.readHdr = format == image::FileFormat::Exr;
    // --bench N: one warm-up frame (pipeline JIT, first-touch of memory), then N timed frames.
    std::vector<double> frameMs;
    std::vector<vk::PassTime> passSum;  // per pass name, in first-seen order; averaged over the timed frames
    int64_t shadowFrames = 0;           // timed frames that rendered the shadow maps (others kept them)
    const int64_t frames = o.bench > 0 ? o.bench + 1 : 1;
    passes::RenderOutput last;
    for (int64_t f = 0; f < frames; ++f) {
        passes::RenderOptions fro = ro;
        const bool final = f + 1 == frames;
        fro.readLdr = fro.readLdr && final;
        fro.readHdr = fro.readHdr && final;
        auto r = (*renderer)->render(s, **gs, *env, fro);
        if (!r) return app::printError(tool, r.error());
        if (f == 0) {
            for (const auto& w : r->warnings) PRISM_WARN("%s: %s", o.scene.c_str(), w.c_str());
            // An override the frame cannot take is said, not silently replaced.
            if (ro.path == passes::ShadingPath::Visibility && !r->visibility)
                PRISM_WARN("%s: --path visibility: this frame cannot take the visibility path (BLEND materials, a "
                           "debug view, or a scene or device it does not support): rendered with the forward pass",
                           o.scene.c_str());
        }
        if (o.bench > 0 && f > 0) {
            frameMs.push_back(r->gpuMs);
            shadowFrames += r->shadowsRendered;
            for (const vk::PassTime& p : r->passes) {
                auto it = std::find_if(passSum.begin(), passSum.end(), [&](const vk::PassTime& q) { return q.name == p.name; });
                if (it == passSum.end()) passSum.push_back(p);
                else it->ms += p.ms;
            }
        }
        if (final) last = std::move(*r);
    }

    image::ExrOptions exr;
    exr.half = !o.exrFloat;
    for (const Layer& layer : layers) {
        scene::Scene ls = s;
        ls.environment.background = scene::BackgroundKind::Transparent;
        ls.render.exposure = 0;
        passes::RenderOptions lo;
        lo.debugView = layer.view;
        lo.readLdr = false;
        lo.readHdr = true;
        auto r = (*renderer)->render(ls, **gs, *env, lo);
        if (!r) return app::printError(tool, r.error());
        for (size_t k = 0; k < layer.channels.size(); ++k) {
            image::ExrChannel ch{layer.channels[k], std::vector<float>(size_t(r->hdr.width) * r->hdr.height)};
            for (size_t i = 0; i < ch.values.size(); ++i) ch.values[i] = r->hdr.pixels[i * 4 + k];
            exr.extra.push_back(std::move(ch));
        }
    }
    const auto writeStart = Clock::now();
    Status written = format == image::FileFormat::Png ? image::writePng(output, last.ldr)
                                                      : image::writeExr(output, last.hdr, exr);
    if (!written) return app::printError(tool, written.error());
    // Still written (the background is a picture), but not in silence: an empty image with exit 0 had said
    // nothing. Once the picture is written, so that an error stays the one line on stderr.
    std::string nothing = scene::nothingToDraw(s.model);
    if (nothing.empty() && !passes::anythingInView(s, float(s.render.width) / float(s.render.height)))
        nothing = "no model is in the camera's view";
    if (!nothing.empty())
        PRISM_WARN("%s: nothing to draw: %s; the image is the background alone", o.scene.c_str(), nothing.c_str());
    const double writeMs = msSince(writeStart);
    const double wallMs = msSince(start);

    if (o.bench > 0) {
        std::vector<double> sorted = frameMs;
        std::sort(sorted.begin(), sorted.end());
        const size_t mid = sorted.size() / 2;
        const double median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
        for (auto& p : passSum) p.ms /= double(frameMs.size());
        if (o.json) {
            nlohmann::ordered_json j;
            j["frames"] = o.bench;
            j["frameMs"] = {{"median", median}, {"min", sorted.front()}, {"max", sorted.back()}};
            j["passes"] = passesJson(passSum);
            j["shadowFrames"] = shadowFrames;
            j["wallMs"] = wallMs;
            j["peakRssMb"] = peakRssMb();
            j["width"] = s.render.width;
            j["height"] = s.render.height;
            j["msaa"] = (*renderer)->samples();
            j["triangles"] = last.triangles;
            j["drawCalls"] = last.drawCalls;
            j["path"] = last.visibility ? "visibility" : "forward";
            j["device"] = c.deviceInfo().name;
            std::printf("%s\n", j.dump().c_str());
        } else {
            std::fprintf(stderr, "%s: %lld frames: median %.2f ms, min %.2f ms (GPU), wall %.0f ms, peak RSS %.0f MB\n",
                         kTool, (long long)o.bench, median, sorted.front(), wallMs, peakRssMb());
        }
        return 0;
    }
    if (o.json || o.stats) {
        if (o.json) {
            nlohmann::ordered_json j;
            j["output"] = output.string();
            j["width"] = s.render.width;
            j["height"] = s.render.height;
            j["msaa"] = (*renderer)->samples();
            j["frameMs"] = last.gpuMs;
            j["passes"] = passesJson(last.passes);
            j["triangles"] = last.triangles;
            j["drawCalls"] = last.drawCalls;
            j["path"] = last.visibility ? "visibility" : "forward";
            j["sceneMs"] = sceneMs;
            j["contextMs"] = contextMs;
            j["environmentMs"] = envMs;
            j["environmentCached"] = env->fromCache;
            j["uploadMs"] = uploadMs;
            j["writeMs"] = writeMs;
            j["wallMs"] = wallMs;
            j["peakRssMb"] = peakRssMb();
            j["device"] = c.deviceInfo().name;
            std::printf("%s\n", j.dump().c_str());
        } else {
            std::fprintf(stderr, "%s: %ux%u msaa %u, %llu triangles, %u draw calls, %s path\n", kTool, s.render.width,
                         s.render.height, (*renderer)->samples(), (unsigned long long)last.triangles, last.drawCalls,
                         last.visibility ? "visibility" : "forward");
            for (const auto& p : last.passes) std::fprintf(stderr, "  %-10s %8.2f ms\n", p.name.c_str(), p.ms);
            std::fprintf(stderr,
                         "  frame      %8.2f ms (GPU)\n  scene %.0f ms, device %.0f ms, environment %.0f ms%s, upload "
                         "%.0f ms, write %.0f ms\n",
                         last.gpuMs, sceneMs, contextMs, envMs, env->fromCache ? " (cached)" : "", uploadMs, writeMs);
            std::fprintf(stderr, "  wall       %8.0f ms, peak RSS %.0f MB\n", wallMs, peakRssMb());
        }
    }
    if (!o.quiet && !o.json) std::fprintf(stderr, "%s: wrote %s (%ux%u)\n", kTool, log::printable(output.string()).c_str(),
                                          s.render.width, s.render.height);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const auto start = Clock::now();
    removeTemporariesOnSignal();  // Ctrl+C leaves no half-written output behind
    log::setProgram(kTool);       // warnings start with the tool's name, as its errors do
    // lavapipe's per-draw scratch memory is returned to the OS and re-faulted every draw without this
    // (shared/lavapipe.md measured ~27% of a large draw in page faults).
    mallopt(M_TOP_PAD, 256 << 20);

    Options o;
    CLI::App app{"Renders a scene file (.json) or a glTF 2.0 model (.gltf/.glb) to PNG or EXR with the forward PBR "
                 "renderer.",
                 kTool};
    app.set_version_flag("--version", std::string(kTool) + " " + PRISM_VERSION);  // as prism-bake's
    // Required unless --list-devices (checked after parsing, as prism-bake's ENV).
    app.add_option("scene", o.scene, "Scene file (.json, see README) or glTF model (.gltf/.glb); required")
        ->check(app::nonEmpty());
    app.add_option("-o,--output", o.output,
                   "Output image, .png (tone-mapped sRGB, 8-bit) or .exr (linear radiance x exposure, half); "
                   "default: the scene's render.output, else SCENE-NAME.png")
        ->check(app::nonEmpty());
    app.add_option("--size", o.size, "Image size WIDTHxHEIGHT (default: the scene's, else 1280x720)");
    app.add_option("--msaa", o.msaa, "Samples per pixel: 1, 2, 4 or 8 (default: the scene's, else 4)")
        ->each([&](const std::string&) { o.msaaSet = true; });
    app.add_option("--exposure", o.exposure, "Exposure in EV (radiance x 2^EV; default: the scene's, else 0)")
        ->each([&](const std::string&) { o.exposureSet = true; });
    app.add_option("--tonemap", o.tonemap, "aces | khronos-neutral | agx | reinhard | none (default: the scene's, "
                                           "else khronos-neutral)")
        ->check(app::nonEmpty());
    app.add_option("--camera", o.camera, "Use a glTF camera of the scene: by name, else by index (camera nodes in scene order, from 0)")->check(app::nonEmpty());
    app.add_option("--debug", o.debug, "Debug view: " + passes::debugViewList())->check(app::nonEmpty());
    app.add_option("--bench", o.bench, "Render N timed frames after one warm-up; print frame statistics")
        ->check(CLI::Range(int64_t(1), int64_t(100000)));
    app.add_option("--exr-layers", o.layers,
                   "Extra EXR channels, comma-separated: depth (Z: distance along the view axis), normal (N.X N.Y "
                   "N.Z: world-space shading normal), base-color (albedo.R/G/B); premultiplied by coverage like RGB")
        ->check(app::nonEmpty());
    app.add_flag("--exr-float", o.exrFloat, "EXR samples as 32-bit float instead of half (rendered into float targets)");
    app.add_flag("--stats", o.stats, "Print per-pass GPU ms, frame ms, triangles, draw calls, peak memory");
    app.add_flag("--json", o.json, "Print the statistics as one JSON object on stdout (no other stdout output)");
    app.add_flag("--no-cache", o.noCache, "Bake the environment even if a cached bake exists (and do not cache it)");
    app.add_flag("-q,--quiet", o.quiet, "No progress bar, summary line or warnings (errors are still printed)");
    app.add_flag("--window", o.window, "Interactive viewer in a window (needs a display): camera controls, panel, "
                                       "hot reload, screenshots (F12), Ctrl+S saves the scene; see README");
    app.add_option("--frames", o.frames, "--window: render N frames, then exit")->check(CLI::Range(uint64_t(1), uint64_t(1) << 40));
    app.add_option("--screenshot", o.screenshot, "--window: write the last frame to this PNG at exit")
        ->check(app::nonEmpty());
    app.add_option("--script", o.script, "--window: play an input script (JSON events per frame; see README)")
        ->check(app::nonEmpty());
    app.add_option("--shader-dir", o.shaderDir, "--window: GLSL folder to hot-reload from (default: "
                                                "$PRISM_SHADER_DIR, else this build's shaders/)")
        ->check(app::nonEmpty());
    app.add_flag("--wireframe", o.wireframe, "Draw every triangle edge over the PNG (as the window's overlay)");
    app.add_flag("--no-vsync", o.noVsync, "--window: present without waiting for vertical blank");
    app.add_flag("--no-dynamic-resolution", o.fixedResolution,
                 "--window: render a moving view at the window's full size, however long its frames take (default: "
                 "smaller frames, scaled up, while the view moves and frames take over 33 ms)");
    app.add_option("--frame-target", o.frameTarget,
                   "--window: the milliseconds a moving view's frames aim at (dynamic resolution; default 33)")
        ->check(CLI::Validator(
            [](std::string& v) {
                // A number (NaN and the infinities are not) in range; CLI11's Range alone let NaN through.
                char* end = nullptr;
                const float ms = std::strtof(v.c_str(), &end);
                if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(ms)) return "not a finite number: " + v;
                if (ms < 0.1f || ms > 10000.0f) return v + ": expected 0.1 to 10000";
                return std::string();
            },
            "MS", "FRAME_TARGET"))
        ->excludes("--no-dynamic-resolution");
    app.add_flag("--no-shadow-cache", o.noShadowCache,
                 "Render the shadow maps every frame, even when the view, lights and scene are unchanged (benchmarks)");
    app.add_option("--path", o.path,
                   "auto | forward | visibility: how opaque surfaces are shaded (default auto: the visibility path "
                   "for fine meshes, where it is faster; it needs a frame without BLEND materials or debug view, and "
                   "says so when it renders with the forward pass instead)")
        ->check(CLI::IsMember({"auto", "forward", "visibility"}));
    app::addDeviceOptions(app, o.device);
    if (auto code = app::parseCommandLine(app, argc, argv, kTool)) return *code;
    o.frameTargetGiven = app.count("--frame-target") > 0;
    if (o.quiet) log::setLevel(log::Level::Error);  // warnings hidden too, as with prism-bake -q
    if (o.device.listDevices) {
        Status st = app::printDeviceList(stdout, o.json);
        return st ? 0 : app::printError(kTool, st.error());
    }
    if (o.scene.empty()) return app::printError(kTool, "scene is required", app::kExitUsage);
    try {
        return run(o, start);
    } catch (const vk::OutOfMemory& e) {  // an image the device cannot hold, a system out of RAM (vk/check.h)
        return app::printError(kTool, o.scene + ": " + e.what() + ": try a smaller --size or --msaa");
    } catch (const std::bad_alloc&) {
        return app::printError(kTool, o.scene + ": out of host memory: try a smaller --size or --msaa");
    }
}
