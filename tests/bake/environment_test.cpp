// prism-bake's input loader: the KTX2 cube -> equirect resampling against the Vulkan face table, and the
// shape rules (too small refused, non-2:1 accepted with a warning, LDR refused).
#include <gtest/gtest.h>

#include <cmath>

#include "environment.h"
#include "scratch.h"

namespace prism::bake {
namespace {

using prism::test::scratchDir;

// A cube whose face f is the constant f + 1, except that +X holds its column index s (to check orientation).
image::Ktx2Texture testCube(uint32_t n) {
    std::vector<image::Image> faces;
    for (uint32_t f = 0; f < 6; ++f) {
        image::Image img(n, n, 4, float(f + 1));
        if (f == 0)
            for (uint32_t y = 0; y < n; ++y)
                for (uint32_t x = 0; x < n; ++x) img.at(x, y, 0) = float(x), img.at(x, y, 1) = float(y);
        faces.push_back(img);
    }
    auto t = image::buildTexture(VK_FORMAT_R32G32B32A32_SFLOAT, 0, 6, {faces}, "cube");
    EXPECT_TRUE(t) << t.error();
    return *t;
}

TEST(CubeToEquirect, FacesLandWhereTheConventionsPutThem) {
    const uint32_t n = 8;
    const image::Image e = cubeToEquirect(testCube(n));
    ASSERT_EQ(e.width, 32u);
    ASSERT_EQ(e.height, 16u);
    ASSERT_EQ(e.channels, 3u);
    // Row 0 is +Y (v = 0 is straight up), the last row -Y; u = 0.75 is +Z, u = 0.25 is -Z, u = 0 is -X.
    EXPECT_FLOAT_EQ(e.at(5, 0, 2), 3.0f);
    EXPECT_FLOAT_EQ(e.at(5, 15, 2), 4.0f);
    EXPECT_FLOAT_EQ(e.at(24, 8, 2), 5.0f);
    EXPECT_FLOAT_EQ(e.at(8, 8, 2), 6.0f);
    EXPECT_FLOAT_EQ(e.at(0, 8, 2), 2.0f);
    EXPECT_FLOAT_EQ(e.at(31, 8, 2), 2.0f);
    // u = 0.5 is +X; there s grows towards -z (u < 0.5) and t grows downwards (-y).
    EXPECT_FLOAT_EQ(e.at(16, 8, 2), 1.0f);
    EXPECT_GT(e.at(15, 8, 0), e.at(16, 8, 0));
    EXPECT_NEAR(e.at(15, 8, 0) + e.at(16, 8, 0), float(n - 1), 1e-4f);  // symmetric about the face centre
    EXPECT_GT(e.at(16, 9, 1), e.at(16, 6, 1));
    // Bilinear: pixel (16, 8) looks along phi = pi/32, theta = 8.5 pi/16; on +X, s = (1 - z/x) / 2 and
    // t = (1 - y/x) / 2, and the face holds its texel coordinates (x + 0.5 = s n).
    const double pi = 3.14159265358979323846, phi = pi / 32, theta = 8.5 * pi / 16;
    const double x = std::sin(theta) * std::cos(phi), y = std::cos(theta), z = std::sin(theta) * std::sin(phi);
    EXPECT_NEAR(e.at(16, 8, 0), 0.5 * (1 - z / x) * n - 0.5, 1e-4);
    EXPECT_NEAR(e.at(16, 8, 1), 0.5 * (1 - y / x) * n - 0.5, 1e-4);
}

TEST(LoadEnvironment, CubeIsResampledAndHashed) {
    const fs::path dir = scratchDir("cube");
    ASSERT_TRUE(image::writeKtx2(dir / "c.ktx2", testCube(4)));
    auto env = loadEnvironment((dir / "c.ktx2").string());
    ASSERT_TRUE(env) << env.error();
    EXPECT_EQ(env->kind, "cube");
    EXPECT_EQ(env->width, 4u);
    EXPECT_EQ(env->equirect.width, 16u);
    EXPECT_EQ(env->equirect.height, 8u);
    EXPECT_EQ(env->hash.size(), 16u);
    EXPECT_TRUE(env->warnings.empty());
}

// A 2-D KTX2 texture is no environment (a bake's brdf_lut.ktx2 had been baked as a stretched sky), nor an array.
TEST(LoadEnvironment, TwoDimensionalKtx2IsRefused) {
    const fs::path dir = scratchDir("ktx2-2d");
    auto flat = image::buildTexture(VK_FORMAT_R16G16_SFLOAT, 0, 1, {{image::Image(16, 8, 2, 0.5f)}}, "flat");
    ASSERT_TRUE(flat) << flat.error();
    ASSERT_TRUE(image::writeKtx2(dir / "lut.ktx2", *flat));
    auto env = loadEnvironment((dir / "lut.ktx2").string());
    ASSERT_FALSE(env) << "a 2-D KTX2 texture was taken as an environment";
    EXPECT_EQ(env.error(), (dir / "lut.ktx2").string() +
                               ": is a 2-D KTX2 texture (16x8 R16G16_SFLOAT), not a cube map (give an .hdr or .exr "
                               "equirect or a KTX2 cube)");

    auto array = image::buildTexture(VK_FORMAT_R32G32B32A32_SFLOAT, 2, 1,
                                     {{image::Image(16, 8, 4, 1.0f), image::Image(16, 8, 4, 1.0f)}}, "array");
    ASSERT_TRUE(array) << array.error();
    ASSERT_TRUE(image::writeKtx2(dir / "array.ktx2", *array));
    auto arrayEnv = loadEnvironment((dir / "array.ktx2").string());
    ASSERT_FALSE(arrayEnv);
    EXPECT_NE(arrayEnv.error().find("array.ktx2: is a KTX2 array texture (2 layers), not a cube map"), std::string::npos)
        << arrayEnv.error();
}

TEST(LoadEnvironment, ShapeRules) {
    const fs::path dir = scratchDir("shapes");
    ASSERT_TRUE(image::writeHdr(dir / "tiny.hdr", image::Image(1, 1, 3, 1.0f)));
    ASSERT_TRUE(image::writeHdr(dir / "narrow.hdr", image::Image(7, 4, 3, 1.0f)));
    ASSERT_TRUE(image::writeHdr(dir / "square.hdr", image::Image(16, 16, 3, 1.0f)));
    ASSERT_TRUE(image::writeHdr(dir / "good.hdr", image::Image(16, 8, 3, 1.0f)));
    ASSERT_TRUE(image::writePng(dir / "ldr.png", image::Image(16, 8, 3, 0.5f)));

    auto tiny = loadEnvironment((dir / "tiny.hdr").string());
    ASSERT_FALSE(tiny);
    EXPECT_EQ(tiny.error(), (dir / "tiny.hdr").string() + ": 1x1 is too small for an environment (at least 8x4)");
    EXPECT_FALSE(loadEnvironment((dir / "narrow.hdr").string()));

    auto square = loadEnvironment((dir / "square.hdr").string());
    ASSERT_TRUE(square) << square.error();
    ASSERT_EQ(square->warnings.size(), 1u);
    EXPECT_NE(square->warnings[0].find("16x16 is not a 2:1 equirect"), std::string::npos) << square->warnings[0];

    auto good = loadEnvironment((dir / "good.hdr").string());
    ASSERT_TRUE(good) << good.error();
    EXPECT_TRUE(good->warnings.empty());
    EXPECT_EQ(good->kind, "equirect");
    EXPECT_EQ(good->hash, hex64(hash64(*readFile(dir / "good.hdr"))));

    auto ldr = loadEnvironment((dir / "ldr.png").string());
    ASSERT_FALSE(ldr);
    EXPECT_NE(ldr.error().find("PNG is not a high-dynamic-range environment"), std::string::npos) << ldr.error();

    auto missing = loadEnvironment((dir / "missing.exr").string());
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("missing.exr"), std::string::npos);
}

}  // namespace
}  // namespace prism::bake
