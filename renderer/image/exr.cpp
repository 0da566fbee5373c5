// OpenEXR through the OpenEXR 3.1 C++ API, from and to memory (so that reads share readFile's errors and
// writes go through writeFileAtomic). Scanline and tiled files, any compression OpenEXR has, half/float/uint
// channels; colour from R,G,B(,A), Y(,A) or luminance/chroma Y,RY,BY(,A); of a multi-part file, the first part
// with colour channels. The first header is checked here before OpenEXR sees it, so that a
// huge data window gets the same "absurd image size" error as every other format and allocates nothing.
#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfInputPart.h>
#include <ImfMultiPartInputFile.h>
#include <ImfOutputFile.h>
#include <ImfPartType.h>
#include <ImfRgbaYca.h>
#include <ImfStandardAttributes.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <type_traits>

#include "config.h"
#include "core/log.h"
#include "image/codecs.h"
#include "image/pack.h"

namespace prism::image::detail {
namespace {

class MemoryIStream final : public Imf::IStream {
public:
    MemoryIStream(std::span<const uint8_t> bytes, const std::string& name) : IStream(name.c_str()), bytes_(bytes) {}
    bool read(char c[], int n) override {
        if (n < 0 || pos_ > bytes_.size() || bytes_.size() - pos_ < size_t(n))
            throw Iex::InputExc("unexpected end of file");
        std::memcpy(c, bytes_.data() + pos_, size_t(n));
        pos_ += size_t(n);
        return pos_ < bytes_.size();
    }
    uint64_t tellg() override { return pos_; }
    void seekg(uint64_t pos) override { pos_ = pos; }  // read() checks the bounds
    void clear() override {}

private:
    std::span<const uint8_t> bytes_;
    uint64_t pos_ = 0;
};

class MemoryOStream final : public Imf::OStream {
public:
    explicit MemoryOStream(const std::string& name) : OStream(name.c_str()) {}
    void write(const char c[], int n) override {
        if (n <= 0) return;
        if (pos_ + size_t(n) > bytes.size()) bytes.resize(pos_ + size_t(n));
        std::memcpy(bytes.data() + pos_, c, size_t(n));
        pos_ += size_t(n);
    }
    uint64_t tellp() override { return pos_; }
    void seekp(uint64_t pos) override { pos_ = pos; }
    std::vector<uint8_t> bytes;

private:
    uint64_t pos_ = 0;
};

int32_t le32(const uint8_t* p) { return int32_t(uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24); }

// Walks the attributes of the first header (name\0 type\0 int32 size, value) to find the data window.
Status checkExrHeader(std::span<const uint8_t> bytes, const std::string& name) {
    const char* file = name.c_str();
    if (bytes.size() < 8) return fail("%s: truncated EXR header", file);
    const uint32_t version = uint32_t(le32(bytes.data() + 4));
    if ((version & 0xff) != 2) return fail("%s: unsupported EXR version %u", file, version & 0xff);
    if (version & 0x800) return fail("%s: deep EXR images are not supported", file);
    size_t pos = 8;
    auto readString = [&](std::string& out) {
        out.clear();
        while (pos < bytes.size() && bytes[pos] != 0 && out.size() < 256) out.push_back(char(bytes[pos++]));
        if (pos >= bytes.size() || bytes[pos] != 0) return false;
        ++pos;
        return true;
    };
    std::string attrName, attrType;
    for (;;) {
        if (pos >= bytes.size()) return fail("%s: truncated EXR header", file);
        if (bytes[pos] == 0) break;  // end of header
        if (!readString(attrName) || !readString(attrType) || bytes.size() - pos < 4)
            return fail("%s: truncated EXR header", file);
        const int32_t size = le32(bytes.data() + pos);
        pos += 4;
        if (size < 0 || bytes.size() - pos < size_t(size)) return fail("%s: truncated EXR header", file);
        if (attrName == "dataWindow") {
            if (attrType != "box2i" || size != 16) return fail("%s: corrupt EXR dataWindow attribute", file);
            const uint8_t* p = bytes.data() + pos;
            const int64_t w = int64_t(le32(p + 8)) - le32(p) + 1, h = int64_t(le32(p + 12)) - le32(p + 4) + 1;
            return checkImageSize(name, w, h);
        }
        pos += size_t(size);
    }
    return fail("%s: EXR header has no dataWindow", file);
}

void limitOpenExr() {
    // Belt and braces for headers we do not inspect (later parts, tiles): OpenEXR refuses them itself.
    static std::once_flag once;
    std::call_once(once, [] {
        Imf::Header::setMaxImageSize(int(config::kMaxImageSide), int(config::kMaxImageSide));
        Imf::Header::setMaxTileSize(int(config::kMaxImageSide), int(config::kMaxImageSide));
    });
}

bool hasColour(const Imf::Header& h) {
    if (h.hasType() && Imf::isDeepData(h.type())) return false;
    const Imf::ChannelList& c = h.channels();
    return c.findChannel("R") || c.findChannel("G") || c.findChannel("B") || c.findChannel("Y");
}

// Luminance/chroma: Y with RY, BY (RgbaOutputFile's WRITE_YCA) and no R, G, B.
bool isLuminanceChroma(const Imf::ChannelList& c) {
    return !c.findChannel("R") && !c.findChannel("G") && !c.findChannel("B") && c.findChannel("Y") &&
           (c.findChannel("RY") || c.findChannel("BY"));
}

std::string channelNames(const Imf::ChannelList& channels) {
    std::string have;
    for (auto it = channels.begin(); it != channels.end(); ++it) have += std::string(have.empty() ? "" : ", ") + it.name();
    return have.empty() ? "none" : log::printable(have);
}

// Y, RY and BY of a luminance/chroma image, read into planes of their own (RY and BY as sampled, 2x2 in the files
// RgbaOutputFile writes), then converted to RGB as OpenEXR's RgbaInputFile converts them (RgbaYca::YCAtoRGBA with
// the weights of the file's chromaticities, Rec. 709 without). The subsampled chroma is interpolated bilinearly
// between its samples (RgbaInputFile's own reconstruction filter is internal to it, and works only on 2x2 chroma
// of a single-part file). Read as Y alone, such a file had been lit grey without a word.
class LuminanceChroma {
public:
    Status insert(Imf::FrameBuffer& fb, const Imf::Header& header, const std::string& name) {
        dw_ = header.dataWindow();
        w_ = size_t(int64_t(dw_.max.x) - dw_.min.x + 1), h_ = size_t(int64_t(dw_.max.y) - dw_.min.y + 1);
        Imf::Chromaticities cr;
        if (Imf::hasChromaticities(header)) cr = Imf::chromaticities(header);
        yw_ = Imf::RgbaYca::computeYw(cr);
        const Imf::ChannelList& list = header.channels();
        if (const Imf::Channel* y = list.findChannel("Y"); y->xSampling != 1 || y->ySampling != 1)
            return fail("%s: subsampled EXR channel Y is not supported", name.c_str());
        y_.assign(w_ * h_, 0.0f);
        fb.insert("Y", Imf::Slice::Make(Imf::FLOAT, y_.data(), dw_, sizeof(float), sizeof(float) * w_, 1, 1, 0.0));
        for (Chroma& c : chroma_) {
            const Imf::Channel* channel = list.findChannel(c.name);
            if (!channel) continue;  // RY alone or BY alone: the other is 0
            c.sx = channel->xSampling, c.sy = channel->ySampling;
            // OpenEXR checks that the data window's origin and size are multiples of the sampling.
            c.w = w_ / size_t(c.sx), c.h = h_ / size_t(c.sy);
            if (c.w == 0 || c.h == 0) return fail("%s: corrupt EXR channel %s (sampling)", name.c_str(), c.name);
            c.values.assign(c.w * c.h, 0.0f);
            fb.insert(c.name, Imf::Slice::Make(Imf::FLOAT, c.values.data(), dw_, sizeof(float), sizeof(float) * c.w,
                                               c.sx, c.sy, 0.0));
        }
        return {};
    }
    // RGB into `out` (`stride` floats a pixel, the data window's pixels in order).
    void toRgb(float* out, size_t stride) const {
        for (size_t y = 0; y < h_; ++y)
            for (size_t x = 0; x < w_; ++x) {
                const float lum = y_[y * w_ + x];
                const float ry = chroma_[0].at(x, y), by = chroma_[1].at(x, y);
                float* p = out + (y * w_ + x) * stride;
                if (ry == 0.0f && by == 0.0f) {
                    p[0] = p[1] = p[2] = lum;
                    continue;
                }
                const float r = (ry + 1.0f) * lum, b = (by + 1.0f) * lum;
                p[0] = r;
                p[1] = (lum - r * yw_.x - b * yw_.z) / yw_.y;
                p[2] = b;
            }
    }

private:
    struct Chroma {
        const char* name;
        int sx = 1, sy = 1;
        size_t w = 0, h = 0;
        std::vector<float> values;  // empty: the channel is absent (0)
        // Bilinear between the samples, which lie on the pixels whose offsets are multiples of the sampling.
        float at(size_t x, size_t y) const {
            if (values.empty()) return 0.0f;
            const float fx = float(x) / float(sx), fy = float(y) / float(sy);
            const size_t x0 = std::min(size_t(fx), w - 1), y0 = std::min(size_t(fy), h - 1);
            const size_t x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
            const float tx = std::min(fx - float(x0), 1.0f), ty = std::min(fy - float(y0), 1.0f);
            const float top = values[y0 * w + x0] * (1 - tx) + values[y0 * w + x1] * tx;
            const float bottom = values[y1 * w + x0] * (1 - tx) + values[y1 * w + x1] * tx;
            return top * (1 - ty) + bottom * ty;
        }
    };
    Imath::Box2i dw_;
    size_t w_ = 0, h_ = 0;
    Imath::V3f yw_;
    std::vector<float> y_;
    Chroma chroma_[2] = {{"RY"}, {"BY"}};
};

// Calls read(part) with the part to decode: the file itself when it has one part; of a multi-part file the first
// part with colour channels, with a warning that says which (part 0 had been read silently, and when it had no
// colour the error had not mentioned the others). `read` takes an Imf::InputFile or an Imf::InputPart.
template <class Read>
std::invoke_result_t<Read&, Imf::InputFile&> withColourPart(std::span<const uint8_t> bytes, const std::string& name,
                                                            Read&& read) {
    MemoryIStream stream(bytes, name);
    const bool multiPart = bytes.size() >= 8 && (uint32_t(le32(bytes.data() + 4)) & 0x1000);
    if (!multiPart) {
        Imf::InputFile in(stream);
        return read(in);
    }
    Imf::MultiPartInputFile file(stream);
    const int parts = file.parts();
    int chosen = -1;
    for (int p = 0; p < parts && chosen < 0; ++p)
        if (hasColour(file.header(p))) chosen = p;
    const auto partName = [&](int p) {
        return file.header(p).hasName() ? " '" + log::printable(file.header(p).name()) + "'" : std::string();
    };
    if (chosen < 0) {
        std::string listing;
        for (int p = 0; p < parts; ++p)
            listing += (p ? "; part " : "part ") + std::to_string(p) + partName(p) + " has " +
                       channelNames(file.header(p).channels());
        return fail("%s: no R, G, B or Y channel in any of the %d parts of the EXR (%s)", name.c_str(), parts,
                    listing.c_str());
    }
    if (parts > 1)
        PRISM_WARN("%s: a multi-part EXR (%d parts): reading part %d%s, the first with colour channels", name.c_str(),
                   parts, chosen, partName(chosen).c_str());
    Imf::InputPart in(file, chosen);
    return read(in);
}

Imf::Compression toImf(ExrCompression c) {
    switch (c) {
        case ExrCompression::None: return Imf::NO_COMPRESSION;
        case ExrCompression::Rle: return Imf::RLE_COMPRESSION;
        case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
        case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
        case ExrCompression::Zip: break;
    }
    return Imf::ZIP_COMPRESSION;
}

// The pixels of `from` (the data window, `channels` interleaved floats a pixel) that lie in `to` (the display
// window), copied to their place in `to`'s image; the rest of it is left as it is (0: OpenEXR's outside).
void copyOverlap(const Imath::Box2i& from, const Imath::Box2i& to, uint32_t channels, const float* src, float* dst) {
    const size_t fromW = size_t(int64_t(from.max.x) - from.min.x + 1), toW = size_t(int64_t(to.max.x) - to.min.x + 1);
    for (int64_t y = std::max(from.min.y, to.min.y); y <= std::min(from.max.y, to.max.y); ++y)
        for (int64_t x = std::max(from.min.x, to.min.x); x <= std::min(from.max.x, to.max.x); ++x)
            for (uint32_t c = 0; c < channels; ++c)
                dst[(size_t(y - to.min.y) * toW + size_t(x - to.min.x)) * channels + c] =
                    src[(size_t(y - from.min.y) * fromW + size_t(x - from.min.x)) * channels + c];
}

}  // namespace

Result<LoadedImage> decodeExr(std::span<const uint8_t> bytes, const std::string& name) {
    const char* file = name.c_str();
    PRISM_TRY(checkExrHeader(bytes, name));
    limitOpenExr();
    try {
        return withColourPart(bytes, name, [&](auto& in) -> Result<LoadedImage> {
            const Imf::Header& header = in.header();
            const Imath::Box2i dw = header.dataWindow();
            const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
            PRISM_TRY(checkImageSize(name, w, h));

            const Imf::ChannelList& channels = header.channels();
            const char* colourNames[3] = {"R", "G", "B"};
            bool anyRgb = false;
            for (const char* c : colourNames) anyRgb |= channels.findChannel(c) != nullptr;
            const bool yca = isLuminanceChroma(channels);
            const bool grey = !anyRgb && !yca && channels.findChannel("Y") != nullptr;
            if (!anyRgb && !grey && !yca)
                return fail("%s: no R, G, B or Y channel in EXR (has: %s)", file, channelNames(channels).c_str());
            if (anyRgb) {
                // R and G without B (say) is lit as B = 0: said, not silent.
                std::string missing;
                for (const char* c : colourNames)
                    if (!channels.findChannel(c)) missing += std::string(missing.empty() ? "" : " and ") + c;
                if (!missing.empty())
                    PRISM_WARN("%s: EXR has no %s channel (of R, G, B): read as 0", file, missing.c_str());
            }

            LoadedImage result;
            result.image = Image(uint32_t(w), uint32_t(h), 4);
            result.sourceBits = 16;
            result.sourceFloat = true;
            Imf::FrameBuffer fb;
            char* base = reinterpret_cast<char*>(result.image.pixels.data());
            const size_t xStride = 4 * sizeof(float), yStride = xStride * size_t(w);
            const auto noteType = [&](const Imf::Channel* c) {
                if (c->type != Imf::HALF) result.sourceBits = 32;
                if (c->type == Imf::UINT) result.sourceFloat = false;
            };
            auto add = [&](const char* channel, int slot, double fill) -> Status {
                if (const Imf::Channel* c = channels.findChannel(channel)) {
                    if (c->xSampling != 1 || c->ySampling != 1)
                        return fail("%s: subsampled EXR channel %s is not supported", file, channel);
                    noteType(c);
                }
                fb.insert(channel, Imf::Slice::Make(Imf::FLOAT, base + slot * sizeof(float), dw, xStride, yStride, 1, 1, fill));
                return {};
            };
            LuminanceChroma lumChroma;
            if (yca) {
                for (const char* c : {"Y", "RY", "BY"})
                    if (const Imf::Channel* channel = channels.findChannel(c)) noteType(channel);
                PRISM_TRY(lumChroma.insert(fb, header, name));
            } else if (grey) {
                PRISM_TRY(add("Y", 0, 0.0));
            } else {
                for (int c = 0; c < 3; ++c) PRISM_TRY(add(colourNames[c], c, 0.0));
            }
            PRISM_TRY(add("A", 3, 1.0));
            in.setFrameBuffer(fb);
            in.readPixels(dw.min.y, dw.max.y);
            if (yca) lumChroma.toRgb(result.image.pixels.data(), 4);
            if (grey)
                for (size_t p = 0; p < size_t(w) * size_t(h); ++p)
                    result.image.pixels[p * 4 + 1] = result.image.pixels[p * 4 + 2] = result.image.pixels[p * 4];
            // The image is the display window (an environment's 2:1 frame, a render's full frame); the data window
            // holds the stored pixels, which may cover only part of it (a crop) or reach past it (overscan). Outside
            // it every channel is 0, as OpenEXR defines.
            const Imath::Box2i disp = header.displayWindow();
            if (disp != dw) {
                const int64_t dispW = int64_t(disp.max.x) - disp.min.x + 1, dispH = int64_t(disp.max.y) - disp.min.y + 1;
                PRISM_TRY(checkImageSize(name, dispW, dispH));
                Image framed(uint32_t(dispW), uint32_t(dispH), 4, 0.0f);
                copyOverlap(dw, disp, 4, result.image.pixels.data(), framed.pixels.data());
                result.image = std::move(framed);
            }
            return result;
        });
    } catch (const std::exception& e) {
        return fail("%s: cannot read EXR: %s", file, log::printable(e.what()).c_str());
    }
}

}  // namespace prism::image::detail

namespace prism::image {

Result<ExrChannels> decodeExrChannels(std::span<const uint8_t> bytes, const std::string& name) {
    const char* file = name.c_str();
    if (bytes.empty()) return fail("%s: empty file", file);
    if (detectFormat(bytes) != FileFormat::Exr) return fail("%s: not an EXR file (wrong magic number)", file);
    PRISM_TRY(detail::checkExrHeader(bytes, name));
    detail::limitOpenExr();
    try {
        // The part readImage decodes, so that info shows what the tools use.
        return detail::withColourPart(bytes, name, [&](auto& in) -> Result<ExrChannels> {
            const Imf::Header& header = in.header();
            const Imath::Box2i dw = header.dataWindow(), disp = header.displayWindow();
            const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
            PRISM_TRY(detail::checkImageSize(name, w, h));
            const int64_t dispW = int64_t(disp.max.x) - disp.min.x + 1, dispH = int64_t(disp.max.y) - disp.min.y + 1;
            PRISM_TRY(detail::checkImageSize(name, dispW, dispH));

            const Imf::ChannelList& list = header.channels();
            // Luminance/chroma is shown as the R, G, B it decodes to (readImage's), in place of Y, RY and BY.
            const bool yca = detail::isLuminanceChroma(list);
            std::vector<std::string> names;
            const bool grey = !yca && !list.findChannel("R") && !list.findChannel("G") && !list.findChannel("B") &&
                              list.findChannel("Y");
            static const std::vector<std::string> kGrey = {"Y", "A"}, kColour = {"R", "G", "B", "A"};
            for (const std::string& c : grey ? kGrey : kColour)
                if (list.findChannel(c) || (yca && c != "A")) names.push_back(c);
            for (auto it = list.begin(); it != list.end(); ++it) {
                const std::string n = it.name();
                if (yca && (n == "Y" || n == "RY" || n == "BY")) continue;
                if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
            }

            ExrChannels out;
            out.width = uint32_t(dispW), out.height = uint32_t(dispH);
            std::vector<std::vector<float>> stored(names.size(), std::vector<float>(size_t(w) * size_t(h)));
            Imf::FrameBuffer fb;
            detail::LuminanceChroma lumChroma;
            if (yca) PRISM_TRY(lumChroma.insert(fb, header, name));
            for (auto it = list.begin(); it != list.end(); ++it) {
                if (it.channel().type != Imf::HALF) out.sourceBits = 32;
                if (it.channel().type == Imf::UINT) out.sourceFloat = false;
            }
            for (size_t i = yca ? 3 : 0; i < names.size(); ++i) {
                const Imf::Channel* c = list.findChannel(names[i]);
                if (c->xSampling != 1 || c->ySampling != 1)
                    return fail("%s: subsampled EXR channel %s is not supported", file, log::printable(names[i]).c_str());
                fb.insert(names[i], Imf::Slice::Make(Imf::FLOAT, stored[i].data(), dw, sizeof(float),
                                                     sizeof(float) * size_t(w), 1, 1, 0.0));
            }
            in.setFrameBuffer(fb);
            in.readPixels(dw.min.y, dw.max.y);
            if (yca) {
                std::vector<float> rgb(size_t(w) * size_t(h) * 3);
                lumChroma.toRgb(rgb.data(), 3);
                for (size_t p = 0; p < size_t(w) * size_t(h); ++p)
                    for (size_t c = 0; c < 3; ++c) stored[c][p] = rgb[p * 3 + c];
            }
            // The display window, 0 outside the data window (as decodeExr frames the colour channels).
            for (size_t i = 0; i < names.size(); ++i) {
                ExrChannel& channel = out.channels.emplace_back();
                channel.name = names[i];
                if (disp == dw) {
                    channel.values = std::move(stored[i]);
                    continue;
                }
                channel.values.assign(size_t(dispW) * size_t(dispH), 0.0f);
                detail::copyOverlap(dw, disp, 1, stored[i].data(), channel.values.data());
            }
            return out;
        });
    } catch (const std::exception& e) {
        return fail("%s: cannot read EXR: %s", file, log::printable(e.what()).c_str());
    }
}

}  // namespace prism::image

namespace prism::image::detail {

Result<std::vector<uint8_t>> encodeExr(const Image& image, const ExrOptions& options, const std::string& name) {
    const char* file = name.c_str();
    if (image.empty() || image.channels < 1 || image.channels > 4)
        return fail("%s: cannot write an empty image or one with %u channels", file, image.channels);
    PRISM_TRY(checkImageSize(name, image.width, image.height));
    static const char* kNames[5][4] = {{}, {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
    const size_t pixels = size_t(image.width) * image.height;
    for (const ExrChannel& extra : options.extra) {
        if (extra.name.empty() || extra.values.size() != pixels)
            return fail("%s: extra EXR channel '%s' needs a name and %zu values", file, extra.name.c_str(), pixels);
        for (uint32_t c = 0; c < image.channels; ++c)
            if (extra.name == kNames[image.channels][c])
                return fail("%s: extra EXR channel '%s' clashes with a colour channel", file, extra.name.c_str());
    }
    try {
        Imf::Header header(int(image.width), int(image.height));
        header.compression() = toImf(options.compression);
        const Imf::PixelType type = options.half ? Imf::HALF : Imf::FLOAT;
        Imf::FrameBuffer fb;
        // Planar copies: half needs conversion anyway, and one layout keeps the two paths the same.
        std::vector<std::vector<uint16_t>> halves;
        std::vector<std::vector<float>> floats;
        auto addPlane = [&](const std::string& channel, auto&& sampleAt) {
            header.channels().insert(channel, Imf::Channel(type));
            if (options.half) {
                auto& plane = halves.emplace_back(pixels);
                for (size_t p = 0; p < pixels; ++p) plane[p] = floatToHalf(sampleAt(p));
                fb.insert(channel, Imf::Slice(type, reinterpret_cast<char*>(plane.data()), 2, 2 * size_t(image.width)));
            } else {
                auto& plane = floats.emplace_back(pixels);
                for (size_t p = 0; p < pixels; ++p) plane[p] = sampleAt(p);
                fb.insert(channel, Imf::Slice(type, reinterpret_cast<char*>(plane.data()), 4, 4 * size_t(image.width)));
            }
        };
        halves.reserve(4 + options.extra.size());
        floats.reserve(4 + options.extra.size());
        for (uint32_t c = 0; c < image.channels; ++c)
            addPlane(kNames[image.channels][c], [&](size_t p) { return image.pixels[p * image.channels + c]; });
        for (const ExrChannel& extra : options.extra)
            addPlane(extra.name, [&](size_t p) { return extra.values[p]; });
        MemoryOStream stream(name);
        {
            Imf::OutputFile out(stream, header);
            out.setFrameBuffer(fb);
            out.writePixels(int(image.height));
        }  // the destructor finishes the file (line offset table)
        return std::move(stream.bytes);
    } catch (const std::exception& e) {
        return fail("%s: cannot write EXR: %s", file, log::printable(e.what()).c_str());
    }
}

}  // namespace prism::image::detail
