// Internal to prism_image: the per-format decoders and encoders behind image.h's readImage/write*. Each decoder
// returns the image as stored (before bad-pixel clamping and channel conversion, which readImage does once).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "image/image.h"

namespace prism::image::detail {

// "NAME: absurd image size WxH" unless 1 <= w, h <= config::kMaxImageSide.
Status checkImageSize(const std::string& name, int64_t width, int64_t height);

Result<LoadedImage> decodeHdr(std::span<const uint8_t> bytes, const std::string& name);
Result<LoadedImage> decodePngJpeg(std::span<const uint8_t> bytes, const std::string& name, FileFormat format);
Result<LoadedImage> decodeExr(std::span<const uint8_t> bytes, const std::string& name);
Result<LoadedImage> decodeKtx2Image(std::span<const uint8_t> bytes, const std::string& name, uint32_t level,
                                    uint32_t layer, uint32_t face);

std::vector<uint8_t> encodeHdr(const Image& image);
Result<std::vector<uint8_t>> encodePng(const Image& image, const PngOptions& options, const std::string& name);
Result<std::vector<uint8_t>> encodeExr(const Image& image, const ExrOptions& options, const std::string& name);

}  // namespace prism::image::detail
