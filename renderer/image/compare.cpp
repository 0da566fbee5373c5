#include "image/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace prism::image {

namespace {

// |a - b| for one sample pair; a non-finite difference of unequal samples is infinite.
double absDifference(float a, float b) {
    if (a == b) return 0.0;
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
            // std::min(1, NaN) is 1: a NaN difference shows at full brightness.
            out.pixels[p * 4 + c] = std::min(1.0f, gain * std::abs(a.pixels[i] - b.pixels[i]));
        }
    return out;
}

}  // namespace prism::image
