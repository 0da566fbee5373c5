// Pixel packers for the GPU formats the IBL baker writes, and their inverses. Pure functions, no state.
//   half        IEEE 754 binary16, round to nearest even, denormals and infinities exact, NaN stays NaN.
//   RGB9E5      VK_FORMAT_E5B9G9R9_UFLOAT_PACK32: three 9-bit mantissas, one shared 5-bit exponent (bias 15), as
//               the EXT_texture_shared_exponent spec encodes it: channels clamped to [0, 65408], NaN -> 0.
//   B10G11R11   VK_FORMAT_B10G11R11_UFLOAT_PACK32: R and G 11-bit (5e6m), B 10-bit (5e5m) unsigned floats, R in
//               the low bits. Round to nearest even; negatives and NaN -> 0; +Inf and too-large values clamp to
//               the largest finite value (an IBL sum must never turn into Inf on the GPU).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

namespace prism::image {

inline constexpr float kHalfMax = 65504.0f;  // the largest finite half
inline constexpr float kHalfMinNormal = 6.103515625e-5f;  // 2^-14, the smallest normal half
uint16_t floatToHalf(float value);
float halfToFloat(uint16_t bits);
// n floats to halves at dst (2 bytes each, host order, no alignment needed), saturating at the largest finite
// half: the bits of floatToHalf(clamp(src[i], -65504, 65504)) (NaN keeps its payload as there), but rounded
// with integer arithmetic and one float add instead of the general mini-float encoder: the bake writes millions.
void floatsToHalvesSaturated(const float* src, size_t n, void* dst);

inline constexpr float kRgb9e5Max = 65408.0f;  // (511/512) * 2^16, the largest RGB9E5 channel value
uint32_t packRgb9e5(float r, float g, float b);
std::array<float, 3> unpackRgb9e5(uint32_t packed);

inline constexpr float kUf11Max = 65024.0f;  // largest finite 11-bit unsigned float (R, G)
inline constexpr float kUf10Max = 64512.0f;  // largest finite 10-bit unsigned float (B)
uint32_t packB10G11R11(float r, float g, float b);
std::array<float, 3> unpackB10G11R11(uint32_t packed);

// The unsigned mini-floats alone (value in the low 11 or 10 bits), for tests and for single-channel use.
uint32_t floatToUf11(float value);
uint32_t floatToUf10(float value);
float uf11ToFloat(uint32_t bits);
float uf10ToFloat(uint32_t bits);

}  // namespace prism::image
