// glTF 2.0 import (.gltf with external/data-URI buffers, .glb) into the CPU scene model (scene/model.h).
// Parsing is tinygltf's; accessor decoding (sparse included), topology, flat normals, tangents (scene/tangents.h),
// the node hierarchy, materials and the supported KHR extensions are ours. Images are decoded with prism_image,
// in parallel. Everything the file gets wrong is a one-line error naming the file; what is merely unsupported
// (points/lines, optional extensions) is one warning each and left out.
#pragma once
#include <filesystem>

#include "core/result.h"
#include "scene/model.h"

namespace prism::scene {

struct GltfOptions {
    bool generateTangents = true;  // primitives with a normal texture but no TANGENT get generated tangents
    bool decodeImages = true;      // false: textures keep their size-0 images (tests, quick inspection)
};

// Reads a .gltf or .glb file into a Model (errors: "FILE: problem").
Result<Model> importGltf(const std::filesystem::path& path, const GltfOptions& options = {});

}  // namespace prism::scene
