// A scene: the merged model (every glTF file and shape of the scene file, placed), the camera, the environment
// and the render settings. scene/scene_file.h reads it from a scene JSON file or straight from a .gltf/.glb.
// No Vulkan here: gpu/ and passes/ consume it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <glm/glm.hpp>

#include "scene/model.h"

namespace prism::scene {

namespace fs = std::filesystem;

enum class EnvironmentSource : uint32_t {
    Procedural,  // the built-in studio environment (scene/procedural.h), needs no file
    Hdr,         // an equirect .hdr/.exr, baked on the fly (cached by content hash)
    Ibl,         // a prism-bake output: the ibl.json file (or its directory)
    Uniform,     // constant radiance `uniform` in every direction (white furnace)
};

enum class IrradianceSource : uint32_t { Cube = 0, Sh9 = 1 };
enum class BackgroundKind : uint32_t { Skybox, Blur, Color, Transparent };

struct Environment {
    EnvironmentSource source = EnvironmentSource::Procedural;
    fs::path file;                 // Hdr / Ibl, resolved against the scene file's directory
    glm::vec3 uniform{1};          // Uniform radiance
    float intensity = 1;           // multiplies the environment's radiance (lighting and background)
    float rotationDegrees = 0;     // about +Y
    BackgroundKind background = BackgroundKind::Skybox;
    glm::vec3 backgroundColor{0};  // Color (linear)
    float blurRoughness = 0.5f;    // Blur: roughness of the prefiltered specular level shown
    // The diffuse image-based light: the baked irradiance cube, or the bake's nine SH coefficients (order 2,
    // Ramamoorthi & Hanrahan 2001), evaluated per pixel without a texture fetch.
    IrradianceSource irradiance = IrradianceSource::Cube;
    bool operator==(const Environment&) const = default;
};

enum class ToneMapper : uint32_t { Aces = 0, KhronosNeutral = 1, Agx = 2, Reinhard = 3, None = 4 };
const char* toneMapperName(ToneMapper t);  // "aces", "khronos-neutral", "agx", "reinhard", "none"
bool parseToneMapper(const std::string& name, ToneMapper& out);

struct RenderSettings {
    uint32_t width = 1280, height = 720;
    uint32_t msaa = 4;          // 1, 2, 4 or 8
    float exposure = 0;         // EV: radiance is multiplied by 2^exposure before tone mapping (and in EXR)
    ToneMapper tonemap = ToneMapper::KhronosNeutral;
    fs::path output;            // empty: chosen by the caller (-o)
    bool operator==(const RenderSettings&) const = default;
};

struct Scene {
    fs::path file;  // the scene file as given (for messages)
    Model model;
    Camera camera;  // world transform and projection, ready to use (aspectRatio 0 = from the image)
    Environment environment;
    RenderSettings render;
    // For the writer (scene/scene_writer.h), which saves a scene back into the document it came from:
    std::string sourceText;      // the scene file's JSON text; empty for a .gltf/.glb opened directly
    size_t fileLightsBegin = 0;  // model.lights[fileLightsBegin..] are the scene file's (after the models' own)

    // The files rendering it reads: the scene file, the models' files, the environment's image.
    std::vector<fs::path> inputs() const;
};

// The input of `scene` that writing `output` would replace (the same file, through any link), or empty.
fs::path inputAt(const Scene& scene, const fs::path& output);

}  // namespace prism::scene
