// KTX2: write -> read is identical for every format and shape; the bytes follow the KTX2 layout rules
// (alignment, level order, DFD words) checked here by hand.
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>
#include <random>

#include "image/ktx2.h"
#include "image/pack.h"
#include "test_util.h"

namespace prism::image {
namespace {

using test::scratchFile;

Image randomImage(uint32_t w, uint32_t h, uint32_t c, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(0.0f, 4.0f);
    Image img(w, h, c);
    for (float& v : img.pixels) v = d(rng);
    return img;
}

Ktx2Texture makeTexture(VkFormat format, uint32_t size, uint32_t layers, uint32_t faces, bool fullMips) {
    std::vector<std::vector<Image>> levels;
    uint32_t seed = 1;
    const uint32_t height = faces == 6 ? size : size / 2;
    for (uint32_t l = 0; l == 0 || (fullMips && ((size >> l) || (height >> l))); ++l) {
        std::vector<Image> images;
        for (uint32_t i = 0; i < std::max(layers, 1u) * faces; ++i)
            images.push_back(randomImage(std::max(size >> l, 1u), std::max(height >> l, 1u), 4, seed++));
        levels.push_back(std::move(images));
    }
    auto t = buildTexture(format, layers, faces, levels);
    EXPECT_TRUE(t) << t.error();
    return *t;
}

uint32_t le32(const std::vector<uint8_t>& b, size_t at) { uint32_t v; std::memcpy(&v, &b[at], 4); return v; }
uint64_t le64(const std::vector<uint8_t>& b, size_t at) { uint64_t v; std::memcpy(&v, &b[at], 8); return v; }

struct Shape { const char* name; uint32_t size, layers, faces; bool mips; };
constexpr Shape kShapes[] = {
    {"2d-mips", 16, 0, 1, true}, {"cube-mips", 8, 0, 6, true}, {"array", 8, 3, 1, false}, {"cube-array", 4, 2, 6, true},
};

TEST(Ktx2, WriteThenReadIsIdenticalForEveryFormatAndShape) {
    for (VkFormat format : supportedFormats()) {
        for (const Shape& shape : kShapes) {
            SCOPED_TRACE(std::string(formatName(format)) + " " + shape.name);
            const Ktx2Texture t = makeTexture(format, shape.size, shape.layers, shape.faces, shape.mips);
            const fs::path p = scratchFile(std::string(formatName(format)) + "-" + shape.name + ".ktx2");
            ASSERT_TRUE(writeKtx2(p, t));
            auto back = readKtx2(p);
            ASSERT_TRUE(back) << back.error();
            EXPECT_EQ(back->format, t.format);
            EXPECT_EQ(back->width, t.width);
            EXPECT_EQ(back->height, t.height);
            EXPECT_EQ(back->layers, t.layers);
            EXPECT_EQ(back->faces, t.faces);
            ASSERT_EQ(back->levelCount(), t.levelCount());
            for (uint32_t l = 0; l < t.levelCount(); ++l) EXPECT_EQ(back->levels[l], t.levels[l]) << "level " << l;
            ASSERT_EQ(back->keyValues.size(), 1u);
            EXPECT_EQ(back->keyValues[0].first, "KTXwriter");
            // And as a plain image: level 0, layer 0, face 0.
            auto img = readImage(p);
            ASSERT_TRUE(img) << img.error();
            EXPECT_EQ(img->format, FileFormat::Ktx2);
            EXPECT_EQ(img->image.channels, formatChannels(format));
            EXPECT_EQ(img->image.pixels, textureImage(t, 0).pixels);
        }
    }
}

TEST(Ktx2, FullMipChainsHaveTheRightCounts) {
    EXPECT_EQ(makeTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 16, 0, 1, true).levelCount(), 5u);  // 16x8 .. 1x1
    EXPECT_EQ(makeTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 8, 0, 6, true).levelCount(), 4u);   // 8 .. 1
}

TEST(Ktx2, FileLayoutFollowsTheSpec) {
    for (VkFormat format : supportedFormats()) {
        SCOPED_TRACE(formatName(format));
        const Ktx2Texture t = makeTexture(format, 8, 0, 6, true);
        auto bytes = encodeKtx2(t);
        ASSERT_TRUE(bytes);
        const std::vector<uint8_t>& b = *bytes;
        const uint8_t id[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
        ASSERT_EQ(std::memcmp(b.data(), id, 12), 0);
        EXPECT_EQ(le32(b, 12), uint32_t(format));
        const uint32_t texel = texelBytes(format);
        const uint32_t typeSize = format == VK_FORMAT_R16G16B16A16_SFLOAT || format == VK_FORMAT_R16G16_SFLOAT ? 2
                                  : format == VK_FORMAT_R8G8B8A8_UNORM || format == VK_FORMAT_R8G8B8A8_SRGB  ? 1
                                                                                                               : 4;
        EXPECT_EQ(le32(b, 16), typeSize);
        EXPECT_EQ(le32(b, 28), 0u);  // pixelDepth
        EXPECT_EQ(le32(b, 36), 6u);
        EXPECT_EQ(le32(b, 40), 4u);
        EXPECT_EQ(le32(b, 44), 0u);
        const uint32_t dfdOffset = le32(b, 48), dfdLength = le32(b, 52), kvdOffset = le32(b, 56), kvdLength = le32(b, 60);
        EXPECT_EQ(dfdOffset, 80u + 24u * 4u);
        EXPECT_EQ(le32(b, dfdOffset), dfdLength);
        EXPECT_EQ(kvdOffset, dfdOffset + dfdLength);
        EXPECT_EQ(kvdLength % 4, 0u);
        EXPECT_EQ(le64(b, 64), 0u);
        EXPECT_EQ(le64(b, 72), 0u);
        const uint64_t alignment = std::lcm(uint64_t(texel), uint64_t(4));
        uint64_t previous = 0;
        for (uint32_t l = 4; l-- > 0;) {  // stored smallest level first
            const uint64_t offset = le64(b, 80 + 24 * l), length = le64(b, 88 + 24 * l);
            EXPECT_EQ(offset % alignment, 0u) << l;
            EXPECT_GE(offset, l == 3 ? uint64_t(kvdOffset + kvdLength) : previous) << l;
            EXPECT_EQ(length, uint64_t(t.levelBytes(l)));
            EXPECT_EQ(le64(b, 96 + 24 * l), length);
            previous = offset + length;
        }
        EXPECT_EQ(previous, b.size());  // level 0 ends the file
    }
}

TEST(Ktx2, DataFormatDescriptorWords) {
    auto words = [](VkFormat format) {
        auto bytes = encodeKtx2(makeTexture(format, 4, 0, 1, false));
        const uint32_t offset = le32(*bytes, 48), length = le32(*bytes, 52);
        std::vector<uint32_t> w(length / 4);
        std::memcpy(w.data(), bytes->data() + offset, length);
        return w;
    };
    // RGBA16F: 4 samples of 16 bits, float + signed, limits -1.0f .. 1.0f.
    const std::vector<uint32_t> rgba16 = words(VK_FORMAT_R16G16B16A16_SFLOAT);
    ASSERT_EQ(rgba16.size(), 1u + 6u + 16u);
    EXPECT_EQ(rgba16[0], 92u);                       // dfdTotalSize
    EXPECT_EQ(rgba16[1], 0u);                        // Khronos, basic descriptor
    EXPECT_EQ(rgba16[2], 2u | (88u << 16));          // version 1.3, block size 24 + 4 * 16
    EXPECT_EQ(rgba16[3], 1u | (1u << 8) | (1u << 16));  // RGBSDA, BT.709, linear
    EXPECT_EQ(rgba16[4], 0u);                        // 1x1x1x1
    EXPECT_EQ(rgba16[5], 8u);                        // bytesPlane0
    const uint32_t channelIds[4] = {0, 1, 2, 15};
    for (uint32_t s = 0; s < 4; ++s) {
        EXPECT_EQ(rgba16[7 + 4 * s], 16 * s | (15u << 16) | ((0xC0u | channelIds[s]) << 24)) << s;
        EXPECT_EQ(rgba16[9 + 4 * s], 0xBF800000u);
        EXPECT_EQ(rgba16[10 + 4 * s], 0x3F800000u);
    }
    // E5B9G9R9: 6 samples, mantissa/exponent pairs per channel.
    const std::vector<uint32_t> e5 = words(VK_FORMAT_E5B9G9R9_UFLOAT_PACK32);
    ASSERT_EQ(e5.size(), 1u + 6u + 24u);
    EXPECT_EQ(e5[5], 4u);
    for (uint32_t c = 0; c < 3; ++c) {
        EXPECT_EQ(e5[7 + 8 * c], 9 * c | (8u << 16) | (c << 24));
        EXPECT_EQ(e5[9 + 8 * c], 0u);
        EXPECT_EQ(e5[10 + 8 * c], 8448u);
        EXPECT_EQ(e5[11 + 8 * c], 27u | (4u << 16) | ((0x20u | c) << 24));
        EXPECT_EQ(e5[13 + 8 * c], 15u);
        EXPECT_EQ(e5[14 + 8 * c], 31u);
    }
    // B10G11R11: R 11 bits at 0, G 11 at 11, B 10 at 22, unsigned float 0.0 .. 1.0.
    const std::vector<uint32_t> b10 = words(VK_FORMAT_B10G11R11_UFLOAT_PACK32);
    ASSERT_EQ(b10.size(), 1u + 6u + 12u);
    EXPECT_EQ(b10[7], 0u | (10u << 16) | (0x80u << 24));
    EXPECT_EQ(b10[11], 11u | (10u << 16) | (0x81u << 24));
    EXPECT_EQ(b10[15], 22u | (9u << 16) | (0x82u << 24));
    EXPECT_EQ(b10[9], 0u);
    EXPECT_EQ(b10[10], 0x3F800000u);
    // SRGB: transfer 2, alpha sample marked linear.
    const std::vector<uint32_t> srgb = words(VK_FORMAT_R8G8B8A8_SRGB);
    EXPECT_EQ((srgb[3] >> 16) & 0xff, 2u);
    EXPECT_EQ(srgb[7 + 12] >> 24, 0x1Fu);
    EXPECT_EQ(srgb[10], 255u);
}

TEST(Ktx2, TexelsUseThePackers) {
    Image img(2, 1, 4);
    img.pixels = {1.0f, 0.5f, 0.25f, 1.0f, 3.0f, 100.0f, 0.001f, 0.0f};
    auto check = [&](VkFormat format, uint32_t pixel, uint32_t expected) {
        const std::vector<uint8_t> texels = encodeTexels(img, format);
        uint32_t v;
        std::memcpy(&v, &texels[4 * pixel], 4);
        EXPECT_EQ(v, expected) << formatName(format);
    };
    check(VK_FORMAT_E5B9G9R9_UFLOAT_PACK32, 1, packRgb9e5(3.0f, 100.0f, 0.001f));
    check(VK_FORMAT_B10G11R11_UFLOAT_PACK32, 1, packB10G11R11(3.0f, 100.0f, 0.001f));
    check(VK_FORMAT_R16G16_SFLOAT, 0, uint32_t(floatToHalf(1.0f)) | uint32_t(floatToHalf(0.5f)) << 16);
    check(VK_FORMAT_R8G8B8A8_UNORM, 0, 255u | 128u << 8 | 64u << 16 | 255u << 24);
    const Image back = decodeTexels(encodeTexels(img, VK_FORMAT_R16G16B16A16_SFLOAT), 2, 1, VK_FORMAT_R16G16B16A16_SFLOAT);
    EXPECT_EQ(back.pixels[5], 100.0f);
    EXPECT_EQ(back.pixels[6], halfToFloat(floatToHalf(0.001f)));
    Image grey(1, 1, 1);
    grey.pixels = {0.5f};
    const Image g = decodeTexels(encodeTexels(grey, VK_FORMAT_R32G32B32A32_SFLOAT), 1, 1, VK_FORMAT_R32G32B32A32_SFLOAT);
    EXPECT_EQ(g.pixels, (std::vector<float>{0.5f, 0.5f, 0.5f, 1.0f}));
    const Image s = decodeTexels(encodeTexels(img, VK_FORMAT_R8G8B8A8_SRGB), 2, 1, VK_FORMAT_R8G8B8A8_SRGB);
    EXPECT_NEAR(s.pixels[1], 0.5f, 0.01f);
    EXPECT_NEAR(s.pixels[2], 0.25f, 0.01f);
}

TEST(Ktx2, KeyValuesAreSortedAndKept) {
    Ktx2Texture t = makeTexture(VK_FORMAT_R16G16_SFLOAT, 4, 0, 1, false);
    t.keyValues = {{"prism.source", "sky.exr"}, {"KTXorientation", "rd"}};
    const fs::path p = scratchFile("kv.ktx2");
    ASSERT_TRUE(writeKtx2(p, t));
    auto back = readKtx2(p);
    ASSERT_TRUE(back);
    ASSERT_EQ(back->keyValues.size(), 3u);
    EXPECT_EQ(back->keyValues[0], (std::pair<std::string, std::string>{"KTXorientation", "rd"}));
    EXPECT_EQ(back->keyValues[1].first, "KTXwriter");
    EXPECT_EQ(back->keyValues[2], (std::pair<std::string, std::string>{"prism.source", "sky.exr"}));
}

// The packed-levels builder (a baked cube's mips as they come back from the GPU) gives the same texture as the
// per-image one; the file writeKtx2 writes piece by piece is the one encodeKtx2 makes in memory, and reads back.
TEST(Ktx2, PackedLevelsBuildTheSameCubeAndFile) {
    for (VkFormat format : {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_E5B9G9R9_UFLOAT_PACK32, VK_FORMAT_R32G32B32A32_SFLOAT}) {
        const Ktx2Texture byImage = makeTexture(format, 8, 0, 6, true);
        std::vector<std::vector<float>> packed(byImage.levelCount());
        for (uint32_t l = 0; l < byImage.levelCount(); ++l)
            for (uint32_t f = 0; f < 6; ++f) {
                const Image img = textureImage(byImage, l, 0, f);
                for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
                    for (uint32_t c = 0; c < 4; ++c) packed[l].push_back(c < img.channels ? img.pixels[p * img.channels + c] : 1.0f);
            }
        auto byLevel = buildTexture(format, 0, 6, 8, 8, 4, packed, "cube.ktx2");
        ASSERT_TRUE(byLevel) << byLevel.error();
        EXPECT_EQ(byLevel->levels, byImage.levels) << formatName(format);

        const fs::path path = scratchFile("pieces.ktx2");
        ASSERT_TRUE(writeKtx2(path, *byLevel));
        auto file = readFile(path);
        auto memory = encodeKtx2(*byLevel, "cube.ktx2");
        ASSERT_TRUE(file && memory);
        EXPECT_EQ(*file, *memory) << formatName(format);
        auto back = readKtx2(path);  // the reader finds each level where the level index says
        ASSERT_TRUE(back) << back.error();
        EXPECT_EQ(back->levels, byImage.levels) << formatName(format);
    }
    std::vector<std::vector<float>> short1{std::vector<float>(6 * 4 * 4 * 4 - 1)};
    EXPECT_EQ(buildTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 0, 6, 4, 4, 4, short1, "s.ktx2").error(),
              "s.ktx2: level 0 holds 383 floats, expected 384 (96 texels x 4 channels)");
    EXPECT_EQ(buildTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 0, 6, 8, 4, 4, short1, "r.ktx2").error(),
              "r.ktx2: cube map faces must be square, not 8x4");
}

TEST(Ktx2, InvalidTexturesAreRefusedWithTheName) {
    Ktx2Texture t = makeTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 8, 0, 1, false);
    t.faces = 6;  // 8x4 cannot be a cube, and the level size no longer matches
    auto r = encodeKtx2(t, "bad.ktx2");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), "bad.ktx2: cube map faces must be square, not 8x4");
    t = makeTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 8, 0, 1, false);
    t.levels[0].pop_back();
    EXPECT_EQ(encodeKtx2(t, "short.ktx2").error(), "short.ktx2: KTX2 level 0 has 255 bytes, expected 256");
    t.format = VK_FORMAT_BC7_UNORM_BLOCK;
    EXPECT_EQ(encodeKtx2(t, "bc7.ktx2").error(), "bc7.ktx2: unsupported KTX2 format VkFormat(145)");
    auto mismatched = buildTexture(VK_FORMAT_R16G16_SFLOAT, 0, 1, {{Image(4, 4, 2)}, {Image(3, 2, 2)}}, "m.ktx2");
    ASSERT_FALSE(mismatched);
    EXPECT_EQ(mismatched.error(), "m.ktx2: level 1 image is 3x2, expected 2x2");
    EXPECT_FALSE(writeKtx2(scratchFile("never.ktx2"), t));
    EXPECT_FALSE(fs::exists(scratchFile("never.ktx2")));
    EXPECT_EQ(parseFormat("VK_FORMAT_E5B9G9R9_UFLOAT_PACK32"), VK_FORMAT_E5B9G9R9_UFLOAT_PACK32);
    EXPECT_EQ(parseFormat("B10G11R11_UFLOAT_PACK32"), VK_FORMAT_B10G11R11_UFLOAT_PACK32);
    EXPECT_FALSE(parseFormat("R8_UNORM"));
}

// Headers a reader must refuse although every size in them adds up (found by mutating headers: they had been read
// as garbage texels): a 2D texture with pixelDepth 1, and a level whose bytes start inside the header.
TEST(Ktx2, LevelsInsideTheHeaderAndOneSliceDepthAreRefused) {
    const Ktx2Texture t = makeTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 8, 0, 6, false);
    auto bytes = encodeKtx2(t, "good.ktx2");
    ASSERT_TRUE(bytes) << bytes.error();
    ASSERT_TRUE(decodeKtx2(*bytes, "good.ktx2"));
    std::vector<uint8_t> depth = *bytes;
    depth[28] = 1;  // pixelDepth
    EXPECT_EQ(decodeKtx2(depth, "depth.ktx2").error(), "depth.ktx2: 3D KTX2 textures are not supported (pixelDepth 1)");
    for (const uint8_t offset : {0, 1, 80}) {
        std::vector<uint8_t> inside = *bytes;
        std::memset(inside.data() + 80, 0, 8);  // level 0's byteOffset (the level index follows the 80-byte header)
        inside[80] = offset;
        auto r = decodeKtx2(inside, "inside.ktx2");
        ASSERT_FALSE(r) << int(offset);
        EXPECT_EQ(r.error(), "inside.ktx2: corrupt KTX2 file (level 0 at byte " + std::to_string(offset) +
                                 " overlaps the header or descriptors)");
    }
}

// The header's optional blocks: a key/value block of length 0 has offset 0, and a file that is not supercompressed
// has no supercompression global data (KTX2 3.7); a reader had taken either.
TEST(Ktx2, AbsentBlocksWithAnOffsetOrGlobalDataAreRefused) {
    const Ktx2Texture t = makeTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 8, 0, 6, false);
    auto bytes = encodeKtx2(t, "good.ktx2");
    ASSERT_TRUE(bytes) << bytes.error();
    const std::string sgd = "g.ktx2: corrupt KTX2 file (supercompression global data in a file that is not supercompressed)";
    for (const size_t at : {size_t(64), size_t(72)}) {  // sgdByteOffset, sgdByteLength
        std::vector<uint8_t> g = *bytes;
        g[at] = 16;
        EXPECT_EQ(decodeKtx2(g, "g.ktx2").error(), sgd) << at;
    }
    std::vector<uint8_t> kvd = *bytes;
    std::memset(kvd.data() + 56, 0, 8);  // no key/value data...
    kvd[56] = 200;                       // ...at an offset
    EXPECT_EQ(decodeKtx2(kvd, "k.ktx2").error(), "k.ktx2: corrupt KTX2 key/value data");
}

// A wrong length in the level index names the field and its value: a bad uncompressedByteLength had been reported
// as "level 0 has 3072 bytes, expected 3072". Then the texture scan for NaN and Inf, by format.
TEST(Ktx2, LevelLengthErrorsNameTheField) {
    const Ktx2Texture t = makeTexture(VK_FORMAT_R16G16B16A16_SFLOAT, 8, 0, 6, false);
    auto bytes = encodeKtx2(t, "good.ktx2");
    ASSERT_TRUE(bytes) << bytes.error();
    const std::string levelBytes = std::to_string(t.levelBytes(0));
    std::vector<uint8_t> uncompressed = *bytes;
    uncompressed[80 + 16 + 2] ^= 0xff;  // level 0's uncompressedByteLength, its third byte
    const uint64_t bad = t.levelBytes(0) ^ (uint64_t(0xff) << 16);
    EXPECT_EQ(decodeKtx2(uncompressed, "u.ktx2").error(),
              "u.ktx2: KTX2 level 0 uncompressedByteLength is " + std::to_string(bad) + ", expected " + levelBytes +
                  " (its byteLength: the file is not supercompressed)");
    std::vector<uint8_t> length = *bytes;
    length[80 + 8] ^= 1;  // level 0's byteLength
    EXPECT_EQ(decodeKtx2(length, "l.ktx2").error(),
              "l.ktx2: KTX2 level 0 byteLength is " + std::to_string(t.levelBytes(0) ^ 1) + ", expected " + levelBytes);
}

TEST(Ktx2, FindNonFiniteNamesTheFirstImageAndCountsItsSamples) {
    for (VkFormat format : {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R16G16_SFLOAT,
                            VK_FORMAT_B10G11R11_UFLOAT_PACK32, VK_FORMAT_E5B9G9R9_UFLOAT_PACK32}) {
        SCOPED_TRACE(formatName(format));
        Ktx2Texture t = makeTexture(format, 8, 0, 6, true);
        ASSERT_FALSE(findNonFinite(t));
        // All bits set in face 4 of level 1: every sample is NaN (the shared exponent of RGB9E5 is a number).
        std::fill_n(t.levels[1].begin() + 4 * t.imageBytes(1), t.imageBytes(1), uint8_t(0xff));
        const auto found = findNonFinite(t);
        if (format == VK_FORMAT_E5B9G9R9_UFLOAT_PACK32) {
            EXPECT_FALSE(found);
            continue;
        }
        ASSERT_TRUE(found);
        EXPECT_EQ(found->level, 1u);
        EXPECT_EQ(found->face, 4u);
        const uint64_t texels = uint64_t(t.levelWidth(1)) * t.levelHeight(1);
        EXPECT_EQ(found->samples, texels * (format == VK_FORMAT_B10G11R11_UFLOAT_PACK32 ? 3 : formatChannels(format)));
    }
}

}  // namespace
}  // namespace prism::image
