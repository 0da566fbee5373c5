// PNG and JPEG: decoded by stb_image (8- and 16-bit PNG, baseline/progressive JPEG), values scaled to [0,1] as
// stored (no sRGB decode here). PNG is written here with zlib, for 8 and 16 bits alike: signature, IHDR, one
// IDAT of filter-0 scanlines (samples big-endian), IEND, each chunk with its CRC-32.
#include <stb_image.h>
#include <zlib.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>

#include "core/log.h"
#include "image/codecs.h"

namespace prism::image::detail {
namespace {

void put32(std::vector<uint8_t>& out, uint32_t v) {
    out.insert(out.end(), {uint8_t(v >> 24), uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)});
}

void putChunk(std::vector<uint8_t>& out, const char type[4], const std::vector<uint8_t>& data) {
    put32(out, uint32_t(data.size()));
    const size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    // The CRC covers the chunk type and data, not the length.
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), out.data() + start, uInt(out.size() - start));
    put32(out, uint32_t(crc));
}

// stb's reasons may quote bytes of the file (a chunk name).
std::string reason() { return log::printable(stbi_failure_reason() ? stbi_failure_reason() : ""); }

uint32_t be16(const uint8_t* p) { return uint32_t(p[0]) << 8 | p[1]; }
uint32_t be32(const uint8_t* p) { return be16(p) << 16 | be16(p + 2); }

// The stored size, read here because stb refuses big images with a vague "unknown image type": PNG's IHDR
// (always the first chunk), JPEG's first SOFn segment. Returns false if not found (stb then reports the error).
bool storedSize(std::span<const uint8_t> b, FileFormat format, int64_t& w, int64_t& h, size_t* sofAt = nullptr) {
    if (format == FileFormat::Png) {
        if (b.size() < 24 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) return false;
        w = be32(b.data() + 16), h = be32(b.data() + 20);
        return true;
    }
    for (size_t pos = 2; pos + 4 <= b.size();) {
        if (b[pos] != 0xff) return false;
        const uint8_t marker = b[pos + 1];
        if (marker == 0xff) {  // fill byte
            ++pos;
            continue;
        }
        const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
        if (sof) {
            if (pos + 9 > b.size()) return false;
            h = be16(&b[pos + 5]), w = be16(&b[pos + 7]);
            if (sofAt) *sofAt = pos;
            return true;
        }
        if (marker == 0xd9 || marker == 0xda) return false;  // end of image / start of scan before any frame
        pos += 2 + be16(&b[pos + 2]);
    }
    return false;
}

// The fewest bytes a JPEG of its frame's size can have (0 when its frame header is not found or is short):
// every 8x8 block of every component codes at least its DC difference, a Huffman code of at least one bit (in
// progressive files too: EOB runs skip AC coefficients, never a DC). stb_image pads the coded data with zeros when
// it runs out, so a small file whose frame header claims 16384x8192 had decoded to 2 GB of grey over 30 s.
uint64_t jpegLeastBytes(std::span<const uint8_t> b) {
    int64_t w = 0, h = 0;
    size_t sof = 0;
    if (!storedSize(b, FileFormat::Jpeg, w, h, &sof) || sof + 10 > b.size()) return 0;
    const uint32_t components = b[sof + 9];
    if (components == 0 || sof + 10 + 3 * size_t(components) > b.size()) return 0;
    uint32_t hMax = 1, vMax = 1;
    for (uint32_t c = 0; c < components; ++c) {
        const uint8_t sampling = b[sof + 10 + 3 * c + 1];
        hMax = std::max<uint32_t>(hMax, sampling >> 4);
        vMax = std::max<uint32_t>(vMax, sampling & 15);
    }
    uint64_t blocks = 0;
    for (uint32_t c = 0; c < components; ++c) {
        const uint8_t sampling = b[sof + 10 + 3 * c + 1];
        const uint64_t cw = (uint64_t(w) * (sampling >> 4) + hMax - 1) / hMax;
        const uint64_t ch = (uint64_t(h) * (sampling & 15) + vMax - 1) / vMax;
        blocks += (cw + 7) / 8 * ((ch + 7) / 8);
    }
    return (blocks + 7) / 8;
}

}  // namespace

}  // namespace prism::image::detail

namespace prism::image {

bool jpegReachesEnd(std::span<const uint8_t> b) {
    const size_t n = b.size();
    const auto isRestart = [](uint8_t m) { return m >= 0xd0 && m <= 0xd7; };
    if (n < 2 || b[0] != 0xff || b[1] != 0xd8) return true;  // not a JPEG's start: for the decoder to refuse
    size_t i = 2;
    while (i < n) {
        if (b[i] != 0xff) return true;  // not at a marker: a structure left to stb_image
        while (i < n && b[i] == 0xff) ++i;  // fill bytes before the marker code
        if (i >= n) return false;
        const uint8_t marker = b[i++];
        if (marker == 0xd9) return true;                        // EOI
        if (marker == 0x01 || isRestart(marker)) continue;      // TEM, RSTn: no length field
        if (i + 2 > n) return false;
        const size_t length = size_t(b[i]) << 8 | b[i + 1];  // counts itself
        if (length < 2) return true;
        if (i + length > n) return false;
        i += length;
        if (marker == 0xda) {  // SOS: entropy-coded data up to the next marker (FF 00 is a stuffed FF)
            while (i + 1 < n && !(b[i] == 0xff && b[i + 1] != 0x00 && b[i + 1] != 0xff && !isRestart(b[i + 1]))) ++i;
            if (i + 1 >= n) return false;
        }
    }
    return false;
}

}  // namespace prism::image

namespace prism::image::detail {

Result<LoadedImage> decodePngJpeg(std::span<const uint8_t> bytes, const std::string& name, FileFormat format) {
    const char* file = name.c_str();
    const char* kind = format == FileFormat::Png ? "PNG" : "JPEG";
    if (bytes.size() > size_t(INT_MAX)) return fail("%s: file too large", file);
    const int len = int(bytes.size());
    if (int64_t sw = 0, sh = 0; storedSize(bytes, format, sw, sh)) PRISM_TRY(checkImageSize(name, sw, sh));
    int w = 0, h = 0, comp = 0;
    if (format == FileFormat::Png && bytes.size() < 33) return fail("%s: truncated PNG header", file);
    if (!stbi_info_from_memory(bytes.data(), len, &w, &h, &comp)) {
        // stb tries every format it knows, so its last reason is often just "unknown image type".
        const std::string why = reason();
        if (why.empty() || why == "unknown image type") return fail("%s: corrupt %s header", file, kind);
        return fail("%s: corrupt %s header (%s)", file, kind, why.c_str());
    }
    PRISM_TRY(checkImageSize(name, w, h));
    if (format == FileFormat::Jpeg && !jpegReachesEnd(bytes))
        return fail("%s: truncated JPEG data (the file ends before its end-of-image marker)", file);
    if (format == FileFormat::Jpeg) {
        if (const uint64_t least = jpegLeastBytes(bytes); bytes.size() < least)
            return fail("%s: truncated JPEG data (%dx%d needs at least %llu bytes, the file has %zu)", file, w, h,
                        (unsigned long long)least, bytes.size());
    }
    const bool sixteen = format == FileFormat::Png && stbi_is_16_bit_from_memory(bytes.data(), len);

    LoadedImage result;
    result.sourceBits = sixteen ? 16 : 8;
    int x = 0, y = 0, n = 0;
    void* data = sixteen ? static_cast<void*>(stbi_load_16_from_memory(bytes.data(), len, &x, &y, &n, 0))
                         : static_cast<void*>(stbi_load_from_memory(bytes.data(), len, &x, &y, &n, 0));
    if (!data) {
        // stb_image's reason is the last loader's: it tries every format, so a JPEG's could be "bad png sig".
        const std::string why = reason();
        if (why == "outofmem") return fail("%s: out of memory decoding the %dx%d %s image", file, w, h, kind);
        if (why.empty() || (format == FileFormat::Jpeg && why.find("png") != std::string::npos))
            return fail("%s: corrupt %s data", file, kind);
        return fail("%s: corrupt %s data (%s)", file, kind, why.c_str());
    }
    if (x != w || y != h || n < 1 || n > 4) {
        stbi_image_free(data);
        return fail("%s: inconsistent %s header", file, kind);
    }
    result.image = Image(uint32_t(x), uint32_t(y), uint32_t(n));
    const size_t count = result.image.pixels.size();
    if (sixteen) {
        const auto* s = static_cast<const uint16_t*>(data);
        for (size_t i = 0; i < count; ++i) result.image.pixels[i] = float(s[i]) / 65535.0f;
    } else {
        const auto* s = static_cast<const uint8_t*>(data);
        for (size_t i = 0; i < count; ++i) result.image.pixels[i] = float(s[i]) / 255.0f;
    }
    stbi_image_free(data);
    return result;
}

Result<std::vector<uint8_t>> encodePng(const Image& image, const PngOptions& options, const std::string& name) {
    const char* file = name.c_str();
    if (options.bits != 8 && options.bits != 16) return fail("%s: PNG bit depth must be 8 or 16", file);
    if (image.empty() || image.channels < 1 || image.channels > 4)
        return fail("%s: cannot write an empty image or one with %u channels", file, image.channels);
    PRISM_TRY(checkImageSize(name, image.width, image.height));

    const uint32_t c = image.channels, bytesPerSample = options.bits / 8;
    const uint32_t colourChannels = (c == 2 || c == 4) ? c - 1 : c;
    const float maxCode = options.bits == 8 ? 255.0f : 65535.0f;
    const size_t rowBytes = 1 + size_t(image.width) * c * bytesPerSample;
    std::vector<uint8_t> raw(rowBytes * image.height);
    for (uint32_t y = 0; y < image.height; ++y) {
        uint8_t* row = &raw[rowBytes * y];
        *row++ = 0;  // filter type None
        for (uint32_t x = 0; x < image.width; ++x) {
            for (uint32_t k = 0; k < c; ++k) {
                float v = image.at(x, y, k);
                v = v > 0.0f ? std::min(v, 1.0f) : 0.0f;  // NaN -> 0
                if (options.srgbEncode && k < colourChannels) v = linearToSrgb(v);
                const uint32_t code = uint32_t(std::lround(v * maxCode));
                if (bytesPerSample == 2) *row++ = uint8_t(code >> 8);
                *row++ = uint8_t(code);
            }
        }
    }
    uLongf packedSize = compressBound(uLong(raw.size()));
    std::vector<uint8_t> packed(packedSize);
    if (compress2(packed.data(), &packedSize, raw.data(), uLong(raw.size()), 6) != Z_OK)
        return fail("%s: zlib compression failed", file);
    packed.resize(packedSize);

    static const uint8_t kColourType[5] = {0, 0, 4, 2, 6};  // grey, grey+alpha, RGB, RGBA
    std::vector<uint8_t> ihdr;
    put32(ihdr, image.width);
    put32(ihdr, image.height);
    ihdr.insert(ihdr.end(), {uint8_t(options.bits), kColourType[c], 0, 0, 0});  // deflate, adaptive, no interlace
    std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    putChunk(out, "IHDR", ihdr);
    putChunk(out, "IDAT", packed);
    putChunk(out, "IEND", {});
    return out;
}

}  // namespace prism::image::detail
