// Bad input never crashes and always gives one line naming the file: missing, empty, wrong magic, absurd sizes,
// and a little fuzzing (every format truncated at many lengths, bytes flipped). Run it under ASan/UBSan.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <stb_image_write.h>
#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <random>

#include "config.h"
#include "image/image.h"
#include "image/ktx2.h"
#include "test_util.h"

namespace prism::image {
namespace {

using test::scratchFile;

void expectErrorNaming(const Result<LoadedImage>& r, const std::string& name, const std::string& what = "") {
    ASSERT_FALSE(r) << name << " should not load";
    EXPECT_EQ(r.error().rfind(name + ": ", 0), 0u) << r.error();
    EXPECT_EQ(r.error().find('\n'), std::string::npos) << r.error();
    if (!what.empty()) {
        EXPECT_EQ(r.error(), name + ": " + what);
    }
}

TEST(BadInput, MissingEmptyAndWrongMagic) {
    expectErrorNaming(readImage("/nonexistent/prism/sky.exr"), "/nonexistent/prism/sky.exr");
    const fs::path empty = scratchFile("empty.hdr");
    test::writeBytes(empty, {});
    expectErrorNaming(readImage(empty), empty.string(), "empty file");
    const fs::path text = scratchFile("text.png");
    test::writeBytes(text, test::bytesOf("hello, not a picture"));
    expectErrorNaming(readImage(text), text.string(), "not a PNG file (wrong magic number)");
    expectErrorNaming(decodeImage(test::bytesOf("GIF89a...."), "x.gif"), "x.gif",
                      "unrecognised image format (expected HDR, PNG, JPEG, EXR or KTX2)");
    expectErrorNaming(readImage(fs::temp_directory_path()), fs::temp_directory_path().string());
    auto ktx = readKtx2(text);
    ASSERT_FALSE(ktx);
    EXPECT_EQ(ktx.error(), text.string() + ": not a KTX2 file (wrong identifier)");
}

TEST(BadInput, AbsurdSizesAreRefusedBeforeAllocating) {
    const std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n";
    const fs::path hdrPath = scratchFile("huge.hdr");
    test::writeBytes(hdrPath, test::bytesOf(hdr));
    expectErrorNaming(readImage(hdrPath), hdrPath.string(), "absurd image size 100000x100000");
    expectErrorNaming(decodeImage(test::bytesOf("#?RGBE\n\n-Y 0 +X 5\n"), "zero.hdr"), "zero.hdr", "absurd image size 5x0");
    expectErrorNaming(decodeImage(test::bytesOf("#?RGBE\n\n-Y 16385 +X 1\n"), "tall.hdr"), "tall.hdr",
                      "absurd image size 1x16385");

    // KTX2 header claiming 2^30 x 5 (and a few bytes of nothing after it).
    std::vector<uint8_t> ktx = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    const uint32_t header[17] = {97, 2, 1u << 30, 5, 0, 0, 1, 1, 0, 104, 44, 0, 0, 0, 0, 0, 0};
    ktx.resize(12 + sizeof header);
    std::memcpy(ktx.data() + 12, header, sizeof header);
    ktx.resize(ktx.size() + 64);
    const fs::path ktxPath = scratchFile("huge.ktx2");
    test::writeBytes(ktxPath, ktx);
    expectErrorNaming(readImage(ktxPath), ktxPath.string(), "absurd image size 1073741824x5");
    std::memcpy(ktx.data() + 20, "\x10\0\0\0", 4);  // width 16 now; layers 2^31
    std::memcpy(ktx.data() + 32, "\0\0\0\x80", 4);
    expectErrorNaming(decodeImage(ktx, "layers.ktx2"), "layers.ktx2", "absurd KTX2 layer count 2147483648 (at most 2048)");

    // PNG whose IHDR (with a valid CRC) claims 100000 x 100000.
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                0, 1, 0x86, 0xa0, 0, 1, 0x86, 0xa0, 8, 2, 0, 0, 0};
    const uLong crc = crc32(0, png.data() + 12, 17);
    png.insert(png.end(), {uint8_t(crc >> 24), uint8_t(crc >> 16), uint8_t(crc >> 8), uint8_t(crc)});
    expectErrorNaming(decodeImage(png, "huge.png"), "huge.png", "absurd image size 100000x100000");

    // JPEG whose SOF0 claims 60000 x 60000 (stb alone would only say "unknown image type").
    const std::vector<uint8_t> jpeg = {0xff, 0xd8, 0xff, 0xe0, 0, 4, 'J', 'F', 0xff, 0xc0, 0, 17, 8, 0xea, 0x60,
                                       0xea, 0x60, 3, 1, 0x11, 0, 2, 0x11, 0, 3, 0x11, 0, 0xff, 0xd9};
    expectErrorNaming(decodeImage(jpeg, "huge.jpg"), "huge.jpg", "absurd image size 60000x60000");

    // EXR with its dataWindow patched to 100000 wide.
    ASSERT_TRUE(writeExr(scratchFile("small.exr"), Image(4, 4, 3, 1.0f)));
    std::vector<uint8_t> exr = *readFile(scratchFile("small.exr"));
    const char key[] = "dataWindow\0box2i";
    auto it = std::search(exr.begin(), exr.end(), key, key + sizeof key);
    ASSERT_NE(it, exr.end());
    const size_t value = size_t(it - exr.begin()) + sizeof key + 4;
    const int32_t xMax = 99999;
    std::memcpy(exr.data() + value + 8, &xMax, 4);
    expectErrorNaming(decodeImage(exr, "wide.exr"), "wide.exr", "absurd image size 100000x4");
}

// Valid files of every kind, small enough to truncate at every length.
std::vector<std::pair<std::string, std::vector<uint8_t>>> sampleFiles() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> d(0.0f, 3.0f);
    Image img(24, 10, 4);
    for (float& v : img.pixels) v = d(rng);
    std::vector<std::pair<std::string, std::vector<uint8_t>>> files;
    auto add = [&](const std::string& name, Status written) {
        EXPECT_TRUE(written) << name;
        files.emplace_back(name, *readFile(scratchFile(name)));
    };
    add("fuzz.hdr", writeHdr(scratchFile("fuzz.hdr"), img));  // RLE scanlines (width 24)
    add("fuzz-flat.hdr", writeHdr(scratchFile("fuzz-flat.hdr"), downsample2x(downsample2x(img))));
    add("fuzz8.png", writePng(scratchFile("fuzz8.png"), img));
    add("fuzz16.png", writePng(scratchFile("fuzz16.png"), img, {.bits = 16}));
    add("fuzz-half.exr", writeExr(scratchFile("fuzz-half.exr"), img));
    add("fuzz-piz.exr", writeExr(scratchFile("fuzz-piz.exr"), img, {.half = false, .compression = ExrCompression::Piz}));
    add("fuzz-rle.exr", writeExr(scratchFile("fuzz-rle.exr"), img, {.half = true, .compression = ExrCompression::Rle}));
    std::vector<std::vector<Image>> levels;
    for (Image level = Image(8, 8, 4, 0.5f);; level = downsample2x(level)) {
        levels.push_back(std::vector<Image>(6, level));
        if (level.width == 1) break;
    }
    add("fuzz.ktx2", writeKtx2(scratchFile("fuzz.ktx2"), *buildTexture(VK_FORMAT_E5B9G9R9_UFLOAT_PACK32, 0, 6, levels)));
    std::vector<uint8_t> rgb(24 * 10 * 3, 100), jpeg;
    stbi_write_jpg_to_func([](void* ctx, void* data, int n) {
        auto* out = static_cast<std::vector<uint8_t>*>(ctx);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + n);
    }, &jpeg, 24, 10, 3, rgb.data(), 90);
    files.emplace_back("fuzz.jpg", jpeg);
    return files;
}

// What any decode must give: a one-line error naming the file, or a sane image.
void expectErrorOrImage(const Result<LoadedImage>& r, const std::string& name) {
    if (r) {
        EXPECT_GE(r->image.width, 1u);
        EXPECT_LE(r->image.width, config::kMaxImageSide);
        EXPECT_EQ(r->image.pixels.size(), size_t(r->image.width) * r->image.height * r->image.channels);
    } else {
        EXPECT_EQ(r.error().rfind(name + ": ", 0), 0u) << r.error();
        for (char c : r.error()) ASSERT_GE(static_cast<unsigned char>(c), 0x20) << "control character in: " << r.error();
    }
}

TEST(BadInput, TruncatedFilesGiveErrors) {
    test::LogCatcher quiet;
    for (const auto& [name, bytes] : sampleFiles()) {
        SCOPED_TRACE(name);
        ASSERT_TRUE(decodeImage(bytes, name)) << "the untruncated file must load";
        const size_t step = std::max<size_t>(1, bytes.size() / 400);
        for (size_t n = 0; n < bytes.size(); n += (n < 300 ? 1 : step)) {
            auto r = decodeImage(std::span(bytes).first(n), name);
            // Our own decoders (HDR, KTX2), OpenEXR and the JPEG marker walk (image::jpegReachesEnd) notice every
            // truncation; stb may pad PNG data.
            const bool strict = name.ends_with(".hdr") || name.ends_with(".ktx2") || name.ends_with(".exr") ||
                                name.ends_with(".jpg");
            if (strict) {
                ASSERT_FALSE(r) << "truncated at " << n << " of " << bytes.size();
            }
            expectErrorOrImage(r, name);
        }
    }
}

TEST(BadInput, FlippedBytesNeverCrash) {
    test::LogCatcher quiet;
    std::mt19937 rng(77);
    // PRISM_FUZZ_ITERATIONS=N fuzzes harder by hand; the suite's default keeps it quick under ASan.
    const char* env = std::getenv("PRISM_FUZZ_ITERATIONS");
    const int iterations = env ? std::max(1, std::atoi(env)) : 300;
    for (const auto& [name, original] : sampleFiles()) {
        SCOPED_TRACE(name);
        for (int i = 0; i < iterations; ++i) {
            std::vector<uint8_t> bytes = original;
            const int flips = 1 + int(rng() % 4);
            for (int f = 0; f < flips; ++f) {
                // Bias towards the header, where sizes and offsets live.
                const size_t at = (i % 2 ? rng() % std::min<size_t>(bytes.size(), 400) : rng() % bytes.size());
                bytes[at] = i % 3 ? uint8_t(bytes[at] ^ (1u << (rng() % 8))) : uint8_t(rng());
            }
            expectErrorOrImage(decodeImage(bytes, name), name);
        }
    }
}

// A broken PNG or JPEG's message gives stb_image's reason only when it is that format's: stb tries every loader,
// and the last one's reason stays, so a JPEG with a zeroed header byte had read "corrupt JPEG data (bad png
// sig)", and some PNGs "corrupt PNG data ()".
TEST(BadInput, DecoderReasonsAreTheFormatsOwn) {
    auto append = [](void* ctx, void* data, int n) {
        auto* out = static_cast<std::vector<uint8_t>*>(ctx);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + n);
    };
    std::vector<uint8_t> rgb(64 * 64 * 3, 100), jpeg, png;
    stbi_write_jpg_to_func(append, &jpeg, 64, 64, 3, rgb.data(), 90);
    stbi_write_png_to_func(append, &png, 64, 64, 3, rgb.data(), 64 * 3);
    int failures = 0;
    for (auto [bytes, name] : {std::pair{&jpeg, "x.jpg"}, std::pair{&png, "x.png"}})
        for (size_t i = 2; i < bytes->size(); ++i) {
            std::vector<uint8_t> m = *bytes;
            m[i] = 0;
            auto r = decodeImage(m, name);
            if (r) continue;
            ++failures;
            EXPECT_EQ(r.error().find("()"), std::string::npos) << i << ": " << r.error();
            if (std::string(name) == "x.jpg") {
                EXPECT_EQ(r.error().find("png"), std::string::npos) << i << ": " << r.error();
            }
        }
    EXPECT_GT(failures, 10);
}

TEST(BadInput, CorruptHdrScanlines) {
    std::vector<uint8_t> base = test::bytesOf("#?RADIANCE\n\n-Y 1 +X 8\n");
    // Each padded to the 12 bytes an RLE scanline of width 8 takes at least: shorter, the file is refused as
    // truncated before its scanline is looked at.
    const auto padded = [&](std::vector<uint8_t> b) {
        b.resize(std::max(b.size(), base.size() + 12), 0);
        return b;
    };
    std::vector<uint8_t> wrongWidth = base;
    wrongWidth.insert(wrongWidth.end(), {2, 2, 0, 9});
    expectErrorNaming(decodeImage(padded(wrongWidth), "w.hdr"), "w.hdr", "corrupt HDR scanline 1 (RLE width mismatch)");
    std::vector<uint8_t> longRun = base;
    longRun.insert(longRun.end(), {2, 2, 0, 8, 128 + 9, 1});
    expectErrorNaming(decodeImage(padded(longRun), "r.hdr"), "r.hdr", "corrupt HDR scanline 1 (run too long)");
    std::vector<uint8_t> zero = base;
    zero.insert(zero.end(), {2, 2, 0, 8, 0});
    expectErrorNaming(decodeImage(padded(zero), "z.hdr"), "z.hdr", "corrupt HDR scanline 1 (bad literal count)");
    expectErrorNaming(decodeImage(test::bytesOf("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n...."), "x.hdr"),
                      "x.hdr", "unsupported HDR pixel format '32-bit_rle_xyze' (only 32-bit_rle_rgbe)");
    expectErrorNaming(decodeImage(test::bytesOf("#?RADIANCE\n\n-Y 1 -X 1\n...."), "o.hdr"), "o.hdr",
                      "unsupported HDR orientation '-Y 1 -X 1' (only -Y H +X W and +Y H +X W)");
    expectErrorNaming(decodeImage(test::bytesOf("#?RADIANCE\n\n-Y 1 +X 1 junk\n"), "j.hdr"), "j.hdr",
                      "bad HDR resolution line '-Y 1 +X 1 junk'");
    // A transposed image (X first) is a legal resolution line: named as an orientation not read, not as a bad line.
    expectErrorNaming(decodeImage(test::bytesOf("#?RADIANCE\n\n+X 1 -Y 1\n...."), "t.hdr"), "t.hdr",
                      "unsupported HDR orientation '+X 1 -Y 1' (only -Y H +X W and +Y H +X W)");
    expectErrorNaming(decodeImage(test::bytesOf("#?RADIANCE\nEXPOSURE=abc\n\n-Y 1 +X 1\n...."), "e.hdr"), "e.hdr",
                      "bad HDR header line 'EXPOSURE=abc' (EXPOSURE= takes a positive number)");
    expectErrorNaming(decodeImage(test::bytesOf("#?RADIANCE\nCOLORCORR=1 0 1\n\n-Y 1 +X 1\n...."), "c.hdr"),
                      "c.hdr", "bad HDR header line 'COLORCORR=1 0 1' (COLORCORR= takes three positive numbers)");
    // Shorter than the declared size can be (two flat scanlines of width 1 are 8 bytes): refused before the
    // pixels are allocated.
    expectErrorNaming(decodeImage(test::bytesOf("#?RADIANCE\n\n-Y 2 +X 1\n\1\1\1\1"), "t.hdr"), "t.hdr",
                      "truncated HDR pixel data (1x2 needs at least 8 bytes, the file has 4 after its header)");
    // Long enough for the declared size as RLE (12 bytes a scanline at width 8), but its first scanline is flat
    // (32 bytes), which leaves nothing for the second.
    std::vector<uint8_t> flatThenNothing = test::bytesOf("#?RADIANCE\n\n-Y 2 +X 8\n");
    flatThenNothing.resize(flatThenNothing.size() + 32, 1);
    expectErrorNaming(decodeImage(flatThenNothing, "f.hdr"), "f.hdr", "truncated HDR pixel data (scanline 2 of 2)");
}

// A tiny file that declares the largest size: refused from the header and the file's length, without allocating
// the 1.6 GB image first (under ASan an allocation that size fails the test by itself).
TEST(BadInput, HdrDeclaringMoreThanTheFileHoldsAllocatesNothing) {
    std::vector<uint8_t> bytes = test::bytesOf("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n");
    bytes.resize(bytes.size() + 4000, 0);
    const auto peakRssBytes = [] {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        return size_t(usage.ru_maxrss) * 1024;
    };
    const size_t before = peakRssBytes();
    expectErrorNaming(decodeImage(bytes, "big.hdr"), "big.hdr",
                      "truncated HDR pixel data (16384x8192 needs at least 8552448 bytes, the file has 4000 after its "
                      "header)");
    EXPECT_LT(peakRssBytes() - before, size_t(64) << 20) << "the pixels were allocated before the check";

    // A whole JPEG (its end-of-image marker there) whose frame header is patched to the largest size: stb_image
    // pads the missing coded blocks with zeros, so it had decoded 2 GB of grey. Each 8x8 block codes at least one
    // bit.
    std::vector<uint8_t> rgb(64 * 64 * 3, 100), jpeg;
    stbi_write_jpg_to_func([](void* ctx, void* data, int n) {
        auto* out = static_cast<std::vector<uint8_t>*>(ctx);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + n);
    }, &jpeg, 64, 64, 3, rgb.data(), 90);
    bool patched = false;
    for (size_t i = 2; i + 9 < jpeg.size() && !patched; i += 2 + (size_t(jpeg[i + 2]) << 8 | jpeg[i + 3])) {
        ASSERT_EQ(jpeg[i], 0xff);
        if (jpeg[i + 1] == 0xc0) {
            jpeg[i + 5] = 8192 >> 8, jpeg[i + 6] = 0, jpeg[i + 7] = 16384 >> 8, jpeg[i + 8] = 0;
            patched = true;
        }
    }
    ASSERT_TRUE(patched) << "no baseline frame header";
    expectErrorNaming(decodeImage(jpeg, "big.jpg"), "big.jpg", "truncated JPEG data (16384x8192 needs at least 393216 bytes, the file has " +
                                                        std::to_string(jpeg.size()) + ")");  // 4:2:0: 3 x 2^20 blocks
    EXPECT_LT(peakRssBytes() - before, size_t(64) << 20) << "the pixels were decoded before the check";
}

}  // namespace
}  // namespace prism::image
