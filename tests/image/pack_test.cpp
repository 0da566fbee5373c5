// The GPU pixel packers against independent references: Imath's half conversion, the EXT_texture_shared_exponent
// formulas written out long-hand in double precision, and "nearest representable value" checks by brute force.
#include <Imath/half.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "image/pack.h"

namespace prism::image {
namespace {

float randomFloat(std::mt19937& rng, float lo, float hi) {
    // Log-uniform magnitude so that every exponent gets exercised.
    std::uniform_real_distribution<double> e(std::log2(lo), std::log2(hi));
    std::uniform_real_distribution<double> sign(0, 1);
    return float(std::exp2(e(rng))) * (sign(rng) < 0.5 ? -1.0f : 1.0f);
}

TEST(Half, EveryHalfRoundTripsBitExactly) {
    for (uint32_t h = 0; h < 0x10000; ++h) {
        const float f = halfToFloat(uint16_t(h));
        ASSERT_EQ(floatToHalf(f), h) << std::hex << h;
        Imath::half reference;
        reference.setBits(uint16_t(h));
        const float expected = float(reference);
        if (!std::isnan(f)) {
            ASSERT_EQ(std::bit_cast<uint32_t>(f), std::bit_cast<uint32_t>(expected)) << h;
        } else {
            ASSERT_TRUE(std::isnan(expected)) << h;
        }
    }
}

TEST(Half, MatchesImathRoundToNearestEven) {
    std::mt19937 rng(1234);
    for (int i = 0; i < 2'000'000; ++i) {
        float f = randomFloat(rng, 1e-9f, 1e6f);
        if (i % 4 == 0) {  // exact ties: a half plus half a unit of its last place
            const uint16_t h = uint16_t(rng() & 0x7bff);
            const uint32_t bits = std::bit_cast<uint32_t>(halfToFloat(h)) | (h >= 0x400 ? 0x1000u : 0u);
            f = std::bit_cast<float>(bits);
        }
        Imath::half reference(f);
        ASSERT_EQ(floatToHalf(f), reference.bits()) << f;
    }
}

// The bulk converter against floatToHalf after clamping: every third pattern of bits 30..8, both signs, each
// with low bits 0x00, 0x80 and 0xff (every exponent, the subnormal boundary, the saturation edge), plus for
// every exponent the ties (0x1000 is half a unit in the last place of a normal half), ties +- 1 ulp and the
// ends of the mantissa, and a few named values.
TEST(Half, BulkSaturatedConversionMatchesFloatToHalfBitForBit) {
    std::vector<float> in;
    auto add = [&](uint32_t bits) { in.push_back(std::bit_cast<float>(bits)); };
    for (uint32_t sign : {0u, 0x80000000u})
        for (uint32_t top = 0; top < 0x800000; top += 3) {  // bits 30..8
            const uint32_t base = sign | (top << 8);
            add(base);
            add(base | 0xffu);
            add(base | 0x80u);
        }
    for (uint32_t e = 0; e < 256; ++e)
        for (uint32_t m : {0x0u, 0x1u, 0xfffu, 0x1000u, 0x1001u, 0x2000u, 0x3000u, 0x7fe000u, 0x7ff000u, 0x7fffffu})
            for (uint32_t sign : {0u, 0x80000000u}) add(sign | (e << 23) | m);
    for (float f : {65504.0f, 65519.0f, 65520.0f, 1e9f, std::numeric_limits<float>::infinity(),
                    std::numeric_limits<float>::denorm_min(), 5.9604645e-8f, 2.9802322e-8f, 2.9802326e-8f,
                    6.1035156e-5f, 6.1035152e-5f})
        in.push_back(f), in.push_back(-f);
    std::vector<uint16_t> out(in.size());
    floatsToHalvesSaturated(in.data(), in.size(), out.data());
    for (size_t i = 0; i < in.size(); ++i) {
        const float f = in[i];
        const uint16_t expected = floatToHalf(std::isnan(f) ? f : std::clamp(f, -65504.0f, 65504.0f));
        ASSERT_EQ(out[i], expected) << std::hex << std::bit_cast<uint32_t>(f);
    }
    // Unaligned destination.
    std::vector<unsigned char> bytes(7);
    const float three[3] = {1.0f, -2.0f, 1e6f};
    floatsToHalvesSaturated(three, 3, bytes.data() + 1);
    uint16_t h[3];
    std::memcpy(h, bytes.data() + 1, 6);
    EXPECT_EQ(h[0], 0x3c00);
    EXPECT_EQ(h[1], 0xc000);
    EXPECT_EQ(h[2], 0x7bff);
}

TEST(Half, NearestAndSpecialValues) {
    std::mt19937 rng(99);
    for (int i = 0; i < 200'000; ++i) {
        const float f = std::abs(randomFloat(rng, 1e-8f, 65000.0f));
        const uint16_t q = floatToHalf(f);
        const double err = std::abs(double(halfToFloat(q)) - f);
        for (int d : {-1, 1}) {
            const int n = int(q) + d;
            if (n < 0 || n > 0x7bff) continue;
            const double other = std::abs(double(halfToFloat(uint16_t(n))) - f);
            ASSERT_LE(err, other) << f;
            if (err == other) {
                ASSERT_EQ(q & 1, 0) << "tie must go to even: " << f;
            }
        }
    }
    EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
    EXPECT_EQ(floatToHalf(-2.0f), 0xc000);
    EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
    EXPECT_EQ(floatToHalf(65519.0f), 0x7bff);
    EXPECT_EQ(floatToHalf(65520.0f), 0x7c00);  // tie between 65504 (odd) and 2^16 -> Inf
    EXPECT_EQ(floatToHalf(std::numeric_limits<float>::infinity()), 0x7c00);
    EXPECT_EQ(floatToHalf(-std::numeric_limits<float>::infinity()), 0xfc00);
    EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -24)), 0x0001);        // smallest denormal
    EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -25)), 0x0000);        // tie to even (0)
    EXPECT_EQ(floatToHalf(std::ldexp(1.5f, -25)), 0x0001);
    EXPECT_EQ(floatToHalf(std::ldexp(3.0f, -25)), 0x0002);        // 1.5 units: tie to even (2)
    EXPECT_EQ(floatToHalf(std::ldexp(1023.5f, -24)), 0x0400);     // rounds up into the smallest normal
    EXPECT_EQ(floatToHalf(std::numeric_limits<float>::denorm_min()), 0x0000);
    EXPECT_EQ(floatToHalf(-0.0f), 0x8000);
    const uint16_t nan = floatToHalf(std::numeric_limits<float>::quiet_NaN());
    EXPECT_EQ(nan & 0x7c00, 0x7c00);
    EXPECT_NE(nan & 0x3ff, 0);
}

// EXT_texture_shared_exponent, section "RGB9E5", written out in double with pow/log2 as the spec states it.
uint32_t referenceRgb9e5(float r, float g, float b) {
    const int N = 9, B = 15, Emax = 31;
    const double sharedexpMax = (std::pow(2.0, N) - 1) / std::pow(2.0, N) * std::pow(2.0, Emax - B);
    auto clampc = [&](double x) { return std::isnan(x) ? 0.0 : std::max(0.0, std::min(sharedexpMax, x)); };
    const double rc = clampc(r), gc = clampc(g), bc = clampc(b);
    const double maxrgb = std::max({rc, gc, bc});
    const double expSharedP = std::max(double(-B - 1), std::floor(std::log2(maxrgb))) + 1 + B;
    const double maxs = std::floor(maxrgb / std::pow(2.0, expSharedP - B - N) + 0.5);
    const double expShared = maxs == std::pow(2.0, N) ? expSharedP + 1 : expSharedP;
    auto m = [&](double c) { return uint32_t(std::floor(c / std::pow(2.0, expShared - B - N) + 0.5)); };
    return m(rc) | m(gc) << 9 | m(bc) << 18 | uint32_t(expShared) << 27;
}

TEST(Rgb9e5, MatchesTheSpecFormulas) {
    std::mt19937 rng(7);
    for (int i = 0; i < 300'000; ++i) {
        float c[3];
        for (float& v : c) v = randomFloat(rng, 1e-7f, 1e5f);
        if (i % 5 == 0) c[1] = c[0] * 0.999f;  // channels close together
        ASSERT_EQ(packRgb9e5(c[0], c[1], c[2]), referenceRgb9e5(c[0], c[1], c[2])) << c[0] << " " << c[1] << " " << c[2];
    }
}

TEST(Rgb9e5, UnpackIsWithinHalfAUnitOfTheSharedScale) {
    std::mt19937 rng(8);
    for (int i = 0; i < 300'000; ++i) {
        float c[3];
        for (float& v : c) v = std::abs(randomFloat(rng, 1e-4f, 6e4f));
        const uint32_t p = packRgb9e5(c[0], c[1], c[2]);
        const auto u = unpackRgb9e5(p);
        const double unit = std::ldexp(1.0, int(p >> 27) - 24);
        for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(double(u[k]) - c[k]), 0.5 * unit + 1e-12) << c[k];
        // Relative precision of the largest channel: 9 bits.
        const float maxc = std::max({c[0], c[1], c[2]});
        const float maxu = std::max({u[0], u[1], u[2]});
        ASSERT_LE(std::abs(maxu - maxc), maxc * (1.0f / 256.0f)) << maxc;
    }
}

TEST(Rgb9e5, KnownValuesAndClamping) {
    EXPECT_EQ(packRgb9e5(1.0f, 1.0f, 1.0f), 0x84020100u);  // exponent 16, mantissas 256
    EXPECT_EQ(packRgb9e5(0.0f, 0.0f, 0.0f), 0u);
    EXPECT_EQ(packRgb9e5(-5.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f), 0u);
    EXPECT_EQ(packRgb9e5(1e9f, std::numeric_limits<float>::infinity(), 1e20f), 0xffffffffu);  // 65408 each
    const auto u = unpackRgb9e5(0xffffffffu);
    EXPECT_EQ(u[0], kRgb9e5Max);
    const auto one = unpackRgb9e5(packRgb9e5(1.0f, 0.5f, 0.25f));
    EXPECT_EQ(one[0], 1.0f);
    EXPECT_EQ(one[1], 0.5f);
    EXPECT_EQ(one[2], 0.25f);
}

TEST(B10G11R11, EveryFiniteValueRoundTrips) {
    for (uint32_t v = 0; v < (31u << 6); ++v) ASSERT_EQ(floatToUf11(uf11ToFloat(v)), v) << v;
    for (uint32_t v = 0; v < (31u << 5); ++v) ASSERT_EQ(floatToUf10(uf10ToFloat(v)), v) << v;
    EXPECT_EQ(uf11ToFloat((30u << 6) | 63), kUf11Max);
    EXPECT_EQ(uf10ToFloat((30u << 5) | 31), kUf10Max);
    EXPECT_TRUE(std::isinf(uf11ToFloat(31u << 6)));
}

TEST(B10G11R11, RoundsToNearestEven) {
    std::mt19937 rng(11);
    for (int i = 0; i < 300'000; ++i) {
        const float f = std::abs(randomFloat(rng, 1e-8f, 64000.0f));
        for (uint32_t mant : {6u, 5u}) {
            const uint32_t q = mant == 6 ? floatToUf11(f) : floatToUf10(f);
            auto decode = [&](uint32_t v) { return double(mant == 6 ? uf11ToFloat(v) : uf10ToFloat(v)); };
            const double err = std::abs(decode(q) - f);
            for (int d : {-1, 1}) {
                const int n = int(q) + d;
                if (n < 0 || n >= int(31u << mant)) continue;
                const double other = std::abs(decode(uint32_t(n)) - f);
                ASSERT_LE(err, other) << f;
                if (err == other) {
                    ASSERT_EQ(q & 1, 0u) << f;
                }
            }
            ASSERT_LE(err, f * std::ldexp(1.0, -int(mant) - 1) + std::ldexp(1.0, -15 - int(mant))) << f;
        }
    }
}

TEST(B10G11R11, LayoutAndClamping) {
    EXPECT_EQ(packB10G11R11(1.0f, 0.0f, 0.0f), 15u << 6);
    EXPECT_EQ(packB10G11R11(0.0f, 1.0f, 0.0f), (15u << 6) << 11);
    EXPECT_EQ(packB10G11R11(0.0f, 0.0f, 1.0f), (15u << 5) << 22);
    EXPECT_EQ(packB10G11R11(-1.0f, std::numeric_limits<float>::quiet_NaN(), -0.0f), 0u);
    const uint32_t big = packB10G11R11(std::numeric_limits<float>::infinity(), 1e30f, 70000.0f);
    const auto u = unpackB10G11R11(big);
    EXPECT_EQ(u[0], kUf11Max);
    EXPECT_EQ(u[1], kUf11Max);
    EXPECT_EQ(u[2], kUf10Max);
    const auto v = unpackB10G11R11(packB10G11R11(0.25f, 3.0f, 100.0f));
    EXPECT_EQ(v[0], 0.25f);
    EXPECT_EQ(v[1], 3.0f);
    EXPECT_EQ(v[2], 100.0f);
}

}  // namespace
}  // namespace prism::image
