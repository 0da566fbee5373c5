// The IBL bake's GPU interface, shared by renderer/ibl (C++) and shaders/ibl/*.comp (GLSL): binding numbers,
// push constants and the per-sample table of the prefilter pass. Conventions (also in the README and ibl.json):
// right-handed, +Y up; equirect u = 0.5 + atan2(d.z, d.x) / 2pi, v = acos(d.y) / pi, v = 0 on the first row;
// cube faces in Vulkan order +X -X +Y -Y +Z -Z with the Vulkan spec's face coordinates.
#ifndef PRISM_SHARED_IBL_H
#define PRISM_SHARED_IBL_H

#include "shared/glsl_cpp.h"

#define PRISM_IBL_GROUP 8             // 8x8 threads per group for per-texel passes
#define PRISM_IBL_MAX_SAMPLES 1024    // prefilter samples per mip (one UBO of vec4: 16 KiB, the guaranteed minimum)
#define PRISM_IBL_CONVOLVE_TILE 64    // source texels staged in shared memory per step of the convolve pass
// Output texels per invocation. On lavapipe a loop's loads and bookkeeping, not its arithmetic, bound these
// passes, so each invocation reuses every load for several texels (measured on the 1k bake: convolve + irradiance
// 80 -> 17 ms, the FIS passes 160 -> 130 ms, the BRDF LUT 44 -> 23 ms). Larger blocks spill registers.
#define PRISM_IBL_CONVOLVE_BLOCK 16   // convolve.comp: consecutive texels (order face, row, column)
#define PRISM_IBL_PREFILTER_BLOCK 8   // prefilter.comp: texels along a row
#define PRISM_IBL_LUT_BLOCK 4         // brdf_lut.comp: texels along a row (n.v)
#define PRISM_IBL_SH_GROUP 64         // threads (and source texels) per group of the SH projection

PRISM_GPU_BEGIN

// Bright texels. The brightest source texels (suns, lamps) are taken out of the environment before it is
// filtered and added back exactly, each as a point of known direction, solid angle and radiance, into every
// integral: a half-degree sun then lands where it is instead of where a coarse texel's centre is, and no
// sample pattern can miss it. Binding BRIGHT of the passes below: buffer { BrightTexel bright[]; }.
struct BrightTexel {
    vec4 direction;  // xyz = unit direction (rotation applied), w = solid angle
    vec4 radiance;   // rgb = radiance (unscaled), w unused
};

// equirect_to_cube.comp: set 0 = {0: image2D equirect (rgba32f; alpha 0 marks a bright texel, left out of the
// radiance), 1: image2DArray radiance (rgba32f), 2: image2DArray specular mip 0 (rgba32f)}. Radiance texels are
// area averages of k x k bilinear samples (so that the pyramid preserves the environment's integrals); specular
// mip 0 is the environment itself: one bilinear lookup at the texel centre direction where a cube texel is no
// larger than a source texel (the default size), else the average of ks x ks lookups over the texel, ks the
// source texels per cube texel rounded up (a sun of one source texel had vanished from mip 0 or come out 6x too
// bright, by where it fell between the centres, at a --size below the map's own). The radiance pyramid is
// float, not half: llvmpipe converts half texels in software, and the FIS pass sampled a float pyramid 18%
// faster (float also holds a sun of 1e5 without the power-of-two scaling a half pyramid needed).
struct EquirectToCubeParams {
    uint size;            // cube face size in texels
    uint subsamples;      // k: k x k samples per texel (source texels per cube texel, rounded up)
    float rotation;       // radians about +Y applied to the lookup direction
    uint specularSubsamples;  // ks: ks x ks lookups per specular mip 0 texel (1: the texel centre)
};

// downsample.comp: set 0 = {0: image2DArray src (level m), 1: image2DArray dst (level m+1)}; 2x2 box filter.
struct DownsampleParams {
    uint dstSize;
    uint pad0, pad1, pad2;
};

// prefilter.comp: set 0 = {0: samplerCube radiance (trilinear, all mips), 1: image2DArray out (rgba32f, one
// level), 2: uniform PrefilterSamples}. Each sample is a direction in the tangent frame of n (= v = r, z along
// n) with w = the radiance LOD chosen by filtered importance sampling. The set is the same for every texel.
// Bindings 3: bright texels, added as sum L_b D(h_b) (n.l_b) dOmega_b / lobeIntegral.
struct PrefilterParams {
    uint size;            // output face size
    uint sampleCount;     // entries of PrefilterSamples used
    uint brightCount;
    float alpha;          // GGX alpha of this mip
    float lobeIntegral;   // integral of D(h) (n.l) dl over the hemisphere for this alpha (n = v)
    uint pad0, pad1, pad2;
};

// convolve.comp: set 0 = {0: image2DArray src (rgba32f, one radiance level), 1: image2DArray out (rgba32f, one
// level)}. Brute force over every source texel: irradiance (alpha < 0) or the normalised GGX lobe.
// Binding 2: bright texels, summed like source texels.
struct ConvolveParams {
    uint size;            // output face size
    uint srcSize;         // source face size
    float alpha;          // GGX alpha = roughness^2, or < 0 for irradiance (E/pi)
    uint brightCount;
    uint pad0, pad1, pad2, pad3;
};

// sh_project.comp: set 0 = {0: image2DArray src, 1: buffer of vec4 partial sums, 9 per group}. One group per
// PRISM_IBL_SH_GROUP source texels; the host adds the partials (a few dozen) and applies the cosine lobe.
// Binding 2: bright texels, projected after the source texels (indices texelCount ...).
struct ShParams {
    uint srcSize;
    uint texelCount;      // 6 * srcSize^2
    uint brightCount;
    uint pad0;
};

// brdf_lut.comp: set 0 = {0: image2D lut (rgba32f: r = A, g = B), 1: uniform { vec4 samples[]; }}. x = n.v at
// texel centres, y = roughness at texel centres. Sample i of the Hammersley set (u, w) = ((i + 0.5) / N,
// radicalInverse2(i)) is stored as (r cos phi, r sin phi, sqrt(1 - (r cos phi)^2), 0) with r = sqrt(u),
// phi = 2 pi w: the parts of visible-normal sampling that do not depend on the texel.
struct BrdfLutParams {
    uint size;
    uint sampleCount;     // samples in this dispatch's table (at most PRISM_IBL_MAX_SAMPLES)
    uint totalCount;      // N: the whole set; more than one table is dispatched in turn, each adding its share
    uint first;           // 0 for the first table (the LUT is then written, not added to)
};

PRISM_GPU_END

#ifdef __cplusplus
static_assert(sizeof(prism::gpu::EquirectToCubeParams) == 16);
static_assert(sizeof(prism::gpu::PrefilterParams) == 32);
static_assert(sizeof(prism::gpu::ConvolveParams) == 32);
static_assert(sizeof(prism::gpu::BrightTexel) == 32);
#endif

#endif  // PRISM_SHARED_IBL_H
