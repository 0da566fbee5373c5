// Image-based lighting on the GPU: the specular and irradiance cubes, the BRDF LUT and the SH9 coefficients of a
// scene::Environment, from whichever source it names:
//   Hdr         an equirect .hdr/.exr, baked by ibl::bake and cached on disk by the file's content hash (plus the
//               bake settings and the manifest version): the first run bakes and writes the cache entry (an
//               ibl::writeBakeOutput directory), later runs only read it. A broken entry is a warning and a re-bake.
//   Ibl         a prism-bake output directory (or its ibl.json)
//   Procedural  the built-in studio environment, baked and cached like an Hdr (keyed by its pixels)
//   Uniform     constant radiance: the cubes are filled with it directly (exact: the white furnace test), the BRDF
//               LUT is the real one (baked once, cached)
// The environment's rotation and intensity are NOT baked in: the shaders apply them, so one cache entry serves
// every rotation and intensity.
#pragma once
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/files.h"
#include "core/result.h"
#include "scene/scene.h"
#include "vk/resources.h"

namespace prism::vk {
class Context;
}

namespace prism::gpu {

struct GpuEnvironment {
    vk::Image specular;    // cube R16G16B16A16_SFLOAT, mip chain (roughness per mip below), SHADER_READ_ONLY_OPTIMAL
    vk::Image irradiance;  // cube R16G16B16A16_SFLOAT, 1 level: E(n)/pi
    vk::Image brdfLut;     // 2D R16G16_SFLOAT: x = n.v, y = roughness; R = A (scale on F0), G = B (bias)
    vk::Sampler cubeSampler;  // trilinear, clamp
    vk::Sampler lutSampler;   // bilinear, clamp
    std::vector<float> roughness;  // per specular mip: lod = roughness * (mips - 1)
    std::array<std::array<float, 3>, 9> sh9{};  // E(n)/pi = sum c_i Y_i(n) (README conventions)
    // The cubes hold radiance / radianceScale, a power of two: 1 unless the environment is brighter than half
    // floats hold (65504), so that an unclipped sun keeps its energy. The frame multiplies it back (sh9 is not
    // divided).
    float radianceScale = 1.0f;
    std::string description;  // for logs: "studio.exr (baked in 812 ms, cached in ~/.cache/prism/ibl/<key>)"
    double loadMs = 0;  // all of loadEnvironment()
    double bakeMs = 0;  // the bake alone (0 when nothing was baked)
    bool fromCache = false;
    fs::path cacheEntry;  // the cache directory used (empty when none)
    uint32_t specularMips() const { return specular ? specular.desc().mipLevels : 0; }
};

struct EnvironmentOptions {
    // Empty: the pipeline cache's directory ($PRISM_CACHE_DIR, $XDG_CACHE_HOME/prism, ~/.cache/prism) + "/ibl".
    fs::path cacheDir;
    bool useCache = true;  // false: always bake, write nothing
    // Bake progress (stage name, fraction done); called from the baking thread.
    std::function<void(const char* stage, float done)> progress;
};

// The cache directory loadEnvironment uses for these options (empty when there is none: no HOME).
fs::path environmentCacheDir(const EnvironmentOptions& options);

Result<GpuEnvironment> loadEnvironment(vk::Context& ctx, const scene::Environment& env,
                                       const EnvironmentOptions& options = {});

}  // namespace prism::gpu
