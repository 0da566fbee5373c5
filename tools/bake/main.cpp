// prism-bake: image-based-lighting assets from an HDR environment (see ibl/bake.h for the passes and
// ibl/manifest.h for the output directory). A thin main: options, input, device, bake, write, summary.
// Exit status: 0 success; 1 runtime error (ONE stderr line "prism-bake: <file>: <problem>", no output directory
// or temporary left behind); 2 usage error (CLI11, a missing --out or ENV, an option value out of range).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <nlohmann/json.hpp>

#include "app/devices.h"
#include "app/errors.h"
#include "app/measure.h"
#include "app/progress.h"
#include "config.h"
#include "core/log.h"
#include "core/temp_paths.h"
#include "environment.h"
#include "ibl/bake.h"
#include "ibl/manifest.h"
#include "vk/check.h"
#include "vk/context.h"

#ifndef PRISM_VERSION
#define PRISM_VERSION "0"
#endif

namespace {

using namespace prism;
constexpr const char* kTool = "prism-bake";

struct Options {
    std::string env, out, preview, format = "rgba16f";
    int64_t size = 0;
    bool sizeSet = false;  // absent: automatic (0 and -1 given are errors)
    int64_t irradianceSize = config::kIrradianceSize;
    int64_t lutSize = config::kBrdfLutSize;
    int64_t lutSamples = config::kBrdfLutSamples;
    double rotate = 0;  // double: reduced modulo 360 before it becomes a float (the float of 360000090 is 6 degrees off)
    bool exr = false, lutOnly = false, sheen = false, json = false, quiet = false;
    app::DeviceOptions device;
};

using app::Clock;
using app::msSince;
using app::peakRssMb;

// Device errors say that they are about Vulkan (most already do).
std::string vulkanError(const std::string& message) {
    return message.find("Vulkan") == std::string::npos ? "Vulkan: " + message : message;
}

bool isPow2(int64_t v) { return v > 0 && !(v & (v - 1)); }

// Size options are checked here, before any file or GPU work; ibl::validateSettings checks the ranges again.
Status checkSizes(const Options& o) {
    if (o.sizeSet && (!isPow2(o.size) || o.size < config::kSpecularMinSize || o.size > config::kSpecularMaxSize))
        return fail("--size %lld: must be a power of two from %u to %u", (long long)o.size, config::kSpecularMinSize,
                    config::kSpecularMaxSize);
    if (!isPow2(o.irradianceSize) || o.irradianceSize > 512)
        return fail("--irradiance-size %lld: must be a power of two up to 512", (long long)o.irradianceSize);
    if (o.lutSize < 2 || o.lutSize > 4096) return fail("--lut-size %lld: must be from 2 to 4096", (long long)o.lutSize);
    if (o.lutSamples < 1 || o.lutSamples > (1 << 20))
        return fail("--lut-samples %lld: must be from 1 to %d", (long long)o.lutSamples, 1 << 20);
    if (std::isnan(o.rotate)) return fail("--rotate: not a number of degrees");
    // 1e300 parses, but no float holds it ("not a finite number" had been said of it).
    if (!std::isfinite(float(o.rotate))) return fail("--rotate: out of range (a float holds up to 3.4e38 degrees)");
    return {};
}

nlohmann::ordered_json gpuMs(const ibl::BakeResult& r) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& t : r.gpuTimes) j[t.name] = t.ms;
    return j;
}

void printSummary(const Options& o, const bake::Environment* env, const ibl::BakeResult& r, double wallMs) {
    // File names as printable text (log::printable), as in the tools' errors and warnings: a name's escape
    // sequence or newline had reached the terminal.
    const std::string out = log::printable(o.out);
    if (env)
        std::fprintf(stderr, "%s: %s (%ux%u %s) -> %s: specular %u (%zu mips, %s), irradiance %u, LUT %u\n", kTool,
                     log::printable(env->file).c_str(), env->width, env->height, env->kind.c_str(), out.c_str(),
                     r.specular.size, r.specular.levels.size(), o.format.c_str(), r.irradiance.size, r.lutSize);
    else
        std::fprintf(stderr, "%s: BRDF LUT %u -> %s\n", kTool, r.lutSize, out.c_str());
    if (o.sheen) {
        if (!r.sheen.levels.empty())
            std::fprintf(stderr, "  sheen %u (%zu mips), sheen LUT %u\n", r.sheen.size, r.sheen.levels.size(),
                         r.sheenLutSize);
        else
            std::fprintf(stderr, "  sheen LUT %u\n", r.sheenLutSize);
    }
    double gpuTotal = 0;
    for (const auto& t : r.gpuTimes) {
        std::fprintf(stderr, "  %-18s %9.2f ms GPU\n", t.name.c_str(), t.ms);
        gpuTotal += t.ms;
    }
    std::fprintf(stderr, "  %-18s %9.2f ms GPU, %.1f ms wall, peak %.0f MiB\n", "total", gpuTotal, wallMs,
                 peakRssMb());
}

void printJson(const Options& o, const bake::Environment* env, const ibl::BakeResult& r, double wallMs,
               const std::vector<std::string>& files) {
    using Json = nlohmann::ordered_json;
    Json j;
    if (env) {
        j["input"] = env->file;
        j["source"] = {{"kind", env->kind},
                       {"format", image::formatName(env->format)},
                       {"width", env->width},
                       {"height", env->height},
                       {"hash", env->hash}};
        j["badPixels"] = env->badPixels;
        j["warnings"] = env->warnings;
    } else {
        j["input"] = nullptr;
    }
    j["out"] = o.out;
    j["format"] = o.lutOnly ? nlohmann::json() : nlohmann::json(o.format);  // a LUT-only bake writes no cube
    if (env) {
        j["size"] = r.specular.size;
        j["mips"] = r.specular.levels.size();
        j["roughness"] = r.roughness;
        j["samplesPerMip"] = r.samplesPerMip;
        j["irradianceSize"] = r.irradiance.size;
        Json sh = Json::array();
        for (const auto& c : r.sh9) sh.push_back({c[0], c[1], c[2]});
        j["sh9"] = sh;
    }
    j["lutSize"] = r.lutSize;
    if (o.sheen) {
        Json sheen = {{"lutSize", r.sheenLutSize}};
        if (env) {
            sheen["size"] = r.sheen.size;
            sheen["mips"] = r.sheen.levels.size();
            sheen["roughness"] = r.sheenRoughness;
            sheen["alpha"] = r.sheenAlphas;
            sheen["computeSize"] = r.sheenComputeSize;
        }
        j["sheen"] = sheen;
    }
    j["gpuMs"] = gpuMs(r);
    double total = 0;
    for (const auto& t : r.gpuTimes) total += t.ms;
    j["gpuTotalMs"] = total;
    j["wallMs"] = wallMs;
    j["peakRssMb"] = peakRssMb();
    Json paths = Json::array();
    for (const std::string& f : files) {
        const fs::path p(f);
        paths.push_back(p.is_absolute() || f == o.preview ? f : (fs::path(o.out) / p).string());
    }
    j["files"] = paths;
    std::printf("%s\n", j.dump(2).c_str());
}

int run(const Options& o, Clock::time_point start) {
    // Option values out of range are usage errors (exit 2), as in prism-render.
    if (auto s = checkSizes(o); !s) return app::printError(kTool, s.error(), app::kExitUsage);
    if (auto s = ibl::checkOutputDirectory(o.out, o.lutOnly ? fs::path() : fs::path(o.env)); !s)
        return app::printError(kTool, s.error());
    if (!o.preview.empty() && image::formatFromExtension(o.preview) != image::FileFormat::Png)
        return app::printError(kTool, o.preview + ": the preview is a PNG (give a .png name)", app::kExitUsage);
    if (auto s = ibl::checkPreviewPath(o.out, o.preview); !s) return app::printError(kTool, s.error(), app::kExitUsage);
    if (!o.preview.empty() && !o.lutOnly && sameFile(o.preview, o.env))
        return app::printError(kTool, o.preview + ": is the input " + o.env + ", which writing the preview would replace");

    app::ProgressBar progress(!o.quiet);
    // The Vulkan instance and device come up on another thread while the environment is read (the loader
    // opening every ICD is ~0.1 s, mostly waiting), as in prism-render.
    auto contextFuture = std::async(std::launch::async, [&o] { return app::createContext(o.device); });
    std::optional<bake::Environment> env;
    if (!o.lutOnly) {
        progress.update("reading", 0);
        auto loaded = bake::loadEnvironment(o.env);
        if (!loaded) {
            progress.clear();
            return app::printError(kTool, loaded.error());
        }
        env = std::move(*loaded);
        progress.clear();
        if (!o.quiet)
            for (const std::string& w : env->warnings) PRISM_WARN("%s", w.c_str());
    }

    ibl::BakeSettings settings;
    settings.specularSize = o.sizeSet ? uint32_t(o.size) : 0;
    settings.irradianceSize = uint32_t(o.irradianceSize);
    settings.lutSize = uint32_t(o.lutSize);
    settings.lutSamples = uint32_t(o.lutSamples);
    settings.rotationDegrees = float(std::fmod(o.rotate, 360.0));
    settings.lutOnly = o.lutOnly;
    settings.sheen = o.sheen;
    settings.progress = [&progress](const char* stage, float done) { progress.update(stage, done); };
    if (auto s = ibl::validateSettings(settings); !s) return app::printError(kTool, s.error());

    progress.update("device", 0);
    auto ctx = contextFuture.get();
    if (!ctx) {
        progress.clear();
        return app::printError(kTool, vulkanError(ctx.error()));
    }
    const image::Image none;  // --lut-only (an lvalue either way, so that the environment is not copied)
    auto result = ibl::bake(**ctx, env ? env->equirect : none, settings);
    if (!result) {
        progress.clear();
        return app::printError(kTool, (env ? env->file + ": " : std::string()) + result.error());
    }

    ibl::BakeOutputInfo info;
    info.generator = std::string(kTool) + " " + PRISM_VERSION;
    if (env) {
        info.sourceFile = env->file;
        info.sourceHash = env->hash;
        info.sourceWidth = env->width;
        info.sourceHeight = env->height;
        info.sourceBadPixels = env->badPixels;
        info.sourceKind = env->kind;
    }
    info.specularSize = result->specular.size;
    info.irradianceSize = result->irradiance.size;
    info.lutSize = result->lutSize;
    info.lutSamples = settings.lutSamples;
    info.rotationDegrees = settings.rotationDegrees;
    info.lutOnly = o.lutOnly;
    info.sheen = o.sheen;
    info.format = *ibl::parseCubeFormat(o.format);
    info.exr = o.exr;
    info.preview = o.preview;
    info.wallMs = msSince(start);
    // One specular mip is roughness 0 alone: the renderer then reflects it as a mirror at every roughness.
    if (env && result->specular.levels.size() == 1) {
        const std::string side = std::to_string(result->specular.size);
        const std::string w = "the " + side + "x" + side + " specular cube has one mip (roughness 0): rough materials reflect it as a mirror; "
                              "--size 16 or more gives rough mips";
        env->warnings.push_back(w);
        if (!o.quiet) PRISM_WARN("%s", w.c_str());
    }
    // Texels past the largest value of the format saturate there (an unclipped sun in rgba16f): said, with the
    // way out, since the renderer cannot give back what the files lost.
    if (env && !o.lutOnly) {
        float largest = std::max(result->specular.largestFinite(), result->irradiance.largestFinite());
        if (o.sheen) largest = std::max(largest, result->sheen.largestFinite());
        if (largest > ibl::cubeFormatMax(info.format)) {
            char w[256];
            std::snprintf(w, sizeof w, "texels up to %.4g saturate at %.6g in %s: --format rgba32f keeps them", largest,
                          ibl::cubeFormatMax(info.format), o.format.c_str());
            env->warnings.push_back(w);
            if (!o.quiet) PRISM_WARN("%s", w);
        }
    }
    progress.update("writing", 0);
    auto files = ibl::writeBakeOutput(o.out, *result, info);
    progress.clear();
    if (!files) return app::printError(kTool, files.error());

    const double wallMs = msSince(start);
    if (!o.quiet) printSummary(o, env ? &*env : nullptr, *result, wallMs);
    if (o.json) printJson(o, env ? &*env : nullptr, *result, wallMs, *files);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const auto start = Clock::now();
    removeTemporariesOnSignal();  // Ctrl+C leaves no half-written output behind
    log::setProgram(kTool);       // warnings start with the tool's name, as its errors do
    Options o;
    CLI::App app{
        "prism-bake: image-based-lighting assets (GGX specular cube with mips, irradiance cube + SH9, split-sum "
        "BRDF LUT; with --sheen the KHR_materials_sheen cube and LUT) from an HDR environment, baked by Vulkan "
        "compute passes.",
        kTool};
    app.footer(
        "ENV: an equirect .hdr/.exr, 2:1 expected; other shapes are ACCEPTED with a warning and stretched to 2:1; "
        "images smaller than 8x4 are refused. Or a KTX2 cube map: resampled on the CPU into a 4N x 2N equirect "
        "(bilinear inside each face, N = face size), then baked.\n"
        "Output: DIR/ibl.json (manifest), specular.ktx2, irradiance.ktx2, brdf_lut.ktx2 (with --sheen also "
        "sheen.ktx2 and sheen_lut.ktx2), written as DIR.tmp-PID and renamed to DIR (an existing DIR, empty or an earlier "
        "bake holding only what bakes write, is replaced in one step where the file system can; on an error, Ctrl+C, "
        "SIGTERM or SIGHUP nothing is left).\n"
        "Device: --device, else $PRISM_DEVICE; PRISM_VALIDATION=1 turns on the Khronos validation layer.\n"
        "Exit status: 0 ok, 1 error (one line on stderr), 2 usage error.");
    app.set_version_flag("--version", std::string(kTool) + " " + PRISM_VERSION);
    app.add_option("ENV", o.env, "Environment: .hdr or .exr equirect, or .ktx2 cube map (not with --lut-only)")
        ->type_name("FILE")
        ->check(app::nonEmpty());
    app.add_option("--out,-o", o.out, "Output directory (required; its parent must exist)")
        ->type_name("DIR")
        ->check(app::nonEmpty());
    app.add_option("--size", o.size,
                   "Specular mip-0 face size, a power of two from 8 to 4096 [default: ENV width / 4 rounded to a "
                   "power of two, 256 for a 1k map; the face size for a cube]")
        ->each([&](const std::string&) { o.sizeSet = true; })
        ->type_name("N");
    app.add_option("--irradiance-size", o.irradianceSize, "Irradiance cube face size, a power of two up to 512")
        ->type_name("N")
        ->capture_default_str();
    app.add_option("--lut-size", o.lutSize, "BRDF LUT width and height, 2 to 4096")
        ->type_name("N")
        ->capture_default_str();
    app.add_option("--lut-samples", o.lutSamples, "GGX samples per BRDF LUT texel")
        ->type_name("N")
        ->capture_default_str();
    app.add_option("--rotate", o.rotate, "Rotate the environment about +Y by DEG degrees, clockwise seen from above (90: +X goes to +Z)")
        ->type_name("DEG")
        ->capture_default_str();
    app.add_option("--format", o.format, "Specular and irradiance storage format (the LUT is always R16G16_SFLOAT)")
        ->type_name("F")
        ->check(CLI::IsMember({"rgba16f", "rgba32f", "rgb9e5", "b10g11r11"}))
        ->capture_default_str();
    app.add_flag("--exr", o.exr, "Also write every face of every mip as float EXR under DIR/exr/");
    app.add_option("--preview", o.preview, "Write a PNG contact sheet of the bake (faces of each mip, the "
                                           "irradiance faces, the LUT); a path inside DIR goes into DIR (not into a "
                                           "sub-folder of it)")
        ->type_name("FILE.png")
        ->check(app::nonEmpty());
    app.add_flag("--lut-only", o.lutOnly, "Bake only the BRDF LUT (no ENV); with --sheen also the sheen LUT");
    app.add_flag("--sheen", o.sheen,
                 "Also bake KHR_materials_sheen's IBL: sheen.ktx2, the Charlie-prefiltered cube (specular's size, "
                 "mips and roughness per mip; alpha = max(roughness^2, 0.07)), and sheen_lut.ktx2, R16G16_SFLOAT "
                 "x = n.v, y = sheen roughness: R = DFG (Ashikhmin V, scales the cube), G = E (Charlie V, the "
                 "directional albedo for the base layer's albedo scaling)");
    app.add_flag("--json", o.json, "Print a machine-readable summary on stdout");
    app.add_flag("--quiet,-q", o.quiet, "No progress bar, summary or warnings (errors are still printed)");
    app::addDeviceOptions(app, o.device);

    if (auto code = app::parseCommandLine(app, argc, argv, kTool)) return *code;
    if (o.quiet) log::setLevel(log::Level::Error);
    try {
        if (o.device.listDevices) {
            if (auto s = app::printDeviceList(stdout, o.json); !s) return app::printError(kTool, vulkanError(s.error()));
            return 0;
        }
        // Nothing given: both are missing, and saying only "--out DIR is required" hid the ENV.
        if (o.out.empty() && o.env.empty() && !o.lutOnly)
            return app::printError(kTool, "ENV and --out DIR are required: prism-bake ENV --out DIR (or "
                                          "prism-bake --lut-only --out DIR)", app::kExitUsage);
        if (o.out.empty()) return app::printError(kTool, "--out DIR is required", app::kExitUsage);
        if (o.lutOnly && !o.env.empty())
            return app::printError(kTool, "--lut-only takes no ENV (" + o.env + ")", app::kExitUsage);
        // Options of the cubes mean nothing to a LUT-only bake: said, not silently dropped.
        if (o.lutOnly)
            for (const char* cubeOption : {"--size", "--irradiance-size", "--rotate", "--format"})
                if (app.count(cubeOption))
                    return app::printError(kTool, std::string("--lut-only makes no cube: ") + cubeOption +
                                                      " does not apply", app::kExitUsage);
        if (!o.lutOnly && o.env.empty())
            return app::printError(kTool, "ENV is required (an .hdr/.exr equirect or a KTX2 cube) unless --lut-only",
                                   app::kExitUsage);
        return run(o, start);
    } catch (const vk::OutOfMemory& e) {  // a cube the device cannot hold (lavapipe: a 2 GiB heap), no RAM left
        return app::printError(kTool, (o.lutOnly ? o.out : o.env) + ": " + e.what() + ": try a smaller --size");
    } catch (const std::exception& e) {  // std::bad_alloc for a huge input, a filesystem error
        return app::printError(kTool, std::string("unexpected error: ") + e.what());
    }
}
