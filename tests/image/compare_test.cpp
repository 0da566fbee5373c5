// compareImages and diffImage: identical images, PSNR values worked out by hand, mismatches, the difference image.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "image/compare.h"

namespace prism::image {
namespace {

Image pattern(uint32_t w, uint32_t h, uint32_t c) {
    Image img(w, h, c);
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float(i % 7) / 8.0f;
    return img;
}

TEST(Compare, IdenticalImagesHaveInfinitePsnr) {
    const Image a = pattern(5, 3, 4);
    auto d = compareImages(a, a);
    ASSERT_TRUE(d) << d.error();
    EXPECT_TRUE(d->identical());
    EXPECT_TRUE(std::isinf(d->psnr));
    EXPECT_GT(d->psnr, 0.0);
    EXPECT_EQ(d->maxAbs, 0.0);
    EXPECT_EQ(d->meanAbs, 0.0);
    EXPECT_EQ(d->differingPixels, 0u);

    auto empty = compareImages(Image(), Image());
    ASSERT_TRUE(empty) << empty.error();
    EXPECT_TRUE(empty->identical());
    EXPECT_TRUE(std::isinf(empty->psnr));
}

// One sample off by d among N samples: MSE = (255 d)^2 / N, so PSNR = 10 log10(255^2 / MSE) = 10 log10(N / d^2).
TEST(Compare, SingleSampleChangeGivesTheHandComputedPsnr) {
    // 2x2 RGBA (N = 16), G of pixel (1, 0) off by 0.25: 10 log10(16 / 0.0625) = 10 log10(256) = 24.0824 dB.
    Image a(2, 2, 4, 0.5f), b = a;
    b.at(1, 0, 1) = 0.75f;
    auto d = compareImages(a, b);
    ASSERT_TRUE(d) << d.error();
    EXPECT_FALSE(d->identical());
    EXPECT_NEAR(d->psnr, 24.082399653118497, 1e-12);
    EXPECT_EQ(d->maxAbs, 0.25);
    EXPECT_EQ(d->meanAbs, 0.25 / 16);
    EXPECT_EQ(d->differingPixels, 1u);

    // 5x5 grey (N = 25), one pixel off by 0.5: 10 log10(25 / 0.25) = 20 dB exactly; symmetric in a and b.
    Image g(5, 5, 1, 0.25f), h = g;
    h.at(3, 4) = 0.75f;
    auto e = compareImages(h, g);
    ASSERT_TRUE(e) << e.error();
    EXPECT_NEAR(e->psnr, 20.0, 1e-12);
    EXPECT_EQ(e->maxAbs, 0.5);
    EXPECT_EQ(e->differingPixels, 1u);

    // Alpha counts like any channel.
    Image alpha = a;
    alpha.at(0, 1, 3) = 0.25f;
    auto f = compareImages(a, alpha);
    ASSERT_TRUE(f) << f.error();
    EXPECT_NEAR(f->psnr, 24.082399653118497, 1e-12);
}

TEST(Compare, OneCodeValueIn320x180Rgba) {
    // The golden tests' images: one 8-bit code off in 320x180x4 samples.
    Image a(320, 180, 4, 100.0f / 255.0f), b = a;
    b.at(17, 33, 0) = 101.0f / 255.0f;
    auto d = compareImages(a, b);
    ASSERT_TRUE(d) << d.error();
    EXPECT_NEAR(d->psnr, 10.0 * std::log10(320.0 * 180.0 * 4.0 * 255.0 * 255.0), 1e-3);  // 101.76 dB
    EXPECT_NEAR(d->maxAbs, 1.0 / 255.0, 1e-7);
    EXPECT_EQ(d->differingPixels, 1u);
}

TEST(Compare, SeveralPixelsAndChannels) {
    Image a(4, 1, 3), b = a;
    b.at(0, 0, 0) = 0.5f, b.at(0, 0, 2) = 0.5f;  // one pixel, two samples
    b.at(2, 0, 1) = 1.0f;                        // another pixel
    auto d = compareImages(a, b);
    ASSERT_TRUE(d) << d.error();
    EXPECT_EQ(d->differingPixels, 2u);
    EXPECT_EQ(d->maxAbs, 1.0);
    EXPECT_DOUBLE_EQ(d->meanAbs, 2.0 / 12);
    // MSE = 255^2 (0.25 + 0.25 + 1) / 12 = 255^2 / 8.
    EXPECT_NEAR(d->psnr, 10.0 * std::log10(8.0), 1e-12);
}

TEST(Compare, NonFiniteSamplesDifferInfinitely) {
    Image a(2, 1, 1), b = a;
    b.pixels[1] = std::numeric_limits<float>::quiet_NaN();
    auto d = compareImages(a, b);
    ASSERT_TRUE(d) << d.error();
    EXPECT_EQ(d->differingPixels, 1u);
    EXPECT_TRUE(std::isinf(d->maxAbs));
    EXPECT_TRUE(std::isinf(d->psnr));
    EXPECT_LT(d->psnr, 0.0);
}

// The definition the golden-image tests used before they called compareImages, kept bit for bit.
TEST(Compare, PsnrIsTheGoldenTestsDefinition) {
    Image a(31, 17, 4), b = a;
    uint32_t state = 12345;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        state = state * 1664525u + 1013904223u;
        a.pixels[i] = float(state >> 24) / 255.0f;
        b.pixels[i] = (state & 0x300) ? a.pixels[i] : float((state >> 12) & 0xff) / 255.0f;
    }
    double se = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const double d = (double(a.pixels[i]) - double(b.pixels[i])) * 255.0;
        se += d * d;
    }
    const double expected = 10.0 * std::log10(255.0 * 255.0 / (se / double(a.pixels.size())));
    auto d = compareImages(a, b);
    ASSERT_TRUE(d) << d.error();
    EXPECT_EQ(d->psnr, expected);
    EXPECT_GT(d->differingPixels, 0u);
}

TEST(Compare, MismatchesAreErrors) {
    auto size = compareImages(Image(320, 180, 4), Image(256, 144, 4));
    ASSERT_FALSE(size);
    EXPECT_EQ(size.error(), "size 320x180 vs 256x144");
    auto channels = compareImages(Image(2, 2, 3), Image(2, 2, 4));
    ASSERT_FALSE(channels);
    EXPECT_EQ(channels.error(), "3 vs 4 channels");
}

TEST(DiffImage, AmplifiedAbsoluteDifferenceWithOpaqueAlpha) {
    Image a(2, 1, 4, 0.5f), b = a;
    b.at(0, 0, 0) = 0.25f;    // 0.25 x 8 = 2 -> clamped to 1
    b.at(0, 0, 1) = 0.5625f;  // 0.0625 x 8 = 0.5
    b.at(1, 0, 3) = 0.0f;     // alpha differences are not shown
    const Image d = diffImage(a, b);
    ASSERT_EQ(d.width, 2u);
    ASSERT_EQ(d.height, 1u);
    ASSERT_EQ(d.channels, 4u);
    EXPECT_EQ(d.pixels, (std::vector<float>{1.0f, 0.5f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f}));
    // The gain is a parameter; the difference is symmetric.
    EXPECT_EQ(diffImage(b, a, 2.0f).pixels, (std::vector<float>{0.5f, 0.125f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f}));
}

TEST(DiffImage, GreyAndRgbBecomeRgba) {
    Image g(1, 1, 2, 0.5f), h = g;
    h.pixels = {0.625f, 0.0f};
    EXPECT_EQ(diffImage(g, h).pixels, (std::vector<float>{1.0f, 1.0f, 1.0f, 1.0f}));
    Image rgb(1, 1, 3, 0.0f), rgb2 = rgb;
    rgb2.pixels = {0.0f, 0.03125f, 0.0625f};
    EXPECT_EQ(diffImage(rgb, rgb2).pixels, (std::vector<float>{0.0f, 0.25f, 0.5f, 1.0f}));
}

TEST(DiffImage, MismatchGivesAnEmptyImage) {
    EXPECT_TRUE(diffImage(Image(2, 2, 4), Image(2, 3, 4)).empty());
    EXPECT_TRUE(diffImage(Image(2, 2, 3), Image(2, 2, 4)).empty());
}

}  // namespace
}  // namespace prism::image
