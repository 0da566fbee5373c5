// RenderOptions::extent, the window's dynamic resolution: a frame smaller than the renderer's targets, in their
// top-left corner, is the render of the same view at that size (on both shading paths), and its shadow maps are
// rendered into the top-left square of the layer at the frame's scale (FrameOptions::shadowTexels), which the
// lookups find where the full-size map has its shadows.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "config.h"
#include "image/compare.h"
#include "passes/frame_data.h"
#include "render_fixture.h"
#include "scene/scene_file.h"

namespace prism {
namespace {

scene::Scene gridScene(uint32_t w, uint32_t h, bool shadows) {
    const std::string text = R"({"models": [{"shape": "sphereGrid", "rows": 3, "columns": 3, "segments": 24},
        {"shape": "plane", "size": 20, "translation": [0, -2, 0]}],
      "camera": {"orbit": {"target": [0, 0, 0], "theta": 20, "phi": 70, "radius": 6}},
      "environment": {"procedural": "studio", "intensity": 0.2},
      "lights": [{"type": "directional", "direction": [0.5, -0.7, -0.5], "intensity": 4, "shadows": )" +
                             std::string(shadows ? "true" : "false") + R"(}],
      "render": {"width": )" + std::to_string(w) + R"(, "height": )" + std::to_string(h) + R"(, "msaa": 4}})";
    auto s = scene::parseScene(text, "grid.json");
    EXPECT_TRUE(s.ok()) << s.error();
    return std::move(s).value();
}

// The top-left w x h of `img`.
image::Image topLeft(const image::Image& img, uint32_t w, uint32_t h) {
    image::Image out(w, h, img.channels);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w * img.channels; ++x)
            out.pixels[size_t(y) * w * img.channels + x] = img.pixels[size_t(y) * img.width * img.channels + x];
    return out;
}

TEST(FrameExtent, ASmallerFrameIsTheRenderAtThatSize) {
    for (passes::ShadingPath path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility}) {
        SCOPED_TRACE(path == passes::ShadingPath::Forward ? "forward" : "visibility");
        passes::RenderOptions ro;
        ro.path = path;
        const test::Rendered small = test::renderScene(gridScene(160, 90, false), true, ro);
        ro.extent = {160, 90};
        const test::Rendered inBig = test::renderScene(gridScene(320, 180, false), true, ro);
        ASSERT_FALSE(small.ldr.empty());
        ASSERT_EQ(inBig.ldr.width, 320u);
        EXPECT_EQ(small.output.visibility, path == passes::ShadingPath::Visibility);
        EXPECT_EQ(inBig.output.visibility, small.output.visibility);
        // Byte for byte: every pass drew the frame's size (viewport, rectangles, levels of detail, the sky).
        EXPECT_EQ(topLeft(inBig.ldr, 160, 90).pixels, small.ldr.pixels);
        EXPECT_EQ(topLeft(inBig.hdr, 160, 90).pixels, small.hdr.pixels);
        EXPECT_EQ(inBig.output.triangles, small.output.triangles);
    }
}

TEST(FrameExtent, ASmallerFramesShadowsAreTheSameShadowsCoarser) {
    // The shadow map of the half-size frame: a 1024-texel square of the 2048 layer.
    passes::RenderOptions ro;
    ro.path = passes::ShadingPath::Forward;
    const test::Rendered full = test::renderScene(gridScene(160, 90, true), true, ro);
    const test::Rendered unshadowed = test::renderScene(gridScene(160, 90, false), true, ro);
    ro.extent = {160, 90};
    const test::Rendered half = test::renderScene(gridScene(320, 180, true), true, ro);
    ASSERT_FALSE(full.ldr.empty());
    ASSERT_FALSE(half.ldr.empty());
    const image::Image scaled = topLeft(half.ldr, 160, 90);
    auto a = image::compareImages(scaled, full.ldr);
    auto b = image::compareImages(scaled, unshadowed.ldr);
    auto c = image::compareImages(full.ldr, unshadowed.ldr);
    ASSERT_TRUE(a && b && c);
    // The shadows are there, where the full map puts them: the coarser map differs from the full one only along
    // the shadows' edges, far less than either differs from the image without shadows.
    EXPECT_GT(a->psnr, 30.0) << "against the full-size map";
    EXPECT_LT(c->psnr, 25.0) << "the shadows' own difference";
    EXPECT_GT(a->psnr, b->psnr + 8.0) << "against no shadows, " << b->psnr;
}

TEST(FrameExtent, ShadowTexelsMapTheLightsViewOntoTheLayersTopLeftSquare) {
    scene::Scene s = gridScene(320, 180, true);
    passes::EnvironmentInfo env;
    passes::FrameOptions fo;
    fo.width = 320;
    fo.height = 180;
    fo.shadowMapSize = 2048;
    const passes::FrameData whole = passes::buildFrame(s, env, fo);
    fo.shadowTexels = 512;
    const passes::FrameData square = passes::buildFrame(s, env, fo);
    ASSERT_EQ(whole.shadows.size(), 1u);
    ASSERT_EQ(square.shadows.size(), 1u);
    EXPECT_EQ(whole.shadows[0].texels, 2048u);
    EXPECT_EQ(square.shadows[0].texels, 512u);
    EXPECT_FLOAT_EQ(whole.frame.shadows[0].params.w, 1.0f);
    EXPECT_FLOAT_EQ(square.frame.shadows[0].params.w, 0.25f);
    // A texel of the quarter-size map spans 4x the world (to the fit's padding, a few texels of the map).
    EXPECT_NEAR(square.frame.shadows[0].params.y / whole.frame.shadows[0].params.y, 4.0f, 4.0f * 16.0f / 512.0f);
    // The scene's points (the box's corners, its centre) land in the square at a quarter of their place in the
    // whole layer (as above, to the padding) and at the same depth.
    const scene::Bounds b = s.model.bounds();
    for (int i = 0; i < 9; ++i) {
        const glm::vec3 p = i == 8 ? b.center()
                                   : glm::vec3((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y,
                                               (i & 4) ? b.max.z : b.min.z);
        const glm::vec4 cw = whole.shadows[0].viewProj * glm::vec4(p, 1.0f);
        const glm::vec4 cs = square.shadows[0].viewProj * glm::vec4(p, 1.0f);
        const glm::vec2 uw = glm::vec2(cw) / cw.w * 0.5f + 0.5f, us = glm::vec2(cs) / cs.w * 0.5f + 0.5f;
        SCOPED_TRACE(i);
        EXPECT_NEAR(us.x, uw.x * 0.25f, 0.25f * 16.0f / 512.0f);
        EXPECT_NEAR(us.y, uw.y * 0.25f, 0.25f * 16.0f / 512.0f);
        EXPECT_NEAR(cs.z / cs.w, cw.z / cw.w, 1e-5f);
        if (i == 8) {  // the grid's centre, in view: inside the square (corners out of view may lie beyond)
            EXPECT_GT(us.x, 0.0f);
            EXPECT_LT(us.x, 0.25f);
            EXPECT_GT(us.y, 0.0f);
            EXPECT_LT(us.y, 0.25f);
        }
    }
}

}  // namespace
}  // namespace prism
