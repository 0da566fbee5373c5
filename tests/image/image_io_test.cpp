// Round trips and known values for the PNG, JPEG, EXR and HDR readers and writers.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfRgbaFile.h>
#include <ImfTiledOutputFile.h>
#include <gtest/gtest.h>
#include <stb_image.h>
#include <stb_image_write.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "image/image.h"
#include "image/pack.h"
#include "test_util.h"

namespace prism::image {
namespace {

using test::scratchFile;

Image ramp(uint32_t w, uint32_t h, uint32_t c, float scale, uint32_t levels) {
    Image img(w, h, c);
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float((i * 37) % (levels + 1)) / float(levels) * scale;
    return img;
}

Image randomImage(uint32_t w, uint32_t h, uint32_t c, uint32_t seed, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(lo, hi);
    Image img(w, h, c);
    for (float& v : img.pixels) v = d(rng);
    return img;
}

TEST(Png, EightBitRoundTripIsExactForEveryChannelCount) {
    for (uint32_t c = 1; c <= 4; ++c) {
        const Image img = ramp(13, 7, c, 1.0f, 255);
        const fs::path p = scratchFile("rt8_" + std::to_string(c) + ".png");
        ASSERT_TRUE(writePng(p, img));
        auto back = readImage(p);
        ASSERT_TRUE(back) << back.error();
        EXPECT_EQ(back->format, FileFormat::Png);
        EXPECT_EQ(back->sourceBits, 8u);
        EXPECT_EQ(back->image.channels, c);
        EXPECT_EQ(back->image.width, 13u);
        EXPECT_EQ(back->image.height, 7u);
        EXPECT_EQ(back->image.pixels, img.pixels) << c << " channels";
    }
}

TEST(Png, SixteenBitRoundTripIsExact) {
    for (uint32_t c : {1u, 3u, 4u}) {
        const Image img = ramp(9, 5, c, 1.0f, 65535);
        const fs::path p = scratchFile("rt16_" + std::to_string(c) + ".png");
        ASSERT_TRUE(writePng(p, img, {.bits = 16}));
        auto back = readImage(p);
        ASSERT_TRUE(back) << back.error();
        EXPECT_EQ(back->sourceBits, 16u);
        EXPECT_EQ(back->image.pixels, img.pixels);
    }
}

TEST(Png, ChunksAreWellFormed) {
    // Structure check independent of the reader: signature, IHDR fields, CRCs, IEND last.
    Image img = ramp(3, 2, 4, 1.0f, 65535);
    const fs::path p = scratchFile("chunks.png");
    ASSERT_TRUE(writePng(p, img, {.bits = 16}));
    auto bytes = readFile(p);
    ASSERT_TRUE(bytes);
    const std::vector<uint8_t>& b = *bytes;
    ASSERT_EQ(std::vector<uint8_t>(b.begin(), b.begin() + 8), (std::vector<uint8_t>{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}));
    auto be32 = [&](size_t at) { return uint32_t(b[at]) << 24 | uint32_t(b[at + 1]) << 16 | uint32_t(b[at + 2]) << 8 | b[at + 3]; };
    std::vector<std::string> types;
    for (size_t pos = 8; pos + 12 <= b.size();) {
        const uint32_t len = be32(pos);
        types.emplace_back(reinterpret_cast<const char*>(&b[pos + 4]), 4);
        EXPECT_EQ(crc32(0, &b[pos + 4], len + 4), be32(pos + 8 + len)) << types.back();
        if (types.back() == "IHDR") {
            EXPECT_EQ(be32(pos + 8), 3u);
            EXPECT_EQ(be32(pos + 12), 2u);
            EXPECT_EQ(b[pos + 16], 16);  // bit depth
            EXPECT_EQ(b[pos + 17], 6);   // RGBA
        }
        pos += 12 + len;
    }
    EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
}

TEST(Png, SrgbEncodeAndDecode) {
    Image img(2, 1, 4);
    img.pixels = {0.5f, 0.2f, 1.0f, 0.5f, 0.0f, 0.0031f, 0.8f, 1.0f};
    const fs::path p = scratchFile("srgb.png");
    ASSERT_TRUE(writePng(p, img, {.bits = 8, .srgbEncode = true}));
    auto raw = readImage(p);
    ASSERT_TRUE(raw);
    EXPECT_EQ(raw->image.at(0, 0, 0), std::round(linearToSrgb(0.5f) * 255.0f) / 255.0f);
    EXPECT_EQ(raw->image.at(0, 0, 3), 128.0f / 255.0f);  // alpha is not encoded
    auto linear = readImage(p, {.srgbToLinear = true});
    ASSERT_TRUE(linear);
    for (size_t i = 0; i < img.pixels.size(); ++i) EXPECT_NEAR(linear->image.pixels[i], img.pixels[i], 0.006f) << i;
    EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-5f);
    EXPECT_NEAR(linearToSrgb(0.214041f), 0.5f, 1e-5f);
    EXPECT_FLOAT_EQ(srgbToLinear(1.0f), 1.0f);
}

TEST(Jpeg, ReadsAFileStbWrote) {
    Image ref = ramp(16, 8, 3, 1.0f, 255);
    std::vector<uint8_t> rgb(ref.pixels.size());
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = 200;  // flat colour survives JPEG almost exactly
    std::vector<uint8_t> jpeg;
    stbi_write_jpg_to_func([](void* ctx, void* data, int n) {
        auto* out = static_cast<std::vector<uint8_t>*>(ctx);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + n);
    }, &jpeg, 16, 8, 3, rgb.data(), 95);
    auto img = decodeImage(jpeg, "flat.jpg");
    ASSERT_TRUE(img) << img.error();
    EXPECT_EQ(img->format, FileFormat::Jpeg);
    EXPECT_EQ(img->image.width, 16u);
    EXPECT_EQ(img->image.channels, 3u);
    for (float v : img->image.pixels) EXPECT_NEAR(v, 200.0f / 255.0f, 2.0f / 255.0f);
    auto forced = decodeImage(jpeg, "flat.jpg", {.channels = 4});
    ASSERT_TRUE(forced);
    EXPECT_EQ(forced->image.channels, 4u);
    EXPECT_EQ(forced->image.at(3, 3, 3), 1.0f);
}

TEST(Exr, FloatRoundTripIsExactForEveryCompression) {
    const Image img = randomImage(37, 19, 4, 1, 0.0f, 1000.0f);
    for (ExrCompression c : {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zips, ExrCompression::Zip,
                             ExrCompression::Piz}) {
        const fs::path p = scratchFile("float" + std::to_string(int(c)) + ".exr");
        ASSERT_TRUE(writeExr(p, img, {.half = false, .compression = c}));
        auto back = readImage(p);
        ASSERT_TRUE(back) << back.error();
        EXPECT_EQ(back->sourceBits, 32u);
        EXPECT_EQ(back->image.pixels, img.pixels) << "compression " << int(c);
    }
}

TEST(Exr, HalfRoundTripIsHalfExact) {
    const Image img = randomImage(20, 11, 4, 2, 0.0f, 70000.0f);  // includes values that overflow to Inf
    const fs::path p = scratchFile("half.exr");
    ASSERT_TRUE(writeExr(p, img, {.half = true, .compression = ExrCompression::Piz}));
    test::LogCatcher logs;
    auto back = readImage(p);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->sourceBits, 16u);
    uint64_t inf = 0;
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        const float expected = halfToFloat(floatToHalf(img.pixels[i]));
        if (std::isinf(expected)) {
            ++inf;
            EXPECT_EQ(back->image.pixels[i], 0.0f);
        } else {
            ASSERT_EQ(back->image.pixels[i], expected) << i;
        }
    }
    EXPECT_GT(inf, 0u);
    EXPECT_GT(back->badPixels, 0u);
}

TEST(Exr, RgbGetsAlphaOneAndGreyIsReplicated) {
    const Image rgb = randomImage(8, 4, 3, 3, 0.0f, 4.0f);
    ASSERT_TRUE(writeExr(scratchFile("rgb.exr"), rgb, {.half = false}));
    auto back = readImage(scratchFile("rgb.exr"));
    ASSERT_TRUE(back);
    ASSERT_EQ(back->image.channels, 4u);
    for (uint32_t y = 0; y < 4; ++y)
        for (uint32_t x = 0; x < 8; ++x) {
            for (uint32_t c = 0; c < 3; ++c) EXPECT_EQ(back->image.at(x, y, c), rgb.at(x, y, c));
            EXPECT_EQ(back->image.at(x, y, 3), 1.0f);
        }
    const Image grey = randomImage(5, 3, 1, 4, 0.0f, 2.0f);
    ASSERT_TRUE(writeExr(scratchFile("y.exr"), grey, {.half = false}));
    auto g = readImage(scratchFile("y.exr"));
    ASSERT_TRUE(g) << g.error();
    for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x < 5; ++x) {
            for (uint32_t c = 0; c < 3; ++c) EXPECT_EQ(g->image.at(x, y, c), grey.at(x, y));
            EXPECT_EQ(g->image.at(x, y, 3), 1.0f);
        }
    auto asGrey = readImage(scratchFile("y.exr"), {.channels = 1});
    ASSERT_TRUE(asGrey);
    EXPECT_EQ(asGrey->image.channels, 1u);
    EXPECT_NEAR(asGrey->image.at(2, 1), grey.at(2, 1), 1e-6f);
}

TEST(Exr, ExtraChannelsAreWritten) {
    const Image img = randomImage(6, 4, 3, 5, 0.0f, 1.0f);
    ExrOptions options{.half = false};
    options.extra.push_back({"Z", std::vector<float>(24)});
    for (size_t i = 0; i < 24; ++i) options.extra[0].values[i] = float(i) * 0.5f;
    const fs::path p = scratchFile("extra.exr");
    ASSERT_TRUE(writeExr(p, img, options));
    Imf::InputFile in(p.c_str());
    ASSERT_NE(in.header().channels().findChannel("Z"), nullptr);
    std::vector<float> z(24);
    Imf::FrameBuffer fb;
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), 4, 4 * 6));
    in.setFrameBuffer(fb);
    in.readPixels(0, 3);
    EXPECT_EQ(z, options.extra[0].values);
    auto back = readImage(p);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->image.at(5, 3, 2), img.at(5, 3, 2));
    options.extra[0].name = "G";
    EXPECT_FALSE(writeExr(scratchFile("clash.exr"), img, options));
}

TEST(Exr, ReadsTiledFilesWithAnOffsetDataWindow) {
    // Written by OpenEXR itself: tiled, data window starting at (10, -3).
    const int w = 20, h = 9;
    Imath::Box2i dw(Imath::V2i(10, -3), Imath::V2i(10 + w - 1, -3 + h - 1));
    Imf::Header header(dw, dw);
    header.channels().insert("R", Imf::Channel(Imf::FLOAT));
    header.channels().insert("G", Imf::Channel(Imf::FLOAT));
    header.channels().insert("B", Imf::Channel(Imf::FLOAT));
    header.setTileDescription(Imf::TileDescription(8, 8, Imf::ONE_LEVEL));
    std::vector<float> rgb(size_t(w) * h * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = float(i);
    const fs::path p = scratchFile("tiled.exr");
    {
        Imf::TiledOutputFile out(p.c_str(), header);
        Imf::FrameBuffer fb;
        const char* names[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c)
            fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, rgb.data() + c, dw, 12, 12 * w));
        out.setFrameBuffer(fb);
        out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
    }
    auto back = readImage(p);
    ASSERT_TRUE(back) << back.error();
    ASSERT_EQ(back->image.width, uint32_t(w));
    ASSERT_EQ(back->image.height, uint32_t(h));
    EXPECT_EQ(back->image.at(0, 0, 0), 0.0f);
    EXPECT_EQ(back->image.at(3, 2, 1), float((2 * w + 3) * 3 + 1));
    EXPECT_EQ(back->image.at(w - 1, h - 1, 2), float(rgb.size() - 1));
}

// The image is the display window: a data window inside it (a crop) is placed where it belongs with every
// channel 0 around it, and one reaching past it (overscan) is cut to it. Written by OpenEXR's scanline writer.
TEST(Exr, TheImageIsTheDisplayWindow) {
    const Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(7, 3));  // 8x4
    const Imath::Box2i windows[] = {
        Imath::Box2i(Imath::V2i(2, 1), Imath::V2i(5, 2)),    // inside: 4x2 at (2, 1)
        Imath::Box2i(Imath::V2i(-2, -1), Imath::V2i(3, 1)),  // overscan up and left: (0, 0)..(3, 1) visible
    };
    for (const Imath::Box2i& dw : windows) {
        const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
        Imf::Header header(display, dw);
        header.channels().insert("R", Imf::Channel(Imf::FLOAT));
        header.channels().insert("G", Imf::Channel(Imf::FLOAT));
        header.channels().insert("B", Imf::Channel(Imf::FLOAT));
        std::vector<float> rgb(size_t(w) * h * 3);
        for (int y = 0; y < h; ++y)  // R, G: the pixel's display coordinates + 1; B: 7
            for (int x = 0; x < w; ++x) {
                float* px = &rgb[(size_t(y) * w + x) * 3];
                px[0] = float(dw.min.x + x + 1), px[1] = float(dw.min.y + y + 1), px[2] = 7.0f;
            }
        const fs::path p = scratchFile("display-window.exr");
        {
            Imf::OutputFile out(p.c_str(), header);
            Imf::FrameBuffer fb;
            const char* names[3] = {"R", "G", "B"};
            for (int c = 0; c < 3; ++c)
                fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, rgb.data() + c, dw, 12, 12 * size_t(w)));
            out.setFrameBuffer(fb);
            out.writePixels(h);
        }
        auto back = readImage(p);
        ASSERT_TRUE(back) << back.error();
        ASSERT_EQ(back->image.width, 8u);
        ASSERT_EQ(back->image.height, 4u);
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 8; ++x) {
                const bool stored = x >= dw.min.x && x <= dw.max.x && y >= dw.min.y && y <= dw.max.y;
                SCOPED_TRACE(testing::Message() << "pixel " << x << "," << y << " of data window " << dw.min.x << ","
                                                << dw.min.y << ".." << dw.max.x << "," << dw.max.y);
                EXPECT_EQ(back->image.at(x, y, 0), stored ? float(x + 1) : 0.0f);
                EXPECT_EQ(back->image.at(x, y, 1), stored ? float(y + 1) : 0.0f);
                EXPECT_EQ(back->image.at(x, y, 2), stored ? 7.0f : 0.0f);
                EXPECT_EQ(back->image.at(x, y, 3), stored ? 1.0f : 0.0f);
            }
    }
}

// Writes float channels (name -> value of pixel x, y) as a scanline EXR of w x h; `sampling` for channels
// subsampled 2x2. Into one part of a multi-part file when `parts` holds more than one set.
struct ExrPart {
    std::string name;
    std::vector<std::pair<std::string, std::function<float(int, int)>>> channels;
    std::vector<std::string> subsampled;
};
void writeExrParts(const fs::path& p, int w, int h, const std::vector<ExrPart>& parts) {
    std::vector<Imf::Header> headers;
    std::vector<std::vector<std::vector<float>>> planes(parts.size());
    std::vector<Imf::FrameBuffer> fbs(parts.size());
    for (size_t i = 0; i < parts.size(); ++i) {
        Imf::Header header(w, h);
        if (parts.size() > 1) {
            header.setName(parts[i].name);
            header.setType(Imf::SCANLINEIMAGE);
        }
        for (const auto& [name, value] : parts[i].channels) {
            const bool sub = std::find(parts[i].subsampled.begin(), parts[i].subsampled.end(), name) !=
                             parts[i].subsampled.end();
            const int s = sub ? 2 : 1;
            header.channels().insert(name, Imf::Channel(Imf::FLOAT, s, s));
            auto& plane = planes[i].emplace_back(size_t(w / s) * size_t(h / s));
            for (int y = 0; y < h; y += s)
                for (int x = 0; x < w; x += s) plane[size_t(y / s) * size_t(w / s) + size_t(x / s)] = value(x, y);
            fbs[i].insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(plane.data()), 4, 4 * size_t(w / s),
                                           s, s));
        }
        headers.push_back(header);
    }
    if (parts.size() == 1) {
        Imf::OutputFile out(p.c_str(), headers[0]);
        out.setFrameBuffer(fbs[0]);
        out.writePixels(h);
        return;
    }
    Imf::MultiPartOutputFile out(p.c_str(), headers.data(), int(headers.size()));
    for (size_t i = 0; i < parts.size(); ++i) {
        Imf::OutputPart part(out, int(i));
        part.setFrameBuffer(fbs[i]);
        part.writePixels(h);
    }
}

// Luminance/chroma files (Y, RY, BY: RgbaOutputFile's WRITE_YCA, the chroma 2x2 subsampled; and the same with
// full-resolution chroma) decode to their RGB: they had been read as Y alone, grey, and info refused the
// subsampled ones. readImage and decodeExrChannels (info) agree.
TEST(Exr, LuminanceChromaDecodesToRgb) {
    const float colour[3] = {0.8f, 0.4f, 0.1f};
    const fs::path sub = scratchFile("yca-sub.exr");
    {
        const int w = 16, h = 8;
        std::vector<Imf::Rgba> px(size_t(w) * h, Imf::Rgba(colour[0], colour[1], colour[2], 1.0f));
        Imf::RgbaOutputFile out(sub.c_str(), Imf::Header(w, h), Imf::WRITE_YCA);
        out.setFrameBuffer(px.data(), 1, size_t(w));
        out.writePixels(h);
    }
    // Rec. 709 weights (no chromaticities attribute).
    const float y = 0.2126f * colour[0] + 0.7152f * colour[1] + 0.0722f * colour[2];
    const fs::path full = scratchFile("yca-full.exr");
    writeExrParts(full, 16, 8,
                  {{"", {{"Y", [&](int, int) { return y; }}, {"RY", [&](int, int) { return (colour[0] - y) / y; }},
                         {"BY", [&](int, int) { return (colour[2] - y) / y; }}}}});
    for (const fs::path& p : {sub, full}) {
        SCOPED_TRACE(p.filename().string());
        test::LogCatcher log;
        auto back = readImage(p);
        ASSERT_TRUE(back) << back.error();
        EXPECT_TRUE(log.lines().empty()) << log.lines().front();
        for (uint32_t c = 0; c < 3; ++c)  // half-float chroma in the subsampled file
            EXPECT_NEAR(back->image.at(5, 3, c), colour[c], 0.01f * colour[c] + 1e-3f) << "channel " << c;
        auto bytes = readFile(p);
        ASSERT_TRUE(bytes);
        auto channels = decodeExrChannels(*bytes, p.string());
        ASSERT_TRUE(channels) << channels.error();
        ASSERT_GE(channels->channels.size(), 3u);
        for (uint32_t c = 0; c < 3; ++c) {
            EXPECT_EQ(channels->channels[c].name, std::string(1, "RGB"[c]));
            EXPECT_EQ(channels->channels[c].values[3 * 16 + 5], back->image.at(5, 3, c));
        }
    }
}

// R and G without B is read with B = 0 and a warning naming it (it had been silent).
TEST(Exr, AMissingColourChannelIsNamed) {
    const fs::path p = scratchFile("rg.exr");
    writeExrParts(p, 8, 4, {{"", {{"R", [](int, int) { return 0.5f; }}, {"G", [](int, int) { return 0.25f; }}}}});
    test::LogCatcher log;
    auto back = readImage(p);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->image.at(1, 1, 2), 0.0f);
    ASSERT_EQ(log.lines().size(), 1u);
    EXPECT_NE(log.lines()[0].find(p.string() + ": EXR has no B channel (of R, G, B): read as 0"), std::string::npos)
        << log.lines()[0];
}

// A multi-part file: the first part with colour channels, with a warning naming it (part 0 had been read
// silently: a depth part first had been "no R, G, B or Y channel"); none with colour: the error lists every part.
TEST(Exr, MultiPartFilesUseTheFirstPartWithColour) {
    const fs::path p = scratchFile("parts.exr");
    writeExrParts(p, 8, 4,
                  {{"depth", {{"Z", [](int, int) { return 1.0f; }}}},
                   {"beauty", {{"R", [](int, int) { return 0.5f; }}, {"G", [](int, int) { return 0.5f; }},
                               {"B", [](int, int) { return 0.5f; }}}},
                   {"other", {{"R", [](int, int) { return 9.0f; }}, {"G", [](int, int) { return 9.0f; }},
                              {"B", [](int, int) { return 9.0f; }}}}});
    {
        test::LogCatcher log;
        auto back = readImage(p);
        ASSERT_TRUE(back) << back.error();
        EXPECT_EQ(back->image.at(2, 2, 0), 0.5f);
        ASSERT_EQ(log.lines().size(), 1u);
        EXPECT_NE(log.lines()[0].find(p.string() +
                                      ": a multi-part EXR (3 parts): reading part 1 'beauty', the first with colour "
                                      "channels"),
                  std::string::npos)
            << log.lines()[0];
        auto bytes = readFile(p);
        ASSERT_TRUE(bytes);
        auto channels = decodeExrChannels(*bytes, p.string());
        ASSERT_TRUE(channels) << channels.error();
        ASSERT_EQ(channels->channels.size(), 3u);  // R G B of part 1
        EXPECT_EQ(channels->channels[0].values[0], 0.5f);
    }
    const fs::path none = scratchFile("no-colour-parts.exr");
    writeExrParts(none, 8, 4,
                  {{"depth", {{"Z", [](int, int) { return 1.0f; }}}},
                   {"mask", {{"M", [](int, int) { return 1.0f; }}, {"N", [](int, int) { return 0.0f; }}}}});
    test::LogCatcher log;
    auto back = readImage(none);
    ASSERT_FALSE(back);
    EXPECT_EQ(back.error(), none.string() + ": no R, G, B or Y channel in any of the 2 parts of the EXR (part 0 "
                                            "'depth' has Z; part 1 'mask' has M, N)");
}

TEST(Exr, BadPixelsAreClampedCountedAndReportedOnce) {
    Image img(4, 2, 4, 0.5f);
    img.at(0, 0, 0) = std::nanf("");
    img.at(1, 0, 1) = std::numeric_limits<float>::infinity();
    img.at(2, 0, 2) = -std::numeric_limits<float>::infinity();
    img.at(3, 1, 3) = -1.0f;
    img.at(0, 1, 0) = -2.0f;
    img.at(0, 1, 1) = -3.0f;  // same pixel as above: counted once
    img.at(2, 1, 0) = 3e38f;  // finite, but past what a bake can sum (kMaxPixelValue)
    const fs::path p = scratchFile("bad.exr");
    ASSERT_TRUE(writeExr(p, img, {.half = false}));
    test::LogCatcher logs;
    auto back = readImage(p);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->badPixels, 6u);
    EXPECT_EQ(back->image.at(2, 1, 0), kMaxPixelValue);
    back->image.at(2, 1, 0) = 0.5f;
    for (float v : back->image.pixels) EXPECT_TRUE(v == 0.0f || v == 0.5f) << v;
    EXPECT_EQ(back->image.at(0, 0, 0), 0.0f);
    EXPECT_EQ(back->image.at(3, 1, 3), 0.0f);
    EXPECT_EQ(back->image.at(1, 1, 1), 0.5f);
    const auto lines = logs.lines();
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0], p.string() + ": 6 bad pixels (NaN/Inf/negative clamped to 0, above 1e20 to 1e20)");
}

std::vector<uint8_t> hdrHeader(const std::string& resolution) {
    return test::bytesOf("#?RADIANCE\n# made by hand\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n" + resolution + "\n");
}

// The JPEG end check against real files: every JPEG of Debian's assimp test models (baseline and progressive
// encoders of many programs) reaches its end-of-image marker, and is refused cut short, with an error naming it.
// Data after the marker (a trailer) is allowed.
TEST(Jpeg, RealFilesReachTheirEndAndTruncatedOnesAreRefused) {
    const std::filesystem::path root = "/usr/share/assimp/models";
    if (!std::filesystem::exists(root)) GTEST_SKIP() << root << " not installed (assimp-testmodels)";
    size_t checked = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
        if (!e.is_regular_file()) continue;
        auto bytes = readFile(e.path());
        ASSERT_TRUE(bytes) << bytes.error();
        if (detectFormat(*bytes) != FileFormat::Jpeg) continue;
        SCOPED_TRACE(e.path().string());
        ++checked;
        EXPECT_TRUE(jpegReachesEnd(*bytes));
        std::vector<uint8_t> trailer = *bytes;
        trailer.insert(trailer.end(), 3000, 0x55);
        EXPECT_TRUE(jpegReachesEnd(trailer));
        // Just before the end, where the file ends with its marker (one has 256 bytes after it).
        const bool endsWithMarker = (*bytes)[bytes->size() - 2] == 0xff && bytes->back() == 0xd9;
        for (size_t cut : {endsWithMarker ? bytes->size() - 1 : bytes->size() / 3, bytes->size() * 9 / 10,
                           bytes->size() / 2}) {
            EXPECT_FALSE(jpegReachesEnd(std::span(*bytes).first(cut))) << "cut at " << cut;
            auto r = decodeImage(std::span(*bytes).first(cut), "cut.jpg");
            ASSERT_FALSE(r) << "cut at " << cut;
            EXPECT_EQ(r.error(), "cut.jpg: truncated JPEG data (the file ends before its end-of-image marker)");
        }
    }
    std::printf("%zu JPEG files checked\n", checked);
    EXPECT_GE(checked, 10u);
}

TEST(Hdr, ReadsHandWrittenFlatAndRleScanlines) {
    // Flat 3x1: RGBE (128,64,32,129) = (1, 0.5, 0.25); (255,0,0,136) = 255; exponent 0 = black.
    std::vector<uint8_t> flat = hdrHeader("-Y 1 +X 3");
    flat.insert(flat.end(), {128, 64, 32, 129, 255, 0, 0, 136, 200, 200, 200, 0});
    auto a = decodeImage(flat, "flat.hdr");
    ASSERT_TRUE(a) << a.error();
    EXPECT_EQ(a->format, FileFormat::Hdr);
    ASSERT_EQ(a->image.channels, 3u);
    EXPECT_EQ(a->image.pixels, (std::vector<float>{1.0f, 0.5f, 0.25f, 255.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f}));

    // RLE 8x2 (new-style): row 0 all (128,128,128,130) = 2.0 as runs; row 1 literal mantissas 1..8 with E=136.
    std::vector<uint8_t> rle = hdrHeader("-Y 2 +X 8");
    rle.insert(rle.end(), {2, 2, 0, 8});
    for (int c = 0; c < 3; ++c) rle.insert(rle.end(), {128 + 8, 128});
    rle.insert(rle.end(), {128 + 8, 130});
    rle.insert(rle.end(), {2, 2, 0, 8});
    for (int c = 0; c < 3; ++c) rle.insert(rle.end(), {8, 1, 2, 3, 4, 5, 6, 7, 8});
    rle.insert(rle.end(), {128 + 3, 136, 5, 136, 136, 136, 136, 136});  // a run then a literal chunk
    auto b = decodeImage(rle, "rle.hdr");
    ASSERT_TRUE(b) << b.error();
    ASSERT_EQ(b->image.width, 8u);
    for (uint32_t x = 0; x < 8; ++x) {
        EXPECT_EQ(b->image.at(x, 0, 1), 2.0f);
        EXPECT_EQ(b->image.at(x, 1, 2), float(x + 1)) << x;
    }
    // The same bytes through stb_image agree.
    int w, h, n;
    float* s = stbi_loadf_from_memory(rle.data(), int(rle.size()), &w, &h, &n, 3);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(std::vector<float>(s, s + 48), b->image.pixels);
    stbi_image_free(s);

    // Bottom-up orientation flips rows.
    std::vector<uint8_t> up = hdrHeader("+Y 2 +X 1");
    up.insert(up.end(), {128, 128, 128, 129, 128, 128, 128, 130});
    auto c = decodeImage(up, "up.hdr");
    ASSERT_TRUE(c) << c.error();
    EXPECT_EQ(c->image.at(0, 0), 2.0f);
    EXPECT_EQ(c->image.at(0, 1), 1.0f);
}

// EXPOSURE= and COLORCORR= say what was multiplied into the stored values, cumulatively (the Radiance file
// format): the radiance read is the stored value divided by their product. They had been ignored.
TEST(Hdr, ExposureAndColorCorrectionAreDividedOut) {
    const std::vector<uint8_t> pixel = {128, 64, 32, 129};  // (1, 0.5, 0.25) as stored
    std::vector<uint8_t> file =
        test::bytesOf("#?RADIANCE\nEXPOSURE=2\nFORMAT=32-bit_rle_rgbe\nEXPOSURE= 2.0\nCOLORCORR=1 2 0.5\n\n-Y 1 +X 1\n");
    file.insert(file.end(), pixel.begin(), pixel.end());
    auto a = decodeImage(file, "exposed.hdr");
    ASSERT_TRUE(a) << a.error();
    EXPECT_EQ(a->image.pixels, (std::vector<float>{1.0f / 4, 0.5f / 8, 0.25f / 2}));
}

// A header saved with Windows line ends (CR LF) reads as the same image; a CR inside a line is still an error.
TEST(Hdr, HeaderWithWindowsLineEndsReads) {
    const std::vector<uint8_t> pixels = {128, 64, 32, 129, 255, 0, 0, 136};
    std::vector<uint8_t> crlf = test::bytesOf("#?RADIANCE\r\nFORMAT=32-bit_rle_rgbe\r\n\r\n-Y 1 +X 2\r\n");
    crlf.insert(crlf.end(), pixels.begin(), pixels.end());
    auto a = decodeImage(crlf, "crlf.hdr");
    ASSERT_TRUE(a) << a.error();
    EXPECT_EQ(a->image.pixels, (std::vector<float>{1.0f, 0.5f, 0.25f, 255.0f, 0.0f, 0.0f}));

    std::vector<uint8_t> bad = test::bytesOf("#?RADIANCE\nFORMAT=32-bit_rle\rrgbe\n\n-Y 1 +X 2\n");
    bad.insert(bad.end(), pixels.begin(), pixels.end());
    auto b = decodeImage(bad, "bad.hdr");
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().find("bad.hdr: unsupported HDR pixel format"), std::string::npos) << b.error();
}

TEST(Hdr, WriterRoundTripsAndStbAgrees) {
    for (uint32_t w : {5u, 64u}) {  // flat and RLE scanlines
        Image img = randomImage(w, 6, 3, w, 0.0f, 50.0f);
        for (uint32_t x = 0; x < w; ++x) img.at(x, 2, 0) = img.at(x, 2, 1) = img.at(x, 2, 2) = 3.0f;  // runs
        img.at(1, 1, 0) = 1000.0f;
        const fs::path p = scratchFile("rt" + std::to_string(w) + ".hdr");
        ASSERT_TRUE(writeHdr(p, img));
        auto back = readImage(p);
        ASSERT_TRUE(back) << back.error();
        for (uint32_t y = 0; y < 6; ++y)
            for (uint32_t x = 0; x < w; ++x) {
                float maxc = std::max({img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)});
                for (uint32_t c = 0; c < 3; ++c)
                    ASSERT_NEAR(back->image.at(x, y, c), img.at(x, y, c), maxc / 128.0f) << x << "," << y;
            }
        EXPECT_EQ(back->image.at(1, 1, 0), 1000.0f);
        EXPECT_EQ(back->image.at(3, 2, 1), 3.0f);
        auto bytes = readFile(p);
        int sw, sh, sn;
        float* s = stbi_loadf_from_memory(bytes->data(), int(bytes->size()), &sw, &sh, &sn, 3);
        ASSERT_NE(s, nullptr);
        EXPECT_EQ(std::vector<float>(s, s + size_t(sw) * sh * 3), back->image.pixels);
        stbi_image_free(s);
    }
}

TEST(Helpers, ConvertChannelsAndDownsample) {
    Image rgba(1, 1, 4);
    rgba.pixels = {1.0f, 0.5f, 0.25f, 0.75f};
    EXPECT_EQ(convertChannels(rgba, 3).pixels, (std::vector<float>{1.0f, 0.5f, 0.25f}));
    EXPECT_EQ(convertChannels(rgba, 2).pixels[1], 0.75f);
    EXPECT_NEAR(convertChannels(rgba, 1).pixels[0], 0.2126f + 0.7152f * 0.5f + 0.0722f * 0.25f, 1e-6f);
    Image grey(1, 1, 1);
    grey.pixels = {0.3f};
    EXPECT_EQ(convertChannels(grey, 4).pixels, (std::vector<float>{0.3f, 0.3f, 0.3f, 1.0f}));

    Image img(5, 2, 1);
    for (uint32_t x = 0; x < 5; ++x) img.at(x, 0) = img.at(x, 1) = float(x);
    const Image half = downsample2x(img);
    ASSERT_EQ(half.width, 2u);
    ASSERT_EQ(half.height, 1u);
    EXPECT_FLOAT_EQ(half.at(0, 0), 0.5f);
    EXPECT_FLOAT_EQ(half.at(1, 0), 3.0f);  // columns 2, 3, 4
    EXPECT_EQ(downsample2x(Image(1, 1, 3, 2.0f)).pixels, (std::vector<float>{2.0f, 2.0f, 2.0f}));
}

TEST(Dispatch, ByContentNotExtension) {
    const Image img = ramp(4, 4, 3, 1.0f, 255);
    ASSERT_TRUE(writePng(scratchFile("really_png.exr"), img));
    auto back = readImage(scratchFile("really_png.exr"));
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->format, FileFormat::Png);
    ASSERT_TRUE(writeImage(scratchFile("w.hdr"), img));
    EXPECT_EQ(readImage(scratchFile("w.hdr"))->format, FileFormat::Hdr);
    auto bad = writeImage(scratchFile("w.bmp"), img);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().find("w.bmp"), std::string::npos);
}

}  // namespace
}  // namespace prism::image

namespace prism::image {
namespace {

// Real Radiance files (../shared beside the checkout, when present): our RLE decoder must agree with stb_image
// to the bit on every pixel.
TEST(Hdr, RealFilesAgreeWithStb) {
    const fs::path dir = fs::path(PRISM_SOURCE_DIR) / ".." / "shared" / "assets" / "env";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) GTEST_SKIP() << "no " << dir;
    int checked = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".hdr") continue;
        SCOPED_TRACE(entry.path().string());
        auto ours = readImage(entry.path());
        ASSERT_TRUE(ours) << ours.error();
        auto bytes = readFile(entry.path());
        int w, h, n;
        float* s = stbi_loadf_from_memory(bytes->data(), int(bytes->size()), &w, &h, &n, 3);
        ASSERT_NE(s, nullptr);
        EXPECT_EQ(uint32_t(w), ours->image.width);
        EXPECT_EQ(uint32_t(h), ours->image.height);
        EXPECT_EQ(std::vector<float>(s, s + size_t(w) * h * 3), ours->image.pixels);
        stbi_image_free(s);
        ++checked;
    }
    EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace prism::image
