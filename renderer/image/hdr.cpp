// Radiance RGBE (.hdr). Decoded here rather than by stb_image: stb pads a truncated file with zeros, and a
// truncated environment map must be an error, not a black band. Supports flat and new-style RLE scanlines,
// "-Y H +X W" (top-down) and "+Y H +X W" (bottom-up) orientations, FORMAT=32-bit_rle_rgbe.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/log.h"
#include "image/codecs.h"

namespace prism::image::detail {
namespace {

constexpr size_t kMaxHeaderBytes = 1 << 16;  // a header longer than this is not a Radiance file

// Reads one '\n'-terminated line without its terminator; false at end of data. A '\r' before the '\n' is dropped
// too: a header saved with Windows line ends is still a Radiance header (the pixel data after it is binary, so
// only the header can have been converted).
bool nextLine(std::span<const uint8_t> bytes, size_t& pos, std::string& line) {
    const size_t end = std::min(bytes.size(), kMaxHeaderBytes);
    line.clear();
    while (pos < end) {
        const char c = char(bytes[pos++]);
        if (c == '\n') {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            return true;
        }
        line.push_back(c);
    }
    return false;
}

float rgbeComponent(uint8_t mantissa, uint8_t exponent) {
    // Same convention as stb_image and Radiance's colr_color without the half-unit offset, so that values
    // written by encodeHdr come back exactly.
    return exponent ? std::ldexp(float(mantissa), int(exponent) - (128 + 8)) : 0.0f;
}

void encodeRgbe(const float* rgb, uint8_t out[4]) {
    auto clean = [](float v) { return v > 0.0f && std::isfinite(v) ? v : 0.0f; };
    const float r = clean(rgb[0]), g = clean(rgb[1]), b = clean(rgb[2]);
    const float v = std::max({r, g, b});
    if (v < 1e-32f) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return;
    }
    int e = 0;
    const float m = std::frexp(v, &e);  // v = m * 2^e, m in [0.5, 1)
    if (e > 127) {                      // beyond RGBE's range: saturate
        out[0] = out[1] = out[2] = out[3] = 255;
        return;
    }
    const float scale = m * 256.0f / v;
    out[0] = uint8_t(std::min(255.0f, r * scale));
    out[1] = uint8_t(std::min(255.0f, g * scale));
    out[2] = uint8_t(std::min(255.0f, b * scale));
    out[3] = uint8_t(e + 128);
}

// One channel of one scanline in new-style RLE: runs of >= 3 equal bytes as (128 + n, value), the rest as
// literal chunks (n, bytes...), n <= 127 for runs and <= 128 for literals.
void encodeRleChannel(const uint8_t* data, size_t count, std::vector<uint8_t>& out) {
    size_t i = 0;
    while (i < count) {
        size_t run = 1;
        while (i + run < count && run < 127 && data[i + run] == data[i]) ++run;
        if (run >= 3) {
            out.push_back(uint8_t(128 + run));
            out.push_back(data[i]);
            i += run;
            continue;
        }
        // Literal chunk up to the next run of 3 or 128 bytes.
        size_t n = 0;
        while (i + n < count && n < 128) {
            if (i + n + 2 < count && data[i + n] == data[i + n + 1] && data[i + n] == data[i + n + 2]) break;
            ++n;
        }
        n = std::max<size_t>(n, 1);  // (a run at i was handled above, so n is at least 1 already)
        out.push_back(uint8_t(n));
        out.insert(out.end(), data + i, data + i + n);
        i += n;
    }
}

}  // namespace

Result<LoadedImage> decodeHdr(std::span<const uint8_t> bytes, const std::string& name) {
    const char* file = name.c_str();
    size_t pos = 0;
    std::string line;
    if (!nextLine(bytes, pos, line) || line.rfind("#?", 0) != 0)
        return fail("%s: not a Radiance HDR file (bad first line)", file);
    // EXPOSURE= and COLORCORR= say what has been multiplied into the pixels, cumulatively (the Radiance file
    // format): the radiance is the stored value divided by their product. They had been ignored, so a file saved
    // at EXPOSURE=2 lit twice as bright.
    double exposure = 1.0;
    double colorCorr[3] = {1.0, 1.0, 1.0};
    for (;;) {
        if (!nextLine(bytes, pos, line)) return fail("%s: truncated HDR header", file);
        if (line.empty()) break;
        if (line.rfind("FORMAT=", 0) == 0) {
            if (line != "FORMAT=32-bit_rle_rgbe")
                return fail("%s: unsupported HDR pixel format '%.40s' (only 32-bit_rle_rgbe)", file, log::printable(line.substr(7)).c_str());
        } else if (line.rfind("EXPOSURE=", 0) == 0) {
            double e = 0;
            int consumed = 0;
            if (std::sscanf(line.c_str() + 9, " %lf %n", &e, &consumed) != 1 || size_t(consumed) != line.size() - 9 ||
                !(e > 0) || !std::isfinite(e))
                return fail("%s: bad HDR header line '%.40s' (EXPOSURE= takes a positive number)", file,
                            log::printable(line).c_str());
            exposure *= e;
        } else if (line.rfind("COLORCORR=", 0) == 0) {
            double c[3] = {0, 0, 0};
            int consumed = 0;
            if (std::sscanf(line.c_str() + 10, " %lf %lf %lf %n", &c[0], &c[1], &c[2], &consumed) != 3 ||
                size_t(consumed) != line.size() - 10 || !(c[0] > 0 && c[1] > 0 && c[2] > 0) ||
                !std::isfinite(c[0] * c[1] * c[2]))
                return fail("%s: bad HDR header line '%.40s' (COLORCORR= takes three positive numbers)", file,
                            log::printable(line).c_str());
            for (int k = 0; k < 3; ++k) colorCorr[k] *= c[k];
        }
    }
    for (double f : {exposure, exposure * colorCorr[0], exposure * colorCorr[1], exposure * colorCorr[2]})
        if (!(f >= 1e-30 && f <= 1e30))
            return fail("%s: the HDR header's EXPOSURE/COLORCORR multiply to %g, beyond 1e-30..1e30", file, f);
    // (FORMAT= is optional: RGBE is the default.)
    if (!nextLine(bytes, pos, line)) return fail("%s: truncated HDR header (no resolution line)", file);
    char ySign = 0, xSign = 0, yAxis = 0, xAxis = 0;
    long long h = 0, w = 0;
    int consumed = 0;
    if (std::sscanf(line.c_str(), "%c%c %lld %c%c %lld%n", &ySign, &yAxis, &h, &xSign, &xAxis, &w, &consumed) != 6 ||
        size_t(consumed) != line.size() || yAxis != 'Y' || xAxis != 'X' || (ySign != '-' && ySign != '+') ||
        (xSign != '-' && xSign != '+'))
    {
        // The other legal forms (X first: a transposed image; -X: mirrored) are named as such.
        char a = 0, b = 0, c = 0, d = 0;
        long long m = 0, n = 0;
        int used = 0;
        const bool legal = std::sscanf(line.c_str(), "%c%c %lld %c%c %lld%n", &a, &b, &m, &c, &d, &n, &used) == 6 &&
                           size_t(used) == line.size() && (a == '-' || a == '+') && (c == '-' || c == '+') &&
                           ((b == 'Y' && d == 'X') || (b == 'X' && d == 'Y'));
        if (!legal) return fail("%s: bad HDR resolution line '%.40s'", file, log::printable(line).c_str());
        return fail("%s: unsupported HDR orientation '%.40s' (only -Y H +X W and +Y H +X W)", file,
                    log::printable(line).c_str());
    }
    if (xSign != '+')
        return fail("%s: unsupported HDR orientation '%.40s' (only -Y H +X W and +Y H +X W)", file,
                    log::printable(line).c_str());
    PRISM_TRY(checkImageSize(name, w, h));
    const bool bottomUp = ySign == '+';

    const uint32_t width = uint32_t(w), height = uint32_t(h);
    // Checked before the image is allocated: a 4 KB file that declares 16384x8192 had made every tool touch
    // 1.6 GB before it said "truncated". Every scanline takes bytes of the file: a flat one 4 x width, an RLE one
    // (widths 8..32767) at least its 4-byte header and, for each of the 4 channels, 2 bytes per run of up to 127
    // texels; a file mixes the two, so the shorter is the bound for each.
    const uint64_t flatBytes = 4 * uint64_t(width);
    const uint64_t rleBytes = width >= 8 && width < 0x8000 ? 4 + 4 * 2 * ((uint64_t(width) + 126) / 127) : flatBytes;
    const uint64_t leastBytes = std::min(flatBytes, rleBytes) * height;
    if (bytes.size() - pos < leastBytes)
        return fail("%s: truncated HDR pixel data (%ux%u needs at least %llu bytes, the file has %zu after its header)",
                    file, width, height, (unsigned long long)leastBytes, bytes.size() - pos);
    LoadedImage result;
    result.image = Image(width, height, 3);
    result.sourceBits = 8;
    result.sourceFloat = true;
    std::vector<uint8_t> rgbe(size_t(width) * 4);
    auto truncated = [&](uint32_t y) { return fail("%s: truncated HDR pixel data (scanline %u of %u)", file, y + 1, height); };
    for (uint32_t y = 0; y < height; ++y) {
        const size_t left = bytes.size() - pos;
        const bool rle = width >= 8 && width < 0x8000 && left >= 4 && bytes[pos] == 2 && bytes[pos + 1] == 2 &&
                         !(bytes[pos + 2] & 0x80);
        if (rle) {
            if (((uint32_t(bytes[pos + 2]) << 8) | bytes[pos + 3]) != width)
                return fail("%s: corrupt HDR scanline %u (RLE width mismatch)", file, y + 1);
            pos += 4;
            for (uint32_t c = 0; c < 4; ++c) {
                uint32_t x = 0;
                while (x < width) {
                    if (pos >= bytes.size()) return truncated(y);
                    uint32_t count = bytes[pos++];
                    if (count > 128) {
                        count -= 128;
                        if (x + count > width) return fail("%s: corrupt HDR scanline %u (run too long)", file, y + 1);
                        if (pos >= bytes.size()) return truncated(y);
                        const uint8_t value = bytes[pos++];
                        for (uint32_t k = 0; k < count; ++k) rgbe[(x++) * 4 + c] = value;
                    } else {
                        if (count == 0 || x + count > width)
                            return fail("%s: corrupt HDR scanline %u (bad literal count)", file, y + 1);
                        if (bytes.size() - pos < count) return truncated(y);
                        for (uint32_t k = 0; k < count; ++k) rgbe[(x++) * 4 + c] = bytes[pos++];
                    }
                }
            }
        } else {
            if (left < rgbe.size()) return truncated(y);
            std::memcpy(rgbe.data(), bytes.data() + pos, rgbe.size());
            pos += rgbe.size();
        }
        const uint32_t row = bottomUp ? height - 1 - y : y;
        float* out = &result.image.pixels[size_t(row) * width * 3];
        for (uint32_t x = 0; x < width; ++x) {
            const uint8_t* p = &rgbe[size_t(x) * 4];
            for (uint32_t c = 0; c < 3; ++c) out[x * 3 + c] = rgbeComponent(p[c], p[3]);
        }
    }
    if (exposure != 1.0 || colorCorr[0] != 1.0 || colorCorr[1] != 1.0 || colorCorr[2] != 1.0) {
        const float scale[3] = {float(1.0 / (exposure * colorCorr[0])), float(1.0 / (exposure * colorCorr[1])),
                                float(1.0 / (exposure * colorCorr[2]))};
        for (size_t i = 0; i < result.image.pixels.size(); ++i) result.image.pixels[i] *= scale[i % 3];
    }
    return result;
}

std::vector<uint8_t> encodeHdr(const Image& image) {
    char header[128];
    const int n = std::snprintf(header, sizeof header, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %u +X %u\n",
                                image.height, image.width);
    std::vector<uint8_t> out(header, header + n);
    const bool rle = image.width >= 8 && image.width < 0x8000;
    std::vector<uint8_t> rgbe(size_t(image.width) * 4), channel(image.width);
    for (uint32_t y = 0; y < image.height; ++y) {
        for (uint32_t x = 0; x < image.width; ++x) {
            float rgb[3];
            for (uint32_t c = 0; c < 3; ++c)
                rgb[c] = image.at(x, y, image.channels <= 2 ? 0 : c);  // grey (and grey+alpha) replicated
            encodeRgbe(rgb, &rgbe[size_t(x) * 4]);
        }
        if (!rle) {  // flat scanlines: widths outside [8, 32767] cannot be run-length encoded
            out.insert(out.end(), rgbe.begin(), rgbe.end());
            continue;
        }
        out.insert(out.end(), {2, 2, uint8_t(image.width >> 8), uint8_t(image.width & 0xff)});
        for (uint32_t c = 0; c < 4; ++c) {
            for (uint32_t x = 0; x < image.width; ++x) channel[x] = rgbe[size_t(x) * 4 + c];
            encodeRleChannel(channel.data(), channel.size(), out);
        }
    }
    return out;
}

}  // namespace prism::image::detail
