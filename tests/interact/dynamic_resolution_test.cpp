// interact::DynamicResolution: the scale a moving view renders at, from the GPU times measured at earlier scales.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "interact/dynamic_resolution.h"

namespace prism::interact {
namespace {

// A frame's milliseconds: `fixed` plus the rest of a full-size frame's `full` times its share of the pixels.
float cost(float scale, float fixed, float full) { return fixed + (full - fixed) * scale * scale; }

// The scale after `frames` frames, each measured at the scale before it: the scene's cost(scale, fixed, full),
// and `unscaledMs` beside it.
float settle(DynamicResolution& d, int frames, float fixed, float full, float unscaledMs = 0.0f) {
    for (int i = 0; i < frames; ++i) d.measured(d.scale(), cost(d.scale(), fixed, full), unscaledMs);
    return d.scale();
}

TEST(DynamicResolution, StartsAtFullSizeAndStaysThereWhenFramesMeetTheTarget) {
    DynamicResolution d(33.0f, 0.5f);
    EXPECT_EQ(d.scale(), 1.0f);
    for (int i = 0; i < 20; ++i) d.measured(d.scale(), 12.0f);
    EXPECT_EQ(d.scale(), 1.0f);
}

TEST(DynamicResolution, SettlesWhereFramesMeetTheTarget) {
    // Proportional to the pixels, 80 ms at full size: the scale whose frames take 90% of 33 ms is
    // sqrt(29.7 / 80) = 0.609.
    DynamicResolution d(33.0f, 0.5f);
    float s = settle(d, 30, 0.0f, 80.0f);
    EXPECT_NEAR(s, std::sqrt(0.9f * 33.0f / 80.0f), 1e-3f);
    EXPECT_LE(cost(s, 0.0f, 80.0f), 33.0f);
    // With a part that does not shrink (the shadow pass, the panel), it settles lower, still meeting the target.
    DynamicResolution e(33.0f, 0.3f);
    s = settle(e, 60, 8.0f, 80.0f);
    EXPECT_LT(s, std::sqrt(0.9f * 33.0f / 80.0f));
    EXPECT_LE(cost(s, 8.0f, 80.0f), 33.0f);
    EXPECT_GT(cost(s, 8.0f, 80.0f), 0.8f * 33.0f);
}

TEST(DynamicResolution, MeasurementsTwoFramesLateDoNotOscillate) {
    // The viewer measures each frame two frames after it rendered it (two in flight).
    DynamicResolution d(33.0f, 0.5f);
    float pending[2] = {1.0f, 1.0f};
    float lo = 1.0f, hi = 0.0f;
    for (int i = 0; i < 40; ++i) {
        const float measuredScale = pending[i % 2];
        d.measured(measuredScale, cost(measuredScale, 0.0f, 80.0f));
        pending[i % 2] = d.scale();
        if (i >= 20) lo = std::min(lo, d.scale()), hi = std::max(hi, d.scale());
    }
    EXPECT_LT(hi - lo, 0.01f);
    EXPECT_NEAR(d.scale(), std::sqrt(0.9f * 33.0f / 80.0f), 0.01f);
}

TEST(DynamicResolution, ClampsToTheSmallestScaleAndReachesIt) {
    DynamicResolution d(1.0f, 0.5f);
    EXPECT_EQ(settle(d, 20, 0.0f, 80.0f), 0.5f);
    // And back to full size once frames are cheap again.
    DynamicResolution e(33.0f, 0.5f);
    for (int i = 0; i < 10; ++i) e.measured(e.scale(), 200.0f);
    EXPECT_EQ(e.scale(), 0.5f);
    for (int i = 0; i < 20; ++i) e.measured(e.scale(), 2.0f);
    EXPECT_EQ(e.scale(), 1.0f);
}

TEST(DynamicResolution, LeavesRoomForThePartOfTheFrameNoScaleChanges) {
    // The window's present (12 ms here) comes on top of the scene's 80 ms at full size: the frames settle where
    // the two together take 90% of 33 ms, sqrt((29.7 - 12) / 80) = 0.470, not at the scene's 0.609.
    DynamicResolution d(33.0f, 0.3f);
    const float s = settle(d, 40, 0.0f, 80.0f, 12.0f);
    EXPECT_NEAR(s, std::sqrt((0.9f * 33.0f - 12.0f) / 80.0f), 1e-3f);
    EXPECT_LE(12.0f + cost(s, 0.0f, 80.0f), 33.0f);
    // A scene that meets the target with room to spare for it stays full size.
    DynamicResolution e(33.0f, 0.5f);
    for (int i = 0; i < 20; ++i) e.measured(e.scale(), 15.0f, 12.0f);
    EXPECT_EQ(e.scale(), 1.0f);
    // A part that alone misses the target: the smallest scale, where the frame is as near it as it can be.
    DynamicResolution f(33.0f, 0.5f);
    for (int i = 0; i < 20; ++i) f.measured(f.scale(), 5.0f, 40.0f);
    EXPECT_EQ(f.scale(), 0.5f);
    // No such part measured (NaN, negative): the scene's time alone counts.
    for (float unknown : {std::numeric_limits<float>::quiet_NaN(), -4.0f}) {
        DynamicResolution g(33.0f, 0.5f);
        for (int i = 0; i < 20; ++i) g.measured(g.scale(), 20.0f, unknown);
        EXPECT_EQ(g.scale(), 1.0f) << unknown;
    }
}

TEST(DynamicResolution, ATargetThatIsNoPositiveNumberNeverScales) {
    for (float target : {std::numeric_limits<float>::quiet_NaN(), 0.0f, -5.0f}) {
        DynamicResolution d(target, 0.5f);
        for (int i = 0; i < 10; ++i) d.measured(d.scale(), 100.0f);
        EXPECT_EQ(d.scale(), 1.0f) << target;
    }
    // A NaN floor is no floor below full size either.
    DynamicResolution n(33.0f, std::numeric_limits<float>::quiet_NaN());
    for (int i = 0; i < 10; ++i) n.measured(n.scale(), 100.0f);
    EXPECT_EQ(n.scale(), 1.0f);
}

TEST(DynamicResolution, IgnoresMissingTimings) {
    DynamicResolution d(33.0f, 0.5f);
    d.measured(1.0f, 0.0f);  // a device without timestamps
    d.measured(1.0f, std::numeric_limits<float>::quiet_NaN());
    d.measured(1.0f, std::numeric_limits<float>::infinity());
    d.measured(0.0f, 100.0f);
    EXPECT_EQ(d.scale(), 1.0f);
}

TEST(DynamicResolution, ExtentIsTheScaledWindowAtLeastOnePixel) {
    DynamicResolution d(33.0f, 0.5f);
    uint32_t w = 0, h = 0;
    d.extent(1280, 720, w, h);
    EXPECT_EQ(w, 1280u);
    EXPECT_EQ(h, 720u);
    for (int i = 0; i < 20; ++i) d.measured(d.scale(), 1000.0f);
    d.extent(1280, 720, w, h);
    EXPECT_EQ(w, 640u);
    EXPECT_EQ(h, 360u);
    d.extent(1, 1, w, h);
    EXPECT_EQ(w, 1u);
    EXPECT_EQ(h, 1u);
    d.extent(3, 1, w, h);
    EXPECT_EQ(w, 2u);  // 1.5 rounds away from zero
    EXPECT_EQ(h, 1u);
}

// A linear blit of the w x h top-left region of `image` (iw wide, ih high) onto dw x dh, as Vulkan defines it
// (the source position of a destination texel's centre, filtered between the texels around it, which are
// clamped to the IMAGE's edge, not the region's).
std::vector<float> linearBlit(const std::vector<float>& image, uint32_t iw, uint32_t ih, uint32_t w, uint32_t h,
                              uint32_t dw, uint32_t dh) {
    auto at = [&](int x, int y) {
        return image[size_t(std::clamp(y, 0, int(ih) - 1)) * iw + size_t(std::clamp(x, 0, int(iw) - 1))];
    };
    std::vector<float> out(size_t(dw) * dh);
    for (uint32_t y = 0; y < dh; ++y)
        for (uint32_t x = 0; x < dw; ++x) {
            const float u = (float(x) + 0.5f) * float(w) / float(dw) - 0.5f;
            const float v = (float(y) + 0.5f) * float(h) / float(dh) - 0.5f;
            const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
            const float fx = u - float(x0), fy = v - float(y0);
            out[size_t(y) * dw + x] = (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) +
                                      (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
        }
    return out;
}

// With the edge copies, scaling up a smaller frame inside a larger image reads nothing of the image beyond the
// frame: it equals scaling up the frame alone. Without them, the texels past the frame's right and bottom edges
// (an older picture) bleed into the window's last column and row.
TEST(DynamicResolution, UpscaleEdgeCopiesKeepTheBlitInsideTheFrame) {
    struct Case {
        uint32_t w, h, iw, ih, dw, dh;
    };
    for (const Case c : {Case{160, 90, 320, 180, 320, 180}, Case{161, 91, 320, 180, 320, 180},
                         Case{7, 5, 10, 9, 23, 17}, Case{10, 4, 10, 9, 10, 9}, Case{3, 9, 10, 9, 10, 9},
                         Case{1, 1, 4, 4, 4, 4}}) {
        SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h) + " in " + std::to_string(c.iw) + "x" +
                     std::to_string(c.ih));
        std::vector<float> image(size_t(c.iw) * c.ih, 1000.0f);  // an older picture around the frame
        std::vector<float> frame(size_t(c.w) * c.h);
        for (uint32_t y = 0; y < c.h; ++y)
            for (uint32_t x = 0; x < c.w; ++x)
                image[size_t(y) * c.iw + x] = frame[size_t(y) * c.w + x] = float(x * 7 + y * 13 % 5);
        const std::vector<float> alone = linearBlit(frame, c.w, c.h, c.w, c.h, c.dw, c.dh);
        const std::vector<TexelCopy> copies = upscaleEdgeCopies(c.w, c.h, c.iw, c.ih);
        EXPECT_EQ(copies.size(), size_t(c.w < c.iw) + size_t(c.h < c.ih) + size_t(c.w < c.iw && c.h < c.ih));
        EXPECT_NE(linearBlit(image, c.iw, c.ih, c.w, c.h, c.dw, c.dh), alone) << "the case tests nothing";
        // The copies read only the frame and write only outside it (no overlap, as vkCmdCopyImage asks).
        for (const TexelCopy& t : copies) {
            EXPECT_LE(t.srcX + t.width, c.w);
            EXPECT_LE(t.srcY + t.height, c.h);
            EXPECT_TRUE(t.dstX >= c.w || t.dstY >= c.h);
            EXPECT_LE(t.dstX + t.width, c.iw);
            EXPECT_LE(t.dstY + t.height, c.ih);
            for (uint32_t y = 0; y < t.height; ++y)
                for (uint32_t x = 0; x < t.width; ++x)
                    image[size_t(t.dstY + y) * c.iw + t.dstX + x] = image[size_t(t.srcY + y) * c.iw + t.srcX + x];
        }
        EXPECT_EQ(linearBlit(image, c.iw, c.ih, c.w, c.h, c.dw, c.dh), alone);
    }
    EXPECT_TRUE(upscaleEdgeCopies(320, 180, 320, 180).empty());
    EXPECT_TRUE(upscaleEdgeCopies(0, 0, 320, 180).empty());
}

}  // namespace
}  // namespace prism::interact
