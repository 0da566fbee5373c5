#include "image/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/files.h"

namespace prism::image {

namespace {

// |a - b| for one sample pair; a non-finite difference of unequal samples is infinite. Two NaNs are the same
// stored value (a file compared with itself is identical).
double absDifference(float a, float b) {
    if (a == b || (std::isnan(a) && std::isnan(b))) return 0.0;
    const double d = std::abs(double(a) - double(b));
    return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

}  // namespace

Result<ImageDifference> compareImages(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height)
        return fail("size %ux%u vs %ux%u", a.width, a.height, b.width, b.height);
    if (a.channels != b.channels) return fail("%u vs %u channels", a.channels, b.channels);
    ImageDifference diff;
    const size_t samples = std::min(a.pixels.size(), b.pixels.size());
    const uint32_t channels = std::max(a.channels, 1u);
    double se = 0.0, sum = 0.0;
    for (size_t p = 0; p < samples; p += channels) {
        bool differs = false;
        for (size_t i = p; i < std::min(p + channels, samples); ++i) {
            const double d = absDifference(a.pixels[i], b.pixels[i]);
            if (d == 0.0) continue;
            differs = true;
            // The golden tests' definition: squared differences of the 8-bit code values.
            se += (d * 255.0) * (d * 255.0);
            sum += d;
            diff.maxAbs = std::max(diff.maxAbs, d);
        }
        diff.differingPixels += differs;
    }
    if (diff.differingPixels == 0) {
        diff.psnr = std::numeric_limits<double>::infinity();
        return diff;
    }
    const double mse = se / double(samples);
    diff.psnr = 10.0 * std::log10(255.0 * 255.0 / mse);
    diff.meanAbs = sum / double(samples);
    return diff;
}

namespace {

// Every image a file holds, as stored, with its label ("" for a file of one image).
struct FileImages {
    std::vector<Image> images;
    std::vector<std::string> labels;
    uint32_t levels = 1, layers = 1, faces = 1;
    std::string extent() const {
        return std::to_string(levels) + " level(s), " + std::to_string(layers) + " layer(s), " +
               std::to_string(faces) + " face(s)";
    }
};

Result<FileImages> readEveryImage(const fs::path& path) {
    auto bytes = readFile(path);
    if (!bytes) return fail("%s", bytes.error().c_str());
    const std::string name = path.string();
    auto first = decodeImage(*bytes, name, {.clampBadPixels = false});
    if (!first) return fail("%s", first.error().c_str());
    FileImages out;
    out.levels = first->levels, out.layers = first->layers, out.faces = first->faces;
    const bool several = out.levels * out.layers * out.faces > 1;
    for (uint32_t level = 0; level < out.levels; ++level)
        for (uint32_t layer = 0; layer < out.layers; ++layer)
            for (uint32_t face = 0; face < out.faces; ++face) {
                std::string label;
                if (several) {
                    label = "level " + std::to_string(level);
                    if (out.layers > 1) label += ", layer " + std::to_string(layer);
                    if (out.faces > 1) label += ", face " + std::to_string(face);
                }
                out.labels.push_back(label);
                if (out.images.empty()) {
                    out.images.push_back(std::move(first->image));
                    continue;
                }
                auto img = decodeImage(*bytes, name,
                                       {.level = level, .layer = layer, .face = face, .clampBadPixels = false});
                if (!img) return fail("%s", img.error().c_str());
                out.images.push_back(std::move(img->image));
            }
    return out;
}

}  // namespace

Result<FileDifference> compareFiles(const fs::path& pathA, const fs::path& pathB) {
    auto a = readEveryImage(pathA);
    if (!a) return fail("%s", a.error().c_str());
    auto b = readEveryImage(pathB);
    if (!b) return fail("%s", b.error().c_str());
    const std::string names = pathA.string() + " vs " + pathB.string();
    if (a->images.size() != b->images.size() || a->levels != b->levels || a->faces != b->faces)
        return fail("%s: %s vs %s", names.c_str(), a->extent().c_str(), b->extent().c_str());
    FileDifference out;
    out.images = a->images.size();
    double squares = 0.0, absSum = 0.0;  // over every sample, in the PSNR's and meanAbs's units
    size_t samples = 0;
    double worstPsnr = 0.0;
    for (size_t i = 0; i < a->images.size(); ++i) {
        Image ia = std::move(a->images[i]), ib = std::move(b->images[i]);
        if (ia.channels != ib.channels) ia = convertChannels(ia, 4), ib = convertChannels(ib, 4);
        auto d = compareImages(ia, ib);
        const std::string& label = a->labels[i];
        if (!d) return fail("%s: %s%s", names.c_str(), label.empty() ? "" : (label + ": ").c_str(), d.error().c_str());
        const size_t n = ia.pixels.size();
        // Back from each image's PSNR to its sum of squared code-value differences (infinite: non-finite ones).
        if (!d->identical()) squares += double(n) * 255.0 * 255.0 / std::pow(10.0, d->psnr / 10.0);
        absSum += d->meanAbs * double(n);
        samples += n;
        out.pixels += size_t(ia.width) * ia.height;
        out.total.maxAbs = std::max(out.total.maxAbs, d->maxAbs);
        out.total.differingPixels += d->differingPixels;
        if (i == 0 || d->psnr < worstPsnr) {
            worstPsnr = d->psnr;
            out.worst = label;
            out.worstA = std::move(ia);
            out.worstB = std::move(ib);
        }
    }
    if (out.total.identical()) {
        out.total.psnr = std::numeric_limits<double>::infinity();
        out.worst.clear();
    } else {
        out.total.psnr = 10.0 * std::log10(255.0 * 255.0 * double(samples) / squares);
        out.total.meanAbs = absSum / double(samples);
    }
    return out;
}

Image diffImage(const Image& a, const Image& b, float gain) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels || a.channels == 0 ||
        a.pixels.size() != b.pixels.size())
        return {};
    Image out(a.width, a.height, 4, 1.0f);
    const bool grey = a.channels <= 2;
    const size_t pixels = size_t(a.width) * a.height;
    for (size_t p = 0; p < pixels; ++p)
        for (uint32_t c = 0; c < 3; ++c) {
            const size_t i = p * a.channels + (grey ? 0 : c);
            // An infinite difference (NaN or Inf against another value) shows at full brightness.
            out.pixels[p * 4 + c] = float(std::min(1.0, double(gain) * absDifference(a.pixels[i], b.pixels[i])));
        }
    return out;
}

}  // namespace prism::image
