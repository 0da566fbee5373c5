// The window's dynamic resolution: the scale (per axis, of the window's size) at which a moving view renders so
// that its frames meet a frame-time target. Pure logic, fed with the measured GPU time of each rendered frame's
// scene, the scale it had, and the frame's time that no scale changes (presenting it); the viewer renders still
// views, screenshots and the frame after motion at scale 1.
#pragma once
#include <cstdint>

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

}  // namespace prism::interact
