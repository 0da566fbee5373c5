// The glTF importer's stages, in the order importGltf (scene/gltf.cpp) runs them. Internal to prism_scene.
//   gltf_load.cpp       file -> tinygltf::Model (GLB checks, JSON pre-checks: version, required extensions,
//                       schema types (gltf_validate.cpp), keys given twice (a warning); external files, encoded
//                       image bytes, errors)
//   gltf_materials.cpp  samplers, textures, materials, KHR_texture_transform and the KHR_materials_* extensions
//   gltf_mesh.cpp       primitives (scene/gltf_mesh.h), gltf_accessors.cpp accessors (scene/gltf_accessors.h)
//   gltf_images.cpp     the images the textures use, decoded in parallel to RGBA8
//   gltf.cpp            extension checks, meshes, the node hierarchy, cameras and lights
// Every function returns errors without the file name; importGltf prefixes it.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "scene/gltf_tinygltf.h"
#include "scene/model.h"

namespace prism::scene::gltf {

struct Loaded {
    tinygltf::Model model;
    // Encoded bytes of each image given by URI (data or file), by glTF image index; images stored in a
    // bufferView are empty here and read from the view (after its bounds are checked).
    std::vector<std::vector<uint8_t>> encoded;
    std::vector<std::filesystem::path> files;  // the external files read (buffers, images)
    // The external files that could not be read, with why ("empty file", "Permission denied"): an image's is
    // said when it is decoded (tinygltf only skips it).
    std::vector<std::pair<std::string, std::string>> readErrors;
};

// The extensions this importer implements beyond the core spec (gltf.cpp).
bool isSupportedExtension(const std::string& name);

// Parses the file. Errors are one line without the file name ("missing buffer file 'x.bin'").
Result<Loaded> load(const std::filesystem::path& path);

// Fills model.samplers, textures, materials and images (undecoded: name only, in first-use order) from
// `loaded`. imageSources[i] is the glTF image behind model.images[i]. Warnings count into `notes`.
struct MaterialNotes {
    size_t unsupportedTextureSources = 0;  // textures with only a KHR_texture_basisu / EXT_texture_webp source
    size_t unsupportedTexCoords = 0;       // texture infos using TEXCOORD_2 or above
    size_t unknownAlphaModes = 0;
};
Status convertMaterials(const tinygltf::Model& gltf, Model& model, std::vector<int>& imageSources,
                        MaterialNotes& notes);

// A number outside the range the glTF schema (or an extension's) gives it is an error, as glTF-Validator has it:
// rendering it would give negative or infinite radiance (1e39 is a valid JSON number, and Inf as a float).
// "WHAT V: expected LO..HI", or "expected a number >= LO" when hi is kAnyFloat. Materials and lights use it.
inline constexpr double kAnyFloat = 3.4028234663852886e38;  // FLT_MAX
Status factorInRange(double v, double lo, double hi, const std::string& what);
Status factorsInRange(std::span<const double> v, double lo, double hi, const char* what);  // WHAT[i] each

// Decodes model.images[i] from glTF image imageSources[i] to RGBA8, in parallel over images.
Status decodeImages(const Loaded& loaded, const std::vector<int>& imageSources, Model& model);

}  // namespace prism::scene::gltf
