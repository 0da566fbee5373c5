#include "interact/dynamic_resolution.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace prism::interact {

DynamicResolution::DynamicResolution(float targetMs, float minScale)
    : targetMs_(targetMs > 0.0f ? targetMs : std::numeric_limits<float>::infinity()),
      minScale_(std::isfinite(minScale) ? std::clamp(minScale, 0.0f, 1.0f) : 1.0f) {}

void DynamicResolution::measured(float scale, float ms, float unscaledMs) {
    if (!(ms > 0.0f) || !std::isfinite(ms) || !(scale > 0.0f)) return;  // no timing (a device without them)
    const float budget = 0.9f * targetMs_ - (unscaledMs > 0.0f && std::isfinite(unscaledMs) ? unscaledMs : 0.0f);
    const float ratio = budget > 0.0f ? std::sqrt(budget / ms) : 0.0f;
    if (std::isnan(ratio)) return;
    const float wanted = std::clamp(scale * ratio, minScale_, 1.0f);
    const float next = scale_ + 0.5f * (wanted - scale_);
    // Within a pixel's worth of a 1280-wide window of the wanted scale: there (half steps never arrive).
    scale_ = std::clamp(std::fabs(next - wanted) < 1.0f / 1024.0f ? wanted : next, minScale_, 1.0f);
}

void DynamicResolution::extent(uint32_t width, uint32_t height, uint32_t& w, uint32_t& h) const {
    w = std::clamp(uint32_t(std::lround(double(width) * scale_)), 1u, std::max(width, 1u));
    h = std::clamp(uint32_t(std::lround(double(height) * scale_)), 1u, std::max(height, 1u));
}

std::vector<TexelCopy> upscaleEdgeCopies(uint32_t width, uint32_t height, uint32_t imageWidth, uint32_t imageHeight) {
    std::vector<TexelCopy> out;
    if (width == 0 || height == 0) return out;
    const bool column = width < imageWidth, row = height < imageHeight;
    if (column) out.push_back({width - 1, 0, width, 0, 1, height});
    if (row) out.push_back({0, height - 1, 0, height, width, 1});
    if (column && row) out.push_back({width - 1, height - 1, width, height, 1, 1});
    return out;
}

}  // namespace prism::interact
