// Internals of the sheen bake (BakeSettings::sheen, KHR_materials_sheen): how each sheen mip is made, and the
// sheen LUT's quadrature nodes. The passes themselves are recorded by bake.cpp with the other IBL passes.
#pragma once
#include <cstdint>
#include <vector>

#include "shared/glsl_cpp.h"

namespace prism::ibl::sheen {

// Every sheen mip is a brute-force Charlie convolution of a small radiance level (exact up to its resolution,
// deterministic), computed at a face size of at most kComputeSize; a larger mip (the sharp end of a big chain)
// is the seamless bilinear upsampling of a rest level (the environment without its bright texels, at
// kRestSize) plus a bright level (the bright texels alone, at kBrightSize). Why that is enough: the Charlie lobe
// is never narrow. At the smallest alpha (0.07) it is a ring 60-90 degrees from n, ~20 degrees wide (half
// maximum), and LD varies on that scale: a 32x32-face texel (<= 2.8 degrees) is <= 1/7 of it. Measured against
// the brute-force reference (tests/ibl/sheen_test.cpp): <= 0.71% luminance RMS on the Blender HDRIs.
inline constexpr uint32_t kComputeSize = 32;
// The rest level of an upsampled mip (the environment without its bright texels, which is smoother).
inline constexpr uint32_t kRestSize = 32;  // = kComputeSize: 16 measured 1.4% RMS on studio.exr (32: 0.7%)
// An upsampled mip's bright texels (suns, lamps: see shared/ibl.h) are summed exactly on a finer level of this
// face size (at most the chain's size), and both levels are upsampled: a lamp's LD is the lobe's own profile,
// which ramps from its peak to 0 within ~7 degrees at 90 degrees from n, too sharp for 2.8-degree texels (1.7%
// RMS error on studio.exr's lamps at 32; 0.67% at 64, 0.56% at full resolution for 6x the cost).
inline constexpr uint32_t kBrightSize = 64;
// Source level: the smallest face size >= kMinSourceSize whose texels are at most 1/kTexelsPerLobe of the
// lobe's half-maximum width, at most kMaxSourceSize.
inline constexpr uint32_t kMinSourceSize = 16;
inline constexpr uint32_t kMaxSourceSize = 32;
inline constexpr double kTexelsPerLobe = 4.0;

struct MipPlan {
    float roughness = 0;       // sheen roughness of the mip (the specular chain's mapping)
    float alpha = 0;           // max(roughness^2, kSheenMinAlpha)
    uint32_t computeSize = 0;  // face size the convolution runs at (= the mip's size when not upsampled)
    uint32_t sourceSize = 0;   // face size of the radiance level summed over
    int computeLevel = -1;     // index of its compute level (upsampled mips), -1: convolved straight into the mip
};

// Plans for a chain of `mips` mips of face size `size` (mip m has size >> m). Upsampled mips with the same
// alpha share one compute level (a 256 chain's mips 0 and 1 both clamp to alpha 0.07).
std::vector<MipPlan> planMips(uint32_t size, uint32_t mips, uint32_t* computeLevels);

// Integral over the sphere of the passes' kernel K(c) = c ((1 - c)/2)^k for c = n.l > 0 (D(h)(n.l) without D's
// constant, v = n): 2 pi int_0^1 c ((1-c)/2)^k dc = 4 pi 2^-(k+1) / ((k+1)(k+2)).
double kernelIntegral(double k);

// Half-maximum width, in radians, of the Charlie lobe's weight D(h) (n.l) sin(theta_l) over theta_l (v = n).
double lobeWidth(double alpha);

// PRISM_SHEEN_LUT_THETA Gauss-Legendre theta nodes (cos, sin, weight, 0) then PRISM_SHEEN_LUT_PHI phi nodes
// (cos, sin, 0, 0), as shaders/ibl/sheen_lut.comp reads them.
std::vector<gpu::vec4> lutNodes();

}  // namespace prism::ibl::sheen
