#include "image/pack.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace prism::image {
namespace {

// Rounds a finite, positive float (given as its bits, below the target's overflow point) to a float with a
// 5-bit exponent of bias 15 and `mantBits` mantissa bits; returns exponent << mantBits | mantissa. Used for
// half (10 bits), uf11 (6) and uf10 (5): they differ only in mantissa width and in what happens on overflow.
uint32_t roundToMiniFloat(uint32_t absBits, uint32_t mantBits) {
    const uint32_t floatExp = absBits >> 23;
    uint32_t value, rem, halfway;
    uint32_t shift;
    if (floatExp >= 113) {
        // Normal in the target: rebias the exponent (127 -> 15) and drop low mantissa bits.
        shift = 23 - mantBits;
        const uint32_t rebiased = absBits - (112u << 23);
        value = rebiased >> shift;
        rem = rebiased & ((1u << shift) - 1);
    } else {
        // Denormal in the target: count units of 2^(-14 - mantBits). Float denormals are far below that unit.
        if (floatExp == 0) return 0;
        shift = 136 - mantBits - floatExp;
        if (shift >= 25) return 0;  // below half a unit (the 24-bit significand is < 2^(shift-1))
        const uint32_t significand = (absBits & 0x7fffff) | 0x800000;
        value = significand >> shift;
        rem = significand & ((1u << shift) - 1);
    }
    halfway = 1u << (shift - 1);
    // A carry out of the mantissa correctly bumps the exponent (and a denormal becomes the smallest normal).
    if (rem > halfway || (rem == halfway && (value & 1))) ++value;
    return value;
}

uint32_t floatToUnsignedMini(float v, uint32_t mantBits, float maxFinite) {
    if (!(v > 0.0f)) return 0;                                       // negative, zero, NaN
    if (v >= maxFinite) return (30u << mantBits) | ((1u << mantBits) - 1);  // clamp (also +Inf)
    return roundToMiniFloat(std::bit_cast<uint32_t>(v), mantBits);
}

float unsignedMiniToFloat(uint32_t bits, uint32_t mantBits) {
    const uint32_t exp = bits >> mantBits, mant = bits & ((1u << mantBits) - 1);
    const int m = int(mantBits);
    if (exp == 0) return std::ldexp(float(mant), -14 - m);
    if (exp == 31) return mant ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
    return std::ldexp(float(mant | (1u << mantBits)), int(exp) - 15 - m);
}

}  // namespace

uint16_t floatToHalf(float value) {
    const uint32_t bits = std::bit_cast<uint32_t>(value);
    const uint16_t sign = uint16_t((bits >> 16) & 0x8000);
    const uint32_t absBits = bits & 0x7fffffff;
    if (absBits > 0x7f800000) {
        // NaN: keep the top payload bits (so half NaNs round-trip exactly); a payload lost here becomes quiet.
        const uint32_t payload = (absBits >> 13) & 0x3ff;
        return uint16_t(sign | 0x7c00 | (payload ? payload : 0x200));
    }
    // 65520 is halfway between the largest half (65504) and 2^16; ties go to even, which is Inf.
    if (absBits >= 0x477ff000) return uint16_t(sign | 0x7c00);
    return uint16_t(sign | roundToMiniFloat(absBits, 10));
}

void floatsToHalvesSaturated(const float* src, size_t n, void* dst) {
    auto* out = static_cast<unsigned char*>(dst);
    constexpr uint32_t kHalfMax = 0x477fe000;      // 65504.0f
    constexpr uint32_t kHalfMinNormal = 0x38800000;  // 2^-14
    constexpr float kSubnormalShift = 0.5f;        // 2^-1: adding it leaves 2^-24 units in the low mantissa bits
    for (size_t i = 0; i < n; ++i) {
        const uint32_t bits = std::bit_cast<uint32_t>(src[i]);
        uint32_t a = bits & 0x7fffffff;
        if (a > 0x7f800000) {  // NaN: rare, keep floatToHalf's payload rule
            const uint16_t h = floatToHalf(src[i]);
            std::memcpy(out + 2 * i, &h, 2);
            continue;
        }
        a = std::min(a, kHalfMax);
        uint32_t h;
        if (a < kHalfMinNormal) {
            // Subnormal or zero: the float add rounds to nearest even at the half's last place (2^-24).
            h = std::bit_cast<uint32_t>(std::bit_cast<float>(a) + kSubnormalShift) -
                std::bit_cast<uint32_t>(kSubnormalShift);
        } else {
            // Normal: rebias the exponent and round the 13 dropped bits to nearest even.
            h = (a + ((15u - 127u) << 23) + 0xfffu + ((a >> 13) & 1u)) >> 13;
        }
        const uint16_t half = uint16_t(((bits >> 16) & 0x8000u) | h);
        std::memcpy(out + 2 * i, &half, 2);
    }
}

float halfToFloat(uint16_t bits) {
    const float magnitude = unsignedMiniToFloat(bits & 0x7fffu, 10);
    if (std::isnan(magnitude)) {
        // Keep sign and payload so that NaN halves round-trip bit-exactly through floatToHalf.
        const uint32_t f = (uint32_t(bits & 0x8000) << 16) | 0x7f800000 | (uint32_t(bits & 0x3ff) << 13);
        return std::bit_cast<float>(f);
    }
    return (bits & 0x8000) ? -magnitude : magnitude;
}

uint32_t floatToUf11(float value) { return floatToUnsignedMini(value, 6, kUf11Max); }
uint32_t floatToUf10(float value) { return floatToUnsignedMini(value, 5, kUf10Max); }
float uf11ToFloat(uint32_t bits) { return unsignedMiniToFloat(bits & 0x7ff, 6); }
float uf10ToFloat(uint32_t bits) { return unsignedMiniToFloat(bits & 0x3ff, 5); }

uint32_t packB10G11R11(float r, float g, float b) {
    return floatToUf11(r) | (floatToUf11(g) << 11) | (floatToUf10(b) << 22);
}

std::array<float, 3> unpackB10G11R11(uint32_t packed) {
    return {uf11ToFloat(packed), uf11ToFloat(packed >> 11), uf10ToFloat(packed >> 22)};
}

uint32_t packRgb9e5(float r, float g, float b) {
    // EXT_texture_shared_exponent, with N = 9 mantissa bits, B = 15 exponent bias, Emax = 31.
    constexpr int kN = 9, kB = 15;
    auto clampChannel = [](float v) { return v > 0.0f ? std::min(v, kRgb9e5Max) : 0.0f; };  // NaN -> 0
    const float rc = clampChannel(r), gc = clampChannel(g), bc = clampChannel(b);
    const float maxc = std::max({rc, gc, bc});
    // floor(log2(maxc)) exactly: frexp gives maxc = f * 2^e with f in [0.5, 1).
    int e = 0;
    std::frexp(maxc, &e);
    const int floorLog2 = maxc > 0.0f ? e - 1 : -kB - 1;
    int sharedExp = std::max(-kB - 1, floorLog2) + 1 + kB;
    const double maxMantissa = std::floor(double(maxc) / std::ldexp(1.0, sharedExp - kB - kN) + 0.5);
    if (maxMantissa == double(1 << kN)) ++sharedExp;
    const double scale = std::ldexp(1.0, sharedExp - kB - kN);
    auto mantissa = [&](float v) { return uint32_t(std::floor(double(v) / scale + 0.5)); };
    return mantissa(rc) | (mantissa(gc) << 9) | (mantissa(bc) << 18) | (uint32_t(sharedExp) << 27);
}

std::array<float, 3> unpackRgb9e5(uint32_t packed) {
    const int exp = int(packed >> 27) - 15 - 9;
    return {std::ldexp(float(packed & 0x1ff), exp), std::ldexp(float((packed >> 9) & 0x1ff), exp),
            std::ldexp(float((packed >> 18) & 0x1ff), exp)};
}

}  // namespace prism::image
