// prism-bake's input: an environment file read into the equirect that ibl::bake() takes.
//   .hdr / .exr (by content): an equirect. A 2:1 shape is expected; other shapes are ACCEPTED (stretched onto
//     the sphere as if they were 2:1) with a warning, because cropped or odd-sized panoramas are common and the
//     result is still usable; images under 8x4 are refused (too small to hold an environment).
//   .ktx2 cube map (6 faces): resampled on the CPU into a 4N x 2N equirect (N = face size) by bilinear filtering
//     inside each face (clamped at face edges), with the conventions of ibl.json (Vulkan face table, u/v
//     formulas); the bake then turns it back into a cube of N (the default size). A 2-D KTX2 texture (a
//     BRDF LUT, an array) is refused: it is no cube, and an equirect comes as .hdr or .exr.
//   PNG / JPEG are refused: they are display-referred, not radiance.
// NaN/Inf/negative samples are clamped to 0, those above 1e20 to 1e20, and counted (badPixels).
#pragma once
#include <string>
#include <vector>

#include "core/result.h"
#include "image/image.h"
#include "image/ktx2.h"

namespace prism::bake {

inline constexpr uint32_t kMinEquirectWidth = 8, kMinEquirectHeight = 4;
inline constexpr uint32_t kMaxCubeInputSize = 4096;  // 4N must stay within config::kMaxImageSide

struct Environment {
    image::Image equirect;  // RGB or RGBA, linear
    std::string file;       // as given
    std::string hash;       // hex64 of the file's bytes
    std::string kind;       // "equirect" or "cube"
    image::FileFormat format = image::FileFormat::Unknown;
    uint32_t width = 0, height = 0;  // of the source (a cube: its face size twice)
    uint64_t badPixels = 0;
    std::vector<std::string> warnings;  // one line each, naming the file
};

Result<Environment> loadEnvironment(const std::string& path);

// Level 0 of a cube texture as a 4N x 2N equirect (RGB), pixel centres mapped through the conventions above.
image::Image cubeToEquirect(const image::Ktx2Texture& cube);

}  // namespace prism::bake
