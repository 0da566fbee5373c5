// Comparing two images of the same size: PSNR and difference statistics (the golden-image tests, prism-image
// compare), and an amplified difference image for people to look at.
#pragma once
#include <cstddef>

#include "core/result.h"
#include "image/image.h"

namespace prism::image {

struct ImageDifference {
    // Peak signal-to-noise ratio in dB over 8-bit code values: MSE of (a - b) x 255 over every sample (all
    // channels, alpha included), PSNR = 10 log10(255^2 / MSE). 1.0 is the peak, so for HDR images it is
    // relative to 1.0. +infinity when the images are identical (see identical()).
    double psnr = 0.0;
    double maxAbs = 0.0;         // max |a - b| over all samples, in 0..1 units (infinity if a sample is NaN/Inf)
    size_t differingPixels = 0;  // pixels with at least one differing sample
    double meanAbs = 0.0;        // mean |a - b| over all samples

    bool identical() const { return differingPixels == 0; }
};

// Errors (no file names; the caller adds them): "size 320x180 vs 256x144", "3 vs 4 channels". Equal-sized empty
// images are identical. Samples are compared as stored; a non-finite difference (NaN, or Inf against a finite
// value) counts as infinite, which makes the PSNR -infinity.
Result<ImageDifference> compareImages(const Image& a, const Image& b);

// min(1, |a - b| x gain) per colour channel, as RGBA with alpha 1, the same size as a and b: for people to look
// at, not for measuring. Grey inputs (1 or 2 channels) show their grey difference on R, G and B; differences in
// alpha are not shown. An empty image when a and b differ in size or channels.
Image diffImage(const Image& a, const Image& b, float gain = 8.0f);

}  // namespace prism::image
