// KTX2 container (KTX 2.0 spec) with a Basic Data Format Descriptor (Khronos Data Format spec 1.3, as KTX
// requires). File layout written here:
//   identifier, header, index, level index (levelCount x {byteOffset, byteLength, uncompressedByteLength}),
//   DFD (dfdTotalSize + one basic block), key/value data (sorted, each entry padded to 4 bytes),
//   mip levels from the smallest (levelCount-1) to the largest (0), each aligned to lcm(texel size, 4).
#include "image/ktx2.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <numeric>

#include "config.h"
#include "core/huge_pages.h"
#include "image/codecs.h"
#include "image/pack.h"

namespace prism::image {
namespace {

constexpr uint8_t kIdentifier[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
constexpr size_t kHeaderBytes = 80;  // identifier (12) + header (36) + index (32)

// Khronos Data Format constants (spec 1.3, section "Basic Data Format Descriptor").
constexpr uint32_t kDfVersion13 = 2;
constexpr uint32_t kModelRgbsda = 1, kPrimariesBt709 = 1, kTransferLinear = 1, kTransferSrgb = 2;
constexpr uint8_t kChannelR = 0, kChannelG = 1, kChannelB = 2, kChannelA = 15;
constexpr uint8_t kQualLinear = 0x10, kQualExponent = 0x20, kQualSigned = 0x40, kQualFloat = 0x80;
constexpr uint32_t kFloatMinusOne = 0xBF800000u, kFloatOne = 0x3F800000u;

struct FormatInfo {
    VkFormat format;
    const char* name;
    uint32_t texelBytes;
    uint32_t typeSize;  // KTX2 typeSize: component size, or the packed word size for _PACK32
    uint32_t channels;
    bool isFloat;
    bool srgb;
};

constexpr FormatInfo kFormats[] = {
    {VK_FORMAT_R16G16B16A16_SFLOAT, "R16G16B16A16_SFLOAT", 8, 2, 4, true, false},
    {VK_FORMAT_R32G32B32A32_SFLOAT, "R32G32B32A32_SFLOAT", 16, 4, 4, true, false},
    {VK_FORMAT_R16G16_SFLOAT, "R16G16_SFLOAT", 4, 2, 2, true, false},
    {VK_FORMAT_E5B9G9R9_UFLOAT_PACK32, "E5B9G9R9_UFLOAT_PACK32", 4, 4, 3, true, false},
    {VK_FORMAT_B10G11R11_UFLOAT_PACK32, "B10G11R11_UFLOAT_PACK32", 4, 4, 3, true, false},
    {VK_FORMAT_R8G8B8A8_UNORM, "R8G8B8A8_UNORM", 4, 1, 4, false, false},
    {VK_FORMAT_R8G8B8A8_SRGB, "R8G8B8A8_SRGB", 4, 1, 4, false, true},
};

const FormatInfo* findFormat(VkFormat format) {
    for (const FormatInfo& f : kFormats)
        if (f.format == format) return &f;
    return nullptr;
}

struct DfdSample {
    uint32_t bitOffset, bitLength;  // bitLength in bits (stored as bitLength - 1)
    uint8_t channelType;            // channel id | qualifier bits
    uint32_t lower, upper;
};

std::vector<DfdSample> dfdSamples(const FormatInfo& f) {
    const uint8_t rgba[4] = {kChannelR, kChannelG, kChannelB, kChannelA};
    std::vector<DfdSample> s;
    switch (f.format) {
        case VK_FORMAT_E5B9G9R9_UFLOAT_PACK32:
            // Shared exponent: each channel is an unsigned mantissa sample plus an EXPONENT sample that points at
            // the shared bits 27..31. Limits as in the spec's worked example: mantissa 0..8448, exponent bias 15
            // as sampleLower and 31 as sampleUpper.
            for (uint32_t c = 0; c < 3; ++c) {
                s.push_back({9 * c, 9, rgba[c], 0, 8448});
                s.push_back({27, 5, uint8_t(rgba[c] | kQualExponent), 15, 31});
            }
            break;
        case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
            // Unsigned floats, R in the low bits: limits are 0.0 and 1.0 as IEEE 754 floats.
            s.push_back({0, 11, uint8_t(kChannelR | kQualFloat), 0, kFloatOne});
            s.push_back({11, 11, uint8_t(kChannelG | kQualFloat), 0, kFloatOne});
            s.push_back({22, 10, uint8_t(kChannelB | kQualFloat), 0, kFloatOne});
            break;
        default: {
            const uint32_t bits = 8 * f.texelBytes / f.channels;
            for (uint32_t c = 0; c < f.channels; ++c) {
                DfdSample sample{bits * c, bits, rgba[c], 0, 0};
                if (f.isFloat) {  // signed float: -1.0 .. 1.0 as IEEE 754 floats, whatever the sample width
                    sample.channelType |= kQualFloat | kQualSigned;
                    sample.lower = kFloatMinusOne;
                    sample.upper = kFloatOne;
                } else {
                    sample.upper = (1u << bits) - 1;
                    // sRGB applies to colour only; alpha is marked linear.
                    if (f.srgb && rgba[c] == kChannelA) sample.channelType |= kQualLinear;
                }
                s.push_back(sample);
            }
        }
    }
    return s;
}

void put32(std::vector<uint8_t>& out, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) out[at + i] = uint8_t(v >> (8 * i));
}
void put64(std::vector<uint8_t>& out, size_t at, uint64_t v) {
    for (int i = 0; i < 8; ++i) out[at + i] = uint8_t(v >> (8 * i));
}
void append32(std::vector<uint8_t>& out, uint32_t v) {
    out.resize(out.size() + 4);
    put32(out, out.size() - 4, v);
}
uint32_t get32(std::span<const uint8_t> b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}
uint64_t get64(std::span<const uint8_t> b, size_t at) { return get32(b, at) | uint64_t(get32(b, at + 4)) << 32; }

std::vector<uint8_t> buildDfd(const FormatInfo& f) {
    const std::vector<DfdSample> samples = dfdSamples(f);
    const uint32_t blockSize = 24 + 16 * uint32_t(samples.size());
    std::vector<uint8_t> dfd;
    append32(dfd, 4 + blockSize);                // dfdTotalSize
    append32(dfd, 0);                            // vendorId Khronos (0), descriptorType basic (0)
    append32(dfd, kDfVersion13 | blockSize << 16);
    append32(dfd, kModelRgbsda | kPrimariesBt709 << 8 | (f.srgb ? kTransferSrgb : kTransferLinear) << 16);  // flags 0
    append32(dfd, 0);             // texel block 1x1x1x1 (dimensions stored minus one)
    append32(dfd, f.texelBytes);  // bytesPlane0; planes 1..7 unused
    append32(dfd, 0);
    for (const DfdSample& s : samples) {
        append32(dfd, s.bitOffset | (s.bitLength - 1) << 16 | uint32_t(s.channelType) << 24);
        append32(dfd, 0);  // sample position 0,0,0,0
        append32(dfd, s.lower);
        append32(dfd, s.upper);
    }
    return dfd;
}

std::vector<uint8_t> buildKeyValues(std::vector<std::pair<std::string, std::string>> kv) {
    const bool hasWriter = std::any_of(kv.begin(), kv.end(), [](auto& e) { return e.first == "KTXwriter"; });
    if (!hasWriter) kv.emplace_back("KTXwriter", "Prism prism_image 0.1");
    // The spec wants entries sorted by key, compared as byte strings.
    std::sort(kv.begin(), kv.end(), [](auto& a, auto& b) { return a.first < b.first; });
    std::vector<uint8_t> out;
    for (const auto& [key, value] : kv) {
        const uint32_t length = uint32_t(key.size() + 1 + value.size() + 1);  // both NUL-terminated
        append32(out, length);
        out.insert(out.end(), key.begin(), key.end());
        out.push_back(0);
        out.insert(out.end(), value.begin(), value.end());
        out.push_back(0);
        out.resize((out.size() + 3) & ~size_t(3));  // valuePadding
    }
    return out;
}

float srgbIfNeeded(float v, bool srgb) { return srgb ? linearToSrgb(v) : v; }

}  // namespace

size_t Ktx2Texture::imageBytes(uint32_t level) const {
    return size_t(levelWidth(level)) * levelHeight(level) * texelBytes(format);
}
size_t Ktx2Texture::levelBytes(uint32_t level) const { return imageBytes(level) * layerCount() * faces; }

bool isSupportedFormat(VkFormat format) { return findFormat(format) != nullptr; }
uint32_t texelBytes(VkFormat format) { return findFormat(format) ? findFormat(format)->texelBytes : 0; }
uint32_t formatChannels(VkFormat format) { return findFormat(format) ? findFormat(format)->channels : 0; }
bool formatIsFloat(VkFormat format) { return findFormat(format) && findFormat(format)->isFloat; }

const char* formatName(VkFormat format) {
    if (const FormatInfo* f = findFormat(format)) return f->name;
    static thread_local char buf[32];
    std::snprintf(buf, sizeof buf, "VkFormat(%d)", int(format));
    return buf;
}

std::optional<VkFormat> parseFormat(std::string_view name) {
    if (name.rfind("VK_FORMAT_", 0) == 0) name.remove_prefix(10);
    for (const FormatInfo& f : kFormats)
        if (name == f.name) return f.format;
    return std::nullopt;
}

std::vector<VkFormat> supportedFormats() {
    std::vector<VkFormat> out;
    for (const FormatInfo& f : kFormats) out.push_back(f.format);
    return out;
}

namespace {

// `pixels` texels of `channels` floats each into `out` (pixels x the format's texel size bytes).
void encodeTexelsInto(const float* src, size_t pixels, uint32_t channels, const FormatInfo* f, uint8_t* out) {
    const VkFormat format = f->format;
    if ((format == VK_FORMAT_R16G16B16A16_SFLOAT || format == VK_FORMAT_R16G16_SFLOAT) && channels == f->channels) {
        // Channel for channel: the bulk converter (the same bits as the loop below, several times faster).
        floatsToHalvesSaturated(src, pixels * channels, out);
        return;
    }
    for (size_t p = 0; p < pixels; ++p) {
        const float* s = &src[p * channels];
        float rgba[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        if (channels == 1) {
            rgba[0] = rgba[1] = rgba[2] = s[0];
        } else {
            for (uint32_t c = 0; c < std::min(channels, 4u); ++c) rgba[c] = s[c];
        }
        uint8_t* d = &out[p * f->texelBytes];
        switch (format) {
            case VK_FORMAT_R16G16B16A16_SFLOAT:
            case VK_FORMAT_R16G16_SFLOAT:
                for (uint32_t c = 0; c < f->channels; ++c) {
                    // Stored texels saturate at the largest finite half (65504), as the packed formats do at
                    // theirs: a sun of 1e5 must not become +Inf in a texture.
                    const uint16_t h = floatToHalf(std::clamp(rgba[c], -65504.0f, 65504.0f));
                    std::memcpy(d + 2 * c, &h, 2);
                }
                break;
            case VK_FORMAT_R32G32B32A32_SFLOAT: std::memcpy(d, rgba, 16); break;
            case VK_FORMAT_E5B9G9R9_UFLOAT_PACK32: {
                const uint32_t v = packRgb9e5(rgba[0], rgba[1], rgba[2]);
                std::memcpy(d, &v, 4);
                break;
            }
            case VK_FORMAT_B10G11R11_UFLOAT_PACK32: {
                const uint32_t v = packB10G11R11(rgba[0], rgba[1], rgba[2]);
                std::memcpy(d, &v, 4);
                break;
            }
            default:  // R8G8B8A8_UNORM / _SRGB
                for (uint32_t c = 0; c < 4; ++c) {
                    float v = c < 3 ? srgbIfNeeded(rgba[c], f->srgb) : rgba[c];
                    v = v > 0.0f ? std::min(v, 1.0f) : 0.0f;
                    d[c] = uint8_t(v * 255.0f + 0.5f);
                }
        }
    }
}

}  // namespace

std::vector<uint8_t> encodeTexels(const Image& image, VkFormat format) {
    const FormatInfo* f = findFormat(format);
    if (!f) return {};
    const size_t pixels = size_t(image.width) * image.height;
    std::vector<uint8_t> out(pixels * f->texelBytes);
    encodeTexelsInto(image.pixels.data(), pixels, image.channels, f, out.data());
    return out;
}

Image decodeTexels(std::span<const uint8_t> bytes, uint32_t width, uint32_t height, VkFormat format) {
    const FormatInfo* f = findFormat(format);
    if (!f || bytes.size() < size_t(width) * height * f->texelBytes) return {};
    Image image(width, height, f->channels);
    for (size_t p = 0; p < size_t(width) * height; ++p) {
        const uint8_t* s = &bytes[p * f->texelBytes];
        float* d = &image.pixels[p * f->channels];
        switch (format) {
            case VK_FORMAT_R16G16B16A16_SFLOAT:
            case VK_FORMAT_R16G16_SFLOAT:
                for (uint32_t c = 0; c < f->channels; ++c) {
                    uint16_t h;
                    std::memcpy(&h, s + 2 * c, 2);
                    d[c] = halfToFloat(h);
                }
                break;
            case VK_FORMAT_R32G32B32A32_SFLOAT: std::memcpy(d, s, 16); break;
            case VK_FORMAT_E5B9G9R9_UFLOAT_PACK32:
            case VK_FORMAT_B10G11R11_UFLOAT_PACK32: {
                uint32_t v;
                std::memcpy(&v, s, 4);
                const auto rgb = format == VK_FORMAT_E5B9G9R9_UFLOAT_PACK32 ? unpackRgb9e5(v) : unpackB10G11R11(v);
                std::copy(rgb.begin(), rgb.end(), d);
                break;
            }
            default:
                for (uint32_t c = 0; c < 4; ++c) {
                    const float v = float(s[c]) / 255.0f;
                    d[c] = c < 3 && f->srgb ? srgbToLinear(v) : v;
                }
        }
    }
    return image;
}

namespace {

// Format, size, faces and layers: what validateTexture checks before the levels.
Status validateShape(const Ktx2Texture& t, const std::string& name) {
    const char* file = name.c_str();
    if (!isSupportedFormat(t.format)) return fail("%s: unsupported KTX2 format %s", file, formatName(t.format));
    PRISM_TRY(detail::checkImageSize(name, t.width, t.height));
    if (t.faces != 1 && t.faces != 6) return fail("%s: KTX2 face count %u (must be 1 or 6)", file, t.faces);
    if (t.faces == 6 && t.width != t.height)
        return fail("%s: cube map faces must be square, not %ux%u", file, t.width, t.height);
    if (t.layers > config::kMaxTextureLayers)
        return fail("%s: absurd KTX2 layer count %u (at most %u)", file, t.layers, config::kMaxTextureLayers);
    return {};
}

}  // namespace

Status validateTexture(const Ktx2Texture& t, const std::string& name) {
    const char* file = name.c_str();
    PRISM_TRY(validateShape(t, name));
    const uint32_t maxLevels = uint32_t(std::bit_width(std::max(t.width, t.height)));
    if (t.levels.empty() || t.levelCount() > maxLevels)
        return fail("%s: KTX2 level count %u (must be 1..%u for %ux%u)", file, t.levelCount(), maxLevels, t.width, t.height);
    for (uint32_t l = 0; l < t.levelCount(); ++l)
        if (t.levels[l].size() != t.levelBytes(l))
            return fail("%s: KTX2 level %u has %zu bytes, expected %zu", file, l, t.levels[l].size(), t.levelBytes(l));
    return {};
}

Result<Ktx2Texture> buildTexture(VkFormat format, uint32_t layers, uint32_t faces,
                                 const std::vector<std::vector<Image>>& images, const std::string& name) {
    const char* file = name.c_str();
    const FormatInfo* f = findFormat(format);
    if (!f) return fail("%s: unsupported KTX2 format %s", file, formatName(format));
    if (images.empty() || images[0].empty()) return fail("%s: no images for the KTX2 texture", file);
    Ktx2Texture t;
    t.format = format;
    t.width = images[0][0].width;
    t.height = images[0][0].height;
    t.layers = layers;
    t.faces = faces;
    const size_t perLevel = size_t(t.layerCount()) * faces;
    for (uint32_t l = 0; l < images.size(); ++l) {
        if (images[l].size() != perLevel)
            return fail("%s: level %u has %zu images, expected %zu (layers x faces)", file, l, images[l].size(), perLevel);
        std::vector<uint8_t> level(t.levelBytes(l));
        for (size_t i = 0; i < perLevel; ++i) {
            const Image& img = images[l][i];
            if (img.width != t.levelWidth(l) || img.height != t.levelHeight(l) || img.channels < 1 || img.channels > 4)
                return fail("%s: level %u image is %ux%u, expected %ux%u", file, l, img.width, img.height,
                            t.levelWidth(l), t.levelHeight(l));
            encodeTexelsInto(img.pixels.data(), size_t(img.width) * img.height, img.channels, f,
                             level.data() + i * t.imageBytes(l));
        }
        t.levels.push_back(std::move(level));
    }
    PRISM_TRY(validateTexture(t, name));
    return t;
}

Result<Ktx2Texture> buildTexture(VkFormat format, uint32_t layers, uint32_t faces, uint32_t width, uint32_t height,
                                 uint32_t channels, std::span<const std::vector<float>> levels,
                                 const std::string& name) {
    const char* file = name.c_str();
    Ktx2Texture t;
    t.format = format;
    t.width = width;
    t.height = height;
    t.layers = layers;
    t.faces = faces;
    PRISM_TRY(validateShape(t, name));  // before the sizes below are multiplied out
    if (levels.empty()) return fail("%s: no images for the KTX2 texture", file);
    if (channels < 1 || channels > 4) return fail("%s: %u channels per texel (1 to 4)", file, channels);
    const FormatInfo* f = findFormat(format);
    const size_t perLevel = size_t(t.layerCount()) * faces;
    for (uint32_t l = 0; l < levels.size(); ++l) {
        const size_t pixels = size_t(t.levelWidth(l)) * t.levelHeight(l) * perLevel;
        if (levels[l].size() != pixels * channels)
            return fail("%s: level %u holds %zu floats, expected %zu (%zu texels x %u channels)", file, l,
                        levels[l].size(), pixels * channels, pixels, channels);
        auto level = core::hugePageVector<uint8_t>(pixels * f->texelBytes);
        encodeTexelsInto(levels[l].data(), pixels, channels, f, level.data());
        t.levels.push_back(std::move(level));
    }
    PRISM_TRY(validateTexture(t, name));
    return t;
}

Image textureImage(const Ktx2Texture& t, uint32_t level, uint32_t layer, uint32_t face) {
    const size_t size = t.imageBytes(level);
    const size_t offset = (size_t(layer) * t.faces + face) * size;
    return decodeTexels(std::span(t.levels[level]).subspan(offset, size), t.levelWidth(level), t.levelHeight(level),
                        t.format);
}

namespace {

// Everything before the level data (header, level index, DFD, key/values, padding) and where each level goes:
// the levels are placed smallest first, each on its alignment (mip padding is zeros), so level l starts at
// offsets[l] and the head ends where the last level (the smallest) starts.
Result<std::vector<uint8_t>> encodeHead(const Ktx2Texture& t, const std::string& name, std::vector<size_t>& offsets) {
    PRISM_TRY(validateTexture(t, name));
    const FormatInfo& f = *findFormat(t.format);
    const uint32_t levels = t.levelCount();
    const std::vector<uint8_t> dfd = buildDfd(f);
    const std::vector<uint8_t> kvd = buildKeyValues(t.keyValues);
    const size_t dfdOffset = kHeaderBytes + 24 * size_t(levels);
    const size_t kvdOffset = dfdOffset + dfd.size();
    const size_t alignment = std::lcm(size_t(f.texelBytes), size_t(4));
    offsets.assign(levels, 0);
    size_t end = kvdOffset + kvd.size();
    for (uint32_t l = levels; l-- > 0;) {
        end = (end + alignment - 1) / alignment * alignment;
        offsets[l] = end;
        end += t.levels[l].size();
    }
    std::vector<uint8_t> out(offsets[levels - 1], 0);
    std::memcpy(out.data(), kIdentifier, sizeof kIdentifier);
    put32(out, 12, uint32_t(t.format));
    put32(out, 16, f.typeSize);
    put32(out, 20, t.width);
    put32(out, 24, t.height);
    put32(out, 28, 0);  // pixelDepth: 2D
    put32(out, 32, t.layers);
    put32(out, 36, t.faces);
    put32(out, 40, levels);
    put32(out, 44, 0);  // supercompressionScheme: none
    put32(out, 48, uint32_t(dfdOffset));
    put32(out, 52, uint32_t(dfd.size()));
    put32(out, 56, kvd.empty() ? 0 : uint32_t(kvdOffset));
    put32(out, 60, uint32_t(kvd.size()));
    put64(out, 64, 0);  // sgdByteOffset
    put64(out, 72, 0);  // sgdByteLength
    for (uint32_t l = 0; l < levels; ++l) {
        const size_t at = kHeaderBytes + 24 * size_t(l);
        put64(out, at, offsets[l]);
        put64(out, at + 8, t.levels[l].size());
        put64(out, at + 16, t.levels[l].size());  // uncompressedByteLength: no supercompression
    }
    std::memcpy(out.data() + dfdOffset, dfd.data(), dfd.size());
    if (!kvd.empty()) std::memcpy(out.data() + kvdOffset, kvd.data(), kvd.size());
    return out;
}

// The file as pieces in order: the head, then each level (smallest first) behind its padding.
std::vector<std::span<const uint8_t>> filePieces(const Ktx2Texture& t, const std::vector<uint8_t>& head,
                                                 const std::vector<size_t>& offsets) {
    static const uint8_t kZeros[16] = {};  // padding is shorter than the alignment, at most 16 bytes
    std::vector<std::span<const uint8_t>> pieces{head};
    size_t at = head.size();
    for (uint32_t l = t.levelCount(); l-- > 0;) {
        if (offsets[l] > at) pieces.emplace_back(kZeros, offsets[l] - at);
        pieces.emplace_back(t.levels[l]);
        at = offsets[l] + t.levels[l].size();
    }
    return pieces;
}

}  // namespace

std::optional<NonFiniteImage> findNonFinite(const Ktx2Texture& t) {
    const FormatInfo* f = findFormat(t.format);
    if (!f || !f->isFloat) return std::nullopt;
    // Counts the samples of `n` words whose exponent field (mask) is all ones: Inf or NaN in every IEEE-like
    // format here.
    const auto count = [](const uint8_t* p, size_t bytes, auto word, std::initializer_list<uint32_t> masks) {
        uint64_t bad = 0;
        using Word = decltype(word);
        for (size_t i = 0; i + sizeof(Word) <= bytes; i += sizeof(Word)) {
            Word w;
            std::memcpy(&w, p + i, sizeof w);
            for (uint32_t m : masks) bad += (uint32_t(w) & m) == m;
        }
        return bad;
    };
    for (uint32_t l = 0; l < t.levelCount(); ++l) {
        const size_t imageBytes = t.imageBytes(l);
        for (uint32_t i = 0; i < t.layerCount() * t.faces; ++i) {
            if (size_t(i + 1) * imageBytes > t.levels[l].size()) break;
            const uint8_t* p = t.levels[l].data() + size_t(i) * imageBytes;
            uint64_t bad = 0;
            switch (t.format) {
                case VK_FORMAT_R16G16B16A16_SFLOAT:
                case VK_FORMAT_R16G16_SFLOAT: bad = count(p, imageBytes, uint16_t(), {0x7c00u}); break;
                case VK_FORMAT_R32G32B32A32_SFLOAT: bad = count(p, imageBytes, uint32_t(), {0x7f800000u}); break;
                // R: bits 0-10, G: 11-21 (11-bit, exponent the top 5), B: 22-31 (10-bit, exponent the top 5).
                case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
                    bad = count(p, imageBytes, uint32_t(), {0x1fu << 6, 0x1fu << 17, 0x1fu << 27});
                    break;
                default: break;  // E5B9G9R9: an exponent of 31 is a large finite value
            }
            if (bad) return NonFiniteImage{l, i / t.faces, i % t.faces, bad};
        }
    }
    return std::nullopt;
}

Result<std::vector<uint8_t>> encodeKtx2(const Ktx2Texture& t, const std::string& name) {
    std::vector<size_t> offsets;
    auto head = encodeHead(t, name, offsets);
    if (!head) return std::move(head).takeError();
    std::vector<uint8_t> out;
    for (std::span<const uint8_t> piece : filePieces(t, *head, offsets)) out.insert(out.end(), piece.begin(), piece.end());
    return out;
}

Status writeKtx2(const fs::path& path, const Ktx2Texture& texture) {
    // Written piece by piece: a copy of a large cube into one buffer would cost a page fault per 4 KiB.
    std::vector<size_t> offsets;
    auto head = encodeHead(texture, path.string(), offsets);
    if (!head) return std::move(head).takeError();
    return writeFileAtomic(path, filePieces(texture, *head, offsets));
}

Result<Ktx2Texture> decodeKtx2(std::span<const uint8_t> b, const std::string& name) {
    const char* file = name.c_str();
    if (b.empty()) return fail("%s: empty file", file);
    if (b.size() < sizeof kIdentifier || std::memcmp(b.data(), kIdentifier, sizeof kIdentifier) != 0)
        return fail("%s: not a KTX2 file (wrong identifier)", file);
    if (b.size() < kHeaderBytes) return fail("%s: truncated KTX2 header", file);
    Ktx2Texture t;
    // Checked as a number before it becomes a VkFormat: a value outside the enum's range is not a valid VkFormat.
    const uint32_t rawFormat = get32(b, 12);
    const bool known = std::any_of(std::begin(kFormats), std::end(kFormats),
                                   [&](const FormatInfo& f) { return uint32_t(f.format) == rawFormat; });
    t.format = known ? VkFormat(rawFormat) : VK_FORMAT_UNDEFINED;
    t.width = get32(b, 20);
    t.height = get32(b, 24);
    const uint32_t depth = get32(b, 28);
    t.layers = get32(b, 32);
    t.faces = get32(b, 36);
    const uint32_t levelCount = get32(b, 40);
    const uint32_t scheme = get32(b, 44);
    const uint32_t dfdOffset = get32(b, 48), dfdLength = get32(b, 52);
    const uint32_t kvdOffset = get32(b, 56), kvdLength = get32(b, 60);

    // Cheap checks first, so that nothing is allocated for a header that claims absurd sizes.
    PRISM_TRY(detail::checkImageSize(name, t.width, t.height));
    // pixelDepth is 0 for 1D and 2D textures; 1 would be a 3D texture one slice deep.
    if (depth != 0) return fail("%s: 3D KTX2 textures are not supported (pixelDepth %u)", file, depth);
    if (!known) return fail("%s: unsupported KTX2 format VkFormat(%u)", file, rawFormat);
    if (get32(b, 16) != findFormat(t.format)->typeSize)
        return fail("%s: KTX2 typeSize %u does not match %s", file, get32(b, 16), formatName(t.format));
    if (scheme != 0) return fail("%s: supercompressed KTX2 (scheme %u) is not supported", file, scheme);
    if (t.faces != 1 && t.faces != 6) return fail("%s: KTX2 face count %u (must be 1 or 6)", file, t.faces);
    if (t.layers > config::kMaxTextureLayers)
        return fail("%s: absurd KTX2 layer count %u (at most %u)", file, t.layers, config::kMaxTextureLayers);
    const uint32_t maxLevels = uint32_t(std::bit_width(std::max(t.width, t.height)));
    const uint32_t levels = std::max(levelCount, 1u);  // 0 means "one level, generate the rest"
    if (levels > maxLevels)
        return fail("%s: KTX2 level count %u (at most %u for %ux%u)", file, levelCount, maxLevels, t.width, t.height);
    const size_t indexEnd = kHeaderBytes + 24 * size_t(levels);
    if (b.size() < indexEnd) return fail("%s: truncated KTX2 level index", file);
    if (dfdLength < 28 || uint64_t(dfdOffset) + dfdLength > b.size() || get32(b, dfdOffset) != dfdLength)
        return fail("%s: corrupt KTX2 data format descriptor", file);
    if (uint64_t(kvdOffset) + kvdLength > b.size() || (kvdLength == 0 && kvdOffset != 0))
        return fail("%s: corrupt KTX2 key/value data", file);
    // Scheme 0 has no supercompression global data, and an absent block has offset 0 (KTX2 3.7).
    if (get64(b, 64) != 0 || get64(b, 72) != 0)
        return fail("%s: corrupt KTX2 file (supercompression global data in a file that is not supercompressed)", file);
    // The file's order: header, level index, descriptor, key/value data, then the levels. Data that overlaps what
    // comes before it (a level at offset 0, inside the header) is corrupt, not texels.
    if (dfdOffset < indexEnd || (kvdLength && kvdOffset < uint64_t(dfdOffset) + dfdLength))
        return fail("%s: corrupt KTX2 file (the descriptor or key/value data overlaps the level index)", file);
    const uint64_t dataStart = std::max<uint64_t>(uint64_t(dfdOffset) + dfdLength, kvdLength ? uint64_t(kvdOffset) + kvdLength : 0);

    for (uint32_t l = 0; l < levels; ++l) {
        const size_t at = kHeaderBytes + 24 * size_t(l);
        const uint64_t offset = get64(b, at), length = get64(b, at + 8), uncompressed = get64(b, at + 16);
        // Each field named on its own: a bad uncompressedByteLength had been reported as "level 0 has 196608
        // bytes, expected 196608", the byteLength that was right.
        if (length != t.levelBytes(l))
            return fail("%s: KTX2 level %u byteLength is %llu, expected %zu", file, l, (unsigned long long)length,
                        t.levelBytes(l));
        if (uncompressed != length)
            return fail("%s: KTX2 level %u uncompressedByteLength is %llu, expected %llu (its byteLength: the file is "
                        "not supercompressed)", file, l, (unsigned long long)uncompressed, (unsigned long long)length);
        if (offset > b.size() || b.size() - offset < length)
            return fail("%s: truncated KTX2 file (level %u lies past the end)", file, l);
        if (offset < dataStart)
            return fail("%s: corrupt KTX2 file (level %u at byte %llu overlaps the header or descriptors)", file, l,
                        (unsigned long long)offset);
        t.levels.emplace_back(b.begin() + offset, b.begin() + offset + length);
    }
    for (size_t pos = kvdOffset, end = size_t(kvdOffset) + kvdLength; kvdLength && pos < end;) {
        if (end - pos < 4) return fail("%s: corrupt KTX2 key/value data", file);
        const uint32_t length = get32(b, pos);
        pos += 4;
        if (length > end - pos) return fail("%s: corrupt KTX2 key/value data", file);
        const char* kv = reinterpret_cast<const char*>(b.data() + pos);
        const size_t keyLength = strnlen(kv, length);
        if (keyLength == length) return fail("%s: corrupt KTX2 key/value data (key without NUL)", file);
        std::string value(kv + keyLength + 1, length - keyLength - 1);
        if (!value.empty() && value.back() == '\0') value.pop_back();
        t.keyValues.emplace_back(std::string(kv, keyLength), std::move(value));
        pos += (size_t(length) + 3) & ~size_t(3);
    }
    PRISM_TRY(validateTexture(t, name));
    return t;
}

Result<Ktx2Texture> readKtx2(const fs::path& path) {
    auto bytes = readFile(path);
    if (!bytes) return std::move(bytes).takeError();
    return decodeKtx2(*bytes, path.string());
}

namespace detail {

Result<LoadedImage> decodeKtx2Image(std::span<const uint8_t> bytes, const std::string& name, uint32_t level,
                                    uint32_t layer, uint32_t face) {
    auto texture = decodeKtx2(bytes, name);
    if (!texture) return std::move(texture).takeError();
    const auto outOfRange = [&](const char* what, uint32_t index, uint32_t count) {
        return fail("%s: %s %u is out of range (the texture has %u %s%s)", name.c_str(), what, index, count, what,
                    count == 1 ? "" : "s");
    };
    if (level >= texture->levelCount()) return outOfRange("level", level, texture->levelCount());
    if (layer >= texture->layerCount()) return outOfRange("layer", layer, texture->layerCount());
    if (face >= texture->faces) return outOfRange("face", face, texture->faces);
    LoadedImage result;
    result.image = textureImage(*texture, level, layer, face);
    result.levels = texture->levelCount();
    result.layers = texture->layerCount();
    result.faces = texture->faces;
    result.sourceFloat = formatIsFloat(texture->format);
    const FormatInfo& f = *findFormat(texture->format);
    result.sourceBits = f.format == VK_FORMAT_E5B9G9R9_UFLOAT_PACK32 || f.format == VK_FORMAT_B10G11R11_UFLOAT_PACK32
                            ? 32  // packed word
                            : 8 * f.typeSize;
    return result;
}

}  // namespace detail
}  // namespace prism::image
