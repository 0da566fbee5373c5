// prism-image: `info FILE [--json]`, `convert IN OUT [options]` and `compare A B [options]` over prism_image.
// Exit status: 0 success, 1 error (one line "prism-image: <message>" on stderr, no output file left behind) or
// images that differ more than --min-psnr allows, 2 usage error (CLI11, or an output type or KTX2 format it cannot
// write).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>

#include "app/errors.h"
#include "core/log.h"
#include "core/temp_paths.h"
#include "image/compare.h"
#include "image/image.h"
#include "image/ktx2.h"

namespace {

constexpr const char* kTool = "prism-image";

using namespace prism;
using namespace prism::image;

// Statistics of one channel over its finite samples; NaN and Inf are counted, not summed.
struct ChannelStats {
    std::string name;
    float min = std::numeric_limits<float>::quiet_NaN(), max = std::numeric_limits<float>::quiet_NaN();
    double mean = std::numeric_limits<double>::quiet_NaN();
    uint64_t nonFinite = 0;
};

// A channel of `pixels` samples at `values[i * stride]`.
ChannelStats statistics(const std::string& name, const float* values, size_t pixels, size_t stride) {
    ChannelStats s;
    s.name = name;
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    double sum = 0.0;
    size_t finite = 0;
    for (size_t p = 0; p < pixels; ++p) {
        const float v = values[p * stride];
        if (!std::isfinite(v)) {
            ++s.nonFinite;
            continue;
        }
        lo = std::min(lo, v), hi = std::max(hi, v), sum += v, ++finite;
    }
    if (finite) s.min = lo, s.max = hi, s.mean = sum / double(finite);
    return s;
}

// `code`: kExitError, or kExitUsage for an output type or option value it cannot take (as in prism-render).
int error(const std::string& message, int code = app::kExitError) {
    return app::printError(kTool, message, code);
}

// The file's own values: no bad-pixel clamp (readImage's is for environments, whose sums it keeps finite), and
// every channel an EXR holds (readImage keeps its colour channels).
int info(const std::string& path, bool json) {
    auto bytes = readFile(path);
    if (!bytes) return error(bytes.error());
    const FileFormat format = detectFormat(*bytes);
    uint32_t width = 0, height = 0, sourceBits = 0;
    bool sourceFloat = false;
    // Planar or interleaved: channel c's sample of pixel p is planes[c][p * stride].
    std::vector<std::string> names;
    std::vector<const float*> planes;
    size_t stride = 1;
    std::optional<ExrChannels> exr;
    std::optional<LoadedImage> loaded;
    std::optional<Ktx2Texture> texture;
    if (format == FileFormat::Exr) {
        auto e = decodeExrChannels(*bytes, path);
        if (!e) return error(e.error());
        exr = std::move(*e);
        width = exr->width, height = exr->height, sourceBits = exr->sourceBits, sourceFloat = exr->sourceFloat;
        for (const ExrChannel& c : exr->channels) names.push_back(c.name), planes.push_back(c.values.data());
    } else {
        auto l = decodeImage(*bytes, path, {.clampBadPixels = false});
        if (!l) return error(l.error());
        loaded = std::move(*l);
        if (loaded->format == FileFormat::Ktx2) {
            auto t = decodeKtx2(*bytes, path);
            if (!t) return error(t.error());
            texture = std::move(*t);
        }
        const Image& img = loaded->image;
        width = img.width, height = img.height, sourceBits = loaded->sourceBits, sourceFloat = loaded->sourceFloat;
        static const char* kNames[5][4] = {{}, {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
        stride = img.channels;
        for (uint32_t c = 0; c < img.channels; ++c) {
            names.push_back(texture && img.channels == 2 ? (c ? "G" : "R") : kNames[img.channels][c]);
            planes.push_back(img.pixels.data() + c);
        }
    }
    const size_t pixels = size_t(width) * height;
    std::vector<ChannelStats> stats;
    for (size_t c = 0; c < names.size(); ++c) stats.push_back(statistics(names[c], planes[c], pixels, stride));
    // Pixels a bake or a render clamps when it reads the file (image::isBadSample: the count their warnings and
    // ibl.json's badPixels give), and of those the ones with a NaN or Inf sample (bad in any image) and with a
    // negative one (legal in a float file, as below-black colour or a signed normal). The statistics are of the
    // file's own values. Only the colour channels a bake reads count (an EXR's depth or normal layer, such as
    // Z or N.X, is not light, and its negative normals had counted as bad pixels).
    uint64_t badPixels = 0, nonFinitePixels = 0, negativePixels = 0;
    for (size_t p = 0; p < pixels; ++p) {
        bool bad = false, nonFinite = false, negative = false;
        for (size_t c = 0; c < planes.size(); ++c) {
            if (names[c] != "R" && names[c] != "G" && names[c] != "B" && names[c] != "A" && names[c] != "Y") continue;
            const float v = planes[c][p * stride];
            bad |= image::isBadSample(v);
            nonFinite |= !std::isfinite(v);
            negative |= v < 0.0f;
        }
        badPixels += bad, nonFinitePixels += nonFinite, negativePixels += negative;
    }
    if (json) {
        nlohmann::json j;
        j["file"] = path;
        j["format"] = formatName(format);
        j["width"] = width;
        j["height"] = height;
        j["channels"] = names.size();
        j["channelNames"] = names;
        j["sourceBits"] = sourceBits;
        j["sourceFloat"] = sourceFloat;
        j["badPixels"] = badPixels;
        j["nonFinitePixels"] = nonFinitePixels;
        j["negativePixels"] = negativePixels;
        // min, max and mean of the finite samples (null when there are none).
        for (const ChannelStats& s : stats)
            j["stats"].push_back({{"name", s.name}, {"min", s.min}, {"max", s.max}, {"mean", s.mean},
                                  {"nonFinite", s.nonFinite}});
        if (texture) {
            j["vkFormat"] = formatName(texture->format);
            j["levels"] = texture->levelCount();
            j["faces"] = texture->faces;
            // KTX2's layerCount 0 is a texture that is not an array: one layer, as convert --layer counts them.
            j["layers"] = std::max(texture->layers, 1u);
            j["array"] = texture->layers > 0;
        }
        // A channel name need not be UTF-8: replaced, not an exception.
        std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
        return 0;
    }
    std::printf("%s: %s, %ux%u, %zu channels, %u-bit %s\n", path.c_str(), formatName(format), width, height,
                names.size(), sourceBits, sourceFloat ? "float" : "integer");
    if (texture) {
        auto count = [](uint32_t n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); };
        std::printf("  KTX2 %s: %s, %s, %s%s (statistics of level 0, layer 0, face 0)\n", formatName(texture->format),
                    count(texture->levelCount(), "level").c_str(), count(texture->faces, "face").c_str(),
                    count(std::max(texture->layers, 1u), "layer").c_str(), texture->layers > 0 ? ", an array" : "");
    }
    std::printf("  bad pixels (%s when a bake or a render reads it): %llu\n", image::kBadPixelRule,
                (unsigned long long)badPixels);
    if (nonFinitePixels) std::printf("  pixels with a NaN or Inf sample: %llu\n", (unsigned long long)nonFinitePixels);
    if (negativePixels) std::printf("  pixels with a negative sample: %llu\n", (unsigned long long)negativePixels);
    for (const ChannelStats& s : stats) {
        std::printf("  %s: min %g max %g mean %g", log::printable(s.name).c_str(), s.min, s.max, s.mean);
        if (s.nonFinite) std::printf(" (%llu NaN/Inf samples left out)", (unsigned long long)s.nonFinite);
        std::printf("\n");
    }
    return 0;
}

struct ConvertOptions {
    std::string ktxFormat = "R16G16B16A16_SFLOAT";
    bool mips = false;
    uint32_t bits = 8;
    bool srgb = false;
    bool exrFloat = false;
    // Which image of a KTX2 input (a cube map, an array, a mip chain); unset: the first, with a warning when the
    // texture holds more than one.
    std::optional<uint32_t> level, layer, face;
};

// An output that is one of the inputs (also through a link or a hard link) would be replaced before it is
// read again: refused, as prism-render refuses its inputs.
int refuseInput(const std::string& out, std::initializer_list<std::string> inputs) {
    for (const std::string& in : inputs)
        if (sameFile(out, in)) return error(out + ": is the input " + in + ", which writing it would replace");
    return 0;
}

int convert(const std::string& in, const std::string& out, const ConvertOptions& opt) {
    if (int rc = refuseInput(out, {in})) return rc;
    const FileFormat target = formatFromExtension(out);
    if (target == FileFormat::Unknown || target == FileFormat::Jpeg)
        return error(out + ": cannot write this file type (use .png, .exr, .hdr or .ktx2)", app::kExitUsage);
    std::optional<VkFormat> vkFormat;
    if (target == FileFormat::Ktx2) {
        vkFormat = parseFormat(opt.ktxFormat);
        if (!vkFormat) return error("unknown KTX2 format '" + opt.ktxFormat + "'", app::kExitUsage);
    }
    const bool picked = opt.level || opt.layer || opt.face;
    // Values an EXR or a signed-float KTX2 can hold (negative, NaN, Inf) go through as they are (they had been
    // set to 0); PNG, HDR and the unsigned or normalised KTX2 formats get the bad-pixel clamp and its warning.
    const bool signedFloat = vkFormat && formatIsFloat(*vkFormat) && *vkFormat != VK_FORMAT_E5B9G9R9_UFLOAT_PACK32 &&
                             *vkFormat != VK_FORMAT_B10G11R11_UFLOAT_PACK32;
    auto loaded = readImage(in, {.level = opt.level.value_or(0), .layer = opt.layer.value_or(0),
                                 .face = opt.face.value_or(0),
                                 .clampBadPixels = !(target == FileFormat::Exr || signedFloat)});
    if (!loaded) return error(loaded.error());
    if (picked && loaded->format != FileFormat::Ktx2)
        return error(std::string(opt.level ? "--level" : opt.layer ? "--layer" : "--face") + " is for KTX2 inputs, not " + in,
                     app::kExitUsage);
    if (!picked && loaded->levels * loaded->layers * loaded->faces > 1)
        PRISM_WARN("%s holds %u level(s), %u layer(s) and %u face(s): converting level 0, layer 0, face 0 (--level, "
                   "--layer and --face pick another)",
                   in.c_str(), loaded->levels, loaded->layers, loaded->faces);
    Image img = std::move(loaded->image);
    // A KTX2 RG texture decodes to 2 channels holding R and G, not grey + alpha: spell it out as RGB.
    if (loaded->format == FileFormat::Ktx2 && img.channels == 2) {
        Image rgb(img.width, img.height, 3);
        for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
            rgb.pixels[p * 3] = img.pixels[p * 2], rgb.pixels[p * 3 + 1] = img.pixels[p * 2 + 1];
        img = std::move(rgb);
    }
    Status status;
    switch (target) {
        case FileFormat::Png: status = writePng(out, img, {opt.bits, opt.srgb}); break;
        case FileFormat::Exr: status = writeExr(out, img, {.half = !opt.exrFloat}); break;
        case FileFormat::Hdr: status = writeHdr(out, img); break;
        case FileFormat::Ktx2: {
            // Grey + alpha means luminance and alpha here; the texel encoder maps channels in order.
            if (img.channels == 2 && formatChannels(*vkFormat) != 2) img = convertChannels(img, 4);
            std::vector<std::vector<Image>> levels{{img}};
            while (opt.mips && (levels.back()[0].width > 1 || levels.back()[0].height > 1))
                levels.push_back({downsample2x(levels.back()[0])});
            auto texture = buildTexture(*vkFormat, 0, 1, levels, out);
            if (!texture) return error(texture.error());
            status = writeKtx2(out, *texture);
            break;
        }
        default: break;
    }
    if (!status) return error(status.error());
    return 0;
}

struct CompareOptions {
    double minPsnr = 40.0;  // the golden-image tests' threshold
    std::string diff;       // PNG to write the difference image to (empty: none)
    bool json = false;
};

int compare(const std::string& pathA, const std::string& pathB, const CompareOptions& opt) {
    if (!opt.diff.empty() && formatFromExtension(opt.diff) != FileFormat::Png)
        return error(opt.diff + ": cannot write this file type (the difference image is a .png)", app::kExitUsage);
    if (!opt.diff.empty())
        if (int rc = refuseInput(opt.diff, {pathA, pathB})) return rc;
    // Every image of a texture (level 0, face 0 alone had been compared: two cubes differing elsewhere were
    // "identical"), and the values as stored (NaN, Inf and negatives had been clamped to 0 first).
    auto diff = compareFiles(pathA, pathB);
    if (!diff) return error(diff.error());
    const ImageDifference& total = diff->total;
    if (!opt.diff.empty())
        if (Status s = writePng(opt.diff, diffImage(diff->worstA, diff->worstB)); !s) return error(s.error());

    const std::string names = pathA + " vs " + pathB;
    const bool pass = total.psnr >= opt.minPsnr;
    if (opt.json) {
        // JSON has no infinities: an infinite difference is the string "inf" ("-inf" for the PSNR).
        auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(v > 0 ? "inf" : "-inf"); };
        nlohmann::json j;
        j["a"] = pathA;
        j["b"] = pathB;
        j["psnr"] = total.identical() ? nlohmann::json(nullptr) : number(total.psnr);
        j["maxAbs"] = number(total.maxAbs);
        j["meanAbs"] = number(total.meanAbs);
        j["differingPixels"] = total.differingPixels;
        j["pixels"] = diff->pixels;
        j["images"] = diff->images;
        j["worst"] = diff->worst.empty() ? nlohmann::json(nullptr) : nlohmann::json(diff->worst);
        j["identical"] = total.identical();
        j["minPsnr"] = std::isinf(opt.minPsnr) ? nlohmann::json(nullptr) : nlohmann::json(opt.minPsnr);
        j["pass"] = pass;
        std::printf("%s\n", j.dump(2).c_str());
    }
    char details[200];
    std::snprintf(details, sizeof details, "max diff %.4f, %zu of %zu pixels differ%s%s", total.maxAbs,
                  total.differingPixels, diff->pixels, diff->worst.empty() ? "" : "; most in ", diff->worst.c_str());
    if (!pass) {
        std::fprintf(stderr, "%s: %s: PSNR %.1f dB < %.1f dB (%s)\n", kTool, log::printable(names).c_str(),
                     total.psnr, opt.minPsnr, details);
        return 1;
    }
    if (!opt.json) {
        if (total.identical()) std::printf("%s: identical\n", names.c_str());
        else std::printf("%s: PSNR %.1f dB, %s\n", names.c_str(), total.psnr, details);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    removeTemporariesOnSignal();  // Ctrl+C leaves no half-written output behind
    log::setProgram(kTool);  // warnings start with the tool's name, as its errors do
    CLI::App app{"prism-image: inspect, convert and compare HDR, PNG, JPEG, EXR and KTX2 images", kTool};
    app.set_version_flag("--version", std::string(kTool) + " " + PRISM_VERSION);  // as prism-bake's and prism-render's
    app.require_subcommand(1);

    std::string infoFile;
    bool json = false;
    CLI::App* infoCmd = app.add_subcommand("info", "Print size, channels, format, bad pixels and per-channel min/max/mean");
    infoCmd->add_option("FILE", infoFile, "Image or KTX2 texture")->required()->check(app::nonEmpty());
    infoCmd->add_flag("--json", json, "Print JSON");

    std::string in, out;
    ConvertOptions opt;
    CLI::App* convertCmd = app.add_subcommand("convert", "Convert by the output's extension: .png .exr .hdr .ktx2");
    convertCmd->add_option("IN", in, "Input image")->required()->check(app::nonEmpty());
    convertCmd->add_option("OUT", out, "Output file")->required()->check(app::nonEmpty());
    convertCmd->add_option("--format", opt.ktxFormat, "KTX2 format (R16G16B16A16_SFLOAT, R32G32B32A32_SFLOAT, "
                                                      "R16G16_SFLOAT, E5B9G9R9_UFLOAT_PACK32, "
                                                      "B10G11R11_UFLOAT_PACK32, R8G8B8A8_UNORM, R8G8B8A8_SRGB)");
    convertCmd->add_flag("--mips", opt.mips, "KTX2: write a full mip chain (2x2 box filter)");
    convertCmd->add_option("--bits", opt.bits, "PNG bits per sample")->check(CLI::IsMember({8u, 16u}));
    convertCmd->add_flag("--srgb", opt.srgb, "PNG: sRGB-encode linear input");
    convertCmd->add_flag("--float", opt.exrFloat, "EXR: 32-bit float samples instead of half");
    convertCmd->add_option("--level", opt.level, "KTX2 input: the mip level to convert (default 0)");
    convertCmd->add_option("--layer", opt.layer, "KTX2 input: the array layer to convert (default 0)");
    convertCmd->add_option("--face", opt.face, "KTX2 input: the cube face to convert, 0..5 = +X -X +Y -Y +Z -Z (default 0)");

    std::string compareA, compareB;
    CompareOptions cmp;
    CLI::App* compareCmd = app.add_subcommand(
        "compare", "Compare two images of the same size, values as stored: PSNR in dB over 8-bit code values (all "
                   "channels, alpha included; 1.0 is the peak), max and mean |difference|, differing pixels; of "
                   "two KTX2 textures every level, layer and face, pooled. Exit 0 when the PSNR is at least "
                   "--min-psnr, else 1 with one stderr line");
    compareCmd->add_option("A", compareA, "First image")->required()->check(app::nonEmpty());
    compareCmd->add_option("B", compareB, "Second image")->required()->check(app::nonEmpty());
    compareCmd
        ->add_option("--min-psnr", cmp.minPsnr,
                     "Least PSNR in dB that passes (default 40, the golden-image tests' threshold; inf: identical "
                     "only)")
        ->check(CLI::Validator(
            [](const std::string& text) {
                const std::string notANumber = "'" + text + "' is not a number of dB";
                try {
                    return std::isnan(std::stod(text)) ? notANumber : std::string();
                } catch (const std::exception&) {
                    return notANumber;
                }
            },
            ""));
    compareCmd->add_option("--diff", cmp.diff, "Write min(1, |A - B| x 8) per colour channel, alpha 1, as this PNG (of a texture: its "
                                        "image that differs most)")
        ->check(app::nonEmpty());
    compareCmd->add_flag("--json", cmp.json, "Print JSON on stdout (also when the check fails); psnr is null "
                                             "when the images are identical");

    if (auto exitCode = prism::app::parseCommandLine(app, argc, argv, kTool)) return *exitCode;
    if (infoCmd->parsed()) return info(infoFile, json);
    if (compareCmd->parsed()) return compare(compareA, compareB, cmp);
    // An option of another output type would be dropped without a word (--bits with an .exr output).
    const FileFormat target = formatFromExtension(out);
    const struct {
        const char* option;
        FileFormat type;
        const char* extension;
    } owned[] = {{"--format", FileFormat::Ktx2, ".ktx2"}, {"--mips", FileFormat::Ktx2, ".ktx2"},
                 {"--bits", FileFormat::Png, ".png"}, {"--srgb", FileFormat::Png, ".png"},
                 {"--float", FileFormat::Exr, ".exr"}};
    for (const auto& o : owned)
        if (convertCmd->count(o.option) && target != o.type && target != FileFormat::Unknown)
            return error(std::string(o.option) + " is for " + o.extension + " outputs, not " + out, app::kExitUsage);
    return convert(in, out, opt);
}
