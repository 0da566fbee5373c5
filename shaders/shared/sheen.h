// The sheen (KHR_materials_sheen) IBL passes' GPU interface, shared by renderer/ibl (C++) and
// shaders/ibl/sheen_*.comp: push constants and table sizes. Conventions as in shared/ibl.h; the sheen model
// (Charlie distribution, alpha = max(roughness^2, 0.07), the two visibility terms) is in lib/sheen.glsl.
#ifndef PRISM_SHARED_SHEEN_H
#define PRISM_SHARED_SHEEN_H

#include "shared/glsl_cpp.h"

// Sheen LUT quadrature: Gauss-Legendre nodes in theta_l (0 .. pi/2) times midpoint nodes in phi_l (0 .. pi,
// the integrand is even in phi). One UBO of vec4: theta nodes first, then phi nodes.
#define PRISM_SHEEN_LUT_THETA 32
#define PRISM_SHEEN_LUT_PHI 16

PRISM_GPU_BEGIN

// sheen_prefilter.comp: set 0 = {0: image2DArray src (rgba32f radiance level), 1: image2DArray out (rgba32f: a
// sheen mip, or the compute level of an upsampled mip), 2: bright texels}. Brute force over every source texel:
// LD(n) = sum L_j D(h_j) (n.l_j) dOmega_j / sum D(h_j) (n.l_j) dOmega_j with the Charlie D, v = n.
struct SheenPrefilterParams {
    uint size;          // output face size
    uint srcSize;       // source face size
    float exponent;     // 1 / (2 alpha): D is proportional to (sin^2 theta_h)^exponent
    uint brightCount;
    float invLobeIntegral;  // srcSize 0 (a bright level: the bright texels alone): divides by the kernel's integral
    uint pad0, pad1, pad2;
};

// sheen_upsample.comp: set 0 = {0: image2DArray rest level (rgba32f: LD of the environment WITHOUT its bright
// texels), 1: image2DArray out (rgba32f), 2: image2DArray bright level (rgba32f: the bright texels' LD alone)}: a
// mip larger than its compute level is the sum of the bilinear lookups of both levels at each texel centre,
// seamless across face edges (taps beyond an edge are read from the neighbouring face). The bright level is finer
// (kBrightSize): a lamp's LD is the lobe's own profile, whose steep edge at 90 degrees the rest level would blur.
struct SheenUpsampleParams {
    uint size;          // output face size
    uint restSize;      // rest level face size
    uint brightSize;    // bright level face size
    uint pad0;
};

// sheen_lut.comp: set 0 = {0: image2D lut (rgba32f: r = DFG (Ashikhmin V), g = E (Charlie V)), 1: uniform nodes}.
struct SheenLutParams {
    uint size;
    float minAlpha;     // alpha = max(roughness^2, minAlpha)
    uint pad0, pad1;
};

PRISM_GPU_END

#ifdef __cplusplus
static_assert(sizeof(prism::gpu::SheenPrefilterParams) == 32);
static_assert(sizeof(prism::gpu::SheenUpsampleParams) == 16);
static_assert(sizeof(prism::gpu::SheenLutParams) == 16);
#endif

#endif  // PRISM_SHARED_SHEEN_H
