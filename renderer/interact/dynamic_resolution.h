// The window's dynamic resolution: the scale (per axis, of the window's size) at which a moving view renders so
// that its frames meet a frame-time target. Pure logic, fed with the measured GPU time of each rendered frame's
// scene, the scale it had, and the frame's time that no scale changes (presenting it); the viewer renders still
// views, screenshots and the frame after motion at scale 1.
#pragma once
#include <cstdint>
#include <vector>

namespace prism::interact {

class DynamicResolution {
public:
    // A target that is no positive number never scales.
    DynamicResolution(float targetMs, float minScale);

    // A rendered frame's scene GPU milliseconds at the scale it was rendered at, and `unscaledMs` of the frame
    // that do not scale (the window's blit and panel, the present; 0: the target is for the scene alone). The
    // scene's cost is taken as proportional to its pixels (the scale squared), so the scale that meets the
    // target (with a 10% margin) is scale * sqrt((0.9 * target - unscaledMs) / ms), the smallest scale where the
    // fixed part alone misses it; the next scale moves half way there (and onto it from within 1/1024), since
    // the measurements arrive frames late (two in flight) and a full step would overshoot.
    void measured(float scale, float ms, float unscaledMs = 0.0f);
    // The scale for the next moving frame, in [minScale, 1].
    float scale() const { return scale_; }
    // The frame's size at the current scale, at least 1x1, for a window of `width` x `height`.
    void extent(uint32_t width, uint32_t height, uint32_t& w, uint32_t& h) const;

private:
    float targetMs_, minScale_;
    float scale_ = 1.0f;
};

// A texel copy inside one image: width x height texels from (srcX, srcY) to (dstX, dstY).
struct TexelCopy {
    uint32_t srcX, srcY, dstX, dstY, width, height;
};

// What a frame of width x height in the top-left corner of an image of imageWidth x imageHeight needs before a
// linear blit scales it up: its last column copied into the column after it, its last row into the row below,
// and the corner, where the image has them. A linear blit's footprint at the frame's right and bottom edges
// reaches one texel beyond the region (it clamps to the image's edge, not the region's), and that texel held an
// earlier frame's picture (a stale line along the window's edge while the view moved); with the copies the blit
// clamps at the frame's edge. None for a frame the image's size.
std::vector<TexelCopy> upscaleEdgeCopies(uint32_t width, uint32_t height, uint32_t imageWidth, uint32_t imageHeight);

}  // namespace prism::interact
