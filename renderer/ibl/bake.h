// The IBL bake: an equirect environment in, image-based-lighting data out, every product computed by compute
// passes on the Vulkan device (lavapipe included):
//   specular    GGX-prefiltered radiance cube; mip 0 is the environment itself (roughness 0), mip m has
//               roughness roughness[m] (linear in m up to 1 at the last, smallest mip)
//   irradiance  E(n)/pi as a small cube, and as 9 SH coefficients per channel (cosine lobe and 1/pi included)
//   brdfLut     split-sum A (scale on F0) and B (bias) for the glTF BRDF, x = n.v, y = roughness
//   sheen       (BakeSettings::sheen) Charlie-prefiltered radiance cube for KHR_materials_sheen, the same size
//               and roughness per mip as specular; every mip is a convolution (the Charlie lobe is never a delta)
//   sheenLut    (BakeSettings::sheen) r = DFG (Ashikhmin V: the scale on the sheen cube), g = E (Estevez-Kulla
//               V: the directional albedo for the base layer's albedo scaling), x = n.v, y = sheen roughness
// This module knows nothing of files or scenes: the caller reads the environment and writes the results
// (ibl/manifest.h writes the ibl.json + KTX2 directory that the renderer loads).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/result.h"
#include "image/image.h"
#include "vk/timing.h"

namespace prism::vk {
class Context;
}

namespace prism::ibl {

struct BakeSettings {
    uint32_t specularSize = 0;     // face size of specular mip 0; 0 = equirect width / 4 rounded to a power of 2
    uint32_t irradianceSize = 0;   // 0 = config::kIrradianceSize
    uint32_t lutSize = 0;          // 0 = config::kBrdfLutSize
    uint32_t lutSamples = 0;       // 0 = config::kBrdfLutSamples
    float rotationDegrees = 0;     // environment rotation about +Y
    bool lutOnly = false;          // only the BRDF LUT (no environment needed; with sheen, the sheen LUT too)
    bool sheen = false;            // also the sheen cube and the sheen LUT (KHR_materials_sheen)
    // Progress for a UI: stage name and fraction done in [0, 1]. Called from the baking thread.
    std::function<void(const char* stage, float done)> progress;
};

// A cube with mips as float RGBA: levels[m] holds 6 faces (+X -X +Y -Y +Z -Z) of size(m)^2 texels, row 0 at
// the top of each face, 4 floats per texel.
struct CubeMips {
    uint32_t size = 0;  // face size of level 0
    std::vector<std::vector<float>> levels;
    uint32_t levelSize(uint32_t m) const { return std::max(1u, size >> m); }
    float largestFinite() const;  // over every level and channel (0 when empty)
};

enum class MipMethod { Copy, FilteredImportance, Convolve };
const char* methodName(MipMethod method);  // "environment", "filtered importance sampling", "convolution"

struct BakeResult {
    CubeMips specular;
    std::vector<float> roughness;  // per specular mip
    CubeMips irradiance;           // one level
    std::array<std::array<float, 3>, 9> sh9{};
    uint32_t lutSize = 0;
    std::vector<float> lut;  // lutSize^2 texels of (A, B), row 0 = roughness at the first texel centre
    uint32_t prefilterSamples = 0;  // total samples per texel summed over mips (for the manifest)
    std::vector<uint32_t> samplesPerMip;       // filtered-importance samples (0 for other methods)
    std::vector<MipMethod> methods;           // how each specular mip was made
    std::vector<uint32_t> convolveSourceSize;  // face size of the radiance level a convolved mip sums over
    uint32_t brightTexels = 0;      // texels taken out of the environment and integrated exactly
    // Sheen (BakeSettings::sheen; empty otherwise). sheenAlphas[m] = sheenAlpha(sheenRoughness[m]).
    CubeMips sheen;                            // empty with lutOnly
    std::vector<float> sheenRoughness, sheenAlphas;
    std::vector<uint32_t> sheenComputeSize;    // face size each sheen mip was convolved at (< size: upsampled)
    std::vector<uint32_t> sheenSourceSize;     // face size of the radiance level it summed over
    uint32_t sheenLutSize = 0;
    std::vector<float> sheenLut;  // sheenLutSize^2 texels of (DFG, E), row 0 = roughness at the first texel centre
    std::vector<vk::PassTime> gpuTimes;
};

// Default face size for an equirect of this width (width / 4 rounded to the nearest power of two, clamped).
uint32_t defaultSpecularSize(uint32_t equirectWidth);
// Number of specular mips for a base size: down to config::kSpecularMinSize (fewer if the base is smaller).
uint32_t specularMipCount(uint32_t size);
// Roughness of mip m of a chain of `count` mips: m / (count - 1).
float mipRoughness(uint32_t m, uint32_t count);

// The sheen model (KHR_materials_sheen, Estevez & Kulla 2017): Charlie D with alpha = sheen roughness^2,
// clamped below at kSheenMinAlpha (the Enterprise PBR model's floor: under it the Lambda fit is out of range and
// the directional albedo exceeds 1). The sheen cube and LUT both use it, so that they stay consistent.
inline constexpr float kSheenMinAlpha = 0.07f;
float sheenAlpha(float roughness);  // max(roughness^2, kSheenMinAlpha), roughness clamped to [0, 1]

// Checks sizes (powers of two, within limits) before any GPU work; messages name the setting.
Status validateSettings(const BakeSettings& settings);

// The warning for an equirect of `width` x `height` that is not 2:1 (the bake stretches it), or "" for 2:1; one
// wording for prism-bake and the renderer's on-the-fly bake.
std::string equirectShapeWarning(const std::string& name, uint32_t width, uint32_t height);

// Bakes everything from an equirect image (RGB or RGBA float, linear; bad pixels already clamped).
Result<BakeResult> bake(vk::Context& ctx, const image::Image& equirect, const BakeSettings& settings);

}  // namespace prism::ibl
