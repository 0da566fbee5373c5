// OpenEXR through the OpenEXR 3.1 C++ API, from and to memory (so that reads share readFile's errors and
// writes go through writeFileAtomic). Scanline and tiled files, any compression OpenEXR has, half/float/uint
// channels; colour from R,G,B(,A) or Y(,A). The first header is checked here before OpenEXR sees it, so that a
// huge data window gets the same "absurd image size" error as every other format and allocates nothing.
#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <cstring>
#include <mutex>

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
        MemoryIStream stream(bytes, name);
        Imf::InputFile in(stream);
        const Imf::Header& header = in.header();
        const Imath::Box2i dw = header.dataWindow();
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
        PRISM_TRY(checkImageSize(name, w, h));

        const Imf::ChannelList& channels = header.channels();
        const char* colourNames[3] = {"R", "G", "B"};
        bool anyRgb = false;
        for (const char* c : colourNames) anyRgb |= channels.findChannel(c) != nullptr;
        const bool grey = !anyRgb && channels.findChannel("Y") != nullptr;
        if (!anyRgb && !grey) {
            std::string have;
            for (auto it = channels.begin(); it != channels.end(); ++it) have += std::string(have.empty() ? "" : ", ") + it.name();
            return fail("%s: no R, G, B or Y channel in EXR (has: %s)", file, have.empty() ? "none" : log::printable(have).c_str());
        }

        LoadedImage result;
        result.image = Image(uint32_t(w), uint32_t(h), 4);
        result.sourceBits = 16;
        result.sourceFloat = true;
        Imf::FrameBuffer fb;
        char* base = reinterpret_cast<char*>(result.image.pixels.data());
        const size_t xStride = 4 * sizeof(float), yStride = xStride * size_t(w);
        auto add = [&](const char* channel, int slot, double fill) -> Status {
            if (const Imf::Channel* c = channels.findChannel(channel)) {
                if (c->xSampling != 1 || c->ySampling != 1)
                    return fail("%s: subsampled EXR channel %s is not supported", file, channel);
                if (c->type != Imf::HALF) result.sourceBits = 32;
                if (c->type == Imf::UINT) result.sourceFloat = false;
            }
            fb.insert(channel, Imf::Slice::Make(Imf::FLOAT, base + slot * sizeof(float), dw, xStride, yStride, 1, 1, fill));
            return {};
        };
        if (grey) {
            PRISM_TRY(add("Y", 0, 0.0));
        } else {
            for (int c = 0; c < 3; ++c) PRISM_TRY(add(colourNames[c], c, 0.0));
        }
        PRISM_TRY(add("A", 3, 1.0));
        in.setFrameBuffer(fb);
        in.readPixels(dw.min.y, dw.max.y);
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
        detail::MemoryIStream stream(bytes, name);
        Imf::InputFile in(stream);
        const Imf::Header& header = in.header();
        const Imath::Box2i dw = header.dataWindow(), disp = header.displayWindow();
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
        PRISM_TRY(detail::checkImageSize(name, w, h));
        const int64_t dispW = int64_t(disp.max.x) - disp.min.x + 1, dispH = int64_t(disp.max.y) - disp.min.y + 1;
        PRISM_TRY(detail::checkImageSize(name, dispW, dispH));

        const Imf::ChannelList& list = header.channels();
        std::vector<std::string> names;
        const bool grey = !list.findChannel("R") && !list.findChannel("G") && !list.findChannel("B") &&
                          list.findChannel("Y");
        static const std::vector<std::string> kGrey = {"Y", "A"}, kColour = {"R", "G", "B", "A"};
        for (const std::string& c : grey ? kGrey : kColour)
            if (list.findChannel(c)) names.push_back(c);
        for (auto it = list.begin(); it != list.end(); ++it)
            if (std::find(names.begin(), names.end(), it.name()) == names.end()) names.push_back(it.name());

        ExrChannels out;
        out.width = uint32_t(dispW), out.height = uint32_t(dispH);
        std::vector<std::vector<float>> stored(names.size(), std::vector<float>(size_t(w) * size_t(h)));
        Imf::FrameBuffer fb;
        for (size_t i = 0; i < names.size(); ++i) {
            const Imf::Channel* c = list.findChannel(names[i]);
            if (c->xSampling != 1 || c->ySampling != 1)
                return fail("%s: subsampled EXR channel %s is not supported", file, log::printable(names[i]).c_str());
            if (c->type != Imf::HALF) out.sourceBits = 32;
            if (c->type == Imf::UINT) out.sourceFloat = false;
            fb.insert(names[i], Imf::Slice::Make(Imf::FLOAT, stored[i].data(), dw, sizeof(float),
                                                 sizeof(float) * size_t(w), 1, 1, 0.0));
        }
        in.setFrameBuffer(fb);
        in.readPixels(dw.min.y, dw.max.y);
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
