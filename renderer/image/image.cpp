// Format dispatch, bad-pixel clamping and the small pixel helpers shared by every codec.
#include "image/image.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "config.h"
#include "core/log.h"
#include "image/codecs.h"

namespace prism::image {
namespace {

bool startsWith(std::span<const uint8_t> bytes, const char* magic, size_t n) {
    return bytes.size() >= n && std::memcmp(bytes.data(), magic, n) == 0;
}

}  // namespace

namespace detail {

Status checkImageSize(const std::string& name, int64_t width, int64_t height) {
    const int64_t maxSide = config::kMaxImageSide;
    if (width < 1 || height < 1 || width > maxSide || height > maxSide)
        return fail("%s: absurd image size %lldx%lld", name.c_str(), (long long)width, (long long)height);
    return {};
}

}  // namespace detail

const char* formatName(FileFormat format) {
    switch (format) {
        case FileFormat::Hdr: return "HDR";
        case FileFormat::Png: return "PNG";
        case FileFormat::Jpeg: return "JPEG";
        case FileFormat::Exr: return "EXR";
        case FileFormat::Ktx2: return "KTX2";
        default: return "unknown";
    }
}

FileFormat detectFormat(std::span<const uint8_t> bytes) {
    if (startsWith(bytes, "\x89PNG\r\n\x1a\n", 8)) return FileFormat::Png;
    if (startsWith(bytes, "\xff\xd8\xff", 3)) return FileFormat::Jpeg;
    if (startsWith(bytes, "\x76\x2f\x31\x01", 4)) return FileFormat::Exr;
    if (startsWith(bytes, "\xabKTX 20\xbb\r\n\x1a\n", 12)) return FileFormat::Ktx2;
    // Radiance files begin "#?" and a program name ("#?RADIANCE", "#?RGBE").
    if (startsWith(bytes, "#?", 2)) return FileFormat::Hdr;
    return FileFormat::Unknown;
}

FileFormat formatFromExtension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".hdr" || ext == ".pic") return FileFormat::Hdr;
    if (ext == ".png") return FileFormat::Png;
    if (ext == ".jpg" || ext == ".jpeg") return FileFormat::Jpeg;
    if (ext == ".exr") return FileFormat::Exr;
    if (ext == ".ktx2") return FileFormat::Ktx2;
    return FileFormat::Unknown;
}

std::string describeImageFile(std::span<const uint8_t> bytes, const fs::path& name) {
    FileFormat f = detectFormat(bytes);
    if (f == FileFormat::Unknown) f = formatFromExtension(name);
    if (f == FileFormat::Unknown) return {};
    const bool vowel = f == FileFormat::Hdr || f == FileFormat::Exr;  // "an HDR", "an EXR"
    return std::string(vowel ? "an " : "a ") + formatName(f) + " image";
}

Result<LoadedImage> decodeImage(std::span<const uint8_t> bytes, const std::string& name,
                                const ReadOptions& options) {
    if (bytes.empty()) return fail("%s: empty file", name.c_str());
    if (options.channels > 4) return fail("%s: cannot convert to %u channels", name.c_str(), options.channels);
    const FileFormat format = detectFormat(bytes);
    Result<LoadedImage> loaded = fail("%s: unrecognised image format", name.c_str());
    switch (format) {
        case FileFormat::Hdr: loaded = detail::decodeHdr(bytes, name); break;
        case FileFormat::Png:
        case FileFormat::Jpeg: loaded = detail::decodePngJpeg(bytes, name, format); break;
        case FileFormat::Exr: loaded = detail::decodeExr(bytes, name); break;
        case FileFormat::Ktx2:
            loaded = detail::decodeKtx2Image(bytes, name, options.level, options.layer, options.face);
            break;
        case FileFormat::Unknown: {
            const FileFormat claimed = formatFromExtension(name);
            if (claimed != FileFormat::Unknown)
                return fail("%s: not a %s file (wrong magic number)", name.c_str(), formatName(claimed));
            return fail("%s: unrecognised image format (expected HDR, PNG, JPEG, EXR or KTX2)", name.c_str());
        }
    }
    if (!loaded) return loaded;
    LoadedImage& result = *loaded;
    result.format = format;
    result.badPixels = options.clampBadPixels ? clampBadPixels(result.image) : 0;
    if (result.badPixels && options.warnBadPixels)
        PRISM_WARN("%s: %llu bad pixels (%s)", name.c_str(), (unsigned long long)result.badPixels, kBadPixelRule);
    if (options.srgbToLinear && (format == FileFormat::Png || format == FileFormat::Jpeg)) {
        Image& img = result.image;
        const uint32_t colour = img.channels == 2 || img.channels == 4 ? img.channels - 1 : img.channels;
        for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
            for (uint32_t c = 0; c < colour; ++c)
                img.pixels[p * img.channels + c] = srgbToLinear(img.pixels[p * img.channels + c]);
    }
    if (options.channels && options.channels != result.image.channels)
        result.image = convertChannels(result.image, options.channels);
    return loaded;
}

Result<LoadedImage> readImage(const fs::path& path, const ReadOptions& options) {
    auto bytes = readFile(path);
    if (!bytes) return std::move(bytes).takeError();
    return decodeImage(*bytes, path.string(), options);
}

Status writePng(const fs::path& path, const Image& image, const PngOptions& options) {
    auto bytes = detail::encodePng(image, options, path.string());
    if (!bytes) return std::move(bytes).takeError();
    return writeFileAtomic(path, *bytes);
}

Status writeExr(const fs::path& path, const Image& image, const ExrOptions& options) {
    auto bytes = detail::encodeExr(image, options, path.string());
    if (!bytes) return std::move(bytes).takeError();
    return writeFileAtomic(path, *bytes);
}

Status writeHdr(const fs::path& path, const Image& image) {
    if (image.empty() || image.channels < 1 || image.channels > 4)
        return fail("%s: cannot write an empty image or one with %u channels", path.c_str(), image.channels);
    return writeFileAtomic(path, detail::encodeHdr(image));
}

Status writeImage(const fs::path& path, const Image& image, bool pngBits16) {
    switch (formatFromExtension(path)) {
        case FileFormat::Png: return writePng(path, image, {pngBits16 ? 16u : 8u, false});
        case FileFormat::Exr: return writeExr(path, image);
        case FileFormat::Hdr: return writeHdr(path, image);
        default:
            return fail("%s: cannot write this file type (use .png, .exr, .hdr, or the KTX2 writer)", path.c_str());
    }
}

float srgbToLinear(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

Image convertChannels(const Image& src, uint32_t channels) {
    Image dst(src.width, src.height, channels);
    const bool srcAlpha = src.channels == 2 || src.channels == 4;
    const bool dstAlpha = channels == 2 || channels == 4;
    for (size_t p = 0; p < size_t(src.width) * src.height; ++p) {
        const float* s = &src.pixels[p * src.channels];
        float* d = &dst.pixels[p * channels];
        float r, g, b;
        if (src.channels <= 2) {
            r = g = b = s[0];
        } else {
            r = s[0], g = s[1], b = s[2];
        }
        const float a = srcAlpha ? s[src.channels - 1] : 1.0f;
        if (channels <= 2) {
            d[0] = src.channels <= 2 ? r : 0.2126f * r + 0.7152f * g + 0.0722f * b;
        } else {
            d[0] = r, d[1] = g, d[2] = b;
        }
        if (dstAlpha) d[channels - 1] = a;
    }
    return dst;
}

Image downsample2x(const Image& src) {
    const uint32_t w = std::max(1u, src.width / 2), h = std::max(1u, src.height / 2);
    Image dst(w, h, src.channels);
    for (uint32_t y = 0; y < h; ++y) {
        // Each output pixel covers source rows/columns [2y, 2y+1]; the last one also takes an odd leftover.
        const uint32_t y0 = std::min(2 * y, src.height - 1);
        const uint32_t y1 = (y == h - 1) ? src.height - 1 : std::min(2 * y + 1, src.height - 1);
        for (uint32_t x = 0; x < w; ++x) {
            const uint32_t x0 = std::min(2 * x, src.width - 1);
            const uint32_t x1 = (x == w - 1) ? src.width - 1 : std::min(2 * x + 1, src.width - 1);
            const float n = float((y1 - y0 + 1) * (x1 - x0 + 1));
            for (uint32_t c = 0; c < src.channels; ++c) {
                float sum = 0.0f;
                for (uint32_t sy = y0; sy <= y1; ++sy)
                    for (uint32_t sx = x0; sx <= x1; ++sx) sum += src.at(sx, sy, c);
                dst.at(x, y, c) = sum / n;
            }
        }
    }
    return dst;
}

uint64_t clampBadPixels(Image& image) {
    uint64_t bad = 0;
    const uint32_t c = std::max(1u, image.channels);
    for (size_t i = 0; i < image.pixels.size(); i += c) {
        bool pixelBad = false;
        for (uint32_t k = 0; k < c && i + k < image.pixels.size(); ++k) {
            float& v = image.pixels[i + k];
            if (isBadSample(v)) {
                v = std::isfinite(v) && v > 0.0f ? kMaxPixelValue : 0.0f;  // a huge sample: the largest kept
                pixelBad = true;
            }
        }
        bad += pixelBad;
    }
    return bad;
}

}  // namespace prism::image
