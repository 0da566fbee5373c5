// Image I/O shared by the IBL baker and the renderer: a float image type, readers for Radiance .hdr, PNG (8/16
// bit), JPEG, OpenEXR and KTX2 (dispatched by content, not by extension), and atomic writers for PNG, EXR and
// .hdr. KTX2 textures (mips, cubes, arrays) are in image/ktx2.h, the GPU pixel packers in image/pack.h, PSNR
// and difference images in image/compare.h.
//
// Conventions, everywhere in this module:
//   - row 0 is the TOP row; pixels are interleaved (R G B A R G B A ...), rows packed without padding;
//   - samples are float and linear light, except PNG/JPEG which are read as stored (encoded values in [0,1])
//     unless ReadOptions::srgbToLinear asks for decoding;
//   - channel layouts by count: 1 = grey (Y), 2 = grey + alpha, 3 = RGB, 4 = RGBA (a KTX2 RG format decodes to
//     2 channels holding R and G, the one exception);
//   - every error is one line that starts with the file name: "sky.exr: truncated file".
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/files.h"
#include "core/huge_pages.h"
#include "core/result.h"

namespace prism::image {

struct Image {
    uint32_t width = 0, height = 0;
    uint32_t channels = 0;      // 1..4
    std::vector<float> pixels;  // width * height * channels samples

    Image() = default;
    Image(uint32_t w, uint32_t h, uint32_t c, float fill = 0.0f)
        : width(w), height(h), channels(c), pixels(core::hugePageVector(size_t(w) * h * c, fill)) {}

    bool empty() const { return pixels.empty(); }
    size_t index(uint32_t x, uint32_t y, uint32_t c = 0) const { return (size_t(y) * width + x) * channels + c; }
    float& at(uint32_t x, uint32_t y, uint32_t c = 0) { return pixels[index(x, y, c)]; }
    float at(uint32_t x, uint32_t y, uint32_t c = 0) const { return pixels[index(x, y, c)]; }
};

enum class FileFormat { Unknown, Hdr, Png, Jpeg, Exr, Ktx2 };
const char* formatName(FileFormat format);              // "HDR", "PNG", ...
FileFormat detectFormat(std::span<const uint8_t> bytes);  // by magic number; Unknown if none matches
FileFormat formatFromExtension(const fs::path& path);     // by extension (case-insensitive); for writers
// "an EXR image" when a file's bytes (by magic number) or else its name (by extension) make it an image of a
// supported format, "" otherwise: the JSON readers (scene files, ibl.json) name an image given in their place
// as one rather than fail as JSON ("line 1 column 1: syntax error").
std::string describeImageFile(std::span<const uint8_t> bytes, const fs::path& name);

// Whether a JPEG's markers run from its start-of-image to an end-of-image marker within `bytes` (false: the file
// ends inside it). stb_image decodes a truncated JPEG without a word, the missing rows from zeros, so the
// readers check this first. Data after the end-of-image marker (a trailer, an appended video) is allowed, and a
// marker structure this walk does not follow counts as complete: stb_image judges those.
bool jpegReachesEnd(std::span<const uint8_t> bytes);

struct ReadOptions {
    bool srgbToLinear = false;  // PNG/JPEG: decode colour channels from sRGB to linear (alpha stays)
    uint32_t channels = 0;      // 0: as the file has them (EXR: always RGBA); 1..4: converted (convertChannels)
    uint32_t level = 0, layer = 0, face = 0;  // KTX2: which image of the texture (out of range: an error)
    bool warnBadPixels = true;  // log the bad-pixel warning (false: the caller reports LoadedImage::badPixels)
    // false: the samples as stored, NaN, Inf, negative and huge ones too (badPixels is then 0), for inspection
    // (prism-image info); the clamp is for inputs that are summed (environments) or shaded.
    bool clampBadPixels = true;
};

struct LoadedImage {
    Image image;
    FileFormat format = FileFormat::Unknown;
    uint32_t sourceBits = 0;   // bits per stored sample: PNG 8/16, JPEG 8, HDR 8 (RGBE), EXR 16/32, KTX2 per format
    bool sourceFloat = false;  // stored samples are floating point (HDR, EXR, float KTX2 formats)
    uint64_t badPixels = 0;    // pixels that had a NaN, Inf, negative or huge sample, now clamped (clampBadPixels)
    uint32_t levels = 1, layers = 1, faces = 1;  // KTX2: the images the texture holds (the image is one of them)
};

// Reads any supported format. KTX2 gives the level, layer and face ReadOptions picks (read the whole texture with
// readKtx2).
// Bad samples (NaN, +-Inf, negative) are set to 0 and counted; one warning names the file and the count.
// Sides of 0 or above config::kMaxImageSide are refused: "FILE: absurd image size WxH".
Result<LoadedImage> readImage(const fs::path& path, const ReadOptions& options = {});
// The same from memory; `name` stands for the file in messages.
Result<LoadedImage> decodeImage(std::span<const uint8_t> bytes, const std::string& name,
                                const ReadOptions& options = {});

struct PngOptions {
    uint32_t bits = 8;        // 8 or 16 bits per sample
    bool srgbEncode = false;  // encode linear colour channels with the sRGB curve (alpha is kept linear)
};
// Values are clamped to [0,1] and rounded to the nearest code. 1..4 channels (grey, grey+alpha, RGB, RGBA).
Status writePng(const fs::path& path, const Image& image, const PngOptions& options = {});

enum class ExrCompression { None, Rle, Zips, Zip, Piz };  // the lossless ones
struct ExrChannel {
    std::string name;           // e.g. "Z" or "mask"; must not clash with the colour channels
    std::vector<float> values;  // width * height, row 0 on top
};
struct ExrOptions {
    bool half = true;  // 16-bit half samples (rounded to nearest even) or 32-bit float
    ExrCompression compression = ExrCompression::Zip;
    std::vector<ExrChannel> extra;  // optional additional channels, stored with the same sample type
};
// 1 channel -> Y, 2 -> Y A, 3 -> R G B, 4 -> R G B A.
Status writeExr(const fs::path& path, const Image& image, const ExrOptions& options = {});

// Every channel of an EXR file as stored (readImage keeps R, G, B, A or Y and clamps bad samples): the colour
// channels first (R G B A, or Y A, those the file has), then the others in the file's (alphabetical) order, each
// over the display window as readImage frames it, with no clamping.
struct ExrChannels {
    uint32_t width = 0, height = 0;
    uint32_t sourceBits = 16;   // 32 when any channel is float or uint
    bool sourceFloat = true;    // false when any channel is uint
    std::vector<ExrChannel> channels;
};
Result<ExrChannels> decodeExrChannels(std::span<const uint8_t> bytes, const std::string& name);

// Radiance RGBE, uncompressed scanlines. Grey is replicated, alpha dropped, bad and negative values become 0.
Status writeHdr(const fs::path& path, const Image& image);

// Writes by the path's extension: .png (8-bit unless bits16), .exr (half), .hdr. KTX2 is not a plain image:
// see image/ktx2.h.
Status writeImage(const fs::path& path, const Image& image, bool pngBits16 = false);

// The sRGB transfer curve (IEC 61966-2-1), for one value in [0,1] (values outside are clamped).
float srgbToLinear(float encoded);
float linearToSrgb(float linear);

// Channel count conversion with the layouts above: grey is replicated to RGB, RGB becomes grey by Rec. 709
// luminance, a missing alpha is 1, a dropped alpha is discarded.
Image convertChannels(const Image& image, uint32_t channels);

// Half-size image by a 2x2 box filter (odd sides: the last row/column is averaged in); 1x1 stays 1x1.
Image downsample2x(const Image& image);

// Largest sample value an input image keeps. Environments above it are broken files, not skies (an unclipped
// sun is ~1e9): a bake sums millions of texels with weights up to ~1e7, which overflowed float to Inf and NaN
// for inputs near 1e38, while 1e20 keeps every sum finite.
inline constexpr float kMaxPixelValue = 1e20f;
// What clampBadPixels does, for the warnings that count them.
inline constexpr const char* kBadPixelRule = "NaN/Inf/negative clamped to 0, above 1e20 to 1e20";

// A sample clampBadPixels changes: NaN, +-Inf, negative, or above kMaxPixelValue (!(v >= 0) catches NaN too).
inline bool isBadSample(float v) { return !(v >= 0.0f) || v > kMaxPixelValue; }

// Sets NaN, +-Inf and negative samples to 0 and those above kMaxPixelValue to it; returns how many pixels had
// at least one such sample.
uint64_t clampBadPixels(Image& image);

}  // namespace prism::image
