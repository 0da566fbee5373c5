// MSAA resolves: the forward pass stores its samples and the composite averages them (render/composite.glsl,
// kSamples); the visibility path weights each shade by the samples it covers (render/shade.glsl). Checked
// analytically on coverage: a silhouette against a transparent background has alpha k/S at its edge pixels,
// and every k in 1..S-1 occurs, so a resolve that read fewer samples (no odd k) or divided by the wrong count
// (no multiple of 1/S) fails. And the composite's two outputs (PNG alone, PNG with EXR) give the same PNG.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "image/compare.h"
#include "render_fixture.h"
#include "scene/procedural.h"

namespace prism {
namespace {

TEST(Msaa, EdgePixelsAverageEverySampleOnBothPaths) {
    // The counts the device renders colour and depth with (lavapipe: 4 only; for others the renderer falls back).
    const auto& limits = test::gpu().properties().limits;
    const VkSampleCountFlags counts = limits.framebufferColorSampleCounts & limits.framebufferDepthSampleCounts;
    uint32_t tested = 0;
    for (uint32_t samples : {2u, 4u, 8u}) {
        if (!(counts & samples)) {
            std::printf("%u samples: not supported by the device, not tested\n", samples);
            continue;
        }
        ++tested;
        for (passes::ShadingPath path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility}) {
            const char* name = path == passes::ShadingPath::Forward ? "forward" : "visibility";
            scene::Scene s = test::blankScene(96, 96);
            s.render.msaa = samples;
            s.model = scene::makeSphere(0.5f, 64);
            s.camera = test::frontOrtho(0.6f);
            passes::RenderOptions o;
            o.path = path;
            const test::Rendered r = test::renderScene(s, false, o);
            ASSERT_FALSE(r.hdr.empty());
            ASSERT_EQ(r.output.visibility, path == passes::ShadingPath::Visibility) << name;
            std::set<int> levels;  // k of the edge pixels' alpha k / S
            size_t off = 0, edge = 0;
            for (uint32_t y = 0; y < 96; ++y)
                for (uint32_t x = 0; x < 96; ++x) {
                    const float a = r.hdr.at(x, y, 3);
                    if (a <= 0.0f || a >= 1.0f) {
                        off += a < 0.0f || a > 1.0f;
                        continue;
                    }
                    ++edge;
                    const float k = a * float(samples);
                    if (std::abs(k - std::round(k)) > 0.01f) ++off;
                    levels.insert(int(std::lround(k)));
                }
            std::printf("%u samples, %s: %zu edge pixels, %zu coverage levels\n", samples, name, edge, levels.size());
            EXPECT_EQ(off, 0u) << samples << " samples, " << name << ": alpha off the multiples of 1/" << samples;
            EXPECT_GT(edge, 100u) << samples << " samples, " << name;
            for (int k = 1; k < int(samples); ++k)
                EXPECT_TRUE(levels.count(k)) << samples << " samples, " << name << ": no edge pixel with alpha " << k
                                             << "/" << samples;
        }
    }
    EXPECT_GT(tested, 0u) << "the device supports none of 2, 4 and 8 samples";
}

TEST(Msaa, PngAloneAndPngWithExrGiveTheSamePng) {
    for (uint32_t samples : {1u, 4u}) {
        scene::Scene s = test::blankScene(128, 72);
        s.render.msaa = samples;
        s.render.tonemap = scene::ToneMapper::KhronosNeutral;
        s.environment.source = scene::EnvironmentSource::Procedural;
        s.environment.background = scene::BackgroundKind::Skybox;
        s.model = scene::makeSphereGrid(2, 3, 1.2f, 0.5f, glm::vec4(0.8f, 0.5f, 0.3f, 1), 32);
        s.camera = test::frontOrtho(1.4f);
        passes::RenderOptions o;
        o.path = passes::ShadingPath::Forward;
        const test::Rendered both = test::renderScene(s, true, o);
        const test::Rendered png = test::renderScene(s, true, o, {}, false);
        ASSERT_FALSE(both.ldr.empty());
        ASSERT_FALSE(png.ldr.empty());
        EXPECT_TRUE(png.hdr.empty());
        auto d = image::compareImages(both.ldr, png.ldr);
        ASSERT_TRUE(d.ok()) << d.error();
        EXPECT_TRUE(d->identical()) << samples << " samples: " << d->differingPixels << " pixels differ";
    }
}

}  // namespace
}  // namespace prism
