// Comparing two images of the same size: PSNR and difference statistics (the golden-image tests, prism-image
// compare), and an amplified difference image for people to look at.
#pragma once
#include <cstddef>
#include <string>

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
// value) counts as infinite, which makes the PSNR -infinity; NaN against NaN, and Inf against the same Inf, are
// equal.
Result<ImageDifference> compareImages(const Image& a, const Image& b);

// Two files' images compared, values as stored (no bad-pixel clamp: a NaN that crept into a render is what a
// comparison is for): of two KTX2 textures every level, layer and face (their extents must agree), one image
// for the other formats. Images of different channel counts are compared as RGBA (every conversion to 4 channels
// is lossless: grey replicated, missing alpha 1).
struct FileDifference {
    ImageDifference total;  // pooled over every image: the PSNR and mean of all their samples together
    size_t pixels = 0;      // in all images
    size_t images = 0;
    std::string worst;      // the image with the lowest PSNR, "level 1, face 3" ("" when the files hold one)
    Image worstA, worstB;   // that image of each file, as compared
};
// Errors name the files: "a.ktx2 vs b.ktx2: level 2, face 0: size 4x4 vs 8x8".
Result<FileDifference> compareFiles(const fs::path& a, const fs::path& b);

// min(1, |a - b| x gain) per colour channel, as RGBA with alpha 1, the same size as a and b: for people to look
// at, not for measuring. Grey inputs (1 or 2 channels) show their grey difference on R, G and B; differences in
// alpha are not shown. An empty image when a and b differ in size or channels.
Image diffImage(const Image& a, const Image& b, float gain = 8.0f);

}  // namespace prism::image
